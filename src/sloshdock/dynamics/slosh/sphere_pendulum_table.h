// First lateral slosh mode of a spherical tank as an equivalent pendulum, by fill fraction
// (configs/reference/sphere_pendulum_first_mode.csv, a copy of shared/reference; PHYSICS.md 4).
#pragma once

#include <string>
#include <vector>

namespace sloshdock::dynamics {

struct SpherePendulumRow {
  double fill_height_over_diameter = 0.0;  // h / (2R) [-]
  double volume_fraction = 0.0;            // V / V_tank [-]
  double frequency_parameter = 0.0;        // omega1^2 R / a [-]
  double slosh_mass_fraction = 0.0;        // m1 / m_L [-]
  double length_over_radius = 0.0;         // L1 / R [-]
};

class SpherePendulumTable {
 public:
  // The table compiled into the library.
  static const SpherePendulumTable& BuiltIn();
  // Parses CSV text (comment lines start with '#', one header line). Throws InputError naming
  // `origin` and the line on malformed or non-monotonic data.
  static SpherePendulumTable Parse(const std::string& csv_text, const std::string& origin);
  static SpherePendulumTable LoadFile(const std::string& path);

  // Linear interpolation in volume fraction; outside the tabulated range the end rows are used
  // (the table spans 0.7 % to 97 % fill).
  double SloshMassFraction(double volume_fraction) const;
  double LengthOverRadius(double volume_fraction) const;
  double FrequencyParameter(double volume_fraction) const;

  const std::vector<SpherePendulumRow>& rows() const { return rows_; }

 private:
  double Interpolate(double volume_fraction, double SpherePendulumRow::*column) const;
  std::vector<SpherePendulumRow> rows_;
};

}  // namespace sloshdock::dynamics
