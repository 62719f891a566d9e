// The loads of the liquid's moving part on the tank (docs/physics.md section 4).
#pragma once

#include <Eigen/Core>

namespace sloshdock::dynamics {

// The force the slosh mass transmits to the tank and its moment about the dry CoM, including
// the hinge damping torque.
struct SloshLoads {
  Eigen::Vector3d force_body = Eigen::Vector3d::Zero();   // f_s [N, body]
  Eigen::Vector3d torque_body = Eigen::Vector3d::Zero();  // tau_s about the dry CoM [N m, body]
};

}  // namespace sloshdock::dynamics
