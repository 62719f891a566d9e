#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"

namespace sloshdock::embedded {
extern const char* const kSpherePendulumFirstModeCsv;
extern const char* const kCfdCalibratedSloshCsv;
}

namespace sloshdock::dynamics {

const SpherePendulumTable& SpherePendulumTable::BuiltIn() {
  static const SpherePendulumTable table =
      Parse(embedded::kSpherePendulumFirstModeCsv, "built-in sphere_pendulum_first_mode.csv");
  return table;
}

const SpherePendulumTable& SpherePendulumTable::CfdCalibrated() {
  static const SpherePendulumTable table =
      Parse(embedded::kCfdCalibratedSloshCsv, "built-in cfd_calibrated_slosh_table.csv");
  return table;
}

const SpherePendulumTable* SpherePendulumTable::Named(const std::string& name, const std::string& field) {
  if (!IsBuiltInTableName(name)) return nullptr;
  if (name == kSp106TableName) return &BuiltIn();
  if (name == kCfdTableName) return &CfdCalibrated();
  throw InputError("field '" + field + "' = '" + name + "' is not allowed: allowed " + kSp106TableName + ", " +
                   kCfdTableName + " or a table file");
}

std::string SpherePendulumTable::SourceText(const std::string& table_path) {
  if (table_path.empty() || table_path == kSp106TableName) return embedded::kSpherePendulumFirstModeCsv;
  if (table_path == kCfdTableName) return embedded::kCfdCalibratedSloshCsv;
  return ReadTextFile(table_path, "slosh table");
}

namespace {

// The column names of the header line; the sixth to eighth are optional, in order.
constexpr const char* kColumns[] = {"fill_height", "volume_fraction", "freq_param",
                                    "slosh_mass_fraction", "pendulum_length_over_R",
                                    "damping_ratio", "damping_exponent", "quadratic_damping"};
constexpr std::size_t kRequiredColumns = 5;
constexpr std::size_t kDampingColumns = 6;
constexpr std::size_t kExponentColumns = 7;
constexpr std::size_t kAllColumns = 8;

// "fill_height,...,pendulum_length_over_R[,damping_ratio[,damping_exponent[,quadratic_damping]]]",
// for messages.
std::string ExpectedHeader() {
  std::string header;
  for (std::size_t c = 0; c < kAllColumns; ++c) {
    if (c >= kRequiredColumns) header += "[";
    header += (c > 0 ? "," : "") + std::string(kColumns[c]);
  }
  return header + "]]]";
}

// A line's comma-separated cells, with surrounding spaces trimmed.
std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream fields(line);
  std::string cell;
  while (std::getline(fields, cell, ',')) {
    const auto first = cell.find_first_not_of(" \t");
    const auto last = cell.find_last_not_of(" \t");
    cells.push_back(first == std::string::npos ? std::string()
                                               : cell.substr(first, last - first + 1));
  }
  return cells;
}

}  // namespace

SpherePendulumTable SpherePendulumTable::Parse(const std::string& csv_text,
                                               const std::string& origin) {
  SpherePendulumTable table;
  table.source_text_ = csv_text;
  table.origin_ = origin;
  std::istringstream in(csv_text);
  std::string line;
  int line_number = 0;
  bool header_seen = false;
  std::size_t columns = kRequiredColumns;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string where = origin + " line " + std::to_string(line_number);

    // The header: the five column names, optionally damping_ratio as a sixth.
    if (!header_seen) {
      header_seen = true;
      const std::vector<std::string> names = SplitCells(line);
      bool match = names.size() >= kRequiredColumns && names.size() <= kAllColumns;
      for (std::size_t c = 0; match && c < names.size(); ++c) match = names[c] == kColumns[c];
      if (!match) {
        throw InputError(where + ": header '" + line + "' is not allowed: expected " +
                         ExpectedHeader());
      }
      columns = names.size();
      table.has_damping_ratio_ = columns >= kDampingColumns;
      continue;
    }

    // One number per header column on each data line.
    std::vector<double> values;
    for (const std::string& cell : SplitCells(line)) {
      try {
        std::size_t used = 0;
        values.push_back(std::stod(cell, &used));
        if (used != cell.size()) throw std::invalid_argument(cell);
      } catch (const std::exception&) {
        throw InputError(where + ": '" + cell + "' is not a number");
      }
    }
    if (values.size() != columns) {
      throw InputError(where + ": expected " + std::to_string(columns) + " columns, got " +
                       std::to_string(values.size()));
    }
    for (std::size_t c = 0; c < kRequiredColumns; ++c) {
      if (!std::isfinite(values[c]) || values[c] <= 0.0) {
        throw InputError(where + ": values must be finite and > 0");
      }
    }
    SpherePendulumRow row{values[0], values[1], values[2], values[3], values[4]};
    // A damping ratio of a real, under-damped to critically damped mode.
    if (table.has_damping_ratio_) {
      row.damping_ratio = values[5];
      if (!(row.damping_ratio > 0.0 && row.damping_ratio <= 1.0)) {
        throw InputError(where + ": damping_ratio = " + FormatNumber(row.damping_ratio) +
                         " is out of range: allowed (0, 1]");
      }
    }
    if (columns >= kExponentColumns) {
      row.damping_exponent = values[6];
      if (!(row.damping_exponent >= 0.0 && row.damping_exponent <= 1.0)) {
        throw InputError(where + ": damping_exponent = " + FormatNumber(row.damping_exponent) +
                         " is out of range: allowed [0, 1]");
      }
    }
    if (columns == kAllColumns) {
      row.quadratic_damping = values[7];
      if (!(row.quadratic_damping >= 0.0 && row.quadratic_damping <= 100.0)) {
        throw InputError(where + ": quadratic_damping = " + FormatNumber(row.quadratic_damping) +
                         " is out of range: allowed [0, 100]");
      }
    }
    if (!table.rows_.empty() && row.volume_fraction <= table.rows_.back().volume_fraction) {
      throw InputError(where + ": volume fractions must increase");
    }
    table.rows_.push_back(row);
  }
  if (!header_seen) {
    throw InputError(origin + ": no header line: expected " + ExpectedHeader());
  }
  if (table.rows_.size() < 2) throw InputError(origin + ": fewer than two data rows");
  return table;
}

SpherePendulumTable SpherePendulumTable::LoadFile(const std::string& path) {
  return Parse(ReadTextFile(path, "slosh table"), path);
}

std::shared_ptr<const SpherePendulumTable> LoadSloshTableFile(const std::string& table_path,
                                                              const std::string& field) {
  if (table_path.empty() || SpherePendulumTable::Named(table_path, field) != nullptr) return nullptr;
  try {
    return std::make_shared<const SpherePendulumTable>(SpherePendulumTable::LoadFile(table_path));
  } catch (const InputError& e) {
    throw InputError("field '" + field + "' = '" + table_path + "': " + e.what());
  }
}

double SpherePendulumTable::Interpolate(double volume_fraction,
                                        double SpherePendulumRow::*column) const {
  if (volume_fraction <= rows_.front().volume_fraction) return rows_.front().*column;
  if (volume_fraction >= rows_.back().volume_fraction) return rows_.back().*column;
  const auto upper = std::upper_bound(
      rows_.begin(), rows_.end(), volume_fraction,
      [](double v, const SpherePendulumRow& row) { return v < row.volume_fraction; });
  const auto lower = upper - 1;
  const double weight =
      (volume_fraction - lower->volume_fraction) / (upper->volume_fraction - lower->volume_fraction);
  return (1.0 - weight) * ((*lower).*column) + weight * ((*upper).*column);
}

double SpherePendulumTable::SloshMassFraction(double v) const {
  return Interpolate(v, &SpherePendulumRow::slosh_mass_fraction);
}
double SpherePendulumTable::LengthOverRadius(double v) const {
  return Interpolate(v, &SpherePendulumRow::length_over_radius);
}
double SpherePendulumTable::FrequencyParameter(double v) const {
  return Interpolate(v, &SpherePendulumRow::frequency_parameter);
}
double SpherePendulumTable::QuadraticDamping(double v) const {
  return Interpolate(v, &SpherePendulumRow::quadratic_damping);
}

double SpherePendulumTable::DampingExponent(double v) const {
  return Interpolate(v, &SpherePendulumRow::damping_exponent);
}

double SpherePendulumTable::DampingRatio(double v) const {
  SLOSHDOCK_ASSERT(has_damping_ratio_, "DampingRatio() of a table without a damping_ratio column");
  return Interpolate(v, &SpherePendulumRow::damping_ratio);
}

}  // namespace sloshdock::dynamics
