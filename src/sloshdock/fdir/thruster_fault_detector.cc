#include "sloshdock/fdir/thruster_fault_detector.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/state_archive.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::fdir {

namespace {

constexpr char kStateTag[] = "thruster-fault-detector";
constexpr double kDegree = M_PI / 180.0;

}  // namespace

const char* ToString(ThrusterFaultMode mode) {
  switch (mode) {
    case ThrusterFaultMode::kNone: return "none";
    case ThrusterFaultMode::kFailedOff: return "failed_off";
    case ThrusterFaultMode::kStuckOn: return "stuck_on";
  }
  return "none";
}

ThrusterFaultDetector::ThrusterFaultDetector(const ThrusterFdirSpec& spec, const dynamics::TankerModel& model)
    : spec_(spec),
      orbit_(model.orbit),
      influence_(model.thrusters.influence),
      hub_inertia_(model.hub_inertia),
      hub_first_moment_(model.hub_first_moment),
      dt_(model.spec.integrator.control_step) {
  ValidateThrusterFdirSpec(spec_);
  const double m = model.total_mass;
  hub_mass_.setZero();
  hub_mass_.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  hub_mass_.topRightCorner<3, 3>() = -math::Skew(hub_first_moment_);
  hub_mass_.bottomLeftCorner<3, 3>() = math::Skew(hub_first_moment_);
  hub_mass_.bottomRightCorner<3, 3>() = hub_inertia_;
  // The residual's variance per axis: the measured increments' noise carried into a wrench,
  // plus the loads the prediction leaves out.
  const double force_noise = m * spec_.velocity_increment_noise / dt_;
  for (int j = 0; j < 3; ++j) {
    floor_variance_(j) = force_noise * force_noise + spec_.force_disturbance * spec_.force_disturbance;
    const double torque_noise = hub_inertia_(j, j) * spec_.rate_increment_noise_deg * kDegree / dt_;
    floor_variance_(3 + j) = torque_noise * torque_noise + spec_.torque_disturbance * spec_.torque_disturbance;
  }
  Reset();
}

void ThrusterFaultDetector::Reset() {
  statistic_.fill(0.0);
  report_ = ThrusterFaultReport();
  residual_.setZero();
  quiet_variance_ = floor_variance_;
  quiet_steps_ = 0;
  weight_ = floor_variance_.cwiseInverse();
}

void ThrusterFaultDetector::Update(const dynamics::TankerState& before, const dynamics::TankerState& after,
                                   const Eigen::Matrix<double, 12, 1>& on_time) {
  if (!spec_.enabled || report_.isolated) return;
  // Above the rate limit the test pauses (docs/robustness.md): the statistics are held.
  if (std::max(before.w_body.norm(), after.w_body.norm()) > spec_.max_rate_deg_s * kDegree) return;
  // The measured accelerations over the step, at its middle.
  const Eigen::Vector3d r_mid = 0.5 * (before.r_rsw + after.r_rsw);
  const Eigen::Vector3d v_mid = 0.5 * (before.v_rsw + after.v_rsw);
  const Eigen::Quaterniond q_mid = before.q_rsw_body.slerp(0.5, after.q_rsw_body);
  const Eigen::Vector3d w_mid = 0.5 * (before.w_body + after.w_body);
  const Eigen::Vector3d a_rsw =
      (after.v_rsw - before.v_rsw) / dt_ - dynamics::RelativeGravityAcceleration(orbit_, r_mid, v_mid);
  Eigen::Matrix<double, 6, 1> acceleration;
  acceleration.head<3>() = math::RotationMatrix(q_mid.normalized()).transpose() * a_rsw;
  acceleration.tail<3>() = (after.w_body - before.w_body) / dt_;
  // The wrench that motion implies, and the one the command should have given.
  Eigen::Matrix<double, 6, 1> measured = hub_mass_ * acceleration;
  measured.head<3>() += w_mid.cross(w_mid.cross(hub_first_moment_));
  measured.tail<3>() += w_mid.cross(hub_inertia_ * w_mid);
  residual_ = measured - influence_ * on_time / dt_;
  // A quiet step measures the residual's variance (before this step's test, so that the test
  // weighs it with what came before).
  if (on_time.sum() <= spec_.quiet_on_time) {
    ++quiet_steps_;
    const double rate = std::max(1.0 / static_cast<double>(quiet_steps_), 1.0 / spec_.noise_memory);
    quiet_variance_ += rate * (residual_.cwiseAbs2() - quiet_variance_);
    weight_ = floor_variance_.cwiseMax(quiet_variance_).cwiseInverse();
  }

  for (int i = 0; i < 12; ++i) {
    const double t = std::clamp(on_time(i), 0.0, dt_);
    const double shares[2] = {-t / dt_, (dt_ - t) / dt_};  // failed off, stuck on
    for (int mode = 0; mode < 2; ++mode) {
      if (shares[mode] == 0.0) continue;  // the hypothesis predicts nothing this step
      const Eigen::Matrix<double, 6, 1> s = shares[mode] * influence_.col(i);
      const Eigen::Matrix<double, 6, 1> weighted = s.cwiseProduct(weight_);
      const double increment = weighted.dot(residual_) - 0.5 * weighted.dot(s);
      double& g = statistic_[12 * mode + i];
      g = std::max(0.0, g + increment);
    }
  }
  int best = 0;
  for (int h = 1; h < kHypotheses; ++h) {
    if (statistic_[h] > statistic_[best]) best = h;
  }
  if (!report_.detected && statistic_[best] >= spec_.detection_threshold) {
    report_.detected = true;
    report_.detected_s = after.time;
  }
  if (!report_.detected) return;
  double second = 0.0;
  for (int h = 0; h < kHypotheses; ++h) {
    if (h != best) second = std::max(second, statistic_[h]);
  }
  if (statistic_[best] - second >= spec_.isolation_margin) {
    report_.isolated = true;
    report_.thruster = best % 12;
    report_.mode = best < 12 ? ThrusterFaultMode::kFailedOff : ThrusterFaultMode::kStuckOn;
    report_.isolated_s = after.time;
  }
}

std::string ThrusterFaultDetector::SaveState() const {
  StateWriter out(kStateTag);
  for (double g : statistic_) out.Value(g);
  out.Value(report_.detected);
  out.Value(report_.detected_s);
  out.Value(report_.isolated);
  out.Value(report_.thruster);
  out.Value(report_.mode);
  out.Value(report_.isolated_s);
  out.Matrix(residual_);
  out.Matrix(quiet_variance_);
  out.Value(quiet_steps_);
  return out.bytes();
}

void ThrusterFaultDetector::LoadState(const std::string& bytes) {
  StateReader in(bytes, kStateTag);
  std::array<double, kHypotheses> statistic{};
  for (double& g : statistic) {
    g = in.Value<double>("statistic");
    if (!(g >= 0.0) || !std::isfinite(g)) in.Fail("a CUSUM statistic out of range");
  }
  ThrusterFaultReport report;
  report.detected = in.Value<bool>("detected");
  report.detected_s = in.Value<double>("detection time");
  report.isolated = in.Value<bool>("isolated");
  report.thruster = in.Value<int>("isolated thruster");
  report.mode = in.Value<ThrusterFaultMode>("isolation mode");
  report.isolated_s = in.Value<double>("isolation time");
  Eigen::Matrix<double, 6, 1> residual;
  in.Matrix("residual", &residual);
  Eigen::Matrix<double, 6, 1> quiet_variance;
  in.Matrix("quiet-step variance", &quiet_variance);
  const long quiet_steps = in.Value<long>("quiet steps");
  in.Finish();
  if (!(quiet_variance.minCoeff() > 0.0) || !quiet_variance.allFinite() || quiet_steps < 0) {
    in.Fail("a measured variance out of range");
  }
  const bool mode_ok = report.mode == ThrusterFaultMode::kNone || report.mode == ThrusterFaultMode::kFailedOff ||
                       report.mode == ThrusterFaultMode::kStuckOn;
  if (!mode_ok || report.thruster < -1 || report.thruster > 11 || (report.isolated && !report.detected)) {
    in.Fail("an isolation out of range");
  }
  statistic_ = statistic;
  report_ = report;
  residual_ = residual;
  quiet_variance_ = quiet_variance;
  quiet_steps_ = quiet_steps;
  weight_ = floor_variance_.cwiseMax(quiet_variance_).cwiseInverse();
}

}  // namespace sloshdock::fdir
