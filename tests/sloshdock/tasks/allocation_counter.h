// Heap-allocation counting for the no-allocation tests of this test program: the replacement
// operator new lives in vector_env_test.cc (one definition per program).
#pragma once

namespace sloshdock::tasks::testing {

// Counts every operator new from now until StopCountingAllocations(), which returns the count.
void StartCountingAllocations();
long StopCountingAllocations();

}  // namespace sloshdock::tasks::testing
