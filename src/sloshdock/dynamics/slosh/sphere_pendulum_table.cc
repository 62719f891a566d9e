#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"

namespace sloshdock::embedded {
extern const char* const kSpherePendulumFirstModeCsv;
}

namespace sloshdock::dynamics {

const SpherePendulumTable& SpherePendulumTable::BuiltIn() {
  static const SpherePendulumTable table =
      Parse(embedded::kSpherePendulumFirstModeCsv, "built-in sphere_pendulum_first_mode.csv");
  return table;
}

SpherePendulumTable SpherePendulumTable::Parse(const std::string& csv_text,
                                               const std::string& origin) {
  SpherePendulumTable table;
  std::istringstream in(csv_text);
  std::string line;
  int line_number = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      header_seen = true;
      continue;
    }
    // Five comma-separated numbers per data line.
    std::istringstream fields(line);
    std::string cell;
    std::vector<double> values;
    while (std::getline(fields, cell, ',')) {
      try {
        std::size_t used = 0;
        values.push_back(std::stod(cell, &used));
      } catch (const std::exception&) {
        throw InputError(origin + " line " + std::to_string(line_number) + ": '" + cell +
                         "' is not a number");
      }
    }
    if (values.size() != 5) {
      throw InputError(origin + " line " + std::to_string(line_number) + ": expected 5 columns, got " +
                       std::to_string(values.size()));
    }
    for (double v : values) {
      if (!std::isfinite(v) || v <= 0.0) {
        throw InputError(origin + " line " + std::to_string(line_number) +
                         ": values must be finite and > 0");
      }
    }
    const SpherePendulumRow row{values[0], values[1], values[2], values[3], values[4]};
    if (!table.rows_.empty() && row.volume_fraction <= table.rows_.back().volume_fraction) {
      throw InputError(origin + " line " + std::to_string(line_number) +
                       ": volume fractions must increase");
    }
    table.rows_.push_back(row);
  }
  if (table.rows_.size() < 2) throw InputError(origin + ": fewer than two data rows");
  return table;
}

SpherePendulumTable SpherePendulumTable::LoadFile(const std::string& path) {
  return Parse(ReadTextFile(path, "slosh table"), path);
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

}  // namespace sloshdock::dynamics
