// The attitude reference of the RL-MPC reward: the closed form solves the second-order error
// dynamics (checked against an independent RK4 integration and its envelope), its analytic
// derivatives match finite differences in every damping regime and across the small-angle
// series, the error helpers agree with each other and with known rotations, and the plan
// survives a save/load round trip.
#include "sloshdock/mpc/attitude/attitude_reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::mpc {
namespace {

AttitudeTrackerSpec SpecWith(double bandwidth, double damping) {
  AttitudeTrackerSpec spec;
  spec.bandwidth = bandwidth;
  spec.damping = damping;
  return spec;
}

const Eigen::Vector3d kTheta0(0.3, -0.25, 0.12);     // ~23 deg [rad]
const Eigen::Vector3d kRate0(-0.004, 0.008, 0.002);  // ~0.5 deg/s [rad/s]

// Under-, barely under-, critically, barely over- and over-damped.
const std::vector<double> kDampings = {0.3, 0.9, 1.0 - 1e-9, 1.0, 1.0 + 1e-9, 1.4, 3.0};

TEST(AttitudeReference, StartsAtTheGivenStateAndObeysTheErrorDynamics) {
  for (double zeta : kDampings) {
    AttitudeReference reference(SpecWith(0.3, zeta));
    ASSERT_TRUE(reference.Plan(40.0, kTheta0, kRate0));
    ASSERT_TRUE(reference.valid());
    const AttitudeReferenceSample s = reference.Evaluate(40.0);
    EXPECT_EQ(s.theta, kTheta0) << zeta;
    EXPECT_EQ(s.theta_dot, kRate0) << zeta;
    // theta'' = -2 zeta wn theta' - wn^2 theta at the plan time, by hand.
    const Eigen::Vector3d accel = -2.0 * zeta * 0.3 * kRate0 - 0.09 * kTheta0;
    EXPECT_LT((s.theta_ddot - accel).norm(), 1e-15) << zeta;
    EXPECT_LT((s.quaternion_vector - std::sin(0.5 * kTheta0.norm()) * kTheta0.normalized()).norm(), 1e-15);
  }
}

// theta(t) from a fine RK4 integration of theta'' = -2 zeta wn theta' - wn^2 theta.
Eigen::Vector3d IntegrateErrorDynamics(double wn, double zeta, double duration) {
  Eigen::Matrix<double, 6, 1> x;
  x << kTheta0, kRate0;
  const auto f = [&](const Eigen::Matrix<double, 6, 1>& y) {
    Eigen::Matrix<double, 6, 1> d;
    d << y.tail<3>(), -2.0 * zeta * wn * y.tail<3>() - wn * wn * y.head<3>();
    return d;
  };
  const int steps = 20000;
  const double h = duration / steps;
  for (int i = 0; i < steps; ++i) {
    const auto k1 = f(x);
    const auto k2 = f(x + 0.5 * h * k1);
    const auto k3 = f(x + 0.5 * h * k2);
    const auto k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x.head<3>();
}

TEST(AttitudeReference, ClosedFormMatchesAnIndependentIntegration) {
  for (double zeta : kDampings) {
    for (double duration : {1.7, 12.0, 55.0}) {
      AttitudeReference reference(SpecWith(0.3, zeta));
      reference.Plan(10.0, kTheta0, kRate0);
      const Eigen::Vector3d exact = IntegrateErrorDynamics(0.3, zeta, duration);
      EXPECT_LT((reference.Evaluate(10.0 + duration).theta - exact).norm(), 1e-12)
          << "zeta " << zeta << " after " << duration << " s";
    }
  }
  // A stiff, strongly over-damped loop far past the plan: the fast pole has died out and the
  // slow one, -wn (zeta - sqrt(zeta^2 - 1)), is all that is left (no overflow of cosh/sinh).
  const double wn = 10.0, zeta = 5.0, tau = 400.0;
  AttitudeReference stiff(SpecWith(wn, zeta));
  stiff.Plan(0.0, kTheta0, kRate0);
  const double slow = -wn * (zeta - std::sqrt(zeta * zeta - 1.0));
  const double fast = -wn * (zeta + std::sqrt(zeta * zeta - 1.0));
  // Slow-mode amplitude per axis: (theta0' - fast theta0) / (slow - fast).
  const Eigen::Vector3d amplitude = (kRate0 - fast * kTheta0) / (slow - fast);
  const AttitudeReferenceSample far = stiff.Evaluate(tau);
  ASSERT_TRUE(far.theta.allFinite());
  EXPECT_LT((far.theta - amplitude * std::exp(slow * tau)).norm(), 1e-12 * amplitude.norm() * std::exp(slow * tau));
}

TEST(AttitudeReference, DecaysWithTheEnvelopeOfTheDampedOscillator) {
  // Under-damped: theta_i exp(zeta wn tau) is a sinusoid of amplitude
  // A_i = sqrt(theta0_i^2 + ((theta0'_i + zeta wn theta0_i) / wd)^2): it never exceeds A_i and
  // reaches it once per half period.
  const double wn = 0.3, zeta = 0.3;
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  AttitudeReference reference(SpecWith(wn, zeta));
  reference.Plan(5.0, kTheta0, kRate0);
  for (int axis = 0; axis < 3; ++axis) {
    const double b = (kRate0(axis) + zeta * wn * kTheta0(axis)) / wd;
    const double amplitude = std::hypot(kTheta0(axis), b);
    double peak_late = 0.0;
    for (double tau = 0.0; tau <= 120.0; tau += 0.01) {
      const double scaled = std::fabs(reference.Evaluate(5.0 + tau).theta(axis)) * std::exp(zeta * wn * tau);
      EXPECT_LE(scaled, amplitude * (1.0 + 1e-12));
      if (tau > 100.0) peak_late = std::max(peak_late, scaled);
    }
    // The last 20 s hold more than a half period (pi / wd = 11 s).
    EXPECT_NEAR(peak_late, amplitude, 1e-4 * amplitude) << "axis " << axis;
  }
  // Critically damped: theta exp(wn tau) = theta0 + (theta0' + wn theta0) tau exactly.
  AttitudeReference critical(SpecWith(wn, 1.0));
  critical.Plan(0.0, kTheta0, kRate0);
  for (double tau : {3.0, 30.0, 90.0}) {
    const Eigen::Vector3d line = kTheta0 + (kRate0 + wn * kTheta0) * tau;
    EXPECT_LT((critical.Evaluate(tau).theta * std::exp(wn * tau) - line).norm(), 1e-12 * line.norm());
  }
  // The default tracker (0.3 rad/s, 0.9) brings a 23 deg error below 0.05 deg within 30 s.
  AttitudeReference defaults{AttitudeTrackerSpec()};
  defaults.Plan(0.0, kTheta0, kRate0);
  EXPECT_LT(defaults.Evaluate(30.0).theta.norm(), 0.05 * M_PI / 180.0);
}

// Fourth-order central difference of a field of Evaluate (error ~ h^4 / 30 of the fifth
// derivative, so that the tolerances below test the analytic derivatives, not the stencil).
template <class Field>
Eigen::Vector3d CentralDifference(const AttitudeReference& r, double t, double h, Field field) {
  const Eigen::Vector3d near = field(r.Evaluate(t + h)) - field(r.Evaluate(t - h));
  const Eigen::Vector3d far = field(r.Evaluate(t + 2.0 * h)) - field(r.Evaluate(t - 2.0 * h));
  return (8.0 * near - far) / (12.0 * h);
}

TEST(AttitudeReference, DerivativesMatchCentralFiniteDifferences) {
  const auto theta = [](const AttitudeReferenceSample& s) { return s.theta; };
  const auto theta_dot = [](const AttitudeReferenceSample& s) { return s.theta_dot; };
  const auto qvec = [](const AttitudeReferenceSample& s) { return s.quaternion_vector; };
  for (double zeta : kDampings) {
    for (double bandwidth : {0.05, 0.3, 2.0}) {
      AttitudeReference reference(SpecWith(bandwidth, zeta));
      reference.Plan(100.0, kTheta0, kRate0);
      // The fastest pole sets the time scale (wn, or wn (zeta + sqrt(zeta^2 - 1)) over-damped);
      // each derivative is compared relative to its own scale, pole^k (|theta0| + |rate0| / pole).
      const double pole = zeta < 1.0 ? bandwidth : bandwidth * (zeta + std::sqrt(zeta * zeta - 1.0));
      const double h = 1e-3 / pole;
      const double scale = kTheta0.norm() + kRate0.norm() / pole;
      for (double tau : {0.0, 0.4, 2.5, 9.0, 31.0}) {
        const double t = 100.0 + tau;
        const AttitudeReferenceSample s = reference.Evaluate(t);
        EXPECT_LT((s.theta_dot - CentralDifference(reference, t, h, theta)).norm(), 1e-11 * pole * scale)
            << "zeta " << zeta << " wn " << bandwidth << " tau " << tau;
        EXPECT_LT((s.theta_ddot - CentralDifference(reference, t, h, theta_dot)).norm(),
                  1e-11 * pole * pole * scale)
            << "zeta " << zeta << " wn " << bandwidth << " tau " << tau;
        EXPECT_LT((s.quaternion_vector_rate - CentralDifference(reference, t, h, qvec)).norm(),
                  1e-11 * pole * scale)
            << "zeta " << zeta << " wn " << bandwidth << " tau " << tau;
      }
    }
  }
}

TEST(AttitudeReference, QuaternionVectorRateIsExactAcrossTheSmallAngleSeries) {
  // Errors that pass the series threshold (0.1 rad) and tiny ones; both sides of the switch
  // must give the same values and rates.
  const auto qvec = [](const AttitudeReferenceSample& s) { return s.quaternion_vector; };
  for (double scale : {0.35, 0.1, 1e-3, 1e-7}) {
    AttitudeReference reference(SpecWith(0.3, 0.9));
    reference.Plan(0.0, scale * kTheta0.normalized(), Eigen::Vector3d(0.01, 0.02, -0.015) * scale);
    for (double t : {0.0, 1.0, 3.0, 7.0}) {
      const AttitudeReferenceSample s = reference.Evaluate(t);
      const Eigen::Vector3d numeric = CentralDifference(reference, t, 1e-2, qvec);
      EXPECT_LT((s.quaternion_vector_rate - numeric).norm(), 1e-10 * scale)
          << "scale " << scale << " t " << t;
    }
  }
  // The map itself against sin(|theta|/2) theta/|theta| just below and above the switch.
  for (double angle : {0.1 - 1e-12, 0.1 + 1e-12, 0.05, 0.2}) {
    const Eigen::Vector3d theta = angle * Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
    const Eigen::Vector3d rate(0.3, 0.1, -0.2);
    Eigen::Vector3d v, v_dot;
    QuaternionVectorFromRotationVector(theta, rate, &v, &v_dot);
    EXPECT_LT((v - std::sin(0.5 * angle) * theta / angle).norm(), 1e-16) << angle;
    // d/dt along the rate, by a central difference of the closed form (no series).
    const double h = 1e-6;
    const auto closed = [](const Eigen::Vector3d& x) { return Eigen::Vector3d(std::sin(0.5 * x.norm()) * x / x.norm()); };
    const Eigen::Vector3d numeric = (closed(theta + h * rate) - closed(theta - h * rate)) / (2.0 * h);
    EXPECT_LT((v_dot - numeric).norm(), 1e-9) << angle;
  }
  // At zero: vec = 0 and its rate is theta' / 2.
  Eigen::Vector3d v, v_dot;
  QuaternionVectorFromRotationVector(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.2, -0.4, 0.6), &v, &v_dot);
  EXPECT_EQ(v, Eigen::Vector3d::Zero());
  EXPECT_LT((v_dot - Eigen::Vector3d(0.1, -0.2, 0.3)).norm(), 1e-16);
}

TEST(AttitudeErrorVector, IsTheBodyAxisRotationFromTheReference) {
  const Eigen::Quaterniond q_ref = math::QuatFromAxisAngle(Eigen::Vector3d(0.2, 1.0, -0.4), 1.3);
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -0.5, 2.0).normalized();
  // q = q_ref (x) rotation about a body axis: the error is that rotation, in body axes.
  for (double angle : {0.0, 1e-9, 0.4, 2.5, M_PI - 1e-6}) {
    const Eigen::Quaterniond q = q_ref * math::QuatFromAxisAngle(axis, angle);
    EXPECT_LT((AttitudeErrorVector(q_ref, q) - angle * axis).norm(), 1e-13) << angle;
    // The sign of either quaternion does not matter.
    const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
    EXPECT_LT((AttitudeErrorVector(q_ref, minus_q) - angle * axis).norm(), 1e-13) << angle;
    EXPECT_LT((QuaternionErrorVector(q_ref, minus_q) - QuaternionErrorVector(q_ref, q)).norm(), 1e-15);
    EXPECT_NEAR(AttitudeErrorVector(q_ref, q).norm(), math::AttitudeErrorAngle(q_ref, q), 1e-13);
  }
  // Beyond pi the shortest rotation is the other way round.
  const Eigen::Quaterniond q = q_ref * math::QuatFromAxisAngle(axis, 1.5 * M_PI);
  EXPECT_LT((AttitudeErrorVector(q_ref, q) + 0.5 * M_PI * axis).norm(), 1e-13);
  EXPECT_GT(QuaternionErrorVector(q_ref, q).dot(-axis), 0.0);
  // Non-normalised inputs.
  Eigen::Quaterniond scaled = q_ref * math::QuatFromAxisAngle(axis, 0.4);
  scaled.coeffs() *= 3.0;
  EXPECT_LT((AttitudeErrorVector(q_ref, scaled) - 0.4 * axis).norm(), 1e-13);
}

TEST(AttitudeErrorVector, AgreesWithTheQuaternionErrorVector) {
  const Eigen::Quaterniond q_ref = math::QuatFromAxisAngle(Eigen::Vector3d(0.0, 0.0, 1.0), 0.7);
  for (const Eigen::Vector3d& turn :
       {Eigen::Vector3d(0.3, -0.2, 0.1), Eigen::Vector3d(1e-5, 2e-5, 0.0), Eigen::Vector3d(2.0, 1.0, -1.5)}) {
    const Eigen::Quaterniond q = q_ref * math::QuatFromAxisAngle(turn, turn.norm());
    const Eigen::Vector3d theta = AttitudeErrorVector(q_ref, q);
    const Eigen::Vector3d qvec = QuaternionErrorVector(q_ref, q);
    EXPECT_LT((qvec - std::sin(0.5 * theta.norm()) * theta.normalized()).norm(), 1e-15);
    // A reference planned from this error starts on the measured quaternion vector.
    AttitudeReference reference{AttitudeTrackerSpec()};
    reference.Plan(3.0, theta, Eigen::Vector3d::Zero());
    EXPECT_LT((reference.Evaluate(3.0).quaternion_vector - qvec).norm(), 1e-15);
  }
}

TEST(AttitudeReference, SaveAndLoadRoundTripBitIdentically) {
  AttitudeReference original(SpecWith(0.25, 0.7));
  original.Plan(12.5, kTheta0, kRate0);
  StateWriter writer("test");
  original.Save(&writer);
  AttitudeReference restored(SpecWith(0.25, 0.7));
  {
    StateReader reader(writer.bytes(), "test");
    restored.Load(&reader);
    reader.Finish();
  }
  ASSERT_TRUE(restored.valid());
  EXPECT_EQ(restored.plan_time(), 12.5);
  for (double t : {12.5, 14.0, 40.0}) {
    const AttitudeReferenceSample a = original.Evaluate(t), b = restored.Evaluate(t);
    EXPECT_EQ(a.theta, b.theta);
    EXPECT_EQ(a.theta_dot, b.theta_dot);
    EXPECT_EQ(a.quaternion_vector_rate, b.quaternion_vector_rate);
  }
  // A reference with other gains rejects the archive; so does a truncated one.
  AttitudeReference other(SpecWith(0.3, 0.7));
  {
    StateReader reader(writer.bytes(), "test");
    EXPECT_THROW(other.Load(&reader), InputError);
  }
  const std::string truncated = writer.bytes().substr(0, writer.bytes().size() - 4);
  StateReader reader(truncated, "test");
  EXPECT_THROW(restored.Load(&reader), InputError);
  // An empty (never planned) reference round-trips as invalid.
  AttitudeReference empty{AttitudeTrackerSpec()}, loaded{AttitudeTrackerSpec()};
  loaded.Plan(1.0, kTheta0, kRate0);
  StateWriter empty_writer("test");
  empty.Save(&empty_writer);
  StateReader empty_reader(empty_writer.bytes(), "test");
  loaded.Load(&empty_reader);
  empty_reader.Finish();
  EXPECT_FALSE(loaded.valid());
}

TEST(AttitudeReference, RejectsBadSpecsAndNonFiniteStates) {
  EXPECT_THROW(AttitudeReference(SpecWith(0.3, 0.0)), InputError);
  EXPECT_THROW(AttitudeReference(SpecWith(-1.0, 0.9)), InputError);
  AttitudeReference reference{AttitudeTrackerSpec()};
  EXPECT_FALSE(reference.valid());
  EXPECT_EQ(reference.Evaluate(0.0).theta, Eigen::Vector3d::Zero());
  EXPECT_FALSE(reference.Plan(0.0, Eigen::Vector3d(std::nan(""), 0.0, 0.0), kRate0));
  EXPECT_FALSE(reference.valid());
  const AttitudeReferenceSample s = reference.Evaluate(1.0);
  EXPECT_TRUE(s.theta.allFinite() && s.theta_dot.allFinite() && s.quaternion_vector_rate.allFinite());
}

}  // namespace
}  // namespace sloshdock::mpc
