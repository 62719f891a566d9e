// Physics tests of the planar lab platform: closed-form motion under constant body wrenches,
// floor slope, actuation delay, thruster impulse, measurement statistics and determinism.
#include "sloshdock/dynamics/planar/planar_platform.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"

namespace sloshdock::dynamics {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// The lab platform with every lab effect off: the ideal rigid body.
PlanarPlatformSpec CleanSpec(PlanarActuation actuation = PlanarActuation::kThrusters) {
  PlanarPlatformSpec spec;
  spec.lab_effects.measurement_noise = false;
  spec.lab_effects.actuation_delay = false;
  spec.lab_effects.floor_slope = false;
  spec.actuation = actuation;
  return spec;
}

PlanarVector MakeX(double x, double y, double theta, double vx, double vy, double omega) {
  PlanarVector v;
  v << x, y, theta, vx, vy, omega;
  return v;
}

// Lab-frame rotation by theta applied to a body 2-vector.
Eigen::Vector2d Rotate(double theta, const Eigen::Vector2d& body) {
  return Eigen::Vector2d(std::cos(theta) * body.x() - std::sin(theta) * body.y(),
                         std::sin(theta) * body.x() + std::cos(theta) * body.y());
}

// Runs `steps` control steps of one constant command; returns the final state.
PlanarPlatformState RunConstant(const PlanarPlatformModel& model, const PlanarVector& x0,
                                const Eigen::Vector3d& wrench, int steps, Rng* rng = nullptr) {
  PlanarPlatformState state;
  ResetPlanarPlatformState(model, x0, rng, &state);
  PlanarStepOutput out;
  for (int k = 0; k < steps; ++k) StepPlanarPlatform(model, wrench, &state, &out);
  return state;
}

// Records the state at every substep end that falls on a grid of `spacing` seconds.
class GridRecorder : public PlanarSubstepObserver {
 public:
  explicit GridRecorder(double spacing) : spacing_(spacing) {}
  void OnSubstep(double time, const PlanarVector& x) override {
    const long index = std::lround(time / spacing_);
    if (std::fabs(time - index * spacing_) < 1e-9) samples[index] = x;
  }
  std::map<long, PlanarVector> samples;

 private:
  double spacing_;
};

TEST(PlanarPlatformTest, FreeMotionKeepsVelocityAndRateExactly) {
  const PlanarPlatformModel model(CleanSpec());
  const PlanarVector x0 = MakeX(0.3, -0.2, 0.4, 0.05, -0.03, 0.2);
  const int steps = 50;
  const PlanarPlatformState state = RunConstant(model, x0, Eigen::Vector3d::Zero(), steps);

  const double t = steps * model.control_step();
  PlanarVector expected = x0;
  expected.head<3>() += t * x0.tail<3>();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(state.x(i), expected(i), 1e-12) << "component " << i;
  EXPECT_NEAR(state.time, t, 1e-12);
}

TEST(PlanarPlatformTest, ConstantBodyForceWithoutRotationIsAParabola) {
  const PlanarPlatformModel model(CleanSpec(PlanarActuation::kIdeal));
  const PlanarVector x0 = MakeX(-0.5, 0.2, 0.7, 0.04, 0.01, 0.0);
  const Eigen::Vector3d wrench(0.6, -0.4, 0.0);
  const int steps = 30;
  const PlanarPlatformState state = RunConstant(model, x0, wrench, steps);

  // x(t) = x0 + v0 t + R(theta0) F t^2 / (2 m), theta constant.
  const double t = steps * model.control_step();
  const double m = model.spec().mass;
  const Eigen::Vector2d a = Rotate(x0(2), wrench.head<2>()) / m;
  const Eigen::Vector2d r = x0.head<2>() + t * x0.segment<2>(3) + 0.5 * t * t * a;
  const Eigen::Vector2d v = x0.segment<2>(3) + t * a;
  EXPECT_NEAR(state.x(0), r.x(), 1e-10);
  EXPECT_NEAR(state.x(1), r.y(), 1e-10);
  EXPECT_NEAR(state.x(3), v.x(), 1e-10);
  EXPECT_NEAR(state.x(4), v.y(), 1e-10);
  EXPECT_EQ(state.x(2), x0(2));
  EXPECT_EQ(state.x(5), 0.0);
}

TEST(PlanarPlatformTest, PureTorqueGivesQuadraticAngle) {
  const PlanarPlatformModel model(CleanSpec(PlanarActuation::kIdeal));
  const PlanarVector x0 = MakeX(0.1, 0.2, -0.3, 0.02, -0.01, 0.15);
  const Eigen::Vector3d wrench(0.0, 0.0, 0.05);
  const int steps = 40;
  const PlanarPlatformState state = RunConstant(model, x0, wrench, steps);

  const double t = steps * model.control_step();
  const double alpha = wrench(2) / model.spec().inertia;
  EXPECT_NEAR(state.x(2), x0(2) + x0(5) * t + 0.5 * alpha * t * t, 1e-10);
  EXPECT_NEAR(state.x(5), x0(5) + alpha * t, 1e-10);
  // No force: the centre coasts.
  EXPECT_NEAR(state.x(0), x0(0) + x0(3) * t, 1e-12);
  EXPECT_NEAR(state.x(1), x0(1) + x0(4) * t, 1e-12);
}

// Closed form of a constant body force F while spinning at constant rate w from theta0:
// with G(th) = [[sin, cos], [-cos, sin]] (dG/dth = R) and H(th) = [[-cos, sin], [-sin, -cos]]
// (dH/dth = G), v(t) = v0 + (G(th1) - G(th0)) F / (m w) and
// r(t) = r0 + v0 t + ((H(th1) - H(th0)) / w - t G(th0)) F / (m w).
void SpinningForceClosedForm(const PlanarVector& x0, const Eigen::Vector2d& force, double m,
                             double t, Eigen::Vector2d* r, Eigen::Vector2d* v) {
  const double w = x0(5);
  const auto g = [](double th) {
    Eigen::Matrix2d out;
    out << std::sin(th), std::cos(th), -std::cos(th), std::sin(th);
    return out;
  };
  const auto h = [](double th) {
    Eigen::Matrix2d out;
    out << -std::cos(th), std::sin(th), -std::sin(th), -std::cos(th);
    return out;
  };
  const double th0 = x0(2);
  const double th1 = th0 + w * t;
  *v = x0.segment<2>(3) + (g(th1) - g(th0)) * force / (m * w);
  *r = x0.head<2>() + t * x0.segment<2>(3) +
       ((h(th1) - h(th0)) / w - t * g(th0)) * force / (m * w);
}

TEST(PlanarPlatformTest, ConstantBodyForceWhileSpinningMatchesRotatingForceIntegral) {
  const PlanarVector x0 = MakeX(0.2, -0.1, 0.5, 0.03, 0.02, 2.0);
  const Eigen::Vector3d wrench(0.8, 0.3, 0.0);
  const int steps = 30;

  // Error at the default substep and at half of it.
  double error[2];
  for (int level = 0; level < 2; ++level) {
    PlanarPlatformSpec spec = CleanSpec(PlanarActuation::kIdeal);
    spec.max_substep /= (level + 1);
    const PlanarPlatformModel model(spec);
    const PlanarPlatformState state = RunConstant(model, x0, wrench, steps);
    const double t = steps * model.control_step();
    Eigen::Vector2d r, v;
    SpinningForceClosedForm(x0, wrench.head<2>(), spec.mass, t, &r, &v);
    EXPECT_NEAR(state.x(2), x0(2) + x0(5) * t, 1e-12);
    EXPECT_EQ(state.x(5), x0(5));
    error[level] = std::max((state.x.head<2>() - r).cwiseAbs().maxCoeff(),
                            (state.x.segment<2>(3) - v).cwiseAbs().maxCoeff());
  }
  // RK4 global error ~ t (w h)^4 F / m / 120 ~ 3e-10 for w h = 0.02: well inside 1e-8, and
  // halving h divides it by about 16 (fourth order), which a heading frozen over a substep
  // (first order) could not do.
  EXPECT_LT(error[0], 1e-8);
  EXPECT_GT(error[0], 0.0);
  EXPECT_GT(error[0] / error[1], 10.0);
  EXPECT_LT(error[0] / error[1], 22.0);
}

TEST(PlanarPlatformTest, FixedFloorSlopeAloneIsAParabola) {
  PlanarPlatformSpec spec = CleanSpec();
  spec.lab_effects.floor_slope = true;
  spec.lab_effects.slope_mode = PlanarSlopeMode::kFixed;
  spec.lab_effects.slope_acceleration = 2e-3;
  spec.lab_effects.slope_direction_deg = 30.0;
  const PlanarPlatformModel model(spec);
  const PlanarVector x0 = MakeX(0.4, -0.6, 1.0, -0.02, 0.01, 0.1);
  const int steps = 100;
  const PlanarPlatformState state = RunConstant(model, x0, Eigen::Vector3d::Zero(), steps);

  const double t = steps * model.control_step();
  const double direction = spec.lab_effects.slope_direction_deg * kDegToRad;
  const Eigen::Vector2d a = spec.lab_effects.slope_acceleration *
                            Eigen::Vector2d(std::cos(direction), std::sin(direction));
  const Eigen::Vector2d r = x0.head<2>() + t * x0.segment<2>(3) + 0.5 * t * t * a;
  EXPECT_NEAR(state.x(0), r.x(), 1e-10);
  EXPECT_NEAR(state.x(1), r.y(), 1e-10);
  EXPECT_NEAR(state.x(3), x0(3) + a.x() * t, 1e-10);
  EXPECT_NEAR(state.x(4), x0(4) + a.y() * t, 1e-10);
  // The slope pushes the centre only: the heading coasts.
  EXPECT_NEAR(state.x(2), x0(2) + x0(5) * t, 1e-12);
}

TEST(PlanarPlatformTest, RandomFloorSlopeIsDrawnPerEpisodeWithinItsBound) {
  PlanarPlatformSpec spec = CleanSpec();
  spec.lab_effects.floor_slope = true;
  spec.lab_effects.slope_mode = PlanarSlopeMode::kRandom;
  const PlanarPlatformModel model(spec);
  const double bound = spec.lab_effects.slope_acceleration;

  // Magnitudes uniform in [0, bound]: mean bound / 2 with std bound / sqrt(12); directions
  // uniform: the mean unit vector is zero with std 1 / sqrt(2) per component.
  Rng rng(7);
  const int n = 20000;
  double magnitude_sum = 0.0;
  Eigen::Vector2d direction_sum = Eigen::Vector2d::Zero();
  PlanarPlatformState state;
  for (int i = 0; i < n; ++i) {
    ResetPlanarPlatformState(model, PlanarVector::Zero(), &rng, &state);
    const double magnitude = state.slope_acceleration_lab.norm();
    ASSERT_LE(magnitude, bound);
    magnitude_sum += magnitude;
    direction_sum += state.slope_acceleration_lab / magnitude;
  }
  EXPECT_NEAR(magnitude_sum / n, 0.5 * bound, 5.0 * bound / std::sqrt(12.0 * n));
  EXPECT_NEAR(direction_sum.x() / n, 0.0, 5.0 / std::sqrt(2.0 * n));
  EXPECT_NEAR(direction_sum.y() / n, 0.0, 5.0 / std::sqrt(2.0 * n));

  // And the episode's slope then drives the motion as a parabola.
  const PlanarVector x0 = MakeX(0.1, 0.1, 0.0, 0.0, 0.0, 0.0);
  ResetPlanarPlatformState(model, x0, &rng, &state);
  const Eigen::Vector2d a = state.slope_acceleration_lab;
  PlanarStepOutput out;
  const int steps = 50;
  for (int k = 0; k < steps; ++k) StepPlanarPlatform(model, Eigen::Vector3d::Zero(), &state, &out);
  const double t = steps * model.control_step();
  EXPECT_NEAR(state.x(0), x0(0) + 0.5 * a.x() * t * t, 1e-12);
  EXPECT_NEAR(state.x(1), x0(1) + 0.5 * a.y() * t * t, 1e-12);
}

// The trajectory sampled at the 10 ms grid for one command followed by zero commands.
std::map<long, PlanarVector> SingleCommandResponse(const PlanarPlatformModel& model,
                                                   const PlanarVector& x0,
                                                   const Eigen::Vector3d& wrench, int steps,
                                                   PlanarStepOutput* first_output) {
  GridRecorder recorder(0.01);
  recorder.samples[0] = x0;
  PlanarPlatformState state;
  ResetPlanarPlatformState(model, x0, nullptr, &state);
  PlanarStepOutput out;
  StepPlanarPlatform(model, wrench, &state, first_output, &recorder);
  for (int k = 1; k < steps; ++k) {
    StepPlanarPlatform(model, Eigen::Vector3d::Zero(), &state, &out, &recorder);
  }
  return recorder.samples;
}

void ExpectDelayedResponseIsShifted(PlanarActuation actuation, const Eigen::Vector3d& wrench) {
  PlanarPlatformSpec spec = CleanSpec(actuation);
  const PlanarPlatformModel undelayed_model(spec);
  spec.lab_effects.actuation_delay = true;
  const PlanarPlatformModel delayed_model(spec);
  const double delay = delayed_model.actuation_delay();
  ASSERT_GT(delay, 0.0);
  const long shift = std::lround(delay / 0.01);
  ASSERT_NEAR(shift * 0.01, delay, 1e-15) << "the delay must lie on the 10 ms grid";

  // Starting at rest, the delayed platform waits `delay`, then moves exactly as the undelayed.
  const PlanarVector x0 = MakeX(0.3, -0.2, 0.6, 0.0, 0.0, 0.0);
  const int steps = 5;
  PlanarStepOutput first;
  const auto undelayed = SingleCommandResponse(undelayed_model, x0, wrench, steps, &first);
  // Every switching instant on the grid, so that substep ends land on it.
  for (int i = 0; i < 8 && actuation == PlanarActuation::kThrusters; ++i) {
    ASSERT_NEAR(first.on_time(i) / 0.01, std::round(first.on_time(i) / 0.01), 1e-9)
        << "on-time of thruster " << i << " is off the 10 ms grid";
  }
  const auto delayed = SingleCommandResponse(delayed_model, x0, wrench, steps, &first);

  int compared = 0;
  for (const auto& [index, x] : delayed) {
    const PlanarVector expected = index < shift ? x0 : undelayed.at(index - shift);
    for (int c = 0; c < 6; ++c) {
      EXPECT_NEAR(x(c), expected(c), 1e-13) << "t = " << index * 0.01 << " s, component " << c;
    }
    ++compared;
  }
  // 0.5 s at 10 ms: the whole grid, and the response is not trivial.
  EXPECT_EQ(compared, steps * 10 + 1);
  EXPECT_GT((delayed.rbegin()->second - x0).norm(), 1e-3);
}

TEST(PlanarPlatformTest, ActuationDelayShiftsIdealResponseByTheDelay) {
  ExpectDelayedResponseIsShifted(PlanarActuation::kIdeal, Eigen::Vector3d(0.5, -0.3, 0.02));
}

TEST(PlanarPlatformTest, ActuationDelayShiftsThrusterResponseByTheDelay) {
  // Two thrusters for 90 ms and 30 ms: a pulse pattern on the 10 ms grid whose delayed
  // 90 ms pulse spills into the next step.
  const PlanarPlatformModel model(CleanSpec());
  const double dt = model.control_step();
  PlanarThrusterLayout::OnTimes on_time = PlanarThrusterLayout::OnTimes::Zero();
  on_time(0) = 0.09;
  on_time(6) = 0.03;
  const Eigen::Vector3d wrench = model.layout().influence * on_time / dt;
  ExpectDelayedResponseIsShifted(PlanarActuation::kThrusters, wrench);
}

TEST(PlanarPlatformTest, ThrusterMomentumChangeMatchesRealisedWrench) {
  // A platform that cannot turn (huge inertia) keeps its heading, so the lab-frame momentum
  // change over a step is R(theta0) F_realised dt.
  PlanarPlatformSpec spec = CleanSpec();
  spec.inertia = 1e12;
  const PlanarPlatformModel stiff(spec);
  const PlanarVector x0 = MakeX(0.0, 0.0, 0.4, 0.01, -0.02, 0.0);
  const Eigen::Vector3d wrench(0.7, -0.5, 0.03);
  PlanarPlatformState state;
  ResetPlanarPlatformState(stiff, x0, nullptr, &state);
  PlanarStepOutput out;
  StepPlanarPlatform(stiff, wrench, &state, &out);

  const double dt = stiff.control_step();
  const double m = spec.mass;
  const Eigen::Vector2d momentum_change = m * (state.x.segment<2>(3) - x0.segment<2>(3));
  const Eigen::Vector2d expected = Rotate(x0(2), out.realised_wrench_body.head<2>()) * dt;
  EXPECT_NEAR(momentum_change.x(), expected.x(), 1e-12);
  EXPECT_NEAR(momentum_change.y(), expected.y(), 1e-12);
  EXPECT_GT(expected.norm(), 0.01);
  // The realised wrench is what the on-times deliver, and the impulse their total thrust time.
  const Eigen::Vector3d from_on_times = stiff.layout().influence * out.on_time / dt;
  EXPECT_LT((out.realised_wrench_body - from_on_times).norm(), 1e-12);
  EXPECT_NEAR(out.impulse, spec.thrusters.max_thrust * out.on_time.sum(), 1e-15);
  EXPECT_FALSE(out.saturated);

  // Angular momentum change I dw = Mz_realised dt holds for any inertia.
  const PlanarPlatformModel model(CleanSpec());
  ResetPlanarPlatformState(model, x0, nullptr, &state);
  StepPlanarPlatform(model, wrench, &state, &out);
  EXPECT_NEAR(model.spec().inertia * (state.x(5) - x0(5)), out.realised_wrench_body(2) * dt,
              1e-14);
}

TEST(PlanarPlatformTest, DelayedTailDeliversTheRestOfTheImpulseNextStep) {
  PlanarPlatformSpec spec = CleanSpec();
  spec.inertia = 1e12;
  spec.lab_effects.actuation_delay = true;
  const PlanarPlatformModel model(spec);
  const double dt = model.control_step();
  const double delay = model.actuation_delay();
  const double m = spec.mass;

  // A saturated command: some thrusters on for (nearly) the whole step.
  const PlanarVector x0 = MakeX(0.0, 0.0, -0.3, 0.0, 0.0, 0.0);
  const Eigen::Vector3d wrench = 2.0 * model.layout().wrench_limit.cwiseProduct(
                                           Eigen::Vector3d(0.6, 0.2, 0.0));
  PlanarPlatformState state;
  ResetPlanarPlatformState(model, x0, nullptr, &state);
  PlanarStepOutput out;
  StepPlanarPlatform(model, wrench, &state, &out);
  EXPECT_TRUE(out.saturated);
  // Saturation scales the command along its own direction.
  EXPECT_NEAR(out.realised_wrench_body.normalized().dot(wrench.normalized()), 1.0, 1e-12);
  EXPECT_LT(out.realised_wrench_body.norm(), wrench.norm());

  // First step: each pulse only up to the end of the step, dt - delay at most.
  const PlanarThrusterLayout::OnTimes on_time = out.on_time;
  const PlanarThrusterLayout::OnTimes head = on_time.cwiseMin(dt - delay);
  const Eigen::Vector2d first_expected =
      Rotate(x0(2), (model.layout().influence * head).head<2>());
  const Eigen::Vector2d first = m * state.x.segment<2>(3);
  EXPECT_NEAR(first.x(), first_expected.x(), 1e-12);
  EXPECT_NEAR(first.y(), first_expected.y(), 1e-12);
  EXPECT_GT((on_time - head).sum(), 0.0) << "the command must spill into the next step";

  // After a zero command: the whole impulse, realised force times dt.
  StepPlanarPlatform(model, Eigen::Vector3d::Zero(), &state, &out);
  const Eigen::Vector2d total_expected =
      Rotate(x0(2), (model.layout().influence * on_time).head<2>());
  const Eigen::Vector2d total = m * state.x.segment<2>(3);
  EXPECT_NEAR(total.x(), total_expected.x(), 1e-12);
  EXPECT_NEAR(total.y(), total_expected.y(), 1e-12);
  EXPECT_EQ(out.impulse, 0.0);
}

TEST(PlanarPlatformTest, IdealActuationTakesEqualSubstepsAndThrustersSplitAtSwitches) {
  const PlanarPlatformModel ideal(CleanSpec(PlanarActuation::kIdeal));
  PlanarPlatformState state;
  ResetPlanarPlatformState(ideal, PlanarVector::Zero(), nullptr, &state);
  PlanarStepOutput out;
  StepPlanarPlatform(ideal, Eigen::Vector3d(0.3, 0.1, 0.01), &state, &out);
  EXPECT_EQ(out.window_count, 1);
  EXPECT_EQ(out.substeps,
            static_cast<int>(std::ceil(ideal.control_step() / ideal.spec().max_substep - 1e-9)));

  const PlanarPlatformModel thrusters(CleanSpec());
  ResetPlanarPlatformState(thrusters, PlanarVector::Zero(), nullptr, &state);
  StepPlanarPlatform(thrusters, Eigen::Vector3d(0.3, 0.1, 0.01), &state, &out);
  EXPECT_GT(out.window_count, 1);
  EXPECT_GE(out.substeps, out.window_count);
}

// Draws n measurements of a fixed state; returns noise samples (measured - reference).
struct NoiseSamples {
  std::vector<Eigen::Vector3d> pose;
  std::vector<Eigen::Vector3d> velocity;
};

NoiseSamples SampleNoise(const PlanarPlatformModel& model, const PlanarPlatformState& state,
                         int n, Rng* rng) {
  NoiseSamples samples;
  PlanarMeasurement measurement;
  for (int i = 0; i < n; ++i) {
    MeasurePlanarPlatform(model, state, rng, &measurement);
    Eigen::Vector3d pose_error = measurement.pose - state.x.head<3>();
    pose_error(2) = WrapAngle(pose_error(2));
    samples.pose.push_back(pose_error);
    samples.velocity.push_back(measurement.velocity - state.frame_fit_velocity);
  }
  return samples;
}

double Mean(const std::vector<Eigen::Vector3d>& v, int axis) {
  double sum = 0.0;
  for (const auto& e : v) sum += e(axis);
  return sum / v.size();
}

double Std(const std::vector<Eigen::Vector3d>& v, int axis) {
  const double mean = Mean(v, axis);
  double sum = 0.0;
  for (const auto& e : v) sum += (e(axis) - mean) * (e(axis) - mean);
  return std::sqrt(sum / (v.size() - 1));
}

double Correlation(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                   int axis) {
  const double mean_a = Mean(a, axis);
  const double mean_b = Mean(b, axis);
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i](axis) - mean_a) * (b[i](axis) - mean_b);
  return sum / (a.size() - 1) / (Std(a, axis) * Std(b, axis));
}

TEST(PlanarPlatformTest, MeasurementNoiseMatchesConfiguredAndDerivedStatistics) {
  PlanarPlatformSpec spec = CleanSpec();
  spec.lab_effects.measurement_noise = true;
  const PlanarPlatformModel model(spec);
  const PlanarLabEffectsSpec& lab = spec.lab_effects;

  // The estimator fits a line to the frames of one control step: N frames spaced 1 / rate,
  // the newest at the control instant. Slope noise std sigma / sqrt(sum (t_j - t_mean)^2),
  // correlation with the newest frame's noise (t_newest - t_mean) / sqrt(sum ...).
  const int frames = static_cast<int>(std::floor(spec.control_step * lab.measurement_rate + 1e-9));
  std::vector<double> times;
  for (int j = 0; j < frames; ++j) {
    times.push_back(spec.control_step - (frames - 1 - j) / lab.measurement_rate);
  }
  double mean_time = 0.0;
  for (double t : times) mean_time += t / frames;
  double sum_of_squares = 0.0;
  for (double t : times) sum_of_squares += (t - mean_time) * (t - mean_time);
  const Eigen::Vector3d pose_std(lab.position_noise_std, lab.position_noise_std,
                                 lab.angle_noise_std_deg * kDegToRad);
  const Eigen::Vector3d velocity_std = pose_std / std::sqrt(sum_of_squares);
  const double correlation = (times.back() - mean_time) / std::sqrt(sum_of_squares);

  // A state after a step at rest (the fit is then exactly zero).
  PlanarPlatformState state;
  ResetPlanarPlatformState(model, MakeX(0.4, -0.3, 0.2, 0.0, 0.0, 0.0), nullptr, &state);
  PlanarStepOutput out;
  StepPlanarPlatform(model, Eigen::Vector3d::Zero(), &state, &out);
  EXPECT_LT(state.frame_fit_velocity.norm(), 1e-14);

  Rng rng(2024);
  const int n = 40000;
  const NoiseSamples samples = SampleNoise(model, state, n, &rng);
  // 5-sigma bounds: mean sigma / sqrt(n), sample std sigma / sqrt(2 (n - 1)), sample
  // correlation (1 - rho^2) / sqrt(n).
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(Mean(samples.pose, axis), 0.0, 5.0 * pose_std(axis) / std::sqrt(n)) << axis;
    EXPECT_NEAR(Std(samples.pose, axis), pose_std(axis),
                5.0 * pose_std(axis) / std::sqrt(2.0 * (n - 1)))
        << axis;
    EXPECT_NEAR(Mean(samples.velocity, axis), 0.0, 5.0 * velocity_std(axis) / std::sqrt(n))
        << axis;
    EXPECT_NEAR(Std(samples.velocity, axis), velocity_std(axis),
                5.0 * velocity_std(axis) / std::sqrt(2.0 * (n - 1)))
        << axis;
    EXPECT_NEAR(Correlation(samples.pose, samples.velocity, axis), correlation,
                5.0 * (1.0 - correlation * correlation) / std::sqrt(n))
        << axis;
  }
  // x and y noise are independent.
  double cross = 0.0;
  for (int i = 0; i < n; ++i) cross += samples.pose[i](0) * samples.pose[i](1);
  EXPECT_NEAR(cross / n / (pose_std(0) * pose_std(1)), 0.0, 5.0 / std::sqrt(n));
}

TEST(PlanarPlatformTest, VelocityEstimateIsTheSlopeAtTheMiddleOfTheFrameWindow) {
  // Noise-free frames: the least-squares slope of a quadratic over symmetric frame times is the
  // derivative at the mean frame time, (N - 1) / (2 rate) before the control instant.
  PlanarPlatformSpec spec = CleanSpec(PlanarActuation::kIdeal);
  spec.lab_effects.measurement_noise = true;
  spec.lab_effects.position_noise_std = 0.0;
  spec.lab_effects.angle_noise_std_deg = 0.0;
  const PlanarPlatformModel model(spec);
  const int frames = static_cast<int>(
      std::floor(spec.control_step * spec.lab_effects.measurement_rate + 1e-9));
  const double lag = 0.5 * (frames - 1) / spec.lab_effects.measurement_rate;

  const PlanarVector x0 = MakeX(0.2, 0.1, 0.3, 0.05, -0.02, 0.1);
  for (const Eigen::Vector3d& wrench : {Eigen::Vector3d(0.4, -0.2, 0.0),
                                        Eigen::Vector3d(0.0, 0.0, 0.03)}) {
    PlanarVector start = x0;
    if (wrench(2) == 0.0) start(5) = 0.0;  // a force needs a fixed heading for a parabola
    const int steps = 7;
    Rng rng(1);
    PlanarPlatformState state = RunConstant(model, start, wrench, steps, &rng);
    PlanarMeasurement measurement;
    MeasurePlanarPlatform(model, state, &rng, &measurement);

    const double t_mid = steps * spec.control_step - lag;
    const Eigen::Vector2d a = Rotate(start(2), wrench.head<2>()) / spec.mass;
    const double alpha = wrench(2) / spec.inertia;
    EXPECT_NEAR(measurement.velocity(0), start(3) + a.x() * t_mid, 1e-12);
    EXPECT_NEAR(measurement.velocity(1), start(4) + a.y() * t_mid, 1e-12);
    EXPECT_NEAR(measurement.velocity(2), start(5) + alpha * t_mid, 1e-12);
    // The pose is the newest frame, at the control instant.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(measurement.pose(c), state.x(c), 1e-15);
  }
}

TEST(PlanarPlatformTest, MeasurementWithoutNoiseIsTheTrueStateWithWrappedAngle) {
  const PlanarPlatformModel model(CleanSpec());
  PlanarPlatformState state;
  const PlanarVector x0 = MakeX(0.1, -0.2, 3.0 * M_PI / 2.0, 0.01, 0.02, 0.3);
  ResetPlanarPlatformState(model, x0, nullptr, &state);
  PlanarMeasurement measurement;
  MeasurePlanarPlatform(model, state, nullptr, &measurement);
  EXPECT_EQ(measurement.pose(0), x0(0));
  EXPECT_EQ(measurement.pose(1), x0(1));
  EXPECT_NEAR(measurement.pose(2), x0(2) - 2.0 * M_PI, 1e-15);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(measurement.velocity(c), x0(3 + c));
}

// A closed-loop episode with every lab effect on; returns states and measurements.
std::vector<PlanarVector> LabEpisode(std::uint64_t seed, std::vector<Eigen::Vector3d>* poses) {
  const PlanarPlatformModel model{PlanarPlatformSpec{}};
  Rng rng(seed);
  PlanarPlatformState state;
  ResetPlanarPlatformState(model, MakeX(0.5, -0.4, 0.3, 0.0, 0.0, 0.0), &rng, &state);
  std::vector<PlanarVector> trajectory;
  PlanarMeasurement measurement;
  PlanarStepOutput out;
  for (int k = 0; k < 50; ++k) {
    MeasurePlanarPlatform(model, state, &rng, &measurement);
    poses->push_back(measurement.pose);
    // A PD law on the measurement, in body axes.
    const Eigen::Vector2d force_lab =
        -2.0 * measurement.pose.head<2>() - 6.0 * measurement.velocity.head<2>();
    const Eigen::Vector2d force_body = Rotate(-measurement.pose(2), force_lab);
    const Eigen::Vector3d wrench(force_body.x(), force_body.y(),
                                 -0.2 * measurement.pose(2) - 0.3 * measurement.velocity(2));
    StepPlanarPlatform(model, wrench, &state, &out);
    trajectory.push_back(state.x);
  }
  return trajectory;
}

TEST(PlanarPlatformTest, SameSeedReproducesTheEpisodeAndAnotherSeedDoesNot) {
  std::vector<Eigen::Vector3d> poses_a, poses_b, poses_c;
  const auto a = LabEpisode(11, &poses_a);
  const auto b = LabEpisode(11, &poses_b);
  const auto c = LabEpisode(12, &poses_c);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (int i = 0; i < 6; ++i) ASSERT_EQ(a[k](i), b[k](i)) << "step " << k;
    for (int i = 0; i < 3; ++i) ASSERT_EQ(poses_a[k](i), poses_b[k](i)) << "step " << k;
  }
  // Another seed: other noise from the first measurement on, and another trajectory.
  EXPECT_NE(poses_a[0](0), poses_c[0](0));
  EXPECT_NE(poses_a[0](2), poses_c[0](2));
  EXPECT_GT((a.back() - c.back()).norm(), 0.0);
}

TEST(PlanarPlatformTest, NonFiniteStateIsFlaggedNotThrown) {
  const PlanarPlatformModel model{PlanarPlatformSpec{}};
  Rng rng(3);
  PlanarPlatformState state;
  ResetPlanarPlatformState(model, PlanarVector::Zero(), &rng, &state);
  PlanarStepOutput out;
  StepPlanarPlatform(model, Eigen::Vector3d(0.1, 0.0, 0.0), &state, &out);
  EXPECT_FALSE(out.non_finite);
  state.x(4) = std::nan("");
  EXPECT_NO_THROW(StepPlanarPlatform(model, Eigen::Vector3d(0.1, 0.0, 0.0), &state, &out));
  EXPECT_TRUE(out.non_finite);
}

TEST(PlanarPlatformDeathTest, NonFiniteCommandIsABug) {
  const PlanarPlatformModel model(CleanSpec());
  PlanarPlatformState state;
  ResetPlanarPlatformState(model, PlanarVector::Zero(), nullptr, &state);
  PlanarStepOutput out;
  EXPECT_DEATH(StepPlanarPlatform(model, Eigen::Vector3d(0.1, std::nan(""), 0.0), &state, &out),
               "non-finite wrench command");
}

TEST(PlanarPlatformTest, StabilityTestUsesTheSpecThresholds) {
  const PlanarPlatformModel model(CleanSpec());
  const PlanarStabilitySpec& limits = model.spec().stability;
  const double inside = 0.999;
  const double outside = 1.001;
  const double angle = limits.angle_tolerance_deg * kDegToRad;
  const double rate = limits.rate_tolerance_deg * kDegToRad;
  // Position and speed are Euclidean norms: put them on the diagonal.
  const double diagonal = 1.0 / std::sqrt(2.0);
  const auto state = [&](double position, double speed, double theta, double omega) {
    return MakeX(position * diagonal, -position * diagonal, theta, speed * diagonal,
                 speed * diagonal, omega);
  };
  const double p = limits.position_tolerance;
  const double v = limits.speed_tolerance;
  EXPECT_TRUE(IsPlanarStable(model, state(inside * p, inside * v, inside * angle, inside * rate)));
  EXPECT_FALSE(IsPlanarStable(model, state(outside * p, 0.0, 0.0, 0.0)));
  EXPECT_FALSE(IsPlanarStable(model, state(0.0, outside * v, 0.0, 0.0)));
  EXPECT_FALSE(IsPlanarStable(model, state(0.0, 0.0, -outside * angle, 0.0)));
  EXPECT_FALSE(IsPlanarStable(model, state(0.0, 0.0, 0.0, outside * rate)));
  // Rate strictly below; heading wrapped (a whole turn is no error).
  EXPECT_FALSE(IsPlanarStable(model, state(0.0, 0.0, 0.0, rate)));
  EXPECT_TRUE(IsPlanarStable(model, state(0.0, 0.0, 2.0 * M_PI + inside * angle, 0.0)));
}

TEST(PlanarPlatformTest, OnFloorChecksTheCentreAgainstTheFloorRectangle) {
  const PlanarPlatformModel model(CleanSpec());
  const double half_x = 0.5 * model.spec().floor_length_x;
  const double half_y = 0.5 * model.spec().floor_length_y;
  EXPECT_TRUE(IsOnFloor(model, MakeX(0.999 * half_x, -0.999 * half_y, 0, 0, 0, 0)));
  EXPECT_FALSE(IsOnFloor(model, MakeX(-1.001 * half_x, 0.0, 0, 0, 0, 0)));
  EXPECT_FALSE(IsOnFloor(model, MakeX(0.0, 1.001 * half_y, 0, 0, 0, 0)));
}

TEST(PlanarPlatformTest, ModelRejectsABadSpecNamingTheField) {
  PlanarPlatformSpec spec;
  spec.inertia = -0.3;
  try {
    const PlanarPlatformModel model(spec);
    FAIL() << "a negative inertia was accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), testing::HasSubstr("platform.inertia"));
  }
}

TEST(PlanarPlatformTest, WrapAngleMapsToHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(WrapAngle(-M_PI), M_PI);
  EXPECT_NEAR(WrapAngle(5.0 * M_PI / 2.0), M_PI / 2.0, 1e-15);
  EXPECT_NEAR(WrapAngle(-0.1 - 4.0 * M_PI), -0.1, 1e-14);
}

}  // namespace
}  // namespace sloshdock::dynamics
