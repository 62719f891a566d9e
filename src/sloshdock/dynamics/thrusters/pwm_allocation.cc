#include "sloshdock/dynamics/thrusters/pwm_allocation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "sloshdock/common/error.h"

namespace sloshdock::dynamics {

namespace {

// A command this little outside the wrench set (relative) is rounding, not saturation.
constexpr double kSaturationTolerance = 1e-12;
// Switching instants closer than this fraction of the step are one instant.
constexpr double kBreakpointMergeTolerance = 1e-12;

// Four thrusters whose columns, in a normalised (force, torque) plane of one force axis, are
// (1, 1), (-1, -1), (-1, 1) and (1, -1). Their zonotope of on-fractions in [0, 1] is the
// diamond |f| + |m| <= 2; (f, m) = a (1, 1) + b (-1, 1) with |a|, |b| <= 1.
struct DiamondGroup {
  int plus_a;   // column (1, 1)
  int minus_a;  // column (-1, -1), the opposite of plus_a
  int plus_b;   // column (-1, 1)
  int minus_b;  // column (1, -1), the opposite of plus_b
};

// Tanker groups in MakeTankerThrusterLayout's numbering, normalised by (F, arm F): x-firing
// with Mz, y-firing with Mx, z-firing with My. A +axis thruster at +arm gives torque -arm F.
constexpr DiamondGroup kTankerGroups[3] = {{1, 3, 2, 0}, {5, 7, 6, 4}, {9, 11, 10, 8}};
constexpr int kTankerTorqueIndex[3] = {5, 3, 4};

// Planar groups in MakePlanarThrusterLayout's numbering, normalised by (F, sqrt(2) arm F):
// forces along e1 = (1, 1)/sqrt(2) (corners 1 and 3) and e2 = (-1, 1)/sqrt(2) (corners 0, 2).
constexpr DiamondGroup kPlanarGroupE1 = {6, 7, 2, 3};
constexpr DiamondGroup kPlanarGroupE2 = {0, 1, 4, 5};

// Fuel-optimal on-fractions of one diamond group for normalised (f, m), the thrusters of
// `excluded` (bit i: thruster i) left out. Any fractions u give (f, m) = a (1, 1) + b (-1, 1)
// with a = u_pa - u_ma and b = u_pb - u_mb; the healthy thrusters bound a and b to a box (|a|,
// |b| <= 1 with all four), and as (f, m) is sqrt(2) times a rotation of (a, b) the closest
// reachable pair in the Euclidean norm has a and b clamped into it. The thruster bounding each
// sign fires |a| and |b|: sum u >= |a| + |b| (= max(|f|, |m|) inside the set), the least fuel.
// Returns false when a clamp cut the command; then (*f, *m) become the pair aimed at.
template <int kThrusters>
bool DiamondFractions(const DiamondGroup& group, double* f, double* m, Eigen::Matrix<double, kThrusters, 1>* fraction,
                      std::uint16_t excluded = 0) {
  const auto healthy = [excluded](int thruster) { return (excluded >> thruster & 1U) != 0U ? 0.0 : 1.0; };
  const double a_wanted = 0.5 * (*f + *m);
  const double b_wanted = 0.5 * (*m - *f);
  const double a = std::clamp(a_wanted, -healthy(group.minus_a), healthy(group.plus_a));
  const double b = std::clamp(b_wanted, -healthy(group.minus_b), healthy(group.plus_b));
  (*fraction)(group.plus_a) = std::max(a, 0.0);
  (*fraction)(group.minus_a) = std::max(-a, 0.0);
  (*fraction)(group.plus_b) = std::max(b, 0.0);
  (*fraction)(group.minus_b) = std::max(-b, 0.0);
  if (a == a_wanted && b == b_wanted) return true;
  *f = a - b;
  *m = a + b;
  return false;
}

// Normalised planar wrench: forces along e1, e2 in units of F and torque in sqrt(2) arm F.
struct PlanarNormalised {
  double f1;
  double f2;
  double m;
};

PlanarNormalised NormalisePlanar(const PlanarThrusterLayout& layout,
                                 const PlanarThrusterLayout::Wrench& wrench) {
  const double sqrt2 = std::sqrt(2.0);
  const double thrust = layout.spec.max_thrust;
  return {(wrench(0) + wrench(1)) / (sqrt2 * thrust), (wrench(1) - wrench(0)) / (sqrt2 * thrust),
          wrench(2) / (sqrt2 * layout.spec.arm * thrust)};
}

// Fraction of the wrench set used along the command's ray (1 on the boundary): the largest
// diamond |F|/(2 F) + |M|/(2 arm F) of the three groups.
double WrenchSetUsage(const TankerThrusterLayout& layout,
                      const TankerThrusterLayout::Wrench& wrench) {
  const double thrust = layout.spec.max_thrust;
  double usage = 0.0;
  for (int group = 0; group < 3; ++group) {
    const double f = wrench(group) / thrust;
    const double m = wrench(kTankerTorqueIndex[group]) / (layout.spec.arm * thrust);
    usage = std::max(usage, 0.5 * (std::fabs(f) + std::fabs(m)));
  }
  return usage;
}

// The planar set is |f1| <= 2, |f2| <= 2, |f1| + |f2| + |m| <= 4: each group's diamond, with
// the torque shared between the two groups.
double WrenchSetUsage(const PlanarThrusterLayout& layout,
                      const PlanarThrusterLayout::Wrench& wrench) {
  const PlanarNormalised n = NormalisePlanar(layout, wrench);
  const double abs1 = std::fabs(n.f1);
  const double abs2 = std::fabs(n.f2);
  return std::max({0.5 * abs1, 0.5 * abs2, 0.25 * (abs1 + abs2 + std::fabs(n.m))});
}

// Tanker: three independent diamonds, each closed-form optimal.
void FuelOptimalFractions(const TankerThrusterLayout& layout,
                          const TankerThrusterLayout::Wrench& wrench,
                          TankerThrusterLayout::OnTimes* fraction) {
  const double thrust = layout.spec.max_thrust;
  for (int group = 0; group < 3; ++group) {
    double f = wrench(group) / thrust;
    double m = wrench(kTankerTorqueIndex[group]) / (layout.spec.arm * thrust);
    DiamondFractions<12>(kTankerGroups[group], &f, &m, fraction);
  }
}

// Planar: the e1 group takes torque m1 and the e2 group m - m1. Total fuel is the convex
// g(m1) = max(|f1|, |m1|) + max(|f2|, |m - m1|) >= max(|f1| + |f2|, |m|), on the interval where
// both diamonds are feasible (|m_k| <= 2 - |f_k|). The proportional split m1 = m |f1| /
// (|f1| + |f2|) attains that lower bound, so it minimises g on the whole line; clamping an
// unconstrained minimiser of a convex function of one variable onto an interval gives the
// constrained minimum. The split is therefore exact, and continuous in the command.
void FuelOptimalFractions(const PlanarThrusterLayout& layout,
                          const PlanarThrusterLayout::Wrench& wrench,
                          PlanarThrusterLayout::OnTimes* fraction) {
  const PlanarNormalised n = NormalisePlanar(layout, wrench);
  const double abs1 = std::fabs(n.f1);
  const double abs2 = std::fabs(n.f2);

  // Torque each group can still take next to its force.
  const double room1 = std::max(0.0, 2.0 - abs1);
  const double room2 = std::max(0.0, 2.0 - abs2);
  double lo = std::max(-room1, n.m - room2);
  double hi = std::min(room1, n.m + room2);
  // An empty interval only comes from rounding on the boundary: take its middle.
  if (lo > hi) lo = hi = 0.5 * (lo + hi);

  const double proportional = abs1 + abs2 > 0.0 ? n.m * abs1 / (abs1 + abs2) : 0.5 * n.m;
  const double split = std::clamp(proportional, lo, hi);
  double f1 = n.f1, m1 = split, f2 = n.f2, m2 = n.m - split;
  DiamondFractions<8>(kPlanarGroupE1, &f1, &m1, fraction);
  DiamondFractions<8>(kPlanarGroupE2, &f2, &m2, fraction);
}

// Rounds an on-time in (0, t_min) to 0 or t_min, whichever is nearer; true if it changed.
bool RoundToMinimumBit(double min_on_time, double* on_time) {
  if (!(*on_time > 0.0 && *on_time < min_on_time)) return false;
  *on_time = *on_time < 0.5 * min_on_time ? 0.0 : min_on_time;
  return true;
}

// Applies the minimum impulse bit to all on-times [s]; true if the wrench was changed
// (rounding). kExact adds the same extra on-time to a short pulse and its opposite thruster,
// which leaves the wrench unchanged, unless that would not fit into dt or the opposite is one of
// the `excluded` thrusters (bit i: thruster i left out); then the pulse is rounded.
template <int kDim, int kThrusters>
bool ApplyMinimumImpulseBit(const ThrusterLayout<kDim, kThrusters>& layout, double dt,
                            typename ThrusterLayout<kDim, kThrusters>::OnTimes* on_time,
                            std::uint16_t excluded = 0) {
  const double min_on_time = layout.spec.min_on_time;
  if (min_on_time <= 0.0) return false;
  bool quantised = false;

  // Rounding: each thruster on its own.
  if (layout.spec.min_impulse_policy == MinImpulsePolicy::kRound) {
    for (int i = 0; i < kThrusters; ++i) {
      quantised |= RoundToMinimumBit(min_on_time, &(*on_time)(i));
    }
    return quantised;
  }

  // Exact: every opposite pair once; the shorter of the two ends at exactly t_min.
  for (int i = 0; i < kThrusters; ++i) {
    const int j = layout.opposite[i];
    if (j < i) continue;
    double& t_i = (*on_time)(i);
    double& t_j = (*on_time)(j);
    const bool short_i = t_i > 0.0 && t_i < min_on_time;
    const bool short_j = t_j > 0.0 && t_j < min_on_time;
    if (!short_i && !short_j) continue;
    double& shorter = t_i <= t_j ? t_i : t_j;
    double& longer = t_i <= t_j ? t_j : t_i;
    const double extra = min_on_time - shorter;  // [s]
    const bool pair_healthy = ((excluded >> i | excluded >> j) & 1U) == 0U;
    if (pair_healthy && longer + extra <= dt) {
      longer = std::max(min_on_time, longer + extra);
      shorter = min_on_time;
    } else {
      quantised |= RoundToMinimumBit(min_on_time, &t_i);
      quantised |= RoundToMinimumBit(min_on_time, &t_j);
    }
  }
  return quantised;
}

template <int kDim, int kThrusters>
void CheckAllocationInput(const ThrusterLayout<kDim, kThrusters>& layout,
                          const typename ThrusterLayout<kDim, kThrusters>::Wrench& commanded, double dt,
                          const PwmCommand<kDim, kThrusters>* out) {
  SLOSHDOCK_ASSERT(out != nullptr, "the allocation needs an output");
  SLOSHDOCK_ASSERT(std::isfinite(dt) && dt > 0.0, "control step dt must be > 0");
  SLOSHDOCK_ASSERT(layout.spec.min_on_time <= dt, "min_on_time must not exceed the control step");
  SLOSHDOCK_ASSERT(commanded.allFinite(), "non-finite wrench command");
}

// On-fractions in [0, 1] to on-times [s] within the step, the minimum impulse bit (sparing the
// `excluded` thrusters), then the wrench and the impulse the on-times really deliver.
template <int kDim, int kThrusters>
void FireFractions(const ThrusterLayout<kDim, kThrusters>& layout,
                   const typename ThrusterLayout<kDim, kThrusters>::OnTimes& fraction, double dt,
                   std::uint16_t excluded, PwmCommand<kDim, kThrusters>* out) {
  out->on_time = (dt * fraction).cwiseMax(0.0).cwiseMin(dt);
  out->quantised = ApplyMinimumImpulseBit(layout, dt, &out->on_time, excluded);
  out->realised = layout.influence * out->on_time / dt;
  out->impulse = layout.spec.max_thrust * out->on_time.sum();
}

}  // namespace

template <int kDim, int kThrusters>
void AllocatePwm(const ThrusterLayout<kDim, kThrusters>& layout,
                 const typename ThrusterLayout<kDim, kThrusters>::Wrench& commanded, double dt,
                 PwmCommand<kDim, kThrusters>* out) {
  CheckAllocationInput(layout, commanded, dt, out);
  out->commanded = commanded;

  // Saturation: scale the whole wrench back to the boundary of the set along its ray.
  const double usage = WrenchSetUsage(layout, commanded);
  out->saturated = usage > 1.0 + kSaturationTolerance;
  const double scale = out->saturated ? 1.0 / usage : 1.0;

  // Fuel-optimal on-fractions in [0, 1].
  typename ThrusterLayout<kDim, kThrusters>::OnTimes fraction;
  FuelOptimalFractions(layout, (scale * commanded).eval(), &fraction);
  out->unachieved = (1.0 - scale) * commanded;
  FireFractions(layout, fraction, dt, 0, out);
}

void AllocateTankerPwm(const TankerThrusterLayout& layout, std::uint16_t excluded,
                       const TankerThrusterLayout::Wrench& commanded, double dt, PwmCommand<6, 12>* out) {
  if (excluded == 0) {
    AllocatePwm(layout, commanded, dt, out);
    return;
  }
  CheckAllocationInput(layout, commanded, dt, out);
  out->commanded = commanded;
  const double thrust = layout.spec.max_thrust;
  const double torque_unit = layout.spec.arm * thrust;
  TankerThrusterLayout::OnTimes fraction;
  out->saturated = false;
  out->unachieved.setZero();
  for (int group = 0; group < 3; ++group) {
    const int torque = kTankerTorqueIndex[group];
    double f = commanded(group) / thrust;
    double m = commanded(torque) / torque_unit;
    if (DiamondFractions<12>(kTankerGroups[group], &f, &m, &fraction, excluded)) continue;
    out->saturated = true;
    out->unachieved(group) = commanded(group) - f * thrust;
    out->unachieved(torque) = commanded(torque) - m * torque_unit;
  }
  FireFractions(layout, fraction, dt, excluded, out);
}

template <int kDim, int kThrusters>
typename ThrusterLayout<kDim, kThrusters>::Wrench WrenchFromAction(
    const ThrusterLayout<kDim, kThrusters>& layout,
    const typename ThrusterLayout<kDim, kThrusters>::Wrench& action) {
  SLOSHDOCK_ASSERT(action.allFinite(), "non-finite action");
  return action.cwiseMax(-1.0).cwiseMin(1.0).cwiseProduct(layout.wrench_limit);
}

template <int kDim, int kThrusters>
void BuildThrustWindows(const ThrusterLayout<kDim, kThrusters>& layout,
                        const typename ThrusterLayout<kDim, kThrusters>::OnTimes& current,
                        const typename ThrusterLayout<kDim, kThrusters>::OnTimes& previous,
                        double dt, double delay, ThrustWindows<kDim, kThrusters>* out) {
  using Windows = ThrustWindows<kDim, kThrusters>;
  SLOSHDOCK_ASSERT(out != nullptr, "BuildThrustWindows needs an output");
  SLOSHDOCK_ASSERT(std::isfinite(dt) && dt > 0.0, "control step dt must be > 0");
  SLOSHDOCK_ASSERT(delay >= 0.0 && delay < dt, "actuation delay must be in [0, dt)");

  // When each thruster is on [s]: the current pulse on [delay, pulse_end), the previous
  // step's delayed tail on [0, tail_end).
  std::array<double, kThrusters> pulse_end{};
  std::array<double, kThrusters> tail_end{};
  std::array<double, Windows::kMaxWindows + 1> breakpoints{};
  int count = 0;
  breakpoints[count++] = 0.0;
  breakpoints[count++] = dt;
  if (delay > 0.0) breakpoints[count++] = delay;
  for (int i = 0; i < kThrusters; ++i) {
    SLOSHDOCK_ASSERT(current(i) >= 0.0 && current(i) <= dt, "on-time outside [0, dt]");
    pulse_end[i] = std::min(dt, delay + current(i));
    if (pulse_end[i] > delay && pulse_end[i] < dt) breakpoints[count++] = pulse_end[i];
    tail_end[i] = 0.0;
    if (delay > 0.0) {
      SLOSHDOCK_ASSERT(previous(i) >= 0.0 && previous(i) <= dt, "on-time outside [0, dt]");
      // delay - (dt - previous) rather than delay + previous - dt: exact for a full pulse.
      tail_end[i] = std::max(0.0, delay - (dt - previous(i)));
      if (tail_end[i] > 0.0) breakpoints[count++] = tail_end[i];
    }
  }

  // Sort the switching instants (few, so insertion sort) and merge those closer than a
  // rounding error, so that no window is empty or a sliver; dt stays the last instant.
  for (int k = 1; k < count; ++k) {
    const double value = breakpoints[k];
    int slot = k;
    while (slot > 0 && breakpoints[slot - 1] > value) {
      breakpoints[slot] = breakpoints[slot - 1];
      --slot;
    }
    breakpoints[slot] = value;
  }
  const double merge_gap = kBreakpointMergeTolerance * dt;  // [s]
  int unique = 1;
  for (int k = 1; k < count; ++k) {
    if (breakpoints[k] - breakpoints[unique - 1] > merge_gap) {
      breakpoints[unique++] = breakpoints[k];
    } else if (breakpoints[k] == dt) {
      breakpoints[unique - 1] = dt;
    }
  }

  // Full-thrust wrench of every thruster on in each window, judged at its midpoint [N; N m].
  out->window_count = unique - 1;
  for (int k = 0; k < unique; ++k) out->start[k] = breakpoints[k];
  for (int k = 0; k < out->window_count; ++k) {
    const double middle = 0.5 * (breakpoints[k] + breakpoints[k + 1]);
    Eigen::Matrix<double, kDim, 1> wrench = Eigen::Matrix<double, kDim, 1>::Zero();
    for (int i = 0; i < kThrusters; ++i) {
      const bool pulse_on = middle >= delay && middle < pulse_end[i];
      const bool tail_on = middle < tail_end[i];
      if (pulse_on || tail_on) wrench += layout.influence.col(i);
    }
    out->wrench[k] = wrench;
  }
}

// The two layouts of sloshdock.
template void AllocatePwm<6, 12>(const TankerThrusterLayout&, const TankerThrusterLayout::Wrench&,
                                 double, PwmCommand<6, 12>*);
template void AllocatePwm<3, 8>(const PlanarThrusterLayout&, const PlanarThrusterLayout::Wrench&,
                                double, PwmCommand<3, 8>*);
template TankerThrusterLayout::Wrench WrenchFromAction<6, 12>(const TankerThrusterLayout&,
                                                              const TankerThrusterLayout::Wrench&);
template PlanarThrusterLayout::Wrench WrenchFromAction<3, 8>(const PlanarThrusterLayout&,
                                                             const PlanarThrusterLayout::Wrench&);
template void BuildThrustWindows<6, 12>(const TankerThrusterLayout&,
                                        const TankerThrusterLayout::OnTimes&,
                                        const TankerThrusterLayout::OnTimes&, double, double,
                                        ThrustWindows<6, 12>*);
template void BuildThrustWindows<3, 8>(const PlanarThrusterLayout&,
                                       const PlanarThrusterLayout::OnTimes&,
                                       const PlanarThrusterLayout::OnTimes&, double, double,
                                       ThrustWindows<3, 8>*);

}  // namespace sloshdock::dynamics
