#include "sloshdock/mpc/docking/reference_docking_qp.h"

#include <cmath>
#include <vector>

#include "sloshdock/common/portable_math.h"

namespace sloshdock::mpc {

namespace {
constexpr int kKeepOutRow = 7;
}  // namespace

void SetReferenceKeepOut(double t0, double dt, OcpQp<6, 3>* p) {
  for (int k = 1; k <= p->horizon; ++k) {
    p->lower[k](kKeepOutRow) = t0 + k * dt <= 50.0 + 1e-9 ? 10.0 : -kInfinity;
  }
}

OcpQp<6, 3> MakeReferenceDockingQp(int horizon, double dt, const Vector6& x0) {
  const CwDiscrete model = DiscretizeCw(1.0831e-3, 400.0, dt);
  std::vector<int> rows(horizon + 1, 14);
  rows[0] = 0;  // x0 is fixed
  OcpQp<6, 3> p;
  p.Resize(horizon, rows);
  p.x0 = x0;
  Vector6 qd;
  qd << 1, 1, 1, 10, 10, 10;
  qd *= 1e-2;
  const double tc = portable::Tan(40.0 * M_PI / 180.0);
  const Eigen::Vector3d los = x0.head<3>().normalized();  // keep-out normal, fixed
  for (int k = 0; k <= horizon; ++k) {
    p.Q[k] = (k == horizon ? 10.0 : 1.0) * Matrix6(qd.asDiagonal());
    if (k < horizon) {
      p.A[k] = model.A;
      p.B[k] = model.B;
      p.R[k] = 0.1 * Eigen::Matrix3d::Identity();
      p.u_lower[k].setConstant(-10.0);
      p.u_upper[k].setConstant(10.0);
    }
    if (k == 0) continue;
    int j = 0;
    // Position box.
    for (int i = 0; i < 3; ++i, ++j) {
      p.C[k](j, i) = 1.0;
      p.lower[k](j) = i == 2 ? -60.0 : -100.0;
      p.upper[k](j) = i == 2 ? 60.0 : 100.0;
    }
    // Approach cone as four half-spaces.
    for (int axis : {0, 2}) {
      for (double sign : {1.0, -1.0}) {
        p.C[k](j, axis) = sign;
        p.C[k](j, 1) = -tc;
        p.upper[k](j++) = tc;
      }
    }
    // Keep-out half-space (bounds set by SetReferenceKeepOut), then the speed box.
    p.C[k].row(j++).head<3>() = los.transpose();
    for (int i = 0; i < 3; ++i) {
      for (double sign : {1.0, -1.0}) {
        p.C[k](j, 3 + i) = sign;
        p.upper[k](j++) = 0.3;
      }
    }
  }
  SetReferenceKeepOut(0.0, dt, &p);
  return p;
}

}  // namespace sloshdock::mpc
