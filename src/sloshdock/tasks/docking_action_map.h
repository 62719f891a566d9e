// The docking agents' action maps (docking_agent_maps.h): the residual correction's bound and
// deadband, and the wrench action made finer near zero.
#pragma once

#include <Eigen/Core>

#include "sloshdock/tasks/docking_task_spec.h"

namespace sloshdock::tasks {

// The residual correction's bound, a share of each axis limit: residual_fraction beyond
// residual_taper_distance from the port, falling linearly to zero at residual_off_distance and
// zero inside it (a taper distance of 0 = no taper), so that the final approach is the MPC's
// alone. Why: the precision envelope is finer than any exploring correction, and the MPC has
// no integral action, so a correction still acting near the port leaves an offset at contact;
// inside residual_off_distance the MPC has about 100 s to remove what the agent left (the
// measurements: docs/tasks.md, "Docking tasks").
double ResidualBound(const DockingTaskSpec& spec, double port_distance);

// The residual action through its deadband d, per entry: sign(a) max(0, |a| - d) / (1 - d), so
// that "no correction" is a whole region of the action space and not the single point a = 0.
// Why: the thrusters are on/off; a correction of 1 % of an axis limit where the MPC commands
// nothing fires that axis at a 1 % duty for the whole flight.
Eigen::Matrix<double, 6, 1> ResidualDeadband(const DockingTaskSpec& spec, const Eigen::Matrix<double, 6, 1>& action);

// The wrench action "finer near zero" (task.wrench_exponent p): the normalised wrench
// sign(a) |a|^p of an action a (clipped to [-1, 1]) per entry, and its inverse, the action
// sign(w) |w|^(1/p) that commands a normalised wrench w (clipped). p = 1 is the identity (the
// paper's map). Why: near the port the MPC-only wrench is a few thousandths of each axis limit,
// the size of the minimum impulse bit, and an action error e near a wrench w costs only
// p |w|^(1 - 1/p) e of wrench (docs/tasks.md, "MPC guidance and the wrench map").
Eigen::Matrix<double, 6, 1> WrenchFromShapedAction(double exponent, const Eigen::Matrix<double, 6, 1>& action);
Eigen::Matrix<double, 6, 1> ShapedActionForWrench(double exponent, const Eigen::Matrix<double, 6, 1>& wrench);

}  // namespace sloshdock::tasks
