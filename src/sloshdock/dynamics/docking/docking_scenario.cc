#include "sloshdock/dynamics/docking/docking_scenario.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::dynamics {

namespace {
constexpr double kDegree = M_PI / 180.0;


// The single contact test of earlier versions became two envelopes (docs/physics.md 5): its keys
// are refused with the names of the new ones rather than silently ignored or reinterpreted.
void RefuseRenamedContactKeys(const ConfigNode& n) {
  for (const char* quantity :
       {"lateral_misalignment", "closing_speed", "lateral_speed", "attitude_deg", "rate_deg"}) {
    const std::string old_key = std::string("success_") + quantity;
    if (n.Has(old_key)) {
      throw InputError(n.PathOf(old_key) + " is no longer a setting: contact is judged by two "
                       "envelopes, scenario.capture_" + quantity + " (success, default " +
                       "IDSS capture) and scenario.precision_" + quantity +
                       " (docked precisely, the old success test)");
    }
  }
}

// The five bounds of a contact envelope, their keys starting with `prefix`.
template <class Fields>
void VisitEnvelopeFields(Fields& f, const std::string& prefix, ContactEnvelope& e) {
  f.Number(prefix + "lateral_misalignment", &e.lateral_misalignment, Allowed::Positive());
  f.Number(prefix + "closing_speed", &e.closing_speed, Allowed::Positive());
  f.Number(prefix + "lateral_speed", &e.lateral_speed, Allowed::Positive());
  f.Number(prefix + "attitude_deg", &e.attitude_deg, Allowed::InOpen(0.0, 180.0));
  f.Number(prefix + "rate_deg", &e.rate_deg, Allowed::Positive());
}

// The fields of the `scenario` section, in the order of configs (the vectors' entries finite, the
// zone's and the start box's bounds are checked together after the walk).
template <class Fields>
void VisitScenarioFields(Fields& f, DockingScenarioSpec& s) {
  f.Section("scenario", [&] {
    f.Vector("target_port", &s.target_port);
    f.Vector("chaser_port", &s.chaser_port);
    f.Vector("zone_min", &s.zone_min);
    f.Vector("zone_max", &s.zone_max);
    f.Number("keep_out_radius", &s.keep_out_radius, Allowed::Positive());
    f.Number("corridor_half_angle_deg", &s.corridor_half_angle_deg, Allowed::InOpen(0.0, 90.0));
    f.Number("speed_limit_base", &s.speed_limit_base, Allowed::Positive());
    f.Number("speed_limit_slope", &s.speed_limit_slope, Allowed::NonNegative());
    f.Number("contact_face_radius", &s.contact_face_radius, Allowed::Positive());
    VisitEnvelopeFields(f, "capture_", s.capture);
    VisitEnvelopeFields(f, "precision_", s.precision);
    f.Number("time_limit", &s.time_limit, Allowed::In(1.0, 1e6));
    f.Vector("start_min", &s.start_min);
    f.Vector("start_max", &s.start_max);
    f.Number("start_speed_per_axis", &s.start_speed_per_axis, Allowed::NonNegative());
    f.Number("start_attitude_error_deg", &s.start_attitude_error_deg, Allowed::In(0.0, 180.0));
    f.Number("start_rate_deg", &s.start_rate_deg, Allowed::NonNegative());
    f.Number("start_pendulum_deg", &s.start_pendulum_deg, Allowed::In(0.0, 180.0));
  });
}
}  // namespace

void ValidateDockingScenarioSpec(const DockingScenarioSpec& spec) {
  ValidateSpecFields(spec, [](auto& f, DockingScenarioSpec& s) { VisitScenarioFields(f, s); });
  const DockingScenarioSpec& s = spec;
  // The start box lies inside the zone box.
  for (int i = 0; i < 3; ++i) {
    const std::string index = "[" + std::to_string(i) + "]";
    if (!(s.zone_max(i) > s.zone_min(i))) {
      ThrowOutOfRange("scenario.zone_max" + index, s.zone_max(i),
                      "> scenario.zone_min" + index + " = " + FormatNumber(s.zone_min(i)));
    }
    RequireInRange("scenario.start_min" + index, s.start_min(i), s.zone_min(i), s.zone_max(i));
    RequireInRange("scenario.start_max" + index, s.start_max(i), s.start_min(i), s.zone_max(i));
  }
}

void ReadDockingScenarioSpec(const ConfigNode& root, DockingScenarioSpec* s) {
  if (root.Has("scenario")) RefuseRenamedContactKeys(root.Child("scenario"));
  ReadSpecFields(root, s, [](auto& f, DockingScenarioSpec& s) { VisitScenarioFields(f, s); });
  ValidateDockingScenarioSpec(*s);
}

std::string DockingScenarioSpecToYaml(const DockingScenarioSpec& spec) {
  return SpecFieldsToYaml(spec, [](auto& f, DockingScenarioSpec& s) { VisitScenarioFields(f, s); });
}

Eigen::Quaterniond DockingAttitude() {
  // +90 deg about z maps body x to RSW +S and keeps body z along W.
  return math::QuatFromAxisAngle(Eigen::Vector3d::UnitZ(), M_PI / 2.0);
}

Eigen::Vector3d DockedPosition(const DockingScenarioSpec& spec) {
  return spec.target_port - DockingAttitude() * spec.chaser_port;
}

Eigen::Vector3d ChaserPortPosition(const DockingScenarioSpec& spec, const TankerState& state) {
  return state.r_rsw + state.q_rsw_body * spec.chaser_port;
}

bool InsideCorridor(const DockingScenarioSpec& spec, const Eigen::Vector3d& point) {
  // Axis -S from the apex: depth along the axis and distance from it.
  const Eigen::Vector3d from_apex = point - spec.target_port;
  const double depth = -from_apex.y();
  const double radial = std::hypot(from_apex.x(), from_apex.z());
  return depth >= 0.0 && radial <= depth * portable::Tan(spec.corridor_half_angle_deg * kDegree);
}

DockingViolation ComputeDockingViolation(const DockingScenarioSpec& spec, const TankerState& state) {
  DockingViolation v;
  const Eigen::Vector3d& r = state.r_rsw;
  v.zone = std::max({0.0, (spec.zone_min - r).maxCoeff(), (r - spec.zone_max).maxCoeff()});
  const double distance = r.norm();
  if (distance < spec.keep_out_radius && !InsideCorridor(spec, r)) {
    v.keep_out = spec.keep_out_radius - distance;
  }
  if (distance < spec.keep_out_radius) {
    const double limit = spec.speed_limit_base +
                         spec.speed_limit_slope * (r - spec.target_port).norm();
    v.speed = std::max(0.0, state.v_rsw.norm() - limit);
  }
  return v;
}

DockingErrors ComputeDockingErrors(const DockingScenarioSpec& spec, const TankerState& state,
                                   double mean_motion) {
  DockingErrors e;
  e.position = (ChaserPortPosition(spec, state) - spec.target_port).norm();
  e.speed = state.v_rsw.norm();
  e.attitude = math::AttitudeErrorAngle(DockingAttitude(), state.q_rsw_body);
  const Eigen::Matrix3d c_rsw_body = state.q_rsw_body.toRotationMatrix();
  const Eigen::Vector3d w_rel = BodyRateRelativeToRsw(c_rsw_body, state.w_body, mean_motion);
  e.rate = w_rel.norm();
  // The port's position and velocity relative to RSW: v + C (w_rel x p_port).
  const Eigen::Vector3d port = ChaserPortPosition(spec, state) - spec.target_port;
  const Eigen::Vector3d port_velocity = state.v_rsw + c_rsw_body * w_rel.cross(spec.chaser_port);
  e.port_s_gap = -port.y();
  e.lateral_misalignment = std::hypot(port.x(), port.z());
  e.closing_speed = port_velocity.y();
  e.lateral_speed = std::hypot(port_velocity.x(), port_velocity.z());
  return e;
}

bool PortPlaneReached(const DockingErrors& e) { return e.port_s_gap <= 0.0; }

bool OnTargetFace(const DockingScenarioSpec& spec, const DockingErrors& e) {
  return e.lateral_misalignment <= spec.contact_face_radius;
}

bool ContactWithinEnvelope(const ContactEnvelope& envelope, const DockingErrors& e) {
  return e.lateral_misalignment <= envelope.lateral_misalignment &&
         e.closing_speed <= envelope.closing_speed && e.lateral_speed <= envelope.lateral_speed &&
         e.attitude <= envelope.attitude_deg * kDegree && e.rate <= envelope.rate_deg * kDegree;
}

TankerState SampleDockingInitialState(const DockingScenarioSpec& spec, double mean_motion, Rng* rng) {
  TankerState s;
  for (int i = 0; i < 3; ++i) s.r_rsw(i) = rng->Uniform(spec.start_min(i), spec.start_max(i));
  for (int i = 0; i < 3; ++i) {
    s.v_rsw(i) = rng->Uniform(-spec.start_speed_per_axis, spec.start_speed_per_axis);
  }
  // Attitude error about a uniformly random axis, angle uniform up to the limit.
  Eigen::Vector3d axis(rng->Normal(), rng->Normal(), rng->Normal());
  if (axis.norm() < 1e-12) axis = Eigen::Vector3d::UnitX();
  const double angle = rng->Uniform(0.0, spec.start_attitude_error_deg * kDegree);
  s.q_rsw_body = (DockingAttitude() * math::QuatFromAxisAngle(axis, angle)).normalized();
  Eigen::Vector3d relative_rate;
  for (int i = 0; i < 3; ++i) {
    relative_rate(i) = rng->Uniform(-spec.start_rate_deg, spec.start_rate_deg) * kDegree;
  }
  s.w_body = relative_rate + RswHoldingRate(s.q_rsw_body, mean_motion);
  // Pendulum deflected from body -x by up to the limit, in a random direction, at rest
  // relative to the tank.
  Eigen::Vector3d tilt_axis(0.0, rng->Normal(), rng->Normal());
  if (tilt_axis.norm() < 1e-12) tilt_axis = Eigen::Vector3d::UnitZ();
  const double tilt = rng->Uniform(0.0, spec.start_pendulum_deg * kDegree);
  s.pendulum_direction_body = math::QuatFromAxisAngle(tilt_axis, tilt) * Eigen::Vector3d(-1, 0, 0);
  const Eigen::Vector3d& u = s.pendulum_direction_body;
  s.pendulum_rate_body = s.w_body - u * u.dot(s.w_body);
  return s;
}

}  // namespace sloshdock::dynamics
