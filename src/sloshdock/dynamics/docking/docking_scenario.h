// The 6-DOF docking scenario of docs/physics.md section 5: target geometry, the constraints every
// controller must respect, the success test, and the random initial states.
//
// Positions are of the chaser's dry centre of mass in RSW unless a name says "port". The
// target sits at the RSW origin with its attitude fixed in RSW and its docking port at
// target_port; the approach axis is -S (V-bar, from behind).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "sloshdock/common/config_node.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/tanker/tanker_state.h"

namespace sloshdock::dynamics {

// Bounds on the contact state (docs/physics.md 5), each an upper bound on a DockingErrors field.
struct ContactEnvelope {
  double lateral_misalignment = 0.0;  // port offset within the plane [m]
  double closing_speed = 0.0;         // port speed along +S [m/s]
  double lateral_speed = 0.0;         // port speed within the plane [m/s]
  double attitude_deg = 0.0;          // attitude error [deg]
  double rate_deg = 0.0;              // body rate relative to RSW [deg/s]
};
// The IDSS initial-contact bounds (success): 0.10 m, 0.10 m/s, 0.04 m/s, 4 deg, 0.2 deg/s.
constexpr ContactEnvelope CaptureEnvelope() { return {0.10, 0.10, 0.04, 4.0, 0.2}; }
// The stricter envelope ("docked precisely"): 0.05 m, 0.02 m/s, 0.01 m/s, 0.5 deg, 0.05 deg/s.
constexpr ContactEnvelope PrecisionEnvelope() { return {0.05, 0.02, 0.01, 0.5, 0.05}; }

struct DockingScenarioSpec {
  Eigen::Vector3d target_port = Eigen::Vector3d(0.0, -1.5, 0.0);  // target's port [m, RSW]
  Eigen::Vector3d chaser_port = Eigen::Vector3d(1.0, 0.0, 0.0);   // chaser's port [m, body]
  // Admissible zone (the paper's 200 x 120 m), a box [m, RSW].
  Eigen::Vector3d zone_min = Eigen::Vector3d(-60.0, -100.0, -10.0);
  Eigen::Vector3d zone_max = Eigen::Vector3d(60.0, 100.0, 10.0);
  double keep_out_radius = 10.0;            // sphere about the target [m]
  double corridor_half_angle_deg = 20.0;    // approach cone about -S, apex at the target port
  // Inside the keep-out radius the relative speed may not exceed
  // speed_limit_base + speed_limit_slope * distance to the target port.
  double speed_limit_base = 0.05;           // [m/s]
  double speed_limit_slope = 0.01;          // [1/s]
  // Contact (docs/physics.md section 5): the chaser port first reaches the target port's plane (the
  // plane through target_port perpendicular to S) within contact_face_radius of the port, i.e.
  // on the target's -S face [assumption: crossing the plane beside the target, tens of metres
  // away, is flying past, not contact].
  double contact_face_radius = 1.5;            // [m]
  // The two contact envelopes of docs/physics.md 5, tested at that instant: contact inside the
  // capture envelope (the IDSS initial-contact bounds) is success ("docked"); inside the
  // precision envelope as well, the episode also "docked precisely".
  ContactEnvelope capture = CaptureEnvelope();
  ContactEnvelope precision = PrecisionEnvelope();
  double time_limit = 10000.0;              // episode length for tests [s] (training: 5000)
  // Random initial states (uniform), docs/physics.md section 5: behind the target, at least 1 m
  // inside every zone boundary (a start on the boundary moving out leaves the zone in its
  // first second whatever the controller does).
  Eigen::Vector3d start_min = Eigen::Vector3d(-59.0, -99.0, -9.0);  // [m, RSW]
  Eigen::Vector3d start_max = Eigen::Vector3d(59.0, -20.0, 9.0);    // [m, RSW]
  double start_speed_per_axis = 0.05;       // [m/s]
  double start_attitude_error_deg = 30.0;   // [deg]
  double start_rate_deg = 0.5;              // per axis [deg/s]
  double start_pendulum_deg = 20.0;         // pendulum deflection from the body -x axis [deg]
};

// Reads the `scenario` section of `root` (if present) and validates it (InputError).
void ReadDockingScenarioSpec(const ConfigNode& root, DockingScenarioSpec* spec);
void ValidateDockingScenarioSpec(const DockingScenarioSpec& spec);
// The `scenario` section as YAML, every field (reads back with ReadDockingScenarioSpec).
std::string DockingScenarioSpecToYaml(const DockingScenarioSpec& spec);

// Desired attitude: body +x along +S, body z along W (fixed in RSW).
Eigen::Quaterniond DockingAttitude();
// Dry-CoM position at which the chaser's port meets the target's port [m, RSW].
Eigen::Vector3d DockedPosition(const DockingScenarioSpec& spec);
// Chaser port position [m, RSW].
Eigen::Vector3d ChaserPortPosition(const DockingScenarioSpec& spec, const TankerState& state);

// How far a state breaks each constraint (0 when satisfied) [m or m/s].
struct DockingViolation {
  double zone = 0.0;       // distance outside the admissible box [m]
  double keep_out = 0.0;   // inside the sphere and outside the corridor: depth into the sphere [m]
  double speed = 0.0;      // excess speed inside the keep-out radius [m/s]
  double Max() const { return std::max(zone, std::max(keep_out, speed)); }
};
DockingViolation ComputeDockingViolation(const DockingScenarioSpec& spec, const TankerState& state);

// Errors of a state, used by the contact test, the metrics and the rewards.
struct DockingErrors {
  double position = 0.0;              // chaser port to target port [m]
  double speed = 0.0;                 // relative speed of the dry CoM [m/s]
  double attitude = 0.0;              // attitude error to DockingAttitude [rad]
  double rate = 0.0;                  // body rate relative to RSW [rad/s]
  double port_s_gap = 0.0;            // target port S minus chaser port S: > 0 before contact [m]
  double lateral_misalignment = 0.0;  // chaser port offset within the port plane, hypot(dR, dW) [m]
  double closing_speed = 0.0;         // chaser port velocity along +S relative to RSW [m/s]
  double lateral_speed = 0.0;         // chaser port velocity within the plane [m/s]
};
DockingErrors ComputeDockingErrors(const DockingScenarioSpec& spec, const TankerState& state,
                                   double mean_motion);
// True when the chaser port has reached the target port's plane (port_s_gap <= 0).
bool PortPlaneReached(const DockingErrors& errors);
// True when `errors` lies on the target's face: lateral_misalignment <= contact_face_radius.
bool OnTargetFace(const DockingScenarioSpec& spec, const DockingErrors& errors);
// The contact test: every bound of `envelope` met by `errors` (taken at contact).
bool ContactWithinEnvelope(const ContactEnvelope& envelope, const DockingErrors& errors);

// True when `point` [m, RSW] is inside the approach cone (apex at the target port, axis -S).
bool InsideCorridor(const DockingScenarioSpec& spec, const Eigen::Vector3d& point);

// A random initial state of docs/physics.md section 5 (deterministic for a given rng state): the
// attitude is DockingAttitude turned by up to start_attitude_error_deg about a random axis,
// the rates are inertial and include the RSW holding rate.
TankerState SampleDockingInitialState(const DockingScenarioSpec& spec, double mean_motion, Rng* rng);

}  // namespace sloshdock::dynamics
