#include "sloshdock/eval/record_fields.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace sloshdock::eval {

RecordFields::RecordFields(const std::string& line) {
  std::istringstream in(line);
  for (std::string item; in >> item;) items_.push_back(item);
}

const std::string* RecordFields::Next() {
  if (next_ >= items_.size()) {
    ok_ = false;
    return nullptr;
  }
  return &items_[next_++];
}

double RecordFields::RealOrNonFinite() {
  const std::string* text = Next();
  if (text == nullptr) return 0.0;
  char* end = nullptr;
  const double value = std::strtod(text->c_str(), &end);
  Require(end == text->c_str() + text->size());
  return value;
}

double RecordFields::Real(bool nan_allowed) {
  const double value = RealOrNonFinite();
  Require(std::isfinite(value) || (nan_allowed && std::isnan(value)));
  return value;
}

long long RecordFields::Integer(long long max) { return SignedInteger(0, max); }

long long RecordFields::SignedInteger(long long min, long long max) {
  const std::string* text = Next();
  if (text == nullptr) return 0;
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text->c_str(), &end, 10);
  Require(end == text->c_str() + text->size() && errno != ERANGE && value >= min && value <= max);
  return value;
}

unsigned long long RecordFields::Seed() {
  const std::string* text = Next();
  if (text == nullptr) return 0;
  char* end = nullptr;
  errno = 0;
  const unsigned long long value = std::strtoull(text->c_str(), &end, 10);
  Require(!text->empty() && (*text)[0] >= '0' && (*text)[0] <= '9' &&
          end == text->c_str() + text->size() && errno != ERANGE);
  return value;
}

}  // namespace sloshdock::eval
