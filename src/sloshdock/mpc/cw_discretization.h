// Exact zero-order-hold discretisation of the Clohessy-Wiltshire translation model (paper
// eq. 4, PHYSICS.md section 7): state [r (3), v (3)] in RSW, input the thrust force in RSW [N]
// held constant over the step, vehicle mass m (liquid treated as rigid).
#pragma once

#include <Eigen/Core>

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

// exp(M) of a small square matrix by scaling and squaring of a Taylor series.
Eigen::MatrixXd MatrixExponential(const Eigen::MatrixXd& m);

}  // namespace sloshdock::mpc
