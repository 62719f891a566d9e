// The tank's rigid motion over a recorded episode, as the liquid feels it: the tank centre's
// non-gravitational (specific) acceleration, the body's rotation, rate and angular acceleration.
//
// Frames. The liquid in a freely falling spacecraft feels only what is not gravity: the
// simulator's equations are written in the local free-fall frame, where gravity does not appear
// (tanker_dynamics.h), and the orbit's uniform gravity and the rotating RSW frame act on the
// whole vehicle alike. The replay therefore uses a non-rotating frame that falls with the target
// ("CFD frame") and moves with the tank centre's velocity at the start: axes = the body axes at
// the replay's start, origin = the tank centre then. (A constant velocity changes nothing for the
// liquid, and the CFD liquid starts at rest with the tank.) The recorded RSW positions are turned into that frame (RSW turns at n about its z axis)
// and the gravitational part of the relative motion (the orbit model's relative gravity minus the
// rotating frame's centrifugal and Coriolis terms) is integrated out, so that the remaining motion
// has exactly the specific acceleration the simulator's liquid felt.
//
// Between the rows (one per control step) the tank centre follows the cubic Hermite curve
// through the rows' positions and velocities, and the rotation the cubic Hermite rotation vector
// through the rows' attitudes and rates, so acceleration and angular acceleration are linear in
// each step. The same curve drives the CFD mesh (motion_table) and the pendulum replay.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sloshdock/cfd/replay_history.h"

namespace sloshdock::cfd {

struct TankKinematics {
  Eigen::Vector3d position_cfd = Eigen::Vector3d::Zero();      // tank centre [m, CFD frame]
  Eigen::Vector3d velocity_cfd = Eigen::Vector3d::Zero();      // its velocity [m/s, CFD frame]
  Eigen::Matrix3d body_to_cfd = Eigen::Matrix3d::Identity();   // rotation body -> CFD frame
  Eigen::Vector3d accel_body = Eigen::Vector3d::Zero();        // tank centre's specific accel [m/s^2, body]
  Eigen::Vector3d w_body = Eigen::Vector3d::Zero();            // inertial rate [rad/s, body]
  Eigen::Vector3d alpha_body = Eigen::Vector3d::Zero();        // angular accel [rad/s^2, body]
  Eigen::Vector3d dry_com_cfd = Eigen::Vector3d::Zero();       // dry CoM [m, CFD frame]
};

class TankMotion {
 public:
  // The motion of rows [first, last] of the history (episode times); `tank_offset` b [m, body]
  // is the tank centre relative to the dry CoM.
  TankMotion(const ReplayHistory& history, const dynamics::TankerModel& model, int first, int last);

  double start_time() const { return knots_.front().time; }  // episode time of CFD time 0 [s]
  double end_time() const { return knots_.back().time; }
  // Kinematics at episode time t in [start_time, end_time].
  TankKinematics At(double time) const;

 private:
  struct Knot {
    double time = 0.0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  // tank centre, free-fall inertial frame
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Matrix3d body_to_inertial = Eigen::Matrix3d::Identity();
    Eigen::Vector3d w_body = Eigen::Vector3d::Zero();
    Eigen::Vector3d rotation_to_next = Eigen::Vector3d::Zero();  // Log(C_k^T C_k+1) [rad, body]
  };
  std::vector<Knot> knots_;
  Eigen::Vector3d tank_offset_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertial_to_cfd_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d origin_velocity_ = Eigen::Vector3d::Zero();
};

// Rotation vector of a rotation matrix and back [rad].
Eigen::Vector3d RotationLog(const Eigen::Matrix3d& rotation);
Eigen::Matrix3d RotationExp(const Eigen::Vector3d& rotation_vector);

// Angles [rad] (a, b, c) with rotation = Rx(a) Ry(b) Rz(c), OpenFOAM's tabulated6DoFMotion
// convention (checked against moveMesh); `previous` picks the branch nearest to it.
Eigen::Vector3d XyzAngles(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& previous);

}  // namespace sloshdock::cfd
