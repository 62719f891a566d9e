// Settings of the thruster fault detection and isolation (the `fdir` section of a config;
// docs/robustness.md): the noise it expects on what it measures, and the thresholds of its
// sequential test.
#pragma once

#include <string>

#include "sloshdock/common/config_node.h"

namespace sloshdock::fdir {

struct ThrusterFdirSpec {
  bool enabled = true;
  // The noise of a measured velocity and body-rate increment over one control step, 1 sigma
  // (about sqrt(2) times the navigation noise, as both ends of the step carry their own draw).
  // With the disturbances below, the least residual variance the test assumes; on quiet steps
  // (commanded on-times adding up to at most quiet_on_time) it measures the residual's variance
  // and uses it where it is larger (a noisier navigation than these settings, a livelier liquid).
  double velocity_increment_noise = 2e-3;  // [m/s]
  double rate_increment_noise_deg = 0.02;  // [deg/s]
  // Loads the prediction leaves out (the liquid's force and torque on the hub, the small-angle
  // error of the frames), 1 sigma.
  double force_disturbance = 1.0;   // [N]
  double torque_disturbance = 0.5;  // [N m]
  // A fault is detected when one hypothesis' cumulative log-likelihood ratio (CUSUM) reaches
  // detection_threshold, and isolated once the best hypothesis leads the second best by
  // isolation_margin [-].
  double detection_threshold = 30.0;
  double isolation_margin = 10.0;
  // The test pauses (its statistics held) while the measured body rate exceeds this [deg/s]:
  // under such a spin the liquid's lag and centrifugal loads on the hub reach several newtons,
  // beyond the disturbance above (random full-range commands spin the tanker to 10-20 deg/s).
  double max_rate_deg_s = 5.0;
  // A quiet step commands at most this much on-time over all thrusters [s]: a failed-off
  // thruster's signature on it is at most 0.5 N, so the residual it measures is noise and
  // disturbance. Its variance is a running mean over the first quiet steps, then an average
  // forgetting with the time constant noise_memory [steps].
  double quiet_on_time = 0.05;
  double noise_memory = 100.0;
};

// Reads the `fdir` section of `root` when present, then validates (InputError naming the field).
void ReadThrusterFdirSpec(const ConfigNode& root, ThrusterFdirSpec* spec);
void ValidateThrusterFdirSpec(const ThrusterFdirSpec& spec);
// The `fdir` section, every field.
std::string ThrusterFdirSpecToYaml(const ThrusterFdirSpec& spec);
// The section when a field differs from the defaults, else "" (so that a config that leaves the
// detection as it is resolves to the text it always had).
std::string ThrusterFdirSpecToYamlUnlessDefault(const ThrusterFdirSpec& spec);

}  // namespace sloshdock::fdir
