#include "sloshdock/dynamics/tanker/tanker_config.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"
#include "sloshdock/dynamics/thrusters/thruster_config.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::dynamics {

namespace {

constexpr double kDegree = M_PI / 180.0;

// A number, or the word "auto" which stores `auto_value`.
void ReadNumberOrAuto(const ConfigNode& node, const std::string& key, double auto_value,
                      double* value) {
  if (!node.Has(key)) return;
  std::string text;
  try {
    node.Read(key, value);
  } catch (const InputError&) {
    node.Read(key, &text);
    if (text != "auto") {
      throw InputError("field '" + node.PathOf(key) + "' = '" + text +
                       "' is not allowed: allowed a number or auto");
    }
    *value = auto_value;
  }
}

}  // namespace

// `path` made absolute: a relative one is taken from `folder` ("" = the current directory).
std::string ResolvePath(const std::string& folder, const std::string& path) {
  std::filesystem::path resolved(path);
  if (resolved.is_relative() && !folder.empty()) {
    resolved = std::filesystem::path(folder) / resolved;
  }
  return std::filesystem::absolute(resolved).lexically_normal().string();
}

// A YAML scalar for a path: plain when that is unambiguous, else double-quoted.
std::string YamlPath(const std::string& path) {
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

void ReadTankerSpec(const ConfigNode& root, TankerSpec* spec, const std::string& config_folder) {
  if (root.Has("orbit")) {
    const ConfigNode orbit = root.Child("orbit");
    orbit.Read("altitude", &spec->orbit.altitude);
    orbit.Read("mu", &spec->orbit.mu);
    orbit.Read("earth_radius", &spec->orbit.earth_radius);
    std::string model = ToString(spec->orbit.model);
    orbit.ReadChoice("model", {"cw", "two_body", "inertial"}, &model);
    spec->orbit.model = ParseOrbitModelKind(orbit.PathOf("model"), model);
  }
  if (root.Has("tanker")) {
    const ConfigNode body = root.Child("tanker");
    body.Read("dry_mass", &spec->body.dry_mass);
    body.Read("dry_inertia", &spec->body.dry_inertia);
    body.Read("tank_offset", &spec->body.tank_offset);
    body.Read("docking_port", &spec->body.docking_port);
  }
  if (root.Has("tank")) {
    const ConfigNode tank = root.Child("tank");
    tank.Read("radius", &spec->slosh.radius);
    tank.Read("fill", &spec->slosh.fill);
    tank.Read("liquid_density", &spec->slosh.liquid_density);
    tank.Read("liquid_viscosity", &spec->slosh.liquid_viscosity);
    tank.Read("surface_tension", &spec->slosh.surface_tension);
    std::string model = ToString(spec->slosh.model);
    tank.ReadChoice("slosh_model", {"coupled", "rigid", "frozen"}, &model);
    spec->slosh.model = ParseSloshModelKind(tank.PathOf("slosh_model"), model);
    // The pendulum table file, stored absolute ("" keeps the built-in table).
    if (tank.Has("slosh_table")) {
      std::string table;
      tank.Read("slosh_table", &table);
      // A keyword (builtin:...) names a compiled-in table; anything else is a file.
      spec->slosh.table_path = table.empty() || IsBuiltInTableName(table) ? table : ResolvePath(config_folder, table);
      // A file is read here, once for every model built from the spec.
      spec->slosh.table = LoadSloshTableFile(spec->slosh.table_path, tank.PathOf("slosh_table"));
    }
    ReadNumberOrAuto(tank, "damping_ratio", -1.0, &spec->slosh.damping_ratio);
    ReadNumberOrAuto(tank, "damping_reference_acceleration", -1.0,
                     &spec->slosh.damping_reference_acceleration);
    ReadNumberOrAuto(tank, "damping_exponent", -1.0, &spec->slosh.damping_exponent);
    ReadNumberOrAuto(tank, "quadratic_damping", -1.0, &spec->slosh.quadratic_damping);
    tank.Read("frozen_direction", &spec->slosh.frozen_direction);
  }
  if (root.Has("thrusters")) ReadThrusterSpec(root.Child("thrusters"), &spec->thrusters);
  if (root.Has("simulation")) {
    const ConfigNode simulation = root.Child("simulation");
    simulation.Read("control_step", &spec->integrator.control_step);
    simulation.Read("max_substep", &spec->integrator.max_substep);
    std::string actuation = ToString(spec->actuation);
    simulation.ReadChoice("actuation", {"thrusters", "ideal"}, &actuation);
    spec->actuation = ParseActuationKind(simulation.PathOf("actuation"), actuation);
  }
}

void ReadTankerInitialState(const ConfigNode& root, TankerState* state) {
  if (!root.Has("initial_state")) return;
  const ConfigNode node = root.Child("initial_state");
  node.Read("position", &state->r_rsw);
  node.Read("velocity", &state->v_rsw);

  // Attitude: a quaternion or an axis-angle, not both.
  if (node.Has("attitude_quaternion") && node.Has("attitude_axis_angle_deg")) {
    throw InputError("field '" + node.PathOf("attitude_quaternion") +
                     "' conflicts with attitude_axis_angle_deg: give one of them");
  }
  if (node.Has("attitude_quaternion")) {
    Eigen::VectorXd q(4);
    node.ReadVector("attitude_quaternion", 4, &q);
    if (std::fabs(q.norm() - 1.0) > 1e-6) {
      ThrowOutOfRange(node.PathOf("attitude_quaternion") + " (norm)", q.norm(),
                      "1 within 1e-6 (a unit quaternion [qx, qy, qz, q4])");
    }
    state->q_rsw_body = math::QuatFromScalarLast(Eigen::Vector4d(q(0), q(1), q(2), q(3))).normalized();
  }
  if (node.Has("attitude_axis_angle_deg")) {
    Eigen::VectorXd axis_angle(4);
    node.ReadVector("attitude_axis_angle_deg", 4, &axis_angle);
    const Eigen::Vector3d axis = axis_angle.head<3>();
    if (axis.norm() < 1e-12) {
      ThrowOutOfRange(node.PathOf("attitude_axis_angle_deg") + " (axis norm)", axis.norm(), "> 0");
    }
    state->q_rsw_body = math::QuatFromAxisAngle(axis, axis_angle(3) * kDegree);
  }

  Eigen::Vector3d rate_deg = state->w_body / kDegree;
  node.Read("body_rate_deg", &rate_deg);
  state->w_body = rate_deg * kDegree;

  // Pendulum: direction (normalised) and rate relative to the tank, made perpendicular.
  Eigen::Vector3d direction = state->pendulum_direction_body;
  node.Read("pendulum_direction", &direction);
  if (direction.norm() < 1e-9) {
    ThrowOutOfRange(node.PathOf("pendulum_direction") + " (norm)", direction.norm(), "> 0");
  }
  direction.normalize();
  Eigen::Vector3d relative_rate_deg = (state->pendulum_rate_body - state->w_body) / kDegree;
  node.Read("pendulum_relative_rate_deg", &relative_rate_deg);
  Eigen::Vector3d relative = relative_rate_deg * kDegree;
  relative -= direction * direction.dot(relative);
  state->pendulum_direction_body = direction;
  state->pendulum_rate_body = state->w_body + relative;
  state->pendulum_rate_body -= direction * direction.dot(state->pendulum_rate_body);
}

std::string TankerSpecToYaml(const TankerSpec& spec) {
  std::ostringstream out;
  out.precision(17);
  auto vec = [](const Eigen::Vector3d& v) { return YamlList(v); };
  auto number_or_auto = [&](double v) { return v < 0.0 ? std::string("auto") : FormatNumber(v); };
  out << "orbit:\n"
      << "  altitude: " << spec.orbit.altitude << "\n"
      << "  mu: " << spec.orbit.mu << "\n"
      << "  earth_radius: " << spec.orbit.earth_radius << "\n"
      << "  model: " << ToString(spec.orbit.model) << "\n"
      << "tanker:\n"
      << "  dry_mass: " << spec.body.dry_mass << "\n"
      << "  dry_inertia: " << vec(spec.body.dry_inertia) << "\n"
      << "  tank_offset: " << vec(spec.body.tank_offset) << "\n"
      << "  docking_port: " << vec(spec.body.docking_port) << "\n"
      << "tank:\n"
      << "  radius: " << spec.slosh.radius << "\n"
      << "  fill: " << spec.slosh.fill << "\n"
      << "  liquid_density: " << spec.slosh.liquid_density << "\n"
      << "  liquid_viscosity: " << spec.slosh.liquid_viscosity << "\n"
      << "  surface_tension: " << spec.slosh.surface_tension << "\n"
      << "  slosh_model: " << ToString(spec.slosh.model) << "\n";
  if (!spec.slosh.table_path.empty()) {
    out << "  slosh_table: " << YamlPath(spec.slosh.table_path) << "\n";
  }
  out << "  damping_ratio: " << number_or_auto(spec.slosh.damping_ratio) << "\n"
      << "  damping_reference_acceleration: "
      << number_or_auto(spec.slosh.damping_reference_acceleration) << "\n";
  if (spec.slosh.damping_exponent >= 0.0) out << "  damping_exponent: " << spec.slosh.damping_exponent << "\n";
  if (spec.slosh.quadratic_damping >= 0.0) out << "  quadratic_damping: " << spec.slosh.quadratic_damping << "\n";
  out << "  frozen_direction: " << vec(spec.slosh.frozen_direction) << "\n"
      << "thrusters:\n"
      << "  max_thrust: " << spec.thrusters.max_thrust << "\n"
      << "  arm: " << spec.thrusters.arm << "\n"
      << "  min_on_time: " << spec.thrusters.min_on_time << "\n"
      << "  min_impulse_policy: " << ToString(spec.thrusters.min_impulse_policy) << "\n"
      << "simulation:\n"
      << "  control_step: " << spec.integrator.control_step << "\n"
      << "  max_substep: " << spec.integrator.max_substep << "\n"
      << "  actuation: " << ToString(spec.actuation) << "\n";
  return out.str();
}

}  // namespace sloshdock::dynamics
