#include "sloshdock/eval/docking_episode_csv.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/eval/csv_row.h"

namespace sloshdock::eval {

namespace {
constexpr double kDegree = M_PI / 180.0;
}  // namespace

std::string DockingEpisodeCsvHeader(bool timings) {
  return std::string(
             "fill,seed,outcome,success,docked_precisely,contact,violated,time_to_dock_s,"
             "lateral_misalignment_m,closing_speed_m_s,lateral_speed_m_s,attitude_error_deg,"
             "rate_deg_s,final_port_distance_m,control_effort_N_s,fuel_floor_N_s,"
             "effort_over_floor,slosh_force_rms_N,slosh_torque_rms_N_m,"
             "peak_zone_violation_m,peak_keep_out_violation_m,peak_speed_violation_m_s,plans,"
             "qp_failures,mean_qp_iterations,") +
         (timings ? "mean_qp_ms,max_slack,wall_time_s," : "max_slack,") +
         "outcome_class,fault_detected_s,isolated_thruster,isolation_mode,isolated_s,"
         "passive_safe_share,fault_thruster,fault_mode,fault_onset_s,fault_first_firing_s\n";
}

void AppendDockingEpisodeCsvRow(const DockingEpisodeRecord& r, std::string* csv, bool timings) {
  const dynamics::DockingEpisodeMetrics& m = r.result.metrics;
  const dynamics::DockingErrors& e = m.final_errors;
  const double solves = std::max(1, r.planner.qp_solves);
  CsvRow row(csv);
  row.Add(r.fill).Add(static_cast<unsigned long long>(r.result.seed)).Add(ToString(m.outcome));
  row.Add(r.result.success).Add(m.docked_precisely).Add(m.contact).Add(m.violated);
  row.Add(m.elapsed_time).Add(e.lateral_misalignment).Add(e.closing_speed).Add(e.lateral_speed);
  row.Add(e.attitude / kDegree).Add(e.rate / kDegree).Add(e.position);
  row.Add(m.control_effort).Add(r.fuel_floor).Add(r.effort_over_floor());
  row.Add(m.slosh_force_rms).Add(m.slosh_torque_rms);
  row.Add(m.peak_violation.zone).Add(m.peak_violation.keep_out).Add(m.peak_violation.speed);
  row.Add(r.planner.plans).Add(r.planner.failures).Add(r.planner.total_iterations / solves);
  if (timings) row.Add(1e3 * r.planner.total_solve_time_s / solves);
  row.Add(r.planner.max_slack);
  if (timings) row.Add(r.result.wall_time_s);
  row.Add(ToString(dynamics::ClassifyOutcome(m))).Add(r.fdir.detected_s).Add(r.fdir.thruster);
  row.Add(fdir::ToString(r.fdir.mode)).Add(r.fdir.isolated_s).Add(m.passive_safe_share);
  // The truth's fault (what the detection is measured against): -1 and none without one.
  const tasks::TruthThrusterFault& t = r.truth_fault;
  row.Add(t.thruster).Add(t.thruster < 0 ? "none" : t.stuck_on ? "stuck_on" : "failed_off");
  row.Add(t.onset_s).Add(t.first_firing_s);
}

}  // namespace sloshdock::eval
