// Exact zero-order-hold discretisation of the Clohessy-Wiltshire translation model (paper
// eq. 4, docs/physics.md section 7): state [r (3), v (3)] in RSW, input the thrust force in RSW [N]
// held constant over the step, vehicle mass m (liquid treated as rigid).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "sloshdock/common/portable_math.h"

namespace sloshdock::mpc {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix63 = Eigen::Matrix<double, 6, 3>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Continuous-time CW system: s' = A s + B f.
struct CwContinuous {
  Matrix6 A = Matrix6::Zero();
  Matrix63 B = Matrix63::Zero();
};
CwContinuous CwContinuousModel(double mean_motion, double mass);

// s_{k+1} = A s_k + B f_k over a step dt [s]: A = exp(A_c dt), B = int_0^dt exp(A_c t) dt B_c,
// from the exponential of the augmented matrix [[A_c, B_c], [0, 0]] dt (scaling and squaring
// with a Taylor series, accurate to machine precision for the CW time scales).
struct CwDiscrete {
  Matrix6 A = Matrix6::Identity();
  Matrix63 B = Matrix63::Zero();
};
CwDiscrete DiscretizeCw(double mean_motion, double mass, double dt);

// exp(M) of a small square matrix by scaling and squaring of a Taylor series. For a fixed-size
// matrix type nothing is allocated (MpcPlanner::Reference in the tasks' Step()).
template <class Matrix>
Matrix MatrixExponential(const Matrix& m) {
  // Scale so that ||M / 2^s|| <= 0.5, sum the series to machine precision, square back.
  const double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  if (norm > 0.5) squarings = static_cast<int>(std::ceil(portable::Log2(norm / 0.5)));
  const Matrix scaled = m / std::ldexp(1.0, squarings);
  Matrix result = Matrix::Identity(m.rows(), m.cols());
  Matrix term = result;
  for (int k = 1; k <= 30; ++k) {
    term = term * scaled / static_cast<double>(k);
    result += term;
    if (term.cwiseAbs().maxCoeff() <= 1e-18 * result.cwiseAbs().maxCoeff()) break;
  }
  for (int i = 0; i < squarings; ++i) result = result * result;
  return result;
}

}  // namespace sloshdock::mpc
