// The fields of one line of eval_state.txt (a finished episode's record, read on resume), taken
// in order. Every reader checks its field in full: a number that does not read to the end of its
// field, an integer out of range, or a missing field marks the record bad (ok() false), and the
// caller refuses the whole line. The values returned after a failure are meaningless.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace sloshdock::eval {

class RecordFields {
 public:
  // The line's whitespace-separated fields.
  explicit RecordFields(const std::string& line);

  std::size_t size() const { return items_.size(); }
  bool ok() const { return ok_; }
  // Marks the record bad when `condition` is false (a cross-field check of the caller).
  void Require(bool condition) { ok_ = ok_ && condition; }

  // A finite number, or also NaN when `nan_allowed` (NaN marks a missing value); infinities and
  // other non-finite values are refused either way.
  double Real(bool nan_allowed = false);
  // A number that may be anything strtod reads, NaN and infinities included.
  double RealOrNonFinite();
  // A whole number in [0, max]; out-of-range text (strtoll's ERANGE) is refused.
  long long Integer(long long max = std::numeric_limits<int>::max());
  // A whole number in [min, max], which may be negative.
  long long SignedInteger(long long min, long long max);
  // A seed: any 64-bit unsigned number, digits only (no sign, no blanks).
  unsigned long long Seed();

 private:
  // The next field, or nullptr (and the record bad) when there is none.
  const std::string* Next();

  std::vector<std::string> items_;
  std::size_t next_ = 0;
  bool ok_ = true;
};

}  // namespace sloshdock::eval
