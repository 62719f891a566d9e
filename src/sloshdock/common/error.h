// Error channels of sloshdock (docs/design.md rule 4).
//
// Bugs abort through SLOSHDOCK_ASSERT with file and line. Bad input (a config value, a file,
// a command-line argument) throws InputError, whose message names the field, the value and
// the allowed range; the CLI catches it once and prints it as one line. Algorithmic outcomes
// (an infeasible QP, a NaN state, a terminated episode) are enums and counters in results,
// never exceptions.
#pragma once

#include <stdexcept>
#include <string>

namespace sloshdock {

// Bad user input. The message is complete and fit to print on one line.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// Formats "field 'name' = value is out of range: allowed range" and throws InputError.
[[noreturn]] void ThrowOutOfRange(const std::string& field, double value,
                                  const std::string& allowed_range);

// Each check throws InputError naming the field when the value is NaN/inf or outside the range.
void RequireFinite(const std::string& field, double value);
void RequirePositive(const std::string& field, double value);
void RequireNonNegative(const std::string& field, double value);
// Closed interval [lo, hi].
void RequireInRange(const std::string& field, double value, double lo, double hi);
// Open interval (lo, hi).
void RequireInOpenRange(const std::string& field, double value, double lo, double hi);

// Formats a double for messages: shortest form that round-trips ("0.3", "1e-09", "nan").
std::string FormatNumber(double value);

namespace detail {
[[noreturn]] void AssertFail(const char* expression, const char* file, int line,
                             const char* message);
}  // namespace detail

}  // namespace sloshdock

// Programming-error check, active in every build type: prints file and line and aborts.
#define SLOSHDOCK_ASSERT(cond, message)                                          \
  do {                                                                           \
    if (!(cond)) ::sloshdock::detail::AssertFail(#cond, __FILE__, __LINE__, message); \
  } while (0)
