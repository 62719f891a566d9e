#include "sloshdock/common/spec_fields.h"

#include <cmath>
#include <filesystem>

namespace sloshdock {

namespace {

// `path` made absolute: a relative one is taken from `folder` ("" = the current directory).
std::string AbsolutePath(const std::string& folder, const std::string& path) {
  std::filesystem::path resolved(path);
  if (resolved.is_relative() && !folder.empty()) resolved = std::filesystem::path(folder) / resolved;
  return std::filesystem::absolute(resolved).lexically_normal().string();
}

bool IsBuiltInName(const std::string& text) { return text.rfind("builtin:", 0) == 0; }

// A YAML scalar for a path: plain when that is unambiguous, else double-quoted.
std::string QuotedPath(const std::string& path) {
  const bool plain =
      !path.empty() && path.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                              "0123456789/._-+") == std::string::npos;
  if (plain) return path;
  std::string quoted = "\"";
  for (char c : path) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace

void Allowed::Check(const std::string& field, double value) const {
  switch (kind_) {
    case Kind::kAny: return;
    case Kind::kFinite: return RequireFinite(field, value);
    case Kind::kPositive: return RequirePositive(field, value);
    case Kind::kNonNegative: return RequireNonNegative(field, value);
    case Kind::kClosed: return RequireInRange(field, value, lo_, hi_);
    case Kind::kOpen: return RequireInOpenRange(field, value, lo_, hi_);
    case Kind::kLeftOpen:
      if (!(std::isfinite(value) && value > lo_ && value <= hi_)) {
        ThrowOutOfRange(field, value, "(" + FormatNumber(lo_) + ", " + FormatNumber(hi_) + "]");
      }
      return;
    case Kind::kRightOpen:
      if (!(std::isfinite(value) && value >= lo_ && value < hi_)) {
        const std::string hi = hi_field_.empty() ? FormatNumber(hi_) : hi_field_ + " = " + FormatNumber(hi_);
        ThrowOutOfRange(field, value, "[" + FormatNumber(lo_) + ", " + hi + ")");
      }
      return;
  }
}

void SpecReader::NumberOrAuto(const std::string& name, double* value, AutoWrite, NumberStyle) {
  if (!node().Has(name)) return;
  try {
    node().Read(name, value);
  } catch (const InputError&) {
    std::string text;
    node().Read(name, &text);
    if (text != "auto") {
      throw InputError("field '" + node().PathOf(name) + "' = '" + text +
                       "' is not allowed: allowed a number or auto");
    }
    *value = -1.0;
  }
}

void SpecReader::List(const std::string& name, double* values, int size, Allowed, NumberStyle,
                      bool one_for_all) {
  if (!node().Has(name)) return;
  Eigen::VectorXd read = Eigen::Map<const Eigen::VectorXd>(values, size);
  if (one_for_all) {
    node().ReadNumberOrVector(name, size, &read);
  } else {
    node().ReadVector(name, size, &read);
  }
  for (int i = 0; i < size; ++i) values[i] = read[i];
}

void SpecReader::Range(const std::string& name, NumberOrRange* value, Allowed) {
  if (!node().Has(name)) return;
  Eigen::VectorXd read(2);
  node().ReadNumberOrVector(name, 2, &read);
  *value = NumberOrRange(read[0], read[1]);
}

void SpecValidator::Range(const std::string& name, NumberOrRange* value, Allowed each) {
  if (!value->drawn()) {
    each.Check(FieldName(name), value->low);
    return;
  }
  each.Check(FieldName(name) + "[0]", value->low);
  each.Check(FieldName(name) + "[1]", value->high);
  if (!(value->low < value->high)) {
    throw InputError("field '" + FieldName(name) + "' = [" + FormatNumber(value->low) + ", " +
                     FormatNumber(value->high) + "] is not a range: allowed [low, high] with low <= high");
  }
}

void SpecReader::Path(const std::string& name, std::string* value, EmptyPath) {
  if (!node().Has(name)) return;
  std::string text;
  node().Read(name, &text);
  *value = text.empty() || IsBuiltInName(text) ? text : AbsolutePath(config_folder_, text);
}

std::string SpecYamlWriter::Format(double value, NumberStyle style) {
  if (style == NumberStyle::kShortest) return FormatNumber(value);
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

void SpecYamlWriter::NumberOrAuto(const std::string& name, double* value, AutoWrite write,
                                  NumberStyle style) {
  if (*value >= 0.0) return Line(name, Format(*value, style));
  if (write == AutoWrite::kWritten) Line(name, "auto");
}

void SpecYamlWriter::List(const std::string& name, double* values, int size, Allowed, NumberStyle style,
                          bool) {
  std::string text = "[";
  for (int i = 0; i < size; ++i) text += (i ? ", " : "") + Format(values[i], style);
  Line(name, text + "]");
}

void SpecYamlWriter::Path(const std::string& name, std::string* value, EmptyPath empty) {
  if (!value->empty()) return Line(name, QuotedPath(*value));
  if (empty == EmptyPath::kQuotedEmpty) Line(name, "\"\"");
}

void SpecYamlWriter::Key(const std::string& name) {
  if (flow_) {
    out_ << (first_ ? "" : ", ") << name << ":";
  } else {
    out_ << indent_ << name << ":";
  }
  first_ = false;
}

void SpecYamlWriter::Line(const std::string& name, const std::string& value) {
  Key(name);
  out_ << " " << value;
  if (!flow_) out_ << "\n";
}

}  // namespace sloshdock
