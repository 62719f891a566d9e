#include "sloshdock/dynamics/tanker/tanker_config.h"

#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"
#include "sloshdock/dynamics/tanker/tanker_spec_fields.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::dynamics {

namespace {

constexpr double kDegree = M_PI / 180.0;

}  // namespace

void ReadTankerSpec(const ConfigNode& root, TankerSpec* spec, const std::string& config_folder) {
  ReadSpecFields(root, spec, [](auto& f, TankerSpec& s) { VisitTankerFields(f, s); }, config_folder);
  // A table file is read here, once for every model built from the spec.
  if (root.Has("tank")) {
    const ConfigNode tank = root.Child("tank");
    if (tank.Has("slosh_table")) {
      spec->slosh.table = LoadSloshTableFile(spec->slosh.table_path, tank.PathOf("slosh_table"));
    }
  }
  // The thruster fields are checked on their own here, as ReadThrusterSpec does; the rest when
  // the model is built.
  if (root.Has("thrusters")) ValidateThrusterSpec(spec->thrusters, root.Child("thrusters").path());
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
  return SpecFieldsToYaml(spec, [](auto& f, TankerSpec& s) { VisitTankerFields(f, s); }, NumberStyle::kDigits17);
}

}  // namespace sloshdock::dynamics
