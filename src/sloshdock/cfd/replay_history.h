// A recorded tanker episode read back for replay: the history.csv of `sloshdock simulate`,
// `sloshdock dock` or an evaluation replay (`dock --method NAME --seed S`), and the vehicle of
// the resolved_config.yaml beside it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "sloshdock/dynamics/tanker/tanker_model.h"

namespace sloshdock::cfd {

// One row of the history: the state at the end of a control step.
struct ReplayRow {
  double time = 0.0;                                    // [s]
  Eigen::Vector3d r_rsw = Eigen::Vector3d::Zero();      // dry CoM [m, RSW]
  Eigen::Vector3d v_rsw = Eigen::Vector3d::Zero();      // [m/s, relative to RSW]
  Eigen::Quaterniond q_rsw_body = Eigen::Quaterniond::Identity();  // body -> RSW
  Eigen::Vector3d w_body = Eigen::Vector3d::Zero();     // inertial rate [rad/s, body]
  Eigen::Vector3d pendulum_direction_body = Eigen::Vector3d(-1.0, 0.0, 0.0);  // unit [-, body]
  Eigen::Vector3d slosh_force_body = Eigen::Vector3d::Zero();   // logged f_s [N, body]
  Eigen::Vector3d slosh_torque_body = Eigen::Vector3d::Zero();  // logged tau_s [N m, body]
};

struct ReplayHistory {
  std::string run_dir;
  std::vector<ReplayRow> rows;          // increasing, evenly spaced times
  double control_step = 0.0;            // row spacing [s]
  dynamics::TankerSpec tanker;          // from resolved_config.yaml
  std::string history_sha;              // ContentHash of history.csv (resume identity)
  std::string config_sha;               // and of resolved_config.yaml
};

// Reads RUN_DIR/history.csv and RUN_DIR/resolved_config.yaml. Throws InputError with one line
// when the folder, the history or the config is missing, when a needed column is absent (the
// pendulum direction columns pendulum_ux/uy/uz are needed: `dock` histories written before
// those columns existed lack them), when a value is not a finite number, when an attitude
// quaternion or a pendulum direction is not a unit vector (to 1e-6), when times are not evenly
// spaced, or when the tank holds no liquid.
ReplayHistory ReadReplayHistory(const std::string& run_dir);

// The same from the two files' texts (`run_dir` names them in messages): every check above but
// the folder's and the files' existence.
ReplayHistory ParseReplayHistory(const std::string& run_dir, const std::string& history_text,
                                 const std::string& config_text);

}  // namespace sloshdock::cfd
