// First lateral slosh mode of a spherical tank as an equivalent pendulum, by fill fraction
// (configs/reference/sphere_pendulum_first_mode.csv, provenance in configs/reference/README.md;
// docs/physics.md 4).
// A calibrated table (tank.slosh_table) has the same columns plus an optional sixth,
// damping_ratio, and after it an optional seventh, damping_exponent (the damping law's, see
// slosh_damping.h), and an eighth, quadratic_damping.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace sloshdock::dynamics {

// tank.slosh_table keywords for the compiled-in tables ("" is the SP-106 one as well).
inline constexpr const char* kSp106TableName = "builtin:sp106";
inline constexpr const char* kCfdTableName = "builtin:cfd";
// True when a tank.slosh_table value is a keyword ("builtin:..."), not a file path.
inline bool IsBuiltInTableName(const std::string& name) { return name.rfind("builtin:", 0) == 0; }

struct SpherePendulumRow {
  double fill_height_over_diameter = 0.0;  // h / (2R) [-]
  double volume_fraction = 0.0;            // V / V_tank [-]
  double frequency_parameter = 0.0;        // omega1^2 R / a [-]
  double slosh_mass_fraction = 0.0;        // m1 / m_L [-]
  double length_over_radius = 0.0;         // L1 / R [-]
  double damping_ratio = 0.0;              // zeta of the first mode [-]; 0 when not tabulated
  double damping_exponent = 0.0;           // c(a) proportional to a^exponent [-]; 0 when not tabulated
  double quadratic_damping = 0.0;          // q of the hinge torque q m1 L1^2 |w| w [-]; 0 when not tabulated
};

class SpherePendulumTable {
 public:
  // The table compiled into the library: the SP-106 first-mode pendulum.
  static const SpherePendulumTable& BuiltIn();
  // The CFD-calibrated table compiled into the library
  // (configs/reference/cfd_calibrated_slosh_table.csv; provenance in its comment lines).
  static const SpherePendulumTable& CfdCalibrated();
  // The compiled-in table a tank.slosh_table keyword names (kSp106TableName, kCfdTableName), or
  // null when `name` is not a keyword (a file path). Throws InputError naming `field` for an
  // unknown "builtin:" name.
  static const SpherePendulumTable* Named(const std::string& name, const std::string& field);
  // The CSV text behind a tank.slosh_table value: the compiled-in text of a keyword (or of "",
  // the SP-106 table), else the file's (InputError when it cannot be read).
  static std::string SourceText(const std::string& table_path);

  // Parses CSV text: comment lines start with '#', then one header line that must read
  // fill_height,volume_fraction,freq_param,slosh_mass_fraction,pendulum_length_over_R with an
  // optional sixth column damping_ratio and, after it, an optional seventh damping_exponent and
  // eighth quadratic_damping, then at least two data rows with every value finite and > 0,
  // damping ratios in (0, 1], damping exponents in [0, 1], quadratic damping in [0, 100] and
  // volume fractions increasing. Throws InputError naming
  // `origin` and the line on a wrong header or malformed or non-monotonic data.
  static SpherePendulumTable Parse(const std::string& csv_text, const std::string& origin);
  // Reads and parses a CSV file; throws InputError naming `path` when it cannot be read or
  // parsed.
  static SpherePendulumTable LoadFile(const std::string& path);

  // Linear interpolation in volume fraction; outside the tabulated range the end rows are used
  // (the table spans 0.7 % to 97 % fill).
  double SloshMassFraction(double volume_fraction) const;
  double LengthOverRadius(double volume_fraction) const;
  double FrequencyParameter(double volume_fraction) const;
  // True when the table has the sixth column damping_ratio.
  bool has_damping_ratio() const { return has_damping_ratio_; }
  // Damping ratio zeta [-] of the first mode, interpolated like the other columns. Only valid
  // when has_damping_ratio() (SLOSHDOCK_ASSERT).
  double DampingRatio(double volume_fraction) const;
  // The damping law's exponent, interpolated; 0 (a constant hinge coefficient) when the table
  // has no damping_exponent column.
  double DampingExponent(double volume_fraction) const;
  // The quadratic hinge damping q (torque q m1 L1^2 |w_rel| w_rel), interpolated; 0 without the
  // eighth column quadratic_damping.
  double QuadraticDamping(double volume_fraction) const;

  const std::vector<SpherePendulumRow>& rows() const { return rows_; }
  // The CSV text the table was parsed from (what a job's identity hashes) and where it came from
  // (Parse's `origin`: the file's path for LoadFile).
  const std::string& source_text() const { return source_text_; }
  const std::string& origin() const { return origin_; }

 private:
  double Interpolate(double volume_fraction, double SpherePendulumRow::*column) const;
  std::vector<SpherePendulumRow> rows_;
  bool has_damping_ratio_ = false;
  std::string source_text_;
  std::string origin_;
};

// The file a tank.slosh_table value names, read and parsed once (for a job's every episode:
// SloshSpec::table); null for a keyword or "" (a compiled-in table). Throws InputError
// "field '<field>' = '<path>': ..." when the file cannot be read or parsed.
std::shared_ptr<const SpherePendulumTable> LoadSloshTableFile(const std::string& table_path,
                                                              const std::string& field);

}  // namespace sloshdock::dynamics
