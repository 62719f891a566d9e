#include "sloshdock/eval/docking_record.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "sloshdock/eval/record_fields.h"

namespace sloshdock::eval {

std::string SerializeDockingEpisodeRecord(const DockingEpisodeRecord& r) {
  const dynamics::DockingEpisodeMetrics& m = r.result.metrics;
  const dynamics::DockingErrors& e = m.final_errors;
  const mpc::MpcPlannerStats& p = r.planner;
  return fmt::format(
      "{:a} {} {} {} {} {} {:a} {} {:a} {:a} {:a} {:a} {:a} {:a} {:a} {:a} {:a} {:a} {:a} {:a} {:a} "
      "{:a} {:a} {} {} {} {} {} {:a} {:a} {} {:a}",
      r.fill, r.result.seed, r.result.success ? 1 : 0, static_cast<int>(m.outcome), m.contact ? 1 : 0,
      m.violated ? 1 : 0, m.elapsed_time, m.steps, m.contact_lateral_misalignment, m.control_effort,
      m.slosh_force_rms, m.slosh_torque_rms, m.peak_violation.zone, m.peak_violation.keep_out,
      m.peak_violation.speed, e.position, e.speed, e.attitude, e.rate, e.port_s_gap,
      e.lateral_misalignment, e.closing_speed, e.lateral_speed, p.plans, p.qp_solves, p.failures,
      p.cold_retries, p.total_iterations, p.total_solve_time_s, p.max_slack,
      m.docked_precisely ? 1 : 0, r.fuel_floor) +
         fmt::format(" {:a} {:a} {} {} {:a} {} {} {} {:a}", r.result.wall_time_s, m.passive_safe_share,
                     m.ended_passively_safe ? 1 : 0, r.fdir.detected ? 1 : 0, r.fdir.detected_s,
                     r.fdir.isolated ? 1 : 0, r.fdir.thruster, static_cast<int>(r.fdir.mode),
                     r.fdir.isolated_s) +
         fmt::format(" {} {} {:a} {:a}", r.truth_fault.thruster, r.truth_fault.stuck_on ? 1 : 0,
                     r.truth_fault.onset_s, r.truth_fault.first_firing_s);
}

bool ParseDockingEpisodeRecord(const std::string& line, DockingEpisodeRecord* r) {
  RecordFields fields(line);
  if (fields.size() != 45) return false;
  DockingEpisodeRecord out;
  dynamics::DockingEpisodeMetrics& m = out.result.metrics;
  dynamics::DockingErrors& e = m.final_errors;
  mpc::MpcPlannerStats& p = out.planner;
  out.fill = fields.Real();
  out.result.seed = static_cast<std::uint64_t>(fields.Seed());
  out.result.success = fields.Integer() != 0;
  const long long outcome = fields.Integer();
  fields.Require(outcome <= static_cast<long long>(dynamics::DockingOutcome::kNonFinite));
  m.outcome = static_cast<dynamics::DockingOutcome>(outcome);
  m.contact = fields.Integer() != 0;
  m.violated = fields.Integer() != 0;
  m.elapsed_time = fields.Real();
  m.steps = static_cast<int>(fields.Integer());
  m.contact_lateral_misalignment = fields.Real();
  m.control_effort = fields.Real();
  m.slosh_force_rms = fields.Real();
  m.slosh_torque_rms = fields.Real();
  m.peak_violation.zone = fields.Real();
  m.peak_violation.keep_out = fields.Real();
  m.peak_violation.speed = fields.Real();
  e.position = fields.Real();
  e.speed = fields.Real();
  e.attitude = fields.Real();
  e.rate = fields.Real();
  e.port_s_gap = fields.Real();
  e.lateral_misalignment = fields.Real();
  e.closing_speed = fields.Real();
  e.lateral_speed = fields.Real();
  p.plans = static_cast<int>(fields.Integer());
  p.qp_solves = static_cast<int>(fields.Integer());
  p.failures = static_cast<int>(fields.Integer());
  p.cold_retries = static_cast<int>(fields.Integer());
  p.total_iterations = static_cast<long>(fields.Integer(std::numeric_limits<long>::max()));
  p.total_solve_time_s = fields.Real();
  p.max_slack = fields.Real();
  m.docked_precisely = fields.Integer() != 0;
  out.fuel_floor = fields.RealOrNonFinite();
  out.result.wall_time_s = fields.Real();
  m.passive_safe_share = fields.Real(true);
  fields.Require(std::isnan(m.passive_safe_share) ||
                 (m.passive_safe_share >= 0.0 && m.passive_safe_share <= 1.0));
  m.ended_passively_safe = fields.Integer(1) != 0;
  fdir::ThrusterFaultReport& f = out.fdir;
  f.detected = fields.Integer(1) != 0;
  f.detected_s = fields.Real(true);
  f.isolated = fields.Integer(1) != 0;
  f.thruster = static_cast<int>(fields.SignedInteger(-1, 11));
  f.mode = static_cast<fdir::ThrusterFaultMode>(fields.Integer(static_cast<int>(fdir::ThrusterFaultMode::kStuckOn)));
  f.isolated_s = fields.Real(true);
  tasks::TruthThrusterFault& t = out.truth_fault;
  t.thruster = static_cast<int>(fields.SignedInteger(-1, 11));
  t.stuck_on = fields.Integer(1) != 0;
  t.onset_s = fields.Real(true);
  t.first_firing_s = fields.Real(true);
  if (!fields.ok()) return false;
  *r = out;
  return true;
}

}  // namespace sloshdock::eval
