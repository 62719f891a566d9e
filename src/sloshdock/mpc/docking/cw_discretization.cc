#include "sloshdock/mpc/docking/cw_discretization.h"

#include <cmath>

namespace sloshdock::mpc {

CwContinuous CwContinuousModel(double n, double mass) {
  CwContinuous model;
  model.A.block<3, 3>(0, 3).setIdentity();
  model.A(3, 0) = 3.0 * n * n;
  model.A(3, 4) = 2.0 * n;
  model.A(4, 3) = -2.0 * n;
  model.A(5, 2) = -n * n;
  model.B.block<3, 3>(3, 0) = Eigen::Matrix3d::Identity() / mass;
  return model;
}

CwDiscrete DiscretizeCw(double n, double mass, double dt) {
  const CwContinuous c = CwContinuousModel(n, mass);
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(9, 9);
  augmented.topLeftCorner(6, 6) = c.A * dt;
  augmented.topRightCorner(6, 3) = c.B * dt;
  const Eigen::MatrixXd e = MatrixExponential(augmented);
  CwDiscrete d;
  d.A = e.topLeftCorner(6, 6);
  d.B = e.topRightCorner(6, 3);
  return d;
}

}  // namespace sloshdock::mpc
