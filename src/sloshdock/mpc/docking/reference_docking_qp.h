// The reference docking QP (docs/mpc.md, "Reference solver figures"), used by the QP solver's tests
// and benchmark: CW translation (n = 1.0831e-3 rad/s, 400 kg) with an exact zero-order hold, cost Q
// = diag(1,1,1,10,10,10) 1e-2, R = 0.1 I, terminal 10 Q, |u_i| <= 10 N; 14 rows at stages 1..N:
// position box |x|, |y| <= 100, |z| <= 60 m (3 ranged rows), approach cone |x|, |z| <= tan(40
// deg)(y + 1) (4 half-spaces), a keep-out half-space (row 7, see SetReferenceKeepOut) along the
// initial line of sight, and |v_i| <= 0.3 m/s (6 rows).
#pragma once

#include "sloshdock/mpc/docking/cw_discretization.h"
#include "sloshdock/mpc/qp/ocp_qp.h"

namespace sloshdock::mpc {

// The problem with horizon N, stage length dt [s] and initial state x0 (RSW, m and m/s), its
// keep-out set for a start at time 0.
OcpQp<6, 3> MakeReferenceDockingQp(int horizon, double dt, const Vector6& x0);

// The keep-out row holds n'r >= 10 m at the stages whose time t0 + k dt is at most 50 s: an
// obstacle the plan must clear during the first 50 s of the approach. Defined on absolute time,
// it moves with a receding horizon like every other part of the problem.
void SetReferenceKeepOut(double t0, double dt, OcpQp<6, 3>* p);

}  // namespace sloshdock::mpc
