#include "sloshdock/cfd/slosh_loads_comparison.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/error.h"

namespace sloshdock::cfd {

std::vector<double> SampleTimes(double start, double end, double step) {
  std::vector<double> times;
  const int count = static_cast<int>(std::floor((end - start) / step + 1e-6));
  for (int i = 1; i <= count; ++i) times.push_back(start + i * step);
  return times;
}

namespace {

void Accumulate(const LiquidLoads& x, double weight, LiquidLoads* sum) {
  sum->force += weight * x.force;
  sum->torque += weight * x.torque;
  sum->slosh_force += weight * x.slosh_force;
  sum->accel += weight * x.accel;
}

}  // namespace

std::vector<LiquidLoads> CfdLoadsInBody(const std::vector<WallLoadSample>& samples, const TankMotion& motion,
                                        const Eigen::Vector3d& tank_offset, double liquid_mass,
                                        const std::vector<double>& times, double step) {
  if (samples.empty()) throw InputError("the CFD run wrote no wall loads");
  const double t0 = motion.start_time();
  if (!times.empty() && times.back() - t0 > samples.back().time + 1e-6) {
    throw InputError("the CFD wall loads end at t = " + FormatNumber(samples.back().time) +
                     " s, before the replay's " + FormatNumber(times.back() - t0) + " s: the run is unfinished");
  }
  // Each sample in body axes about the dry CoM, at its own time.
  std::vector<LiquidLoads> body(samples.size());
  for (std::size_t j = 0; j < samples.size(); ++j) {
    const double time = std::min(t0 + samples[j].time, motion.end_time());
    const TankKinematics k = motion.At(time);
    const Eigen::Vector3d& force = samples[j].force;
    // Moment about the tank centre, then about the dry CoM (r_c - r_O = R b).
    const Eigen::Vector3d about_centre = samples[j].moment - k.position_cfd.cross(force);
    const Eigen::Vector3d about_dry_com = about_centre + (k.body_to_cfd * tank_offset).cross(force);
    // The tank's mean specific acceleration over the solver step (it is linear between rows and
    // jumps at them), in body axes at the step's end.
    const double begin = j == 0 ? 0.0 : samples[j - 1].time;
    Eigen::Vector3d accel = Eigen::Vector3d::Zero();
    constexpr int kPoints = 8;
    for (int p = 0; p < kPoints; ++p) {
      const TankKinematics kp =
          motion.At(std::min(t0 + begin + (p + 0.5) * (samples[j].time - begin) / kPoints, motion.end_time()));
      accel += k.body_to_cfd.transpose() * (kp.body_to_cfd * kp.accel_body) / kPoints;
    }
    body[j].time = time;
    body[j].accel = accel;
    body[j].force = k.body_to_cfd.transpose() * force;
    body[j].torque = k.body_to_cfd.transpose() * about_dry_com;
    body[j].slosh_force = body[j].force + liquid_mass * accel;
  }
  // Window means: sample j holds over its step (t_j-1, t_j].
  std::vector<LiquidLoads> out;
  std::size_t j = 0;
  for (double time : times) {
    const double lo = time - step - t0, hi = time - t0;
    LiquidLoads mean;
    mean.time = time;
    while (j < samples.size() && samples[j].time <= lo) ++j;
    for (std::size_t i = j; i < samples.size(); ++i) {
      const double begin = i == 0 ? 0.0 : samples[i - 1].time;
      const double overlap = std::min(hi, samples[i].time) - std::max(lo, begin);
      if (overlap > 0.0) Accumulate(body[i], overlap / step, &mean);
      if (samples[i].time >= hi) break;
    }
    out.push_back(mean);
  }
  return out;
}

std::vector<LiquidLoads> PendulumWindowMeans(const TankMotion& motion, const PendulumParameters& params,
                                             const Eigen::Vector3d& direction_body,
                                             const Eigen::Vector3d& relative_rate_body,
                                             const std::vector<double>& times, double step, int substeps) {
  std::vector<double> points;
  for (double time : times) {
    for (int i = 0; i < substeps; ++i) points.push_back(time - step + (i + 0.5) * step / substeps);
  }
  const std::vector<LiquidLoads> fine =
      ReplayPendulum(motion, params, direction_body, relative_rate_body, points, step / substeps);
  std::vector<LiquidLoads> out(times.size());
  for (std::size_t w = 0; w < times.size(); ++w) {
    out[w].time = times[w];
    for (int i = 0; i < substeps; ++i) Accumulate(fine[w * substeps + i], 1.0 / substeps, &out[w]);
  }
  return out;
}

LoadsErrorMetrics CompareLoads(const std::vector<LiquidLoads>& cfd, const std::vector<LiquidLoads>& model) {
  SLOSHDOCK_ASSERT(cfd.size() == model.size() && !cfd.empty(), "comparison sizes");
  LoadsErrorMetrics m;
  m.samples = static_cast<int>(cfd.size());
  double force_error = 0.0, slosh_scale = 0.0, torque_error = 0.0, torque_scale = 0.0;
  double sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < cfd.size(); ++i) {
    force_error += (model[i].force - cfd[i].force).squaredNorm();
    slosh_scale += cfd[i].slosh_force.squaredNorm();
    torque_error += (model[i].torque - cfd[i].torque).squaredNorm();
    torque_scale += cfd[i].torque.squaredNorm();
    for (int a = 0; a < 3; ++a) {
      const double x = cfd[i].slosh_force(a), y = model[i].slosh_force(a);
      sx += x;
      sy += y;
      sxx += x * x;
      syy += y * y;
      sxy += x * y;
    }
  }
  const double n = static_cast<double>(cfd.size());
  m.force_rms_error = std::sqrt(force_error / n);
  m.force_rms_cfd_slosh = std::sqrt(slosh_scale / n);
  m.relative_force_error = m.force_rms_cfd_slosh > 0.0 ? m.force_rms_error / m.force_rms_cfd_slosh : 0.0;
  m.torque_rms_error = std::sqrt(torque_error / n);
  m.torque_rms_cfd = std::sqrt(torque_scale / n);
  const double k = 3.0 * n;
  const double cov = sxy / k - (sx / k) * (sy / k);
  const double vx = sxx / k - (sx / k) * (sx / k), vy = syy / k - (sy / k) * (sy / k);
  m.slosh_force_correlation = vx > 0.0 && vy > 0.0 ? cov / std::sqrt(vx * vy) : 0.0;
  return m;
}

}  // namespace sloshdock::cfd
