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
constexpr double kMinQuadratic = 0.0, kMaxQuadratic = 20.0;

// Fit variables: m1/m_L, L1/R, log(zeta), then the damping exponent and the quadratic damping
// when they are fitted (the others ride along at their start values); clamped to the bounds.
struct Layout {
  bool exponent = false, quadratic = false;
  int size() const { return 3 + (exponent ? 1 : 0) + (quadratic ? 1 : 0); }
  int exponent_index() const { return 3; }
  int quadratic_index() const { return exponent ? 4 : 3; }
};

Eigen::VectorXd Bound(const Layout& layout, bool upper) {
  Eigen::VectorXd v(layout.size());
  v.head<3>() << (upper ? kMaxFraction : kMinFraction), (upper ? kMaxLength : kMinLength),
      std::log(upper ? kMaxZeta : kMinZeta);
  if (layout.exponent) v(layout.exponent_index()) = upper ? kMaxExponent : kMinExponent;
  if (layout.quadratic) v(layout.quadratic_index()) = upper ? kMaxQuadratic : kMinQuadratic;
  return v;
}

Eigen::VectorXd Clamp(const Layout& layout, const Eigen::VectorXd& x) {
  return x.cwiseMax(Bound(layout, false)).cwiseMin(Bound(layout, true));
}

Eigen::VectorXd ToVariables(const Layout& layout, const PendulumFit& p) {
  Eigen::VectorXd x(layout.size());
  x.head<3>() << p.slosh_mass_fraction, p.length_over_radius, std::log(std::max(p.damping_ratio, kMinZeta));
  if (layout.exponent) x(layout.exponent_index()) = p.damping_exponent;
  if (layout.quadratic) x(layout.quadratic_index()) = p.quadratic_damping;
  return Clamp(layout, x);
}

PendulumFit FromVariables(const Layout& layout, const Eigen::VectorXd& x, const PendulumFit& fixed) {
  PendulumFit fit;
  fit.slosh_mass_fraction = x(0);
  fit.length_over_radius = x(1);
  fit.damping_ratio = std::exp(x(2));
  fit.damping_exponent = layout.exponent ? x(layout.exponent_index()) : fixed.damping_exponent;
  fit.quadratic_damping = layout.quadratic ? x(layout.quadratic_index()) : fixed.quadratic_damping;
  return fit;
}

Eigen::VectorXd Residuals(const std::vector<CalibrationReplay>& replays, const PendulumTank& tank,
                          const PendulumFit& p) {
  std::size_t size = 0;
  for (const CalibrationReplay& r : replays) size += 3 * r.times.size();
  Eigen::VectorXd out(size);
  std::size_t i = 0;
  const PendulumParameters params =
      ToPendulumParameters(tank, p.slosh_mass_fraction, p.length_over_radius, p.damping_ratio, p.damping_exponent,
                           p.quadratic_damping);
  for (const CalibrationReplay& r : replays) {
    const std::vector<LiquidLoads> model =
        PendulumWindowMeans(*r.motion, params, r.initial_direction, Eigen::Vector3d::Zero(), r.times, r.step);
    for (std::size_t s = 0; s < model.size(); ++s, i += 3) out.segment<3>(i) = model[s].force - r.cfd[s].force;
  }
  return out;
}

}  // namespace

PendulumParameters ToPendulumParameters(const PendulumTank& tank, double slosh_mass_fraction,
                                        double length_over_radius, double damping_ratio, double damping_exponent,
                                        double quadratic_damping) {
  PendulumParameters p;
  p.liquid_mass = tank.liquid_mass;
  p.slosh_mass = slosh_mass_fraction * tank.liquid_mass;
  p.length = length_over_radius * tank.radius;
  p.hinge_damping = HingeDampingFromRatio(damping_ratio, p.slosh_mass, p.length, tank.reference_acceleration);
  p.damping_exponent = damping_exponent;
  p.quadratic_damping = quadratic_damping * p.slosh_mass * p.length * p.length;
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
                     double damping_ratio, double damping_exponent, double quadratic_damping, double* fraction) {
  const PendulumParameters params = ToPendulumParameters(tank, 1.0 / tank.liquid_mass, length_over_radius, damping_ratio,
                                                         damping_exponent, quadratic_damping);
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
                        const PendulumFit& start, const PendulumFitForm& form, int max_iterations) {
  SLOSHDOCK_ASSERT(!replays.empty(), "no replays to fit");
  const Layout layout{form.damping_exponent, form.quadratic_damping};
  // Start: the best of the given values and a grid over L1/R, zeta (and the exponent and the
  // quadratic term) with m1 in closed form. The cost is not convex in L1 (a frequency error
  // turns into a phase error that grows over the replay), so a local method alone can stop in a
  // side valley.
  PendulumFit best = start;
  double best_cost = std::pow(PendulumForceRmsError(replays, tank, start), 2);
  std::size_t samples = 0;
  for (const CalibrationReplay& r : replays) samples += r.times.size();
  const std::vector<double> exponents =
      form.damping_exponent ? std::vector<double>{0.0, 0.25, 0.5, 0.75} : std::vector<double>{start.damping_exponent};
  const std::vector<double> quadratics =
      form.quadratic_damping ? std::vector<double>{0.0, 0.3, 1.0, 3.0} : std::vector<double>{start.quadratic_damping};
  for (double exponent : exponents) {
    for (double quadratic : quadratics) {
      for (double length = kMinLength + 0.05; length <= kMaxLength + 1e-9; length += 0.02) {
        for (double zeta : {0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2}) {
          double fraction = 0.0;
          const double cost = BestSloshMass(replays, tank, length, zeta, exponent, quadratic, &fraction);
          if (cost / samples < best_cost) {
            best_cost = cost / samples;
            best.slosh_mass_fraction = fraction;
            best.length_over_radius = length;
            best.damping_ratio = zeta;
            best.damping_exponent = exponent;
            best.quadratic_damping = quadratic;
          }
        }
      }
    }
  }
  const int n = layout.size();
  Eigen::VectorXd x = ToVariables(layout, best);
  Eigen::VectorXd r = Residuals(replays, tank, FromVariables(layout, x, start));
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  int iteration = 0;
  const Eigen::VectorXd upper = Bound(layout, true);
  for (; iteration < max_iterations; ++iteration) {
    // Jacobian by forward differences (steps relative to each variable's range).
    Eigen::MatrixXd jacobian(r.size(), n);
    for (int j = 0; j < n; ++j) {
      const double step = j == 2 ? 1e-3 : 1e-4;
      Eigen::VectorXd xj = x;
      xj(j) += x(j) + step > upper(j) ? -step : step;
      jacobian.col(j) = (Residuals(replays, tank, FromVariables(layout, xj, start)) - r) / (xj(j) - x(j));
    }
    const Eigen::MatrixXd jtj = jacobian.transpose() * jacobian;
    const Eigen::VectorXd gradient = jacobian.transpose() * r;
    // Damped Gauss-Newton steps until one lowers the cost.
    bool improved = false;
    for (int attempt = 0; attempt < 12 && !improved; ++attempt) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-12);
      const Eigen::VectorXd candidate = Clamp(layout, x - a.ldlt().solve(gradient));
      const Eigen::VectorXd rc = Residuals(replays, tank, FromVariables(layout, candidate, start));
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
  PendulumFit fit = FromVariables(layout, x, start);
  fit.iterations = std::min(iteration, max_iterations);
  fit.force_rms_error = std::sqrt(cost / (static_cast<double>(r.size()) / 3.0));
  return fit;
}

}  // namespace sloshdock::cfd
