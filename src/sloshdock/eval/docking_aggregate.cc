#include "sloshdock/eval/docking_aggregate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace sloshdock::eval {

namespace {

constexpr double kDegree = M_PI / 180.0;

const std::vector<dynamics::DockingOutcome>& FailureKinds() {
  static const std::vector<dynamics::DockingOutcome> kinds = {
      dynamics::DockingOutcome::kContactOutOfTolerance, dynamics::DockingOutcome::kSpeedViolation,
      dynamics::DockingOutcome::kLeftZone, dynamics::DockingOutcome::kKeepOut,
      dynamics::DockingOutcome::kTimeLimit, dynamics::DockingOutcome::kNonFinite};
  return kinds;
}

}  // namespace

std::string DockingAggregate::FailureText() const {
  std::string text;
  for (const auto& [reason, count] : failures) {
    text += fmt::format("{}{} {}", text.empty() ? "" : ", ", reason, count);
  }
  return text.empty() ? "none" : text;
}

std::string DockingAggregate::OutcomeClassText() const {
  return fmt::format("{:.1f} / {:.1f} / {:.1f}", 100.0 * class_share(dynamics::OutcomeClass::kDocked),
                     100.0 * class_share(dynamics::OutcomeClass::kSafeAbort),
                     100.0 * class_share(dynamics::OutcomeClass::kUnsafe));
}

std::string DockingAggregate::FaultText() const {
  return fmt::format("{} / {}", faults_detected, faults_isolated);
}

nlohmann::json DockingAggregate::ToJson(bool timings) const {
  nlohmann::json failure_counts = nlohmann::json::object();
  for (dynamics::DockingOutcome kind : FailureKinds()) failure_counts[ToString(kind)] = 0;
  for (const auto& [reason, count] : failures) failure_counts[reason] = count;
  auto pair = [](const MeanStd& a) { return nlohmann::json::array({a.mean, a.stddev}); };
  nlohmann::json json = {{"episodes", episodes},
          {"success_ratio", success_ratio()},
          {"success_ratio_95ci", {success_low, success_high}},
          {"precise_docking_ratio", precise_ratio()},
          {"precise_docking_ratio_95ci", {precise_low, precise_high}},
          {"failures", failure_counts},
          {"peak_violation", peak_violation},
          {"lateral_misalignment_m", pair(lateral_misalignment)},
          {"closing_speed_m_s", pair(closing_speed)},
          {"attitude_error_deg", pair(attitude_error_deg)},
          {"control_effort_N_s", pair(control_effort)},
          {"fuel_floor_N_s", pair(fuel_floor)},
          {"effort_over_floor", pair(effort_over_floor)},
          {"mean_effort_over_mean_floor", mean_effort_over_mean_floor},
          {"time_to_dock_s", pair(time_to_dock)},
          {"slosh_force_rms_N", pair(slosh_force_rms)},
          {"slosh_torque_rms_N_m", pair(slosh_torque_rms)}};
  nlohmann::json classes = nlohmann::json::object();
  for (dynamics::OutcomeClass c :
       {dynamics::OutcomeClass::kDocked, dynamics::OutcomeClass::kSafeAbort, dynamics::OutcomeClass::kUnsafe}) {
    classes[ToString(c)] = class_share(c);
  }
  json["outcome_class_shares"] = classes;
  json["passive_safe_share"] = pair(passive_safe_share);
  json["faults_detected"] = faults_detected;
  json["faults_isolated"] = faults_isolated;
  if (timings) json["wall_time_per_episode_s"] = pair(wall_time);
  return json;
}

DockingAggregate AggregateDocking(const std::vector<const DockingEpisodeRecord*>& records) {
  DockingAggregate a;
  std::vector<double> lateral, closing, attitude, effort, time, slosh, torque, wall;
  std::vector<double> floor, over_floor, effort_with_floor, passive_safe;
  std::vector<int> failure_counts(FailureKinds().size(), 0);
  for (const DockingEpisodeRecord* r : records) {
    const dynamics::DockingEpisodeMetrics& m = r->result.metrics;
    ++a.episodes;
    a.peak_violation = std::max(a.peak_violation, m.peak_violation.Max());
    wall.push_back(r->result.wall_time_s);
    ++a.outcome_classes[static_cast<int>(dynamics::ClassifyOutcome(m))];
    if (std::isfinite(m.passive_safe_share)) passive_safe.push_back(m.passive_safe_share);
    if (r->fdir.detected) ++a.faults_detected;
    if (r->fdir.isolated) ++a.faults_isolated;
    if (!r->result.success) {
      for (std::size_t k = 0; k < FailureKinds().size(); ++k) {
        if (FailureKinds()[k] == m.outcome) ++failure_counts[k];
      }
      continue;
    }
    ++a.successes;
    if (m.docked_precisely) ++a.precise;
    if (std::isfinite(r->fuel_floor)) {
      floor.push_back(r->fuel_floor);
      over_floor.push_back(r->effort_over_floor());
      effort_with_floor.push_back(m.control_effort);
    }
    lateral.push_back(m.final_errors.lateral_misalignment);
    closing.push_back(m.final_errors.closing_speed);
    attitude.push_back(m.final_errors.attitude / kDegree);
    effort.push_back(m.control_effort);
    time.push_back(m.elapsed_time);
    slosh.push_back(m.slosh_force_rms);
    torque.push_back(m.slosh_torque_rms);
  }
  for (std::size_t k = 0; k < FailureKinds().size(); ++k) {
    if (failure_counts[k] > 0) a.failures.emplace_back(ToString(FailureKinds()[k]), failure_counts[k]);
  }
  if (a.episodes > 0) {
    std::tie(a.success_low, a.success_high) = WilsonInterval(a.successes, a.episodes);
    std::tie(a.precise_low, a.precise_high) = WilsonInterval(a.precise, a.episodes);
  }
  a.fuel_floor = ComputeMeanStd(floor);
  a.effort_over_floor = ComputeMeanStd(over_floor);
  if (!floor.empty()) a.mean_effort_over_mean_floor = ComputeMeanStd(effort_with_floor).mean / a.fuel_floor.mean;
  a.lateral_misalignment = ComputeMeanStd(lateral);
  a.closing_speed = ComputeMeanStd(closing);
  a.attitude_error_deg = ComputeMeanStd(attitude);
  a.control_effort = ComputeMeanStd(effort);
  a.time_to_dock = ComputeMeanStd(time);
  a.slosh_force_rms = ComputeMeanStd(slosh);
  a.slosh_torque_rms = ComputeMeanStd(torque);
  a.wall_time = ComputeMeanStd(wall);
  a.passive_safe_share = ComputeMeanStd(passive_safe);
  return a;
}

}  // namespace sloshdock::eval
