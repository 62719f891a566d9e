// The 3-DOF floating platform of the Zero-G lab (docs/physics.md section 6): a rigid body on an air
// bearing floor, moved by the eight on/off thrusters of MakePlanarThrusterLayout, with the
// lab's three imperfections (pose measurement noise, actuation delay, residual floor slope).
//
// Frames and state. The lab frame L has its origin at the target pose, in the middle of the
// floor, x along the floor's long side, z up. The platform state is
//   x = [x, y, theta, vx, vy, omega]  [m, m, rad, m/s, m/s, rad/s]
// with (x, y) the platform centre (its centre of mass) in L, theta the heading of the body
// x axis from the lab x axis (counter-clockwise, not wrapped: it counts whole turns), and the
// rates their time derivatives. Thrust acts in body axes: the lab-frame force is
// R(theta(t)) F_body, evaluated at the current heading inside every RK4 stage.
//
// Use. A PlanarPlatformSpec (plain struct, in-class defaults mirrored by
// configs/planar_platform.yaml) is validated once into an immutable PlanarPlatformModel. An
// episode starts with ResetPlanarPlatformState (which draws the episode's floor slope from the
// episode Rng when the slope is random); then, every control step,
//   MeasurePlanarPlatform(model, state, &rng, &measurement);   // what the controller sees
//   StepPlanarPlatform(model, wrench_body, &state, &output);   // thrusters -> integrate -> outputs
// Nothing allocates memory inside MeasurePlanarPlatform or StepPlanarPlatform.
//
// Lab effects (each switchable in PlanarLabEffectsSpec; the models and the noise derivation:
// docs/simulator.md, "Planar platform"):
//  - Measurement noise: motion capture at measurement_rate (240 Hz), Gaussian per frame and
//    axis. The control loop runs on every N-th frame (N = floor(control_step * measurement_rate),
//    24): the newest frame is the measured pose, the velocity the least-squares slope of the last
//    step's N frames, its noise drawn per axis jointly with the pose noise from their exact 2-D
//    Gaussian. With the noise off the controller sees the true state exactly.
//  - Actuation delay: a command's thrust starts `delay` (20 ms) after its control instant; the
//    state keeps the previous on-times (or wrench, for ideal actuation) for the next step's start.
//  - Floor slope: a constant lab-frame acceleration on the centre, fixed (kFixed) or drawn at
//    every reset from the episode Rng (kRandom); the episode's value lives in the state.
//
// Errors. A spec out of range throws InputError naming the field as written in the YAML file
// ("platform.mass"). A non-finite command is a bug of the caller (SLOSHDOCK_ASSERT). A
// non-finite state after a step is an outcome: PlanarStepOutput::non_finite, never an exception.
#pragma once

#include <Eigen/Core>
#include <string>

#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/thrusters/pwm_allocation.h"
#include "sloshdock/dynamics/thrusters/thruster_layout.h"

namespace sloshdock::dynamics {

// [x, y, theta, vx, vy, omega] of the platform in the lab frame [m, m, rad, m/s, m/s, rad/s].
using PlanarVector = Eigen::Matrix<double, 6, 1>;

// How a commanded body wrench reaches the platform.
enum class PlanarActuation {
  kThrusters,  // PWM allocation on the eight on/off thrusters, piecewise-constant thrust
  kIdeal,      // the commanded wrench itself, constant over the step (tests and ablations)
};

// How the episode's floor slope is chosen.
enum class PlanarSlopeMode {
  kFixed,   // slope_acceleration [m/s^2] towards slope_direction_deg
  kRandom,  // at each reset: magnitude uniform in [0, slope_acceleration], direction uniform
};

// Thresholds of the stability test of docs/physics.md section 6 (paper section V.A).
struct PlanarStabilitySpec {
  double position_tolerance = 0.05;   // largest distance of the centre from the target [m]
  double speed_tolerance = 0.1;       // largest speed of the centre [m/s]
  double angle_tolerance_deg = 5.0;   // largest heading error, wrapped to [-180, 180] [deg]
  double rate_tolerance_deg = 1.0;    // the turn rate must stay below this [deg/s]
};

// The lab's imperfections; see the header comment and docs/simulator.md for the models.
struct PlanarLabEffectsSpec {
  bool measurement_noise = true;      // noisy motion-capture pose and fitted velocity
  double position_noise_std = 1e-3;   // std of x and y in one frame [m]
  double angle_noise_std_deg = 0.1;   // std of theta in one frame [deg]
  double measurement_rate = 240.0;    // motion-capture frame rate [Hz]
  bool actuation_delay = true;        // thrust starts `delay` after its control instant
  double delay = 0.02;                // actuation delay [s], in [0, control_step)
  bool floor_slope = true;            // constant residual slope acceleration
  PlanarSlopeMode slope_mode = PlanarSlopeMode::kRandom;
  double slope_acceleration = 2e-3;   // magnitude (kFixed) or its upper bound (kRandom) [m/s^2]
  double slope_direction_deg = 0.0;   // direction of the acceleration from lab x (kFixed) [deg]
};

// User-editable description of the platform; defaults are the lab of docs/physics.md section 6.
struct PlanarPlatformSpec {
  double mass = 10.0;             // platform mass [kg]
  double inertia = 0.3;           // moment of inertia about the vertical axis [kg m^2]
  double floor_length_x = 5.0;    // floor extent along lab x, centred on the target [m]
  double floor_length_y = 3.0;    // floor extent along lab y, centred on the target [m]
  double control_step = 0.1;      // time between commands [s]
  double max_substep = 0.01;      // longest RK4 substep [s]
  PlanarStabilitySpec stability;
  // Lab thrusters: 1 N each, corners of a 0.3 m square, 10 ms minimum impulse bit.
  ThrusterSpec thrusters{1.0, 0.15, 0.01, MinImpulsePolicy::kRound};
  PlanarLabEffectsSpec lab_effects;
  // Not read by ReadPlanarPlatformSpec: the simulate CLI sets it from `simulation.actuation`.
  PlanarActuation actuation = PlanarActuation::kThrusters;
};

// Throws InputError naming the first bad field by its YAML path ("platform.mass",
// "lab_effects.delay", "thrusters.max_thrust"), its value and the allowed range.
void ValidatePlanarPlatformSpec(const PlanarPlatformSpec& spec);

PlanarActuation ParsePlanarActuation(const std::string& field, const std::string& text);
const char* ToString(PlanarActuation actuation);
PlanarSlopeMode ParsePlanarSlopeMode(const std::string& field, const std::string& text);
const char* ToString(PlanarSlopeMode mode);

// The validated, immutable platform model with the quantities derived from the spec.
class PlanarPlatformModel {
 public:
  // Validates `spec` (InputError on a bad field) and derives everything a step needs.
  explicit PlanarPlatformModel(const PlanarPlatformSpec& spec);

  const PlanarPlatformSpec& spec() const { return spec_; }
  const PlanarThrusterLayout& layout() const { return layout_; }
  double control_step() const { return spec_.control_step; }  // [s]
  double inverse_mass() const { return inverse_mass_; }        // [1/kg]
  double inverse_inertia() const { return inverse_inertia_; }  // [1/(kg m^2)]
  // Actuation delay in force: lab_effects.delay when actuation_delay is on, else 0 [s].
  double actuation_delay() const { return actuation_delay_; }
  // Measurement model (used when lab_effects.measurement_noise is on).
  bool measurement_noise() const { return spec_.lab_effects.measurement_noise; }
  int frames_per_step() const { return frames_per_step_; }    // N
  double frame_interval() const { return frame_interval_; }   // D = 1 / rate [s]
  // Per-frame pose noise std [m, m, rad].
  const Eigen::Vector3d& pose_noise_std() const { return pose_noise_std_; }
  // Std of the fitted velocity's noise, pose_noise_std / sqrt(S) [m/s, m/s, rad/s].
  const Eigen::Vector3d& velocity_noise_std() const { return velocity_noise_std_; }
  // S = sum_j (t_j - t_mean)^2 over the frame times of one step [s^2].
  double frame_time_sum_of_squares() const { return frame_time_sum_of_squares_; }
  // Correlation between the newest frame's noise and the fitted slope's noise.
  double pose_velocity_noise_correlation() const { return noise_correlation_; }

 private:
  PlanarPlatformSpec spec_;
  PlanarThrusterLayout layout_;
  double inverse_mass_ = 0.0;
  double inverse_inertia_ = 0.0;
  double actuation_delay_ = 0.0;
  int frames_per_step_ = 0;
  double frame_interval_ = 0.0;
  double frame_time_sum_of_squares_ = 0.0;  // S = sum_j (t_j - t_mean)^2 [s^2]
  Eigen::Vector3d pose_noise_std_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_noise_std_ = Eigen::Vector3d::Zero();
  double noise_correlation_ = 0.0;
};

// Everything about one platform that changes during an episode.
struct PlanarPlatformState {
  PlanarVector x = PlanarVector::Zero();  // [x, y, theta, vx, vy, omega], lab frame
  double time = 0.0;                      // time since the reset [s]
  // The previous command, whose delayed tail fires at the start of the next step.
  PlanarThrusterLayout::OnTimes previous_on_time = PlanarThrusterLayout::OnTimes::Zero();  // [s]
  Eigen::Vector3d previous_wrench_body = Eigen::Vector3d::Zero();  // ideal actuation [N, N, N m]
  // This episode's floor-slope acceleration (zero when the slope is off) [m/s^2, lab].
  Eigen::Vector2d slope_acceleration_lab = Eigen::Vector2d::Zero();
  // Least-squares slope of the true pose at the frame times of the last control step
  // [m/s, m/s, rad/s, lab]; the noise-free part of the velocity estimate.
  Eigen::Vector3d frame_fit_velocity = Eigen::Vector3d::Zero();
};

// Starts an episode at x0: time 0, no previous command, the floor slope of the episode (drawn
// from `rng` when slope_mode is kRandom and the slope is on; `rng` is not used otherwise and
// may then be null), and a frame fit as if the platform had coasted at x0's velocity before.
void ResetPlanarPlatformState(const PlanarPlatformModel& model, const PlanarVector& x0, Rng* rng,
                              PlanarPlatformState* state);

// What the controller measures at a control instant.
struct PlanarMeasurement {
  // Newest frame [x, y, theta] [m, m, rad], theta wrapped to (-pi, pi].
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();
  // Velocity estimate [vx, vy, omega] [m/s, m/s, rad/s], lab frame.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

// Measures the state at the current control instant. With measurement noise on it draws six
// normals from `rng` (pose and slope noise per axis); with it off it returns the true state
// and does not use `rng` (which may then be null).
void MeasurePlanarPlatform(const PlanarPlatformModel& model, const PlanarPlatformState& state,
                           Rng* rng, PlanarMeasurement* out);

// Results of one control step.
struct PlanarStepOutput {
  Eigen::Vector3d commanded_wrench_body = Eigen::Vector3d::Zero();  // as asked [N, N, N m]
  // Average wrench the command delivers over its (delayed) pulse window [N, N, N m]: the
  // allocation's realised wrench; the command itself for ideal actuation.
  Eigen::Vector3d realised_wrench_body = Eigen::Vector3d::Zero();
  // Thruster on-times of this command [s]. For ideal actuation: what the thrusters would need.
  PlanarThrusterLayout::OnTimes on_time = PlanarThrusterLayout::OnTimes::Zero();
  double impulse = 0.0;    // impulse of this command, max_thrust * sum(on_time) [N s]
  bool saturated = false;  // the command was outside the thrusters' wrench set (scaled down,
                           // except for ideal actuation, which applies it anyway)
  bool quantised = false;  // an on-time was changed by the minimum impulse bit
  int window_count = 0;    // piecewise-constant thrust windows integrated
  int substeps = 0;        // RK4 substeps taken
  bool non_finite = false; // the state after the step contains NaN or inf
};

// Receives the state after every RK4 substep (dense trajectories for tests and logs).
class PlanarSubstepObserver {
 public:
  virtual ~PlanarSubstepObserver() = default;
  // `time` is the absolute time since the reset [s].
  virtual void OnSubstep(double time, const PlanarVector& x) = 0;
};

// Advances the platform by one control step under `commanded_wrench_body` [N, N, N m, body]:
// thrusters (allocation and thrust windows) -> integrate (one IntegrateWindow per window)
// -> derived outputs. `observer` may be null.
void StepPlanarPlatform(const PlanarPlatformModel& model,
                        const Eigen::Vector3d& commanded_wrench_body, PlanarPlatformState* state,
                        PlanarStepOutput* out, PlanarSubstepObserver* observer = nullptr);

// dx/dt for a body wrench [N, N, N m] and a lab-frame acceleration [m/s^2] held constant.
void PlanarPlatformDerivative(const PlanarPlatformModel& model, const Eigen::Vector3d& wrench_body,
                              const Eigen::Vector2d& acceleration_lab, const PlanarVector& x,
                              PlanarVector* dx);

// theta wrapped to (-pi, pi] [rad].
double WrapAngle(double theta);

// The stability test of docs/physics.md section 6 on x (true or estimated): |r| <= position, |v| <=
// speed, |wrap(theta)| <= angle tolerances, and |omega| strictly below the rate tolerance.
bool IsPlanarStable(const PlanarPlatformModel& model, const PlanarVector& x);

// True when the platform centre is on the floor: |x| <= floor_length_x / 2, |y| <=
// floor_length_y / 2 (the footprint of the platform is not taken into account).
bool IsOnFloor(const PlanarPlatformModel& model, const PlanarVector& x);

}  // namespace sloshdock::dynamics
