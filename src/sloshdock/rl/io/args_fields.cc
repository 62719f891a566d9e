// The four field visitors of args_fields.h. Torch-free: the CLI and the tests use them without
// libtorch's headers.
#include "sloshdock/rl/io/args_fields.h"

#include <cmath>
#include <iomanip>
#include <limits>

#include "sloshdock/common/error.h"

namespace sloshdock::rl {

namespace {

std::string Interval(double lo, double hi) {
  return "[" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]";
}

std::string JoinChoices(const std::vector<std::string>& choices, const char* separator) {
  std::string joined;
  for (const std::string& choice : choices) joined += (joined.empty() ? "" : separator) + choice;
  return joined;
}

std::string IntListText(const std::vector<int>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    text += (i == 0 ? "" : ", ") + std::to_string(values[i]);
  }
  return text + "]";
}

// A whole number in [lo, hi], or InputError "field 'x' = 2.5 must be a whole number in [lo, hi]".
// Values that are whole but outside the range get the common out-of-range message.
void RequireWhole(const std::string& field, double value, double lo, double hi) {
  if (!std::isfinite(value) || value != std::floor(value)) {
    throw InputError("field '" + field + "' = " + FormatNumber(value) +
                     " must be a whole number in " + Interval(lo, hi));
  }
  if (value < lo || value > hi) ThrowOutOfRange(field, value, Interval(lo, hi));
}

// Every range in the Args structs fits the integer type of its field; a range that does not is
// a bug in the struct, not bad input.
template <class Integer>
void CheckRangeFitsType(double lo, double hi) {
  SLOSHDOCK_ASSERT(lo >= static_cast<double>(std::numeric_limits<Integer>::min()) &&
                       hi <= static_cast<double>(std::numeric_limits<Integer>::max()) && lo <= hi,
                   "an Args integer range does not fit its type");
}

void RequireChoice(const std::string& field, const std::string& value,
                   const std::vector<std::string>& choices) {
  for (const std::string& choice : choices) {
    if (value == choice) return;
  }
  throw InputError("field '" + field + "' = '" + value + "' is not allowed: allowed " +
                   JoinChoices(choices, ", "));
}

void RequireIntList(const std::string& field, const std::vector<double>& values, double lo,
                    double hi) {
  if (values.empty()) {
    throw InputError("field '" + field + "' is an empty list: allowed one or more whole numbers in " +
                     Interval(lo, hi));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    RequireWhole(field + "[" + std::to_string(i) + "]", values[i], lo, hi);
  }
}

template <class Integer>
void ReadInteger(const ConfigNode& node, const char* name, Integer* value, double lo, double hi) {
  CheckRangeFitsType<Integer>(lo, hi);
  if (!node.Has(name)) return;
  double number = static_cast<double>(*value);
  node.Read(name, &number);
  RequireWhole(node.PathOf(name), number, lo, hi);
  *value = static_cast<Integer>(number);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// ArgsYamlReader: only the keys present in the file are read (and so marked used).

void ArgsYamlReader::Int(const char* name, std::int64_t* value, double lo, double hi,
                         const char*) {
  ReadInteger(node_, name, value, lo, hi);
}

void ArgsYamlReader::Int(const char* name, int* value, double lo, double hi, const char*) {
  ReadInteger(node_, name, value, lo, hi);
}

void ArgsYamlReader::Real(const char* name, double* value, double lo, double hi, const char*) {
  if (!node_.Has(name)) return;
  double number = *value;
  node_.Read(name, &number);
  RequireInRange(node_.PathOf(name), number, lo, hi);
  *value = number;
}

void ArgsYamlReader::Bool(const char* name, bool* value, const char*) { node_.Read(name, value); }

void ArgsYamlReader::Choice(const char* name, std::string* value,
                            const std::vector<std::string>& choices, const char*) {
  node_.ReadChoice(name, choices, value);
}

void ArgsYamlReader::IntList(const char* name, std::vector<int>* value, double lo, double hi,
                             const char*) {
  CheckRangeFitsType<int>(lo, hi);
  if (!node_.Has(name)) return;
  std::vector<double> numbers;
  node_.Read(name, &numbers);
  RequireIntList(node_.PathOf(name), numbers, lo, hi);
  value->assign(numbers.begin(), numbers.end());
}

// ---------------------------------------------------------------------------------------------
// ArgsValidator: the reader's checks on values set in code. The prefix is prepended to each
// field name as given (pass "ppo." to get "ppo.gamma").

void ArgsValidator::Int(const char* name, std::int64_t* value, double lo, double hi,
                        const char*) {
  CheckRangeFitsType<std::int64_t>(lo, hi);
  RequireWhole(prefix_ + name, static_cast<double>(*value), lo, hi);
}

void ArgsValidator::Int(const char* name, int* value, double lo, double hi, const char*) {
  CheckRangeFitsType<int>(lo, hi);
  RequireWhole(prefix_ + name, static_cast<double>(*value), lo, hi);
}

void ArgsValidator::Real(const char* name, double* value, double lo, double hi, const char*) {
  RequireInRange(prefix_ + name, *value, lo, hi);
}

void ArgsValidator::Choice(const char* name, std::string* value,
                           const std::vector<std::string>& choices, const char*) {
  RequireChoice(prefix_ + name, *value, choices);
}

void ArgsValidator::IntList(const char* name, std::vector<int>* value, double lo, double hi,
                            const char*) {
  CheckRangeFitsType<int>(lo, hi);
  RequireIntList(prefix_ + name, std::vector<double>(value->begin(), value->end()), lo, hi);
}

// ---------------------------------------------------------------------------------------------
// ArgsYamlWriter: "name: value  # doc"; numbers in their shortest round-trip form.

void ArgsYamlWriter::Int(const char* name, std::int64_t* value, double, double, const char* doc) {
  out_ << name << ": " << *value << "  # " << doc << "\n";
}

void ArgsYamlWriter::Int(const char* name, int* value, double, double, const char* doc) {
  out_ << name << ": " << *value << "  # " << doc << "\n";
}

void ArgsYamlWriter::Real(const char* name, double* value, double, double, const char* doc) {
  out_ << name << ": " << FormatNumber(*value) << "  # " << doc << "\n";
}

void ArgsYamlWriter::Bool(const char* name, bool* value, const char* doc) {
  out_ << name << ": " << (*value ? "true" : "false") << "  # " << doc << "\n";
}

void ArgsYamlWriter::Choice(const char* name, std::string* value,
                            const std::vector<std::string>&, const char* doc) {
  out_ << name << ": " << *value << "  # " << doc << "\n";
}

void ArgsYamlWriter::IntList(const char* name, std::vector<int>* value, double, double,
                             const char* doc) {
  out_ << name << ": " << IntListText(*value) << "  # " << doc << "\n";
}

// ---------------------------------------------------------------------------------------------
// ArgsHelpWriter: "  name  (default X; range [lo, hi])  doc", columns padded to fixed widths
// wide enough for the longest names and defaults of PpoArgs and SacArgs.

void ArgsHelpWriter::Line(const char* name, const std::string& value, const std::string& range,
                          const char* doc) {
  constexpr int kNameWidth = 26;
  constexpr int kDefaultWidth = 44;
  const std::string middle = "(default " + value + (range.empty() ? "" : "; " + range) + ")";
  out_ << "  " << std::left << std::setw(kNameWidth) << name << "  " << std::setw(kDefaultWidth)
       << middle << "  " << doc << "\n";
}

void ArgsHelpWriter::Int(const char* name, std::int64_t* value, double lo, double hi,
                         const char* doc) {
  Line(name, std::to_string(*value), "range " + Interval(lo, hi), doc);
}

void ArgsHelpWriter::Int(const char* name, int* value, double lo, double hi, const char* doc) {
  Line(name, std::to_string(*value), "range " + Interval(lo, hi), doc);
}

void ArgsHelpWriter::Real(const char* name, double* value, double lo, double hi,
                          const char* doc) {
  Line(name, FormatNumber(*value), "range " + Interval(lo, hi), doc);
}

void ArgsHelpWriter::Bool(const char* name, bool* value, const char* doc) {
  Line(name, *value ? "true" : "false", "true|false", doc);
}

void ArgsHelpWriter::Choice(const char* name, std::string* value,
                            const std::vector<std::string>& choices, const char* doc) {
  Line(name, *value, "one of " + JoinChoices(choices, "|"), doc);
}

void ArgsHelpWriter::IntList(const char* name, std::vector<int>* value, double lo, double hi,
                             const char* doc) {
  Line(name, IntListText(*value), "each in " + Interval(lo, hi), doc);
}

}  // namespace sloshdock::rl
