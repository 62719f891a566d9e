// Physics of the coupled tanker: conservation laws, small-oscillation frequencies and damping
// against linearisations derived from the model's own parameters, attitude kinematics against
// closed forms.
#include "sloshdock/dynamics/tanker/tanker_dynamics.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/math/rotation.h"
#include "tanker_test_support.h"

namespace sloshdock::dynamics {
namespace {

using testing::RunConstantCommand;
using testing::TestTankerSpec;

// A tumbling hub with a displaced, moving pendulum, drifting through space.
TankerState TumblingState() {
  TankerState state;
  state.r_rsw = Eigen::Vector3d(3.0, -40.0, 1.0);
  state.v_rsw = Eigen::Vector3d(0.02, 0.05, -0.01);
  state.q_rsw_body = math::QuatFromAxisAngle(Eigen::Vector3d(1, 2, 3), 0.7);
  state.w_body = Eigen::Vector3d(0.02, -0.03, 0.05);
  const Eigen::Vector3d u =
      math::QuatFromAxisAngle(Eigen::Vector3d(0, 1, 1), 20.0 * M_PI / 180.0) *
      Eigen::Vector3d(-1, 0, 0);
  state.pendulum_direction_body = u;
  // Rod turning relative to the tank at ~2 deg/s, perpendicular to the rod.
  const Eigen::Vector3d relative = Eigen::Vector3d(0.01, 0.03, -0.02).cross(u);
  state.pendulum_rate_body = state.w_body + relative - u * u.dot(state.w_body);
  return state;
}

double RelativeChange(const Eigen::Vector3d& now, const Eigen::Vector3d& start) {
  return (now - start).norm() / start.norm();
}

// Conservation: no thrust, no damping, 1000 s: momentum, angular momentum about the system CoM
// and energy conserved to 1e-9 relative (inertial frame, orbital terms off), with either damping
// law (the acceleration exponent must not add or remove energy when damping is off).
TEST(TankerDynamics, UndampedFreeMotionConservesMomentumAndEnergy) {
  for (double fill : {0.1, 0.5, 0.9}) {
   for (double exponent : {0.0, 0.5}) {
    TankerSpec spec = TestTankerSpec(fill);
    spec.slosh.damping_ratio = 0.0;
    spec.slosh.damping_exponent = exponent;
    const TankerModel model = BuildTankerModel(spec);
    TankerState state = TumblingState();
    const TankerInvariants start = ComputeTankerInvariants(model, state);
    double worst_p = 0, worst_l = 0, worst_e = 0;
    RunConstantCommand(model, TankerWrench::Zero(), 1000, &state,
                       [&](const TankerState& s, const TankerStepOutput&) {
                         const TankerInvariants now = ComputeTankerInvariants(model, s);
                         worst_p = std::max(worst_p, RelativeChange(now.linear_momentum,
                                                                    start.linear_momentum));
                         worst_l = std::max(worst_l, RelativeChange(now.angular_momentum,
                                                                    start.angular_momentum));
                         worst_e = std::max(worst_e, std::fabs(now.kinetic_energy -
                                                               start.kinetic_energy) /
                                                         start.kinetic_energy);
                       });
    EXPECT_NEAR(state.time, 1000.0, 1e-9);
    EXPECT_LT(worst_p, 1e-9) << "fill " << fill;
    EXPECT_LT(worst_l, 1e-9) << "fill " << fill;
    EXPECT_LT(worst_e, 1e-9) << "fill " << fill;
    RecordProperty("fill_" + std::to_string(fill) + "_worst_energy", FormatNumber(worst_e));
    // The pendulum really moved relative to the tank (the test exercises the coupling).
    const double swing = std::acos(state.pendulum_direction_body.dot(
        TumblingState().pendulum_direction_body));
    EXPECT_GT(swing, 0.1);
   }
  }
}

TEST(TankerDynamics, DampedFreeMotionLosesEnergyMonotonicallyAndKeepsMomentum) {
 // Linear damping with either law, and quadratic damping alone.
 for (double exponent : {0.0, 0.5, -1.0}) {
  SCOPED_TRACE("damping exponent " + std::to_string(exponent));
  TankerSpec spec = TestTankerSpec(0.5);
  spec.slosh.damping_ratio = exponent < 0.0 ? 0.0 : 0.1;
  spec.slosh.damping_exponent = std::max(exponent, 0.0);  // no thrust: the law's floor acceleration sets c
  spec.slosh.quadratic_damping = exponent < 0.0 ? 2.0 : 0.0;
  const TankerModel model = BuildTankerModel(spec);
  ASSERT_GT(model.slosh.hinge_damping + model.slosh.quadratic_damping, 0.0);
  TankerState state = TumblingState();
  const TankerInvariants start = ComputeTankerInvariants(model, state);
  double previous_energy = start.kinetic_energy;
  double worst_p = 0, worst_l = 0;
  int increases = 0;
  RunConstantCommand(model, TankerWrench::Zero(), 1000, &state,
                     [&](const TankerState& s, const TankerStepOutput&) {
                       const TankerInvariants now = ComputeTankerInvariants(model, s);
                       if (now.kinetic_energy > previous_energy * (1.0 + 1e-13)) ++increases;
                       previous_energy = now.kinetic_energy;
                       worst_p = std::max(worst_p, RelativeChange(now.linear_momentum,
                                                                  start.linear_momentum));
                       worst_l = std::max(worst_l, RelativeChange(now.angular_momentum,
                                                                  start.angular_momentum));
                     });
  EXPECT_EQ(increases, 0);
  EXPECT_LT(previous_energy, start.kinetic_energy * (1.0 - 1e-4));  // damping did dissipate
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_l, 1e-9);
 }
}

// Pendulum deflection in the body x-y plane relative to the tank, from the body -x axis [rad].
double RelativeAngle(const TankerState& s) {
  return std::atan2(s.pendulum_direction_body.y(), -s.pendulum_direction_body.x());
}

struct MeasuredOscillation {
  double damped_frequency = 0.0;  // [rad/s]
  double decay_rate = 0.0;        // sigma [1/s]
  int half_periods = 0;
};

// Frequency from zero crossings and decay from successive extrema of a sampled signal.
MeasuredOscillation MeasureOscillation(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> crossings;
  std::vector<double> extrema_times, extrema_values;
  for (std::size_t k = 1; k + 1 < y.size(); ++k) {
    if ((y[k] <= 0.0) != (y[k + 1] <= 0.0)) {
      crossings.push_back(t[k] + (t[k + 1] - t[k]) * y[k] / (y[k] - y[k + 1]));
    }
    // Extremum: fit a parabola through three samples.
    if ((y[k] - y[k - 1]) * (y[k + 1] - y[k]) < 0.0) {
      const double denom = y[k - 1] - 2.0 * y[k] + y[k + 1];
      const double offset = 0.5 * (y[k - 1] - y[k + 1]) / denom;
      extrema_times.push_back(t[k] + offset * (t[k + 1] - t[k]));
      extrema_values.push_back(y[k] - 0.25 * (y[k - 1] - y[k + 1]) * offset);
    }
  }
  MeasuredOscillation m;
  m.half_periods = static_cast<int>(crossings.size()) - 1;
  if (m.half_periods < 2) return m;
  m.damped_frequency = M_PI * m.half_periods / (crossings.back() - crossings.front());
  if (extrema_values.size() >= 3) {
    // Successive extrema are exactly half a damped period apart with ratio exp(-sigma pi / wd).
    const int count = static_cast<int>(extrema_values.size()) - 1;
    const double ratio = std::fabs(extrema_values.front() / extrema_values.back());
    m.decay_rate = std::log(ratio) / (extrema_times.back() - extrema_times.front());
    (void)count;
  }
  return m;
}

// Runs the tanker under a constant body +x force from a small in-plane pendulum deflection
// and returns the measured oscillation of the pendulum relative to the tank.
MeasuredOscillation SimulateThrustOscillation(const TankerModel& model, double force,
                                              double duration, TankerState state) {
  TankerWrench command = TankerWrench::Zero();
  command(0) = force;
  std::vector<double> t, y;
  const int steps = static_cast<int>(duration / model.spec.integrator.control_step);
  RunConstantCommand(model, command, steps, &state,
                     [&](const TankerState& s, const TankerStepOutput&) {
                       t.push_back(s.time);
                       y.push_back(RelativeAngle(s));
                     });
  return MeasureOscillation(t, y);
}

TankerState DeflectedPendulum(double angle) {
  TankerState state;
  state.pendulum_direction_body = Eigen::Vector3d(-std::cos(angle), std::sin(angle), 0.0);
  return state;
}

// Small oscillations, hub rotation held fixed: omega^2 = (a / L1)(1 + m1 / M_h) to 1 %, and the
// damping ratio zeta = c / (2 sqrt(k m_eff)) of the same linearisation to 5 %.
TEST(TankerDynamics, FixedHubSloshFrequencyAndDampingMatchLinearisation) {
  for (double fill : {0.1, 0.5, 0.9}) {
    TankerSpec spec = TestTankerSpec(fill);
    spec.body.dry_inertia = Eigen::Vector3d(1e12, 1e12, 1e12);  // rotation held fixed
    spec.integrator.control_step = 0.05;
    spec.integrator.max_substep = 0.05;
    const TankerModel model = BuildTankerModel(spec);
    const double force = 20.0;
    const double m1 = model.slosh.slosh_mass;
    const double length = model.slosh.pendulum_length;
    const double hub_mass = model.dry_mass + model.slosh.fixed_mass;  // M_h = M + m0
    const double a = force / model.total_mass;
    const double omega_n = std::sqrt(a / length * (1.0 + m1 / hub_mass));
    const double effective_inertia = m1 * length * length * hub_mass / (hub_mass + m1);
    const double stiffness = m1 * a * length;
    const double zeta = model.slosh.hinge_damping / (2.0 * std::sqrt(stiffness * effective_inertia));
    ASSERT_GT(zeta, 0.004);

    const double period = 2.0 * M_PI / omega_n;
    const MeasuredOscillation m = SimulateThrustOscillation(
        model, force, 8.0 * period,
        DeflectedPendulum(0.5 * M_PI / 180.0));
    ASSERT_GE(m.half_periods, 4) << "fill " << fill;
    const double measured_omega_n =
        std::sqrt(m.damped_frequency * m.damped_frequency + m.decay_rate * m.decay_rate);
    const double measured_zeta = m.decay_rate / measured_omega_n;
    EXPECT_NEAR(measured_omega_n / omega_n, 1.0, 0.01) << "fill " << fill;
    EXPECT_NEAR(measured_zeta / zeta, 1.0, 0.05) << "fill " << fill;
    RecordProperty("fill_" + std::to_string(fill) + "_omega_ratio",
                   FormatNumber(measured_omega_n / omega_n));
    RecordProperty("fill_" + std::to_string(fill) + "_zeta_ratio",
                   FormatNumber(measured_zeta / zeta));
    // Sanity of the coupling: faster than the fixed-tank pendulum sqrt(a / L1).
    EXPECT_GT(measured_omega_n, std::sqrt(a / length) * (1.0 + 0.25 * m1 / hub_mass));
  }
}

// The damping law c(a) = c_ref (a / a_ref)^p: under constant thrust the fixed-hub linearisation's
// damping ratio is c(a) / (2 sqrt(k m_eff)) with the thrust's acceleration a, at every thrust
// level. With p = 0.5 the ratio is the same at every level; with p = 0 (a constant coefficient) it
// halves when the thrust is four times larger.
TEST(TankerDynamics, DampingLawSetsTheDampingRatioAtEveryThrustLevel) {
  for (double exponent : {0.0, 0.5}) {
    TankerSpec spec = TestTankerSpec(0.5);
    spec.body.dry_inertia = Eigen::Vector3d(1e12, 1e12, 1e12);  // rotation held fixed
    spec.integrator.control_step = 0.05;
    spec.integrator.max_substep = 0.05;
    spec.slosh.damping_ratio = 0.05;
    spec.slosh.damping_exponent = exponent;
    const TankerModel model = BuildTankerModel(spec);
    ASSERT_EQ(model.slosh.damping_exponent, exponent);
    const double m1 = model.slosh.slosh_mass;
    const double length = model.slosh.pendulum_length;
    const double hub_mass = model.dry_mass + model.slosh.fixed_mass;
    std::vector<double> measured;
    for (double force : {5.0, 20.0}) {
      const double a = force / model.total_mass;
      const double omega_n = std::sqrt(a / length * (1.0 + m1 / hub_mass));
      const double effective_inertia = m1 * length * length * hub_mass / (hub_mass + m1);
      const double stiffness = m1 * a * length;
      const double c = model.slosh.hinge_damping * std::pow(a / model.slosh.reference_acceleration, exponent);
      const double zeta = c / (2.0 * std::sqrt(stiffness * effective_inertia));
      const MeasuredOscillation m =
          SimulateThrustOscillation(model, force, 16.0 * M_PI / omega_n, DeflectedPendulum(0.5 * M_PI / 180.0));
      ASSERT_GE(m.half_periods, 4) << "force " << force;
      const double measured_omega_n = std::sqrt(m.damped_frequency * m.damped_frequency + m.decay_rate * m.decay_rate);
      measured.push_back(m.decay_rate / measured_omega_n);
      EXPECT_NEAR(measured.back() / zeta, 1.0, 0.05) << "exponent " << exponent << ", force " << force;
    }
    const double ratio = measured[0] / measured[1];  // 5 N over 20 N
    EXPECT_NEAR(ratio, exponent == 0.0 ? 2.0 : 1.0, 0.1) << "exponent " << exponent;
  }
}

// Quadratic hinge damping q m1 L1^2 |w| w: it vanishes in the small-oscillation limit (frequency
// and damping ratio those of the linear hinge alone, as linearised above) and damps a large swing
// faster, by at most the harmonic-balance equivalent c_eq = 8 / (3 pi) c2 w_n A.
TEST(TankerDynamics, QuadraticDampingVanishesForSmallSwingsAndGrowsWithAmplitude) {
  TankerSpec spec = TestTankerSpec(0.5);
  spec.body.dry_inertia = Eigen::Vector3d(1e12, 1e12, 1e12);  // rotation held fixed
  spec.integrator.control_step = 0.05;
  spec.integrator.max_substep = 0.05;
  spec.slosh.damping_ratio = 0.02;
  spec.slosh.quadratic_damping = 2.0;
  const TankerModel model = BuildTankerModel(spec);
  TankerSpec linear_spec = spec;
  linear_spec.slosh.quadratic_damping = 0.0;
  const TankerModel linear = BuildTankerModel(linear_spec);
  ASSERT_GT(model.slosh.quadratic_damping, 0.0);
  const double force = 20.0;
  const double m1 = model.slosh.slosh_mass, length = model.slosh.pendulum_length;
  const double hub_mass = model.dry_mass + model.slosh.fixed_mass;
  const double a = force / model.total_mass;
  const double omega_n = std::sqrt(a / length * (1.0 + m1 / hub_mass));
  const double duration = 8.0 * 2.0 * M_PI / omega_n;
  auto zeta_of = [&](const TankerModel& m, double amplitude_deg) {
    const MeasuredOscillation o =
        SimulateThrustOscillation(m, force, duration, DeflectedPendulum(amplitude_deg * M_PI / 180.0));
    EXPECT_GE(o.half_periods, 4);
    return o.decay_rate / std::sqrt(o.damped_frequency * o.damped_frequency + o.decay_rate * o.decay_rate);
  };
  // 0.01 deg: the quadratic term is 1e-3 of the linear one.
  EXPECT_NEAR(zeta_of(model, 0.01) / zeta_of(linear, 0.01), 1.0, 0.01);
  // 10 deg: a faster decay than the linear hinge's, but below the harmonic-balance estimate at the
  // starting amplitude (an upper bound: the amplitude, and with it c_eq, falls over the run).
  const double effective_inertia = m1 * length * length * hub_mass / (hub_mass + m1);
  const double stiffness = m1 * a * length;
  const double rate_amplitude = 10.0 * M_PI / 180.0 * omega_n;  // relative swing rate ~ A w_n
  const double c_eq = 8.0 / (3.0 * M_PI) * model.slosh.quadratic_damping * rate_amplitude;
  const double zeta_upper = (model.slosh.hinge_damping + c_eq) / (2.0 * std::sqrt(stiffness * effective_inertia));
  const double zeta_large = zeta_of(model, 10.0);
  EXPECT_GT(zeta_large, 1.5 * zeta_of(linear, 10.0));
  EXPECT_LT(zeta_large, zeta_upper);
}

// Small oscillations, hub free to rotate: planar linearisation derived by hand.
//
// Generalised coordinates (small): y lateral position of the dry CoM, psi hub rotation about z,
// phi inertial rod angle from -X; nominal acceleration a = F / (M + m_L) along X, tank centre
// at -d along body x (d = |b|). Lateral positions: dry y, m0 at y - d psi, m1 at
// y - d psi - L1 phi. In the frame accelerating at a, pseudo-gravity potential
// V = m_L a d psi^2 / 2 + m1 a L1 phi^2 / 2; the thrust, turning with the hub, adds the
// lateral force F psi. Rayleigh dissipation c (phi' - psi')^2 / 2. Hence
//   M = [[m, -m_L d, -m1 L1], [-m_L d, I_z + m_L d^2, m1 d L1], [-m1 L1, m1 d L1, m1 L1^2]],
//   K = [[0, -F, 0], [0, m_L a d, 0], [0, 0, m1 a L1]],  D = c [[0,0,0],[0,1,-1],[0,-1,1]].
TEST(TankerDynamics, FreeHubSloshFrequencyMatchesHandDerivedPlanarLinearisation) {
  for (double fill : {0.1, 0.5, 0.9}) {
    TankerSpec spec = TestTankerSpec(fill);
    spec.integrator.control_step = 0.05;
    spec.integrator.max_substep = 0.05;
    const TankerModel model = BuildTankerModel(spec);
    const double force = 20.0;
    const double m = model.total_mass;
    const double ml = model.slosh.liquid_mass;
    const double m1 = model.slosh.slosh_mass;
    const double length = model.slosh.pendulum_length;
    const double d = -model.tank_offset.x();
    const double iz = spec.body.dry_inertia.z();
    const double a = force / m;
    const double c = model.slosh.hinge_damping;
    Eigen::Matrix3d mass, stiffness, damping;
    mass << m, -ml * d, -m1 * length, -ml * d, iz + ml * d * d, m1 * d * length, -m1 * length,
        m1 * d * length, m1 * length * length;
    stiffness << 0, -force, 0, 0, ml * a * d, 0, 0, 0, m1 * a * length;
    damping << 0, 0, 0, 0, c, -c, 0, -c, c;
    // First-order system and its oscillatory eigenvalue.
    Eigen::Matrix<double, 6, 6> system = Eigen::Matrix<double, 6, 6>::Zero();
    system.block<3, 3>(0, 3).setIdentity();
    system.block<3, 3>(3, 0) = -mass.inverse() * stiffness;
    system.block<3, 3>(3, 3) = -mass.inverse() * damping;
    const Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> eigen(system);
    double predicted_damped = 0.0, predicted_decay = 0.0;
    for (int k = 0; k < 6; ++k) {
      if (eigen.eigenvalues()(k).imag() > 1e-6) {
        EXPECT_EQ(predicted_damped, 0.0) << "expected a single oscillatory mode";
        predicted_damped = eigen.eigenvalues()(k).imag();
        predicted_decay = -eigen.eigenvalues()(k).real();
      }
    }
    ASSERT_GT(predicted_damped, 0.0);
    const double period = 2.0 * M_PI / predicted_damped;
    const MeasuredOscillation measured = SimulateThrustOscillation(
        model, force, 8.0 * period, DeflectedPendulum(0.5 * M_PI / 180.0));
    ASSERT_GE(measured.half_periods, 4);
    EXPECT_NEAR(measured.damped_frequency / predicted_damped, 1.0, 0.02) << "fill " << fill;
    RecordProperty("fill_" + std::to_string(fill) + "_free_hub_frequency_ratio",
                   FormatNumber(measured.damped_frequency / predicted_damped));
    // The free hub changes the answer measurably compared with the fixed-hub formula.
    const double fixed_hub = std::sqrt(a / length * (1.0 + m1 / (m - m1)));
    EXPECT_GT(std::fabs(predicted_damped / fixed_hub - 1.0), 0.005) << "fill " << fill;
    (void)predicted_decay;
  }
}

// Attitude kinematics: constant-rate attitude against q(t) = q0 (x) exp(w t / 2), unit norm kept.
TEST(TankerDynamics, ConstantRateAttitudeMatchesClosedForm) {
  TankerSpec spec = TestTankerSpec(0.5);
  spec.slosh.model = SloshModelKind::kRigid;
  spec.body.tank_offset = Eigen::Vector3d::Zero();
  spec.body.dry_inertia = Eigen::Vector3d(120.0, 120.0, 150.0);
  const TankerModel model = BuildTankerModel(spec);
  TankerState state;
  state.q_rsw_body = math::QuatFromAxisAngle(Eigen::Vector3d(1, -1, 2), 1.1);
  state.w_body = Eigen::Vector3d(0.0, 0.0, 0.05);  // principal axis: constant rate
  const math::Quat q0 = state.q_rsw_body;
  double worst_norm = 0.0;
  RunConstantCommand(model, TankerWrench::Zero(), 2000, &state,
                     [&](const TankerState& s, const TankerStepOutput&) {
                       worst_norm = std::max(worst_norm, std::fabs(s.q_rsw_body.norm() - 1.0));
                     });
  const math::Quat exact = math::PropagateConstantRate(q0, state.w_body, state.time);
  EXPECT_LT(math::AttitudeErrorAngle(exact, state.q_rsw_body), 1e-9);
  EXPECT_LT(worst_norm, 1e-12);
}

// A target holding its attitude in RSW needs w = C_R^B [0, 0, n] (docs/physics.md section 1).
TEST(TankerDynamics, AttitudeIsRelativeToTheRotatingRswFrame) {
  TankerSpec spec = TestTankerSpec(0.5, OrbitModelKind::kClohessyWiltshire);
  spec.slosh.model = SloshModelKind::kRigid;
  spec.body.tank_offset = Eigen::Vector3d::Zero();
  const TankerModel model = BuildTankerModel(spec);
  TankerState state;
  state.q_rsw_body = math::QuatFromAxisAngle(Eigen::Vector3d(0, 0, 1), 0.3);
  state.w_body = RswHoldingRate(state.q_rsw_body, model.orbit.mean_motion);
  const math::Quat q0 = state.q_rsw_body;
  RunConstantCommand(model, TankerWrench::Zero(), 1000, &state, nullptr);
  EXPECT_LT(math::AttitudeErrorAngle(q0, state.q_rsw_body), 1e-10);
  // With w = 0 instead, the body appears to turn at -n relative to RSW.
  TankerState inertial_hold;
  inertial_hold.q_rsw_body = q0;
  RunConstantCommand(model, TankerWrench::Zero(), 1000, &inertial_hold, nullptr);
  EXPECT_NEAR(math::AttitudeErrorAngle(q0, inertial_hold.q_rsw_body),
              model.orbit.mean_motion * 1000.0, 1e-9);
}

// Euler's equation sign: torque-free asymmetric body, I w' = -w x (I w).
TEST(TankerDynamics, EulerEquationHasTheGyroscopicSignOfPhysics) {
  TankerSpec spec = TestTankerSpec(0.5);
  spec.slosh.model = SloshModelKind::kRigid;
  spec.body.tank_offset = Eigen::Vector3d::Zero();
  spec.body.dry_inertia = Eigen::Vector3d(80.0, 100.0, 150.0);
  const TankerModel model = BuildTankerModel(spec);
  TankerState state;
  state.w_body = Eigen::Vector3d(0.1, -0.2, 0.3);
  TankerVector dx;
  TankerDerivative(model, PackTankerState(state), TankerWrench::Zero(), &dx, nullptr);
  const Eigen::Vector3d expected =
      -model.hub_inertia.inverse() * state.w_body.cross(model.hub_inertia * state.w_body);
  EXPECT_LT((dx.segment<3>(10) - expected).norm(), 1e-14);
  // The opposite sign would change the rotational energy; the right one keeps it.
  const Eigen::Vector3d w = state.w_body;
  EXPECT_NEAR(w.dot(model.hub_inertia * dx.segment<3>(10)), 0.0, 1e-14);
}

// The pendulum formulation has no singular direction: it works pointing along every axis.
TEST(TankerDynamics, PendulumHasNoSingularDirection) {
  TankerSpec spec = TestTankerSpec(0.5);
  spec.slosh.damping_ratio = 0.0;
  spec.integrator.max_substep = 0.02;  // fast swinging (0.3 rad/s relative) needs finer steps
  const TankerModel model = BuildTankerModel(spec);
  for (const Eigen::Vector3d& u :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1),
        Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(-1, 0, 0)}) {
    TankerState state;
    state.w_body = Eigen::Vector3d(0.01, 0.02, -0.03);
    state.pendulum_direction_body = u;
    state.pendulum_rate_body = state.w_body + Eigen::Vector3d(0.2, -0.1, 0.3).cross(u);
    const TankerInvariants start = ComputeTankerInvariants(model, state);
    RunConstantCommand(model, TankerWrench::Zero(), 200, &state, nullptr);
    const TankerInvariants end = ComputeTankerInvariants(model, state);
    EXPECT_TRUE(PackTankerState(state).allFinite());
    EXPECT_NEAR(end.kinetic_energy / start.kinetic_energy, 1.0, 1e-9);
    EXPECT_NEAR(state.pendulum_direction_body.norm(), 1.0, 1e-14);
  }
}

}  // namespace
}  // namespace sloshdock::dynamics
