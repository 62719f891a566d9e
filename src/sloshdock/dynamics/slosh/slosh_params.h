// Equivalent mechanical model of the liquid in a spherical tank, docs/physics.md section 4:
// a fixed mass m0 at the tank centre plus a slosh mass m1 on a spherical pendulum of length L1
// hinged at the tank centre, with a viscous hinge torque of coefficient c opposing the
// pendulum's motion relative to the tank.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

namespace sloshdock::dynamics {

class SpherePendulumTable;  // sphere_pendulum_table.h

enum class SloshModelKind {
  kCoupled,  // pendulum coupled to the hub (default)
  kRigid,    // all liquid rigidly at the tank centre (no slosh), for ablations
  kFrozen,   // slosh mass locked to the tank at its initial direction, for ablations
};

struct SloshSpec {
  double radius = 0.5;               // tank radius R [m] [assumption, docs/physics.md 3]
  double fill = 0.5;                 // liquid volume / tank volume, in (0, 1) [-]
  double liquid_density = 900.0;     // [kg/m^3]
  double liquid_viscosity = 0.1;     // dynamic viscosity [Pa s]
  double surface_tension = 0.03;     // [N/m]; used for the Bond number in summaries
  SloshModelKind model = SloshModelKind::kCoupled;
  // Equivalent-pendulum table (CSV, see SpherePendulumTable::Parse) giving m1/mL, L1/R and
  // optionally the damping ratio by fill: a file, or a compiled-in table by keyword
  // (builtin:sp106, builtin:cfd; sphere_pendulum_table.h). Empty = builtin:sp106 (default of the
  // tanker; the docking tasks and commands default to builtin:cfd).
  std::string table_path;
  // The file table_path names, as it was read once for the job (ReadTankerSpec, a command's
  // --slosh-table; LoadSloshTableFile); null = read when a model is built (once per path and
  // process). Not a config key.
  std::shared_ptr<const SpherePendulumTable> table;
  // Damping ratio of the fixed-tank pendulum at the reference acceleration. Negative = from the
  // table's damping_ratio column when it has one, else the SP-106 correlation (default).
  double damping_ratio = -1.0;
  // Apparent acceleration [m/s^2] at which the damping ratio is evaluated and converted into a
  // hinge coefficient. Negative = the vehicle's single-axis full-thrust acceleration.
  double damping_reference_acceleration = -1.0;
  // Exponent of the damping law c(a) = c_ref (max(a, 1e-3 m/s^2) / a_ref)^exponent (slosh_damping.h),
  // in [0, 1]. Negative = the table's damping_exponent column, else 0 (a constant coefficient).
  double damping_exponent = -1.0;
  // Quadratic hinge damping q [-]: the hinge torque adds -q m1 L1^2 |w_rel| w_rel (w_rel the rod's
  // swing rate relative to the tank), dissipation that grows with the slosh speed. Negative = the
  // table's quadratic_damping column, else 0.
  double quadratic_damping = -1.0;
  // Multipliers of the table's slosh mass fraction, pendulum length and damping ratio (the
  // docking tasks' per-episode domain randomisation, task.slosh_*_scale; not config keys of the
  // tank). 1 = the table's values; the products are clamped to m1 <= m_L, L1 <= R, zeta <= 1.
  double slosh_mass_scale = 1.0;
  double length_scale = 1.0;
  double damping_scale = 1.0;
  // kFrozen only: body-frame direction from the tank centre to the locked slosh mass [-].
  Eigen::Vector3d frozen_direction = Eigen::Vector3d(-1.0, 0.0, 0.0);
};

// Derived, validated slosh parameters.
struct SloshParams {
  SloshModelKind model = SloshModelKind::kCoupled;
  double liquid_mass = 0.0;          // m_L = rho fill (4/3) pi R^3 [kg]
  double fixed_mass = 0.0;           // m0 at the tank centre [kg]
  double slosh_mass = 0.0;           // m1 on the pendulum [kg] (0 for kRigid)
  double pendulum_length = 0.0;      // L1 [m]
  double fill_height = 0.0;          // liquid depth h [m]
  double reference_acceleration = 0.0;  // a_ref [m/s^2]
  double damping_ratio = 0.0;        // zeta at a_ref [-]
  double hinge_damping = 0.0;        // c = 2 zeta m1 L1^2 sqrt(a_ref / L1) [N m s/rad], at a_ref
  // The damping law (slosh_damping.h): c(a) = hinge_damping (max(a, floor) / a_ref)^exponent with a
  // the control step's mean thrust acceleration. 0 = a constant coefficient.
  double damping_exponent = 0.0;     // [-]
  double damping_floor_acceleration = 1e-3;  // [m/s^2]
  double quadratic_damping = 0.0;    // c2 = q m1 L1^2 of the torque -c2 |w_rel| w_rel [N m s^2/rad^2]
  double bond_number = 0.0;          // rho a_ref R^2 / sigma [-]
  Eigen::Vector3d frozen_direction = Eigen::Vector3d(-1.0, 0.0, 0.0);  // unit, body (kFrozen)
};

// The table `spec.table` holds when it is still the one spec.table_path names (read once for the
// job), else null (a keyword, "", or a table of another path).
const SpherePendulumTable* LoadedSloshTable(const SloshSpec& spec);

// Builds the parameters; `default_reference_acceleration` [m/s^2] is used when the spec asks
// for the automatic value. Throws InputError naming `prefix`.field on bad input.
SloshParams BuildSloshParams(const SloshSpec& spec, double default_reference_acceleration,
                             const std::string& prefix);

SloshModelKind ParseSloshModelKind(const std::string& field, const std::string& text);
const char* ToString(SloshModelKind kind);

}  // namespace sloshdock::dynamics
