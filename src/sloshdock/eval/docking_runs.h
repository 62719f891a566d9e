// A docking method flown on the random episodes of docs/physics.md 5, shared by `dock` and `eval`:
// the MPC-only controller or a trained policy on its own task (in test mode), one episode per
// (fill, seed), its per-episode CSV row and the per-group aggregates (success ratio with its
// Wilson interval, failures by reason, mean +- std of each metric over the successful episodes).
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sloshdock/eval/docking_setup.h"
#include "sloshdock/eval/table_statistics.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"
#include "sloshdock/mpc/mpc_planner.h"
#include "sloshdock/tasks/docking_episode.h"

namespace sloshdock::eval {

struct DockingEpisodeRecord {
  double fill = 0.0;
  tasks::DockingEpisodeResult result;
  mpc::MpcPlannerStats planner;
  // The episode's fuel floor (docs/physics.md 5a, mpc/fuel_floor.h) [N s]: NaN unless docked.
  double fuel_floor = std::numeric_limits<double>::quiet_NaN();
  // Control effort over the fuel floor [-], NaN without a floor.
  double effort_over_floor() const { return result.metrics.control_effort / fuel_floor; }
};

struct SloshTableOption;

class DockingMethod {
 public:
  // The MPC-only controller with `setup`; `config_name` is what summaries call the config.
  static DockingMethod Mpc(const DockingSetup& setup, const std::string& config_name,
                           bool initial_state_from_config);
  // A trained docking policy (docking, docking_mpc or docking_residual) on its own task with the
  // settings of `task_config_path`, else the task_config.yaml beside the policy, else the
  // defaults. Throws InputError for a missing or corrupt file, a policy of another task, a build
  // without RL, or settings that do not fit the policy.
  static DockingMethod Policy(const std::string& policy_path, const std::string& task_config_path);

  DockingMethod(DockingMethod&&) noexcept;
  DockingMethod& operator=(DockingMethod&&) noexcept;
  ~DockingMethod();

  bool is_policy() const;
  // The fill the method's config names (tank.fill, or the task's fixed fill).
  double default_fill() const;
  // Ipopt's sequential MUMPS is not thread-safe: such a method's episodes run one at a time.
  bool thread_safe() const;
  // The resolved settings (DockingSetupToYaml or the task's YAML); with fill > 0, those of the
  // episodes flown at that fill (tank.fill set to it: what `cfd replay` reads for the liquid).
  std::string ResolvedConfigYaml(double fill = -1.0) const;
  // The config or policy file the method was made from.
  std::string source() const;
  // The equivalent-pendulum table file of the method's vehicle (tank.slosh_table), "" for the
  // built-in table.
  std::string slosh_table() const;
  // That table's CSV text (a job's identity hashes it): a keyword's compiled-in text, a file's
  // as it was read for the job.
  std::string slosh_table_text() const;
  // Replaces the vehicle's table by `table` (ResolveSloshTableOption) for every episode flown
  // afterwards; a SloshTableOption() restores the built-in one.
  void SetSloshTable(const SloshTableOption& table);

  // The truth's faults (tanker_faults.h) for every episode flown afterwards; the controller
  // keeps its nominal model. A FaultsSpec() restores the fault-free truth.
  void SetFaults(const dynamics::FaultsSpec& faults);
  const dynamics::FaultsSpec& faults() const;

  // Flies the episode of `seed` at `fill`; with `history`, writes its per-step CSV. Safe to call
  // from several threads at once (each call builds its own vehicle, controller and policy).
  DockingEpisodeRecord Fly(double fill, std::uint64_t seed, std::string* history) const;

 private:
  struct Impl;
  explicit DockingMethod(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// A table given to a command's option: a keyword, or a file's absolute path and the file as it
// was read, once, for the whole job.
struct SloshTableOption {
  std::string path;
  std::shared_ptr<const dynamics::SpherePendulumTable> table;  // null for a keyword
};
// The table given to option `option` ("--slosh-table"): a keyword (builtin:sp106, builtin:cfd)
// as it is, a file as an absolute path (a relative one is taken from the current directory),
// read and parsed (SpherePendulumTable::Parse). Throws InputError naming the option and the file.
SloshTableOption ResolveSloshTableOption(const std::string& option, const std::string& path);

// The `faults` section of the file given to option `option` ("--faults"), read and validated
// (tanker_faults.h). Throws InputError naming the option and the file.
dynamics::FaultsSpec LoadFaultsOption(const std::string& option, const std::string& path);

// A comma-separated list of fill fractions in (0, 1) given to option `option` ("--fill");
// `default_fill` alone when `text` is empty. Throws InputError naming the option and the item.
std::vector<double> ParseFillList(const std::string& option, const std::string& text,
                                  double default_fill);

// The per-episode CSV: header line (with its newline) and one row per episode. Without
// `timings` the two timing columns (mean_qp_ms, wall_time_s) are left out, so that the file
// depends only on the episodes.
std::string DockingEpisodeCsvHeader(bool timings = true);
void AppendDockingEpisodeCsvRow(const DockingEpisodeRecord& record, std::string* csv,
                                bool timings = true);

// One record as one line of exact text (hex floats), and back: the state file of an
// interrupted evaluation. Parse returns false for a line that is not such a record.
std::string SerializeDockingEpisodeRecord(const DockingEpisodeRecord& record);
bool ParseDockingEpisodeRecord(const std::string& line, DockingEpisodeRecord* record);

// The note under every docking table: what its means are over and what the ratios count.
inline constexpr const char* kDockingTableFootnote =
    "Means +- sample std over the successful episodes; success = contact inside the capture "
    "envelope (the IDSS initial-contact bounds) with no constraint violated; docked precisely = "
    "success with the contact inside the precision envelope as well (docs/physics.md 5; bounds in "
    "resolved_config.yaml). Fuel floor = the least translational impulse from the episode's start "
    "to the docked state in its flight time (docs/physics.md 5a); effort / floor = the per-episode "
    "ratio.\n";

// Aggregates of a group of episodes (one fill of one method, or all of them).
struct DockingAggregate {
  int episodes = 0;
  int successes = 0;
  double success_low = 0.0, success_high = 0.0;  // 95 % Wilson interval
  int precise = 0;                               // docked precisely (precision envelope)
  double precise_low = 0.0, precise_high = 0.0;  // 95 % Wilson interval
  std::vector<std::pair<std::string, int>> failures;  // by reason, in a fixed order, count > 0
  double peak_violation = 0.0;
  // Means +- std over the successful episodes.
  MeanStd lateral_misalignment, closing_speed, attitude_error_deg, control_effort, time_to_dock,
      slosh_force_rms, slosh_torque_rms;
  // The fuel floor and effort / floor over the successful episodes that have a floor, and the
  // ratio of the mean effort to the mean floor over the same episodes.
  MeanStd fuel_floor, effort_over_floor;
  double mean_effort_over_mean_floor = std::numeric_limits<double>::quiet_NaN();
  MeanStd wall_time;  // over every episode

  double success_ratio() const { return episodes > 0 ? static_cast<double>(successes) / episodes : 0.0; }
  double precise_ratio() const { return episodes > 0 ? static_cast<double>(precise) / episodes : 0.0; }
  // "none" or "reason n, reason m".
  std::string FailureText() const;
  // The summary.json entry (metrics as [mean, std], NaN as null); `timings` adds the wall time
  // per episode.
  nlohmann::json ToJson(bool timings = true) const;
};
DockingAggregate AggregateDocking(const std::vector<const DockingEpisodeRecord*>& records);

}  // namespace sloshdock::eval
