// Least-squares fit of the equivalent pendulum (slosh mass fraction m1/m_L, length L1/R,
// damping ratio zeta and, optionally, the damping law's acceleration exponent) to CFD force
// histories of one fill: the pendulum is replayed on each trajectory (driven_pendulum.h) and the
// sum over samples of |F_model - F_cfd|^2 is minimised by Levenberg-Marquardt with a
// finite-difference Jacobian, within m1/m_L in [0.01, 1], L1/R in [0.05, 1], zeta in [1e-4, 0.5]
// the exponent in [0, 1] and the quadratic term in [0, 20], from the best point of a grid over
// L1/R, zeta, the exponent and the quadratic term
// (m1 in closed form there: the force is linear in it).
#pragma once

#include <vector>

#include "sloshdock/cfd/driven_pendulum.h"

namespace sloshdock::cfd {

struct CalibrationReplay {
  const TankMotion* motion = nullptr;
  Eigen::Vector3d initial_direction = Eigen::Vector3d(-1.0, 0.0, 0.0);  // at rest [-, body]
  std::vector<double> times;       // window ends [s] (slosh_loads_comparison.h)
  std::vector<LiquidLoads> cfd;    // CFD window means
  double step = 0.5;               // window length [s]
};

struct PendulumFit {
  double slosh_mass_fraction = 0.0;  // m1 / m_L [-]
  double length_over_radius = 0.0;   // L1 / R [-]
  double damping_ratio = 0.0;        // zeta at the reference acceleration [-]
  double damping_exponent = 0.0;     // c(a) proportional to a^exponent (slosh_damping.h) [-]
  double quadratic_damping = 0.0;    // q: the hinge's quadratic term q m1 L1^2 |w_rel| w_rel [-]
  double force_rms_error = 0.0;      // over every replay's samples [N]
  int iterations = 0;
};

// The tank and liquid the pendulum stands for.
struct PendulumTank {
  double liquid_mass = 0.0;             // [kg]
  double radius = 0.0;                  // [m]
  double reference_acceleration = 0.0;  // a_ref of the damping conversion [m/s^2]
  Eigen::Vector3d tank_offset = Eigen::Vector3d::Zero();  // [m, body]
};

PendulumParameters ToPendulumParameters(const PendulumTank& tank, double slosh_mass_fraction,
                                        double length_over_radius, double damping_ratio,
                                        double damping_exponent = 0.0, double quadratic_damping = 0.0);

// RMS force error of a parameter set over the replays (fills fit.force_rms_error).
double PendulumForceRmsError(const std::vector<CalibrationReplay>& replays, const PendulumTank& tank,
                             const PendulumFit& params);

// Which of the damping law's extra parameters the fit varies (the others stay at start's).
struct PendulumFitForm {
  bool damping_exponent = false;
  bool quadratic_damping = false;
};

// The fit from `start` (e.g. the built-in table's values).
PendulumFit FitPendulum(const std::vector<CalibrationReplay>& replays, const PendulumTank& tank,
                        const PendulumFit& start, const PendulumFitForm& form = {}, int max_iterations = 60);

}  // namespace sloshdock::cfd
