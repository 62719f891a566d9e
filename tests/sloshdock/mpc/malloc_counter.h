// The mpc test program's heap-allocation counter, defined with the interposed malloc in
// riccati_ipm_solver_test.cc: every malloc while g_count_mallocs is set adds one to g_mallocs.
#pragma once

#include <atomic>

namespace sloshdock::mpc::testing {

extern std::atomic<bool> g_count_mallocs;
extern std::atomic<long> g_mallocs;

}  // namespace sloshdock::mpc::testing
