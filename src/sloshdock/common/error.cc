#include "sloshdock/common/error.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace sloshdock {

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // Shortest representation that reads back to the same double ("-250", "0.3", "1e-09").
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

void ThrowOutOfRange(const std::string& field, double value, const std::string& allowed_range) {
  throw InputError("field '" + field + "' = " + FormatNumber(value) +
                   " is out of range: allowed " + allowed_range);
}

void RequireFinite(const std::string& field, double value) {
  if (!std::isfinite(value)) ThrowOutOfRange(field, value, "a finite number");
}

void RequirePositive(const std::string& field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) ThrowOutOfRange(field, value, "> 0");
}

void RequireNonNegative(const std::string& field, double value) {
  if (!(std::isfinite(value) && value >= 0.0)) ThrowOutOfRange(field, value, ">= 0");
}

void RequireInRange(const std::string& field, double value, double lo, double hi) {
  if (!(std::isfinite(value) && value >= lo && value <= hi)) {
    ThrowOutOfRange(field, value, "[" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
  }
}

void RequireInOpenRange(const std::string& field, double value, double lo, double hi) {
  if (!(std::isfinite(value) && value > lo && value < hi)) {
    ThrowOutOfRange(field, value, "(" + FormatNumber(lo) + ", " + FormatNumber(hi) + ")");
  }
}

namespace detail {
void AssertFail(const char* expression, const char* file, int line, const char* message) {
  std::fprintf(stderr, "sloshdock internal error at %s:%d: %s (%s)\n", file, line, message,
               expression);
  std::abort();
}
}  // namespace detail

}  // namespace sloshdock
