#include "sloshdock/dynamics/planar/planar_platform.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/dynamics/planar/planar_platform_fields.h"
#include "sloshdock/dynamics/rk4.h"

namespace sloshdock::dynamics {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

using PlanarWindows = ThrustWindows<3, 8>;

// Frames of one control step: the newest at the control instant, spaced 1 / rate.
int FramesPerStep(double control_step, double measurement_rate) {
  return static_cast<int>(std::floor(control_step * measurement_rate + 1e-9));
}

// Number of substeps IntegrateWindow takes for a window (mirrors rk4.h; checked after the call).
int SubstepCount(double duration, double max_substep) {
  const int substeps = static_cast<int>(std::ceil(duration / max_substep - 1e-9));
  return substeps < 1 ? 1 : substeps;
}

// Accumulates the least-squares slope of the true pose at the frame times of one step, from
// the substep end points by cubic Hermite interpolation (position and velocity at both ends:
// exact for cubic motion, O(h^4) otherwise).
class FrameFit {
 public:
  explicit FrameFit(const PlanarPlatformModel& model)
      : count_(model.frames_per_step()),
        interval_(model.frame_interval()),
        step_(model.control_step()),
        weight_scale_(model.frame_interval() / model.frame_time_sum_of_squares()) {}

  // Samples every frame time in (t_a, t_b] (step-relative [s]) between states x_a and x_b.
  void Sample(double t_a, const PlanarVector& x_a, double t_b, const PlanarVector& x_b) {
    const double h = t_b - t_a;
    while (next_ < count_) {
      const double t_frame = step_ - (count_ - 1 - next_) * interval_;
      if (t_frame > t_b + 1e-12) return;
      const double s = h > 0.0 ? std::clamp((t_frame - t_a) / h, 0.0, 1.0) : 1.0;
      const double s2 = s * s;
      const double s3 = s2 * s;
      const Eigen::Vector3d pose = (2.0 * s3 - 3.0 * s2 + 1.0) * x_a.head<3>() +
                                   (h * (s3 - 2.0 * s2 + s)) * x_a.tail<3>() +
                                   (3.0 * s2 - 2.0 * s3) * x_b.head<3>() +
                                   (h * (s3 - s2)) * x_b.tail<3>();
      // Weight (t_j - t_mean) / S of frame j in the slope.
      const double weight = (next_ - 0.5 * (count_ - 1)) * weight_scale_;
      slope_ += weight * pose;
      ++next_;
    }
  }

  bool complete() const { return next_ == count_; }
  const Eigen::Vector3d& slope() const { return slope_; }

 private:
  int count_;
  double interval_;
  double step_;
  double weight_scale_;
  int next_ = 0;
  Eigen::Vector3d slope_ = Eigen::Vector3d::Zero();
};

// Phase 1, thrusters: the command's allocation and the thrust windows of this step.
void ActuatePlanarThrusters(const PlanarPlatformModel& model,
                            const Eigen::Vector3d& commanded_wrench_body,
                            const PlanarPlatformState& state, PlanarStepOutput* out,
                            PlanarWindows* windows) {
  const double dt = model.control_step();
  const double delay = model.actuation_delay();

  // The allocation is computed for ideal actuation too, to report what the thrusters need.
  PwmCommand<3, 8> pwm;
  AllocatePwm(model.layout(), commanded_wrench_body, dt, &pwm);
  out->commanded_wrench_body = commanded_wrench_body;
  out->on_time = pwm.on_time;
  out->impulse = pwm.impulse;
  out->saturated = pwm.saturated;
  out->quantised = pwm.quantised;

  if (model.spec().actuation == PlanarActuation::kThrusters) {
    out->realised_wrench_body = pwm.realised;
    BuildThrustWindows(model.layout(), pwm.on_time, state.previous_on_time, dt, delay, windows);
  } else {
    // Ideal: the previous command until the delay has passed, then this one.
    out->realised_wrench_body = commanded_wrench_body;
    int k = 0;
    windows->start[0] = 0.0;
    if (delay > 0.0) {
      windows->wrench[k] = state.previous_wrench_body;
      windows->start[++k] = delay;
    }
    windows->wrench[k] = commanded_wrench_body;
    windows->start[++k] = dt;
    windows->window_count = k;
  }
  out->window_count = windows->window_count;
}

// Phase 2, integrate: one IntegrateWindow per constant-thrust window, sampling the frames of
// the velocity fit and feeding the observer after each substep.
void IntegratePlanarWindows(const PlanarPlatformModel& model, const PlanarWindows& windows,
                            PlanarPlatformState* state, PlanarStepOutput* out,
                            PlanarSubstepObserver* observer) {
  const double max_substep = model.spec().max_substep;
  const Eigen::Vector2d acceleration_lab = state->slope_acceleration_lab;
  const bool fit_frames = model.measurement_noise();
  FrameFit fit(model);
  out->substeps = 0;

  for (int k = 0; k < windows.window_count; ++k) {
    const double t_start = windows.start[k];
    const double t_end = windows.start[k + 1];
    const double duration = t_end - t_start;
    if (!(duration > 0.0)) continue;
    const Eigen::Vector3d wrench_body = windows.wrench[k];
    const int expected = SubstepCount(duration, max_substep);
    const double h = duration / expected;

    const auto derivative = [&](const PlanarVector& x, PlanarVector* dx) {
      PlanarPlatformDerivative(model, wrench_body, acceleration_lab, x, dx);
    };
    int substep = 0;
    PlanarVector x_before = state->x;
    const auto after_substep = [&](PlanarVector* x) {
      const double t_a = t_start + substep * h;
      const double t_b = substep + 1 == expected ? t_end : t_start + (substep + 1) * h;
      ++substep;
      if (fit_frames) fit.Sample(t_a, x_before, t_b, *x);
      if (observer != nullptr) observer->OnSubstep(state->time + t_b, *x);
      x_before = *x;
    };
    const int taken = IntegrateWindow(&state->x, duration, max_substep, derivative, after_substep);
    SLOSHDOCK_ASSERT(taken == expected, "substep count differs from IntegrateWindow's");
    out->substeps += taken;
  }

  if (fit_frames) {
    SLOSHDOCK_ASSERT(fit.complete(), "not every motion-capture frame of the step was sampled");
    state->frame_fit_velocity = fit.slope();
  }
}

// Phase 3, derived outputs and bookkeeping: remember the command for the next step's delayed
// tail, advance the clock and flag a non-finite state.
void FinishPlanarStep(const PlanarPlatformModel& model, PlanarPlatformState* state,
                      PlanarStepOutput* out) {
  state->previous_on_time = out->on_time;
  state->previous_wrench_body = out->commanded_wrench_body;
  state->time += model.control_step();
  out->non_finite = !state->x.allFinite();
}

}  // namespace

void ValidatePlanarPlatformSpec(const PlanarPlatformSpec& spec) {
  ValidateSpecFields(spec, kPlanarPlatformFields);
}

PlanarActuation ParsePlanarActuation(const std::string& field, const std::string& text) {
  if (text == "thrusters") return PlanarActuation::kThrusters;
  if (text == "ideal") return PlanarActuation::kIdeal;
  throw InputError("field '" + field + "' = '" + text +
                   "' is not allowed: allowed thrusters, ideal");
}

const char* ToString(PlanarActuation actuation) {
  switch (actuation) {
    case PlanarActuation::kThrusters: return "thrusters";
    case PlanarActuation::kIdeal: return "ideal";
  }
  return "?";
}

PlanarSlopeMode ParsePlanarSlopeMode(const std::string& field, const std::string& text) {
  if (text == "fixed") return PlanarSlopeMode::kFixed;
  if (text == "random") return PlanarSlopeMode::kRandom;
  throw InputError("field '" + field + "' = '" + text + "' is not allowed: allowed fixed, random");
}

const char* ToString(PlanarSlopeMode mode) {
  switch (mode) {
    case PlanarSlopeMode::kFixed: return "fixed";
    case PlanarSlopeMode::kRandom: return "random";
  }
  return "?";
}

PlanarPlatformModel::PlanarPlatformModel(const PlanarPlatformSpec& spec) : spec_(spec) {
  ValidatePlanarPlatformSpec(spec_);
  layout_ = MakePlanarThrusterLayout(spec_.thrusters);
  inverse_mass_ = 1.0 / spec_.mass;
  inverse_inertia_ = 1.0 / spec_.inertia;
  const PlanarLabEffectsSpec& lab = spec_.lab_effects;
  actuation_delay_ = lab.actuation_delay ? lab.delay : 0.0;

  // Least-squares slope over N equally spaced frames: S = D^2 N (N^2 - 1) / 12; the newest
  // frame sits (N - 1) D / 2 after the mean frame time.
  const int n = FramesPerStep(spec_.control_step, lab.measurement_rate);
  frames_per_step_ = n;
  frame_interval_ = 1.0 / lab.measurement_rate;
  const double index_sum_of_squares = n * (static_cast<double>(n) * n - 1.0) / 12.0;
  frame_time_sum_of_squares_ = frame_interval_ * frame_interval_ * index_sum_of_squares;
  pose_noise_std_ = Eigen::Vector3d(lab.position_noise_std, lab.position_noise_std,
                                    lab.angle_noise_std_deg * kDegToRad);
  velocity_noise_std_ = pose_noise_std_ / std::sqrt(frame_time_sum_of_squares_);
  noise_correlation_ = 0.5 * (n - 1) / std::sqrt(index_sum_of_squares);
}

void ResetPlanarPlatformState(const PlanarPlatformModel& model, const PlanarVector& x0, Rng* rng,
                              PlanarPlatformState* state) {
  SLOSHDOCK_ASSERT(state != nullptr, "ResetPlanarPlatformState needs a state");
  state->x = x0;
  state->time = 0.0;
  state->previous_on_time.setZero();
  state->previous_wrench_body.setZero();

  // The episode's floor slope.
  const PlanarLabEffectsSpec& lab = model.spec().lab_effects;
  state->slope_acceleration_lab.setZero();
  if (lab.floor_slope) {
    double magnitude = lab.slope_acceleration;          // [m/s^2]
    double direction = lab.slope_direction_deg * kDegToRad;  // [rad]
    if (lab.slope_mode == PlanarSlopeMode::kRandom) {
      SLOSHDOCK_ASSERT(rng != nullptr, "a random floor slope needs the episode Rng");
      magnitude = rng->Uniform(0.0, lab.slope_acceleration);
      direction = rng->Uniform(0.0, 2.0 * M_PI);
    }
    state->slope_acceleration_lab = magnitude * Eigen::Vector2d(portable::Cos(direction),
                                                                portable::Sin(direction));
  }

  // Frames of the (virtual) step before the reset: coasting at x0's velocity, fitted exactly.
  state->frame_fit_velocity = x0.tail<3>();
}

void MeasurePlanarPlatform(const PlanarPlatformModel& model, const PlanarPlatformState& state,
                           Rng* rng, PlanarMeasurement* out) {
  SLOSHDOCK_ASSERT(out != nullptr, "MeasurePlanarPlatform needs an output");
  if (!model.measurement_noise()) {
    out->pose = state.x.head<3>();
    out->velocity = state.x.tail<3>();
    out->pose(2) = WrapAngle(out->pose(2));
    return;
  }
  SLOSHDOCK_ASSERT(rng != nullptr, "measurement noise needs the episode Rng");

  // Per axis, (newest-frame noise, slope noise) from their joint Gaussian: z1 drives the
  // frame, rho z1 + sqrt(1 - rho^2) z2 the slope.
  const double rho = model.pose_velocity_noise_correlation();
  const double rho_complement = std::sqrt(1.0 - rho * rho);
  for (int axis = 0; axis < 3; ++axis) {
    const double z1 = rng->Normal();
    const double z2 = rng->Normal();
    out->pose(axis) = state.x(axis) + model.pose_noise_std()(axis) * z1;
    out->velocity(axis) = state.frame_fit_velocity(axis) +
                          model.velocity_noise_std()(axis) * (rho * z1 + rho_complement * z2);
  }
  out->pose(2) = WrapAngle(out->pose(2));
}

void StepPlanarPlatform(const PlanarPlatformModel& model,
                        const Eigen::Vector3d& commanded_wrench_body, PlanarPlatformState* state,
                        PlanarStepOutput* out, PlanarSubstepObserver* observer) {
  SLOSHDOCK_ASSERT(state != nullptr && out != nullptr, "StepPlanarPlatform needs state and output");
  SLOSHDOCK_ASSERT(commanded_wrench_body.allFinite(), "non-finite wrench command");
  PlanarWindows windows;
  ActuatePlanarThrusters(model, commanded_wrench_body, *state, out, &windows);
  IntegratePlanarWindows(model, windows, state, out, observer);
  FinishPlanarStep(model, state, out);
}

void PlanarPlatformDerivative(const PlanarPlatformModel& model, const Eigen::Vector3d& wrench_body,
                              const Eigen::Vector2d& acceleration_lab, const PlanarVector& x,
                              PlanarVector* dx) {
  (*dx)(0) = x(3);
  (*dx)(1) = x(4);
  (*dx)(2) = x(5);
  // Body force rotated into the lab frame at the current heading, plus the floor slope.
  double force_x_lab = 0.0;
  double force_y_lab = 0.0;
  if (wrench_body(0) != 0.0 || wrench_body(1) != 0.0) {
    const double c = portable::Cos(x(2));
    const double s = portable::Sin(x(2));
    force_x_lab = c * wrench_body(0) - s * wrench_body(1);
    force_y_lab = s * wrench_body(0) + c * wrench_body(1);
  }
  (*dx)(3) = force_x_lab * model.inverse_mass() + acceleration_lab(0);
  (*dx)(4) = force_y_lab * model.inverse_mass() + acceleration_lab(1);
  (*dx)(5) = wrench_body(2) * model.inverse_inertia();
}

double WrapAngle(double theta) {
  double wrapped = std::remainder(theta, 2.0 * M_PI);
  if (wrapped <= -M_PI) wrapped += 2.0 * M_PI;
  return wrapped;
}

bool IsPlanarStable(const PlanarPlatformModel& model, const PlanarVector& x) {
  const PlanarStabilitySpec& limits = model.spec().stability;
  return std::hypot(x(0), x(1)) <= limits.position_tolerance &&
         std::hypot(x(3), x(4)) <= limits.speed_tolerance &&
         std::fabs(WrapAngle(x(2))) <= limits.angle_tolerance_deg * kDegToRad &&
         std::fabs(x(5)) < limits.rate_tolerance_deg * kDegToRad;
}

bool IsOnFloor(const PlanarPlatformModel& model, const PlanarVector& x) {
  return std::fabs(x(0)) <= 0.5 * model.spec().floor_length_x &&
         std::fabs(x(1)) <= 0.5 * model.spec().floor_length_y;
}

}  // namespace sloshdock::dynamics
