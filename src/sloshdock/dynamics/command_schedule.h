// A piecewise-constant open-loop command schedule from YAML (`commands:` of a simulate config).
//
// Each entry is active on [start, end) and gives either a normalised `action` in [-1, 1]^dim
// (scaled by the vehicle's wrench limits) or a body `wrench` [N; N m]. Active entries add up.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sloshdock/common/config_node.h"

namespace sloshdock::dynamics {

struct CommandSegment {
  double start = 0.0;             // [s]
  double end = 0.0;               // [s], > start
  bool is_action = false;         // true: normalised action; false: wrench [N; N m]
  Eigen::VectorXd value;          // dim entries
};

class CommandSchedule {
 public:
  // Reads the list under `key` of `root` (absent = empty schedule). `dim` is the wrench size
  // (6 tanker, 3 planar). Throws InputError naming e.g. "commands[2].end".
  static CommandSchedule Read(const ConfigNode& root, const std::string& key, int dim);

  // Sum of the active wrenches at time t [s]; `wrench_limit` scales the actions.
  Eigen::VectorXd WrenchAt(double t, const Eigen::VectorXd& wrench_limit) const;

  const std::vector<CommandSegment>& segments() const { return segments_; }
  int dim() const { return dim_; }

 private:
  int dim_ = 0;
  std::vector<CommandSegment> segments_;
};

}  // namespace sloshdock::dynamics
