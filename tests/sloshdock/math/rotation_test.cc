// Pins the quaternion convention of rotation.h: scalar last, q_rsw_body maps body components to
// RSW components, q' = 1/2 q (x) [w; 0].
#include "sloshdock/math/rotation.h"

#include <gtest/gtest.h>

namespace sloshdock::math {
namespace {

TEST(Rotation, ScalarLastStorageAndBodyToFrameMapping) {
  // 90 deg about z: body x must land on frame y.
  const Quat q = QuatFromAxisAngle(Eigen::Vector3d::UnitZ(), M_PI / 2);
  const Eigen::Vector4d stored = ScalarLast(q);
  EXPECT_NEAR(stored(2), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(stored(3), std::sqrt(0.5), 1e-15);
  EXPECT_LT((RotationMatrix(q) * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((QuatFromScalarLast(stored).coeffs() - q.coeffs()).norm(), 1e-15);
}

TEST(Rotation, DerivativeMatchesFiniteDifferenceOfExactPropagation) {
  const Quat q = QuatFromAxisAngle(Eigen::Vector3d(1, 2, -1), 0.8);
  const Eigen::Vector3d w(0.3, -0.2, 0.5);
  const double h = 1e-6;
  const Eigen::Vector4d numeric = (PropagateConstantRate(q, w, h).coeffs() -
                                   PropagateConstantRate(q, w, -h).coeffs()) / (2 * h);
  EXPECT_LT((QuatDerivative(q.coeffs(), w) - numeric).norm(), 1e-9);
}

TEST(Rotation, BodyRateRotatesAboutTheBodyAxis) {
  // Spinning about body x: body x stays put in the frame, body y turns toward body z.
  const Quat q0 = QuatFromAxisAngle(Eigen::Vector3d::UnitZ(), 0.4);
  const Quat q = PropagateConstantRate(q0, Eigen::Vector3d(0.1, 0, 0), 2.0);
  EXPECT_LT((RotationMatrix(q) * Eigen::Vector3d::UnitX() - RotationMatrix(q0) * Eigen::Vector3d::UnitX()).norm(), 1e-15);
  EXPECT_NEAR(AttitudeErrorAngle(q0, q), 0.2, 1e-14);
}

TEST(Rotation, SkewIsTheCrossProduct) {
  const Eigen::Vector3d a(1, -2, 3), b(0.5, 4, -1);
  EXPECT_LT((Skew(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(Rotation, AttitudeErrorIsAccurateForTinyAngles) {
  const Quat q0 = QuatFromAxisAngle(Eigen::Vector3d(0, 1, 1), 1.0);
  const Quat q1 = q0 * QuatFromAxisAngle(Eigen::Vector3d(1, 0, 0), 1e-9);
  EXPECT_NEAR(AttitudeErrorAngle(q0, q1), 1e-9, 1e-15);
  // q and -q are the same attitude.
  Quat negated(-q1.w(), -q1.x(), -q1.y(), -q1.z());
  EXPECT_NEAR(AttitudeErrorAngle(q0, negated), 1e-9, 1e-15);
}

}  // namespace
}  // namespace sloshdock::math
