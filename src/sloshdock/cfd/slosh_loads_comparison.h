// CFD wall loads turned into the tanker's body frame about the dry CoM, set beside the pendulum
// model's on the same trajectory, with the error measures of the comparison.
#pragma once

#include <vector>

#include "sloshdock/cfd/driven_pendulum.h"
#include "sloshdock/cfd/openfoam_output.h"
#include "sloshdock/cfd/tank_motion.h"

namespace sloshdock::cfd {

// Loads are compared as means over windows (t - step, t] that end at the sample times: the CFD's
// value at a step end is its step's (implicit Euler), and the replayed acceleration jumps at the
// rows (one thrust pulse per control step), so instantaneous values at a row are not comparable.
//
// The CFD loads' window means: each wall sample (CFD frame, moments about the CFD origin) stands
// for its solver step, is moved to the dry CoM and turned into body axes at its time; the slosh
// part adds m_L a_c (what a rigid liquid of mass `liquid_mass` would pull). Windows beyond the
// samples are an InputError (an unfinished run).
std::vector<LiquidLoads> CfdLoadsInBody(const std::vector<WallLoadSample>& samples, const TankMotion& motion,
                                        const Eigen::Vector3d& tank_offset, double liquid_mass,
                                        const std::vector<double>& times, double step);

// The pendulum's window means (midpoint rule, `substeps` points per window).
std::vector<LiquidLoads> PendulumWindowMeans(const TankMotion& motion, const PendulumParameters& params,
                                             const Eigen::Vector3d& direction_body,
                                             const Eigen::Vector3d& relative_rate_body,
                                             const std::vector<double>& times, double step, int substeps = 10);

struct LoadsErrorMetrics {
  double force_rms_error = 0.0;          // sqrt(mean |F_model - F_cfd|^2) [N]
  double force_rms_cfd_slosh = 0.0;      // sqrt(mean |F_slosh,cfd|^2), the scale [N]
  double relative_force_error = 0.0;     // force_rms_error / force_rms_cfd_slosh [-]
  double slosh_force_correlation = 0.0;  // Pearson over the three components' slosh parts [-]
  double torque_rms_error = 0.0;         // [N m]
  double torque_rms_cfd = 0.0;           // [N m]
  int samples = 0;
};
LoadsErrorMetrics CompareLoads(const std::vector<LiquidLoads>& cfd, const std::vector<LiquidLoads>& model);

// Window ends from start + step to `end` [s] every `step`.
std::vector<double> SampleTimes(double start, double end, double step);

}  // namespace sloshdock::cfd
