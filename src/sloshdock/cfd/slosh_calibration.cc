#include "sloshdock/cfd/slosh_calibration.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "sloshdock/cfd/slosh_loads_comparison.h"
#include "sloshdock/common/error.h"

namespace sloshdock::cfd {

namespace {

constexpr double kMinFraction = 0.01, kMaxFraction = 1.0;
constexpr double kMinLength = 0.05, kMaxLength = 1.0;
constexpr double kMinZeta = 1e-4, kMaxZeta = 0.5;
constexpr double kMinExponent = 0.0, kMaxExponent = 1.0;

// Fit variables: m1/m_L, L1/R, log(zeta) and, when fitted, the damping exponent; clamped to the
// bounds. A fixed exponent rides along in `fixed_exponent`.
struct Variables {
  Eigen::VectorXd x;
  double fixed_exponent = 0.0;
};

Eigen::VectorXd Lower(int n) {
  Eigen::VectorXd v(n);
  v.head<3>() << kMinFraction, kMinLength, std::log(kMinZeta);
  if (n == 4) v(3) = kMinExponent;
  return v;
}

Eigen::VectorXd Upper(int n) {
  Eigen::VectorXd v(n);
  v.head<3>() << kMaxFraction, kMaxLength, std::log(kMaxZeta);
  if (n == 4) v(3) = kMaxExponent;
  return v;
}

Eigen::VectorXd Clamp(const Eigen::VectorXd& x) {
  return x.cwiseMax(Lower(static_cast<int>(x.size()))).cwiseMin(Upper(static_cast<int>(x.size())));
}

PendulumFit FromVariables(const Eigen::VectorXd& x, double fixed_exponent) {
  PendulumFit fit;
  fit.slosh_mass_fraction = x(0);
  fit.length_over_radius = x(1);
  fit.damping_ratio = std::exp(x(2));
  fit.damping_exponent = x.size() == 4 ? x(3) : fixed_exponent;
  return fit;
}

Eigen::VectorXd Residuals(const std::vector<CalibrationReplay>& replays, const PendulumTank& tank,
                          const PendulumFit& p) {
  std::size_t size = 0;
  for (const CalibrationReplay& r : replays) size += 3 * r.times.size();
  Eigen::VectorXd out(size);
  std::size_t i = 0;
  const PendulumParameters params =
      ToPendulumParameters(tank, p.slosh_mass_fraction, p.length_over_radius, p.damping_ratio, p.damping_exponent);
  for (const CalibrationReplay& r : replays) {
    const std::vector<LiquidLoads> model =
        PendulumWindowMeans(*r.motion, params, r.initial_direction, Eigen::Vector3d::Zero(), r.times, r.step);
    for (std::size_t s = 0; s < model.size(); ++s, i += 3) out.segment<3>(i) = model[s].force - r.cfd[s].force;
  }
  return out;
}

}  // namespace

PendulumParameters ToPendulumParameters(const PendulumTank& tank, double slosh_mass_fraction,
                                        double length_over_radius, double damping_ratio, double damping_exponent) {
  PendulumParameters p;
  p.liquid_mass = tank.liquid_mass;
  p.slosh_mass = slosh_mass_fraction * tank.liquid_mass;
  p.length = length_over_radius * tank.radius;
  p.hinge_damping = HingeDampingFromRatio(damping_ratio, p.slosh_mass, p.length, tank.reference_acceleration);
  p.damping_exponent = damping_exponent;
  p.reference_acceleration = tank.reference_acceleration;
  p.tank_offset = tank.tank_offset;
  return p;
}

double PendulumForceRmsError(const std::vector<CalibrationReplay>& replays, const PendulumTank& tank,
                             const PendulumFit& params) {
  const Eigen::VectorXd r = Residuals(replays, tank, params);
  return std::sqrt(r.squaredNorm() / (static_cast<double>(r.size()) / 3.0));
}

namespace {

// The best slosh mass for a pendulum length, damping ratio and exponent, in closed form: the
// rod's motion does not depend on m1 (the hinge coefficient scales with it), and the force
// -m_L a_c + m1 g (g = the slosh part per kg of slosh mass) is linear in m1. Returns the cost.
double BestSloshMass(const std::vector<CalibrationReplay>& replays, const PendulumTank& tank, double length_over_radius,
                     double damping_ratio, double damping_exponent, double* fraction) {
  const PendulumParameters params =
      ToPendulumParameters(tank, 1.0 / tank.liquid_mass, length_over_radius, damping_ratio, damping_exponent);
  double gg = 0.0, gr = 0.0, rr = 0.0;
  for (const CalibrationReplay& r : replays) {
    const std::vector<LiquidLoads> model =
        PendulumWindowMeans(*r.motion, params, r.initial_direction, Eigen::Vector3d::Zero(), r.times, r.step);
    for (std::size_t s = 0; s < model.size(); ++s) {
      const Eigen::Vector3d g = model[s].slosh_force;                                // per kg of m1
      const Eigen::Vector3d rest = (model[s].force - model[s].slosh_force) - r.cfd[s].force;  // -m_L a_c - F_cfd
      gg += g.squaredNorm();
      gr += g.dot(rest);
      rr += rest.squaredNorm();
    }
  }
  const double m1 = gg > 0.0 ? std::clamp(-gr / gg, kMinFraction * tank.liquid_mass, kMaxFraction * tank.liquid_mass) : 0.0;
  *fraction = m1 / tank.liquid_mass;
  return rr + 2.0 * m1 * gr + m1 * m1 * gg;
}

}  // namespace

PendulumFit FitPendulum(const std::vector<CalibrationReplay>& replays, const PendulumTank& tank,
                        const PendulumFit& start, bool fit_damping_exponent, int max_iterations) {
  SLOSHDOCK_ASSERT(!replays.empty(), "no replays to fit");
  // Start: the best of the given values and a grid over L1/R, zeta (and the exponent) with m1 in
  // closed form. The cost is not convex in L1 (a frequency error turns into a phase error that
  // grows over the replay), so a local method alone can stop in a side valley.
  PendulumFit best = start;
  double best_cost = std::pow(PendulumForceRmsError(replays, tank, start), 2);
  std::size_t samples = 0;
  for (const CalibrationReplay& r : replays) samples += r.times.size();
  const std::vector<double> exponents =
      fit_damping_exponent ? std::vector<double>{0.0, 0.25, 0.5, 0.75} : std::vector<double>{start.damping_exponent};
  for (double exponent : exponents) {
    for (double length = kMinLength + 0.05; length <= kMaxLength + 1e-9; length += 0.02) {
      for (double zeta : {0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2}) {
        double fraction = 0.0;
        const double cost = BestSloshMass(replays, tank, length, zeta, exponent, &fraction);
        if (cost / samples < best_cost) {
          best_cost = cost / samples;
          best.slosh_mass_fraction = fraction;
          best.length_over_radius = length;
          best.damping_ratio = zeta;
          best.damping_exponent = exponent;
        }
      }
    }
  }
  const int n = fit_damping_exponent ? 4 : 3;
  Eigen::VectorXd x(n);
  x.head<3>() << best.slosh_mass_fraction, best.length_over_radius, std::log(std::max(best.damping_ratio, kMinZeta));
  if (n == 4) x(3) = best.damping_exponent;
  x = Clamp(x);
  const double fixed_exponent = start.damping_exponent;
  Eigen::VectorXd r = Residuals(replays, tank, FromVariables(x, fixed_exponent));
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  int iteration = 0;
  const Eigen::VectorXd upper = Upper(n);
  for (; iteration < max_iterations; ++iteration) {
    // Jacobian by forward differences (steps relative to each variable's range).
    Eigen::MatrixXd jacobian(r.size(), n);
    for (int j = 0; j < n; ++j) {
      const double step = j == 2 ? 1e-3 : 1e-4;
      Eigen::VectorXd xj = x;
      xj(j) += x(j) + step > upper(j) ? -step : step;
      jacobian.col(j) = (Residuals(replays, tank, FromVariables(xj, fixed_exponent)) - r) / (xj(j) - x(j));
    }
    const Eigen::MatrixXd jtj = jacobian.transpose() * jacobian;
    const Eigen::VectorXd gradient = jacobian.transpose() * r;
    // Damped Gauss-Newton steps until one lowers the cost.
    bool improved = false;
    for (int attempt = 0; attempt < 12 && !improved; ++attempt) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-12);
      const Eigen::VectorXd candidate = Clamp(x - a.ldlt().solve(gradient));
      const Eigen::VectorXd rc = Residuals(replays, tank, FromVariables(candidate, fixed_exponent));
      const double cost_candidate = rc.squaredNorm();
      if (cost_candidate < cost) {
        const bool converged = (cost - cost_candidate) < 1e-9 * cost || (candidate - x).norm() < 1e-7;
        x = candidate;
        r = rc;
        cost = cost_candidate;
        lambda = std::max(lambda / 3.0, 1e-9);
        improved = true;
        if (converged) iteration = max_iterations;
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) break;
  }
  PendulumFit fit = FromVariables(x, fixed_exponent);
  fit.iterations = std::min(iteration, max_iterations);
  fit.force_rms_error = std::sqrt(cost / (static_cast<double>(r.size()) / 3.0));
  return fit;
}

}  // namespace sloshdock::cfd
