// Fixed-step classical Runge-Kutta (RK4) on fixed-size Eigen state vectors. Allocation-free.
#pragma once

#include <cmath>

namespace sloshdock::dynamics {

// One RK4 step of length h [s]. `derivative(x, &dx)` writes dx/dt at state x.
template <typename Vector, typename Derivative>
void Rk4Step(Vector* x, double h, Derivative&& derivative) {
  Vector k1, k2, k3, k4, probe;
  derivative(*x, &k1);
  probe = *x + (0.5 * h) * k1;
  derivative(probe, &k2);
  probe = *x + (0.5 * h) * k2;
  derivative(probe, &k3);
  probe = *x + h * k3;
  derivative(probe, &k4);
  *x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// Integrates over `duration` [s] with equal RK4 substeps no longer than `max_substep` [s].
// Within one thrust window the input is constant, so calling this once per window integrates
// piecewise-constant thrust without ever stepping across a switching instant. `after_substep(x)`
// runs after each substep (e.g. to renormalise unit quaternions). Returns the substep count.
template <typename Vector, typename Derivative, typename AfterSubstep>
int IntegrateWindow(Vector* x, double duration, double max_substep, Derivative&& derivative,
                    AfterSubstep&& after_substep) {
  if (!(duration > 0.0)) return 0;
  const int substeps = static_cast<int>(std::ceil(duration / max_substep - 1e-9));
  const int count = substeps < 1 ? 1 : substeps;
  const double h = duration / count;
  for (int i = 0; i < count; ++i) {
    Rk4Step(x, h, derivative);
    after_substep(x);
  }
  return count;
}

}  // namespace sloshdock::dynamics
