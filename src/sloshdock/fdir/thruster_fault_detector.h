// Thruster fault detection and isolation from what the vehicle measures (docs/physics.md 5b):
// the navigated state at both ends of each control step and the on-times it commanded. Never
// the truth, never the fault configuration.
//
// Each step, the wrench the measured motion implies (the hub's mass matrix times its measured
// linear and angular acceleration, with the orbit's free-fall acceleration and the gyroscopic
// torque taken out) is compared with the wrench the commanded on-times should have given. The
// difference, the residual e [N; N m, body], is tested against 24 hypotheses, each thruster
// failed off or stuck on. Hypothesis h predicts the residual s_h of this step: a failed-off
// thruster i removes its column B_i for its on-time, s = -B_i t_i / dt; a stuck-on one adds it
// for the rest of the step, s = +B_i (dt - t_i) / dt. With the residual's noise as independent
// Gaussians of variance sigma_j^2 (ThrusterFdirSpec), each hypothesis keeps a CUSUM of its
// log-likelihood ratio against "no fault",
//   g_h <- max(0, g_h + s' W e - s' W s / 2),   W = diag(1 / sigma_j^2),
// sigma_j^2 the larger of the settings' variance and the residual's variance measured on quiet
// steps (almost nothing commanded, so no fault signature to speak of),
// which grows by s' W s / 2 per step under h and falls under any other explanation. A fault is
// detected when the largest g_h reaches the detection threshold, and isolated (thruster and
// mode) once the largest leads the second largest by the isolation margin: the torque part
// tells the two thrusters of a pair apart (same force, opposite torques). Detection and
// isolation are latched.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>

#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/dynamics/tanker/tanker_state.h"
#include "sloshdock/fdir/thruster_fdir_spec.h"

namespace sloshdock::fdir {

enum class ThrusterFaultMode { kNone, kFailedOff, kStuckOn };
const char* ToString(ThrusterFaultMode mode);  // "none", "failed_off", "stuck_on"

// What the detector has concluded so far.
struct ThrusterFaultReport {
  bool detected = false;
  double detected_s = std::numeric_limits<double>::quiet_NaN();  // episode time of the alarm [s]
  bool isolated = false;
  int thruster = -1;  // 0-11 once isolated
  ThrusterFaultMode mode = ThrusterFaultMode::kNone;
  double isolated_s = std::numeric_limits<double>::quiet_NaN();  // [s]
};

class ThrusterFaultDetector {
 public:
  static constexpr int kHypotheses = 24;  // thruster i failed off: i; stuck on: 12 + i

  // `model`: the vehicle the controller knows (the nominal model, never the truth). Throws
  // InputError when the spec is out of range.
  ThrusterFaultDetector(const ThrusterFdirSpec& spec, const dynamics::TankerModel& model);

  // A new episode: no statistics, nothing detected.
  void Reset();
  bool enabled() const { return spec_.enabled; }

  // One control step: the navigated state at its start and end and the on-times commanded for
  // it [s]. Does nothing when disabled or once a fault is isolated. Allocation-free.
  void Update(const dynamics::TankerState& before, const dynamics::TankerState& after,
              const Eigen::Matrix<double, 12, 1>& on_time);

  const ThrusterFaultReport& report() const { return report_; }
  // The CUSUM statistics g_h [-] (failed off 0-11, stuck on 12-23).
  const std::array<double, kHypotheses>& statistics() const { return statistic_; }
  // The last step's residual e [N; N m, body].
  const Eigen::Matrix<double, 6, 1>& residual() const { return residual_; }

  // The statistics and the report, for a mid-episode save; LoadState throws InputError on text
  // SaveState did not write.
  std::string SaveState() const;
  void LoadState(const std::string& bytes);

 private:
  ThrusterFdirSpec spec_;
  dynamics::OrbitModel orbit_;
  Eigen::Matrix<double, 6, 12> influence_;     // B: each thruster's wrench at full thrust [N; N m]
  Eigen::Matrix<double, 6, 6> hub_mass_;       // the hub's mass matrix [[m I, -[h]x], [[h]x, I]]
  Eigen::Matrix3d hub_inertia_;                // [kg m^2, body]
  Eigen::Vector3d hub_first_moment_;           // [kg m, body]
  Eigen::Matrix<double, 6, 1> floor_variance_;  // sigma_j^2 of the settings [N^2; (N m)^2]
  Eigen::Matrix<double, 6, 1> quiet_variance_;  // measured on quiet steps [N^2; (N m)^2]
  long quiet_steps_ = 0;
  Eigen::Matrix<double, 6, 1> weight_;         // W = 1 / max(floor, quiet) [1/N^2; 1/(N m)^2]
  double dt_ = 0.0;                            // control step [s]
  std::array<double, kHypotheses> statistic_{};
  ThrusterFaultReport report_;
  Eigen::Matrix<double, 6, 1> residual_ = Eigen::Matrix<double, 6, 1>::Zero();
};

}  // namespace sloshdock::fdir
