// One CSV row of the CLI's tables (history.csv, episodes.csv): values are appended in column
// order and the row is ended once, so every command formats numbers the same way
// ({:.10g}: enough digits to reproduce a metric to 1e-9 relative).
#pragma once

#include <fmt/format.h>

#include <Eigen/Core>
#include <cmath>
#include <iterator>
#include <string>

namespace sloshdock::eval {

class CsvRow {
 public:
  explicit CsvRow(std::string* csv) : csv_(csv) {}
  CsvRow(const CsvRow&) = delete;
  CsvRow& operator=(const CsvRow&) = delete;
  ~CsvRow() { End(); }

  CsvRow& Add(double value) {
    Separate();
    fmt::format_to(std::back_inserter(row_), "{:.10g}", value);
    return *this;
  }
  CsvRow& Add(int value) {
    Separate();
    fmt::format_to(std::back_inserter(row_), "{}", value);
    return *this;
  }
  CsvRow& Add(bool value) { return Add(value ? 1 : 0); }
  CsvRow& Add(unsigned long long value) {
    Separate();
    fmt::format_to(std::back_inserter(row_), "{}", value);
    return *this;
  }
  CsvRow& Add(const std::string& text) {
    Separate();
    row_.append(text.data(), text.data() + text.size());
    return *this;
  }
  CsvRow& Add(const char* text) { return Add(std::string(text)); }
  // A value that may be missing: an empty cell when it is not finite.
  CsvRow& AddOptional(double value) {
    if (std::isfinite(value)) return Add(value);
    Separate();
    return *this;
  }
  // Every entry of a vector or matrix, in storage order.
  template <class Derived>
  CsvRow& AddAll(const Eigen::DenseBase<Derived>& values) {
    for (Eigen::Index i = 0; i < values.size(); ++i) Add(static_cast<double>(values.derived()(i)));
    return *this;
  }
  // Appends the row and its newline to the CSV text (also done by the destructor).
  void End() {
    if (csv_ == nullptr) return;
    row_.push_back('\n');
    csv_->append(row_.data(), row_.size());
    csv_ = nullptr;
  }

 private:
  void Separate() {
    if (!first_) row_.push_back(',');
    first_ = false;
  }

  std::string* csv_;
  fmt::memory_buffer row_;
  bool first_ = true;
};

}  // namespace sloshdock::eval
