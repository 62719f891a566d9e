#include "sloshdock/dynamics/slosh/slosh_params.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include "sloshdock/common/error.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/slosh/slosh_damping.h"
#include "sloshdock/dynamics/slosh/slosh_spec_fields.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"

namespace sloshdock::dynamics {

namespace {

// The table of `spec`: the built-in one, or the file table_path, loaded once per path and
// process (thousands of episodes build models, from several threads).
const SpherePendulumTable& PendulumTableOf(const SloshSpec& spec, const std::string& prefix) {
  if (spec.table_path.empty()) return SpherePendulumTable::BuiltIn();
  if (const SpherePendulumTable* loaded = LoadedSloshTable(spec)) return *loaded;
  if (const SpherePendulumTable* named = SpherePendulumTable::Named(spec.table_path, prefix + ".slosh_table")) {
    return *named;
  }
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<const SpherePendulumTable>> tables;
  std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<const SpherePendulumTable>& table = tables[spec.table_path];
  if (table == nullptr) {
    try {
      table = std::make_unique<const SpherePendulumTable>(
          SpherePendulumTable::LoadFile(spec.table_path));
    } catch (const InputError& e) {
      tables.erase(spec.table_path);
      throw InputError("field '" + prefix + ".slosh_table' = '" + spec.table_path + "': " +
                       e.what());
    }
  }
  return *table;
}

}  // namespace

const SpherePendulumTable* LoadedSloshTable(const SloshSpec& spec) {
  return spec.table != nullptr && !spec.table_path.empty() && spec.table->origin() == spec.table_path
             ? spec.table.get()
             : nullptr;
}

SloshModelKind ParseSloshModelKind(const std::string& field, const std::string& text) {
  if (text == "coupled") return SloshModelKind::kCoupled;
  if (text == "rigid") return SloshModelKind::kRigid;
  if (text == "frozen") return SloshModelKind::kFrozen;
  throw InputError("field '" + field + "' = '" + text +
                   "' is not allowed: allowed coupled, rigid, frozen");
}

const char* ToString(SloshModelKind kind) {
  switch (kind) {
    case SloshModelKind::kCoupled: return "coupled";
    case SloshModelKind::kRigid: return "rigid";
    case SloshModelKind::kFrozen: return "frozen";
  }
  return "?";
}

SloshParams BuildSloshParams(const SloshSpec& spec, double default_reference_acceleration,
                             const std::string& prefix) {
  // Input ranges: a physical tank, liquid and fill; the auto numbers only when set.
  ValidateSpecFields(spec, [](auto& f, SloshSpec& s) { VisitSloshFields(f, s); }, prefix);
  if (spec.damping_ratio >= 0.0 || !std::isfinite(spec.damping_ratio)) {
    RequireInRange(prefix + ".damping_ratio", spec.damping_ratio, 0.0, 1.0);
  }
  if (spec.damping_exponent >= 0.0 || !std::isfinite(spec.damping_exponent)) {
    RequireInRange(prefix + ".damping_exponent", spec.damping_exponent, 0.0, 1.0);
  }
  if (spec.quadratic_damping >= 0.0 || !std::isfinite(spec.quadratic_damping)) {
    RequireInRange(prefix + ".quadratic_damping", spec.quadratic_damping, 0.0, 100.0);
  }
  if (spec.damping_reference_acceleration >= 0.0 ||
      !std::isfinite(spec.damping_reference_acceleration)) {
    RequirePositive(prefix + ".damping_reference_acceleration",
                    spec.damping_reference_acceleration);
  }

  RequireInRange(prefix + " slosh mass scale", spec.slosh_mass_scale, 1e-3, 1e3);
  RequireInRange(prefix + " pendulum length scale", spec.length_scale, 1e-3, 1e3);
  RequireInRange(prefix + " damping ratio scale", spec.damping_scale, 1e-3, 1e3);
  if (spec.frozen_direction.norm() < 1e-9) {
    ThrowOutOfRange(prefix + ".frozen_direction (norm)", spec.frozen_direction.norm(), "> 0");
  }

  SloshParams params;
  params.model = spec.model;
  params.frozen_direction = spec.frozen_direction.normalized();
  const double tank_volume = 4.0 / 3.0 * M_PI * spec.radius * spec.radius * spec.radius;
  params.liquid_mass = spec.liquid_density * spec.fill * tank_volume;
  params.fill_height = SphereFillHeight(spec.radius, spec.fill);

  // First-mode pendulum from the reference table (or tank.slosh_table); a rigid liquid has no
  // slosh mass.
  const SpherePendulumTable& table = PendulumTableOf(spec, prefix);
  const double mass_fraction =
      spec.model == SloshModelKind::kRigid ? 0.0 : std::min(1.0, spec.slosh_mass_scale * table.SloshMassFraction(spec.fill));
  params.slosh_mass = mass_fraction * params.liquid_mass;
  params.fixed_mass = params.liquid_mass - params.slosh_mass;
  params.pendulum_length = std::min(1.0, spec.length_scale * table.LengthOverRadius(spec.fill)) * spec.radius;

  // Damping: the override, else the table's damping_ratio column, else SP-106 at a_ref; turned
  // into a constant hinge coefficient.
  params.reference_acceleration = spec.damping_reference_acceleration >= 0.0
                                      ? spec.damping_reference_acceleration
                                      : default_reference_acceleration;
  RequirePositive(prefix + ".damping_reference_acceleration (automatic value)",
                  params.reference_acceleration);
  const double kinematic_viscosity = spec.liquid_viscosity / spec.liquid_density;
  if (spec.damping_ratio >= 0.0) {
    params.damping_ratio = spec.damping_ratio;
  } else if (table.has_damping_ratio()) {
    params.damping_ratio = table.DampingRatio(spec.fill);
  } else {
    params.damping_ratio =
        SphereSloshDampingRatio(spec.radius, kinematic_viscosity, params.fill_height,
                                params.reference_acceleration);
  }
  params.damping_ratio = std::min(1.0, spec.damping_scale * params.damping_ratio);
  params.damping_exponent = spec.damping_exponent >= 0.0 ? spec.damping_exponent : table.DampingExponent(spec.fill);
  const double quadratic = spec.quadratic_damping >= 0.0 ? spec.quadratic_damping : table.QuadraticDamping(spec.fill);
  params.quadratic_damping = spec.damping_scale * quadratic * params.slosh_mass * params.pendulum_length *
                             params.pendulum_length;
  const double omega_fixed_tank = std::sqrt(params.reference_acceleration / params.pendulum_length);
  params.hinge_damping = 2.0 * params.damping_ratio * params.slosh_mass * params.pendulum_length *
                         params.pendulum_length * omega_fixed_tank;
  params.bond_number = spec.liquid_density * params.reference_acceleration * spec.radius *
                       spec.radius / spec.surface_tension;
  return params;
}

}  // namespace sloshdock::dynamics
