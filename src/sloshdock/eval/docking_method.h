// A docking method flown on the random episodes of docs/physics.md 5, shared by `dock`, `eval`
// and Python: the MPC-only controller or a trained policy on its own task (in test mode), one
// docking episode (tasks/docking_episode.h) per (fill, seed); and the options that set its
// vehicle (--slosh-table, --faults, --fill).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"
#include "sloshdock/dynamics/tanker/tanker_faults.h"
#include "sloshdock/eval/docking_record.h"
#include "sloshdock/eval/docking_setup.h"

namespace sloshdock::eval {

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
  // Thruster fault detection and isolation on or off (`--fdir`) for every episode flown
  // afterwards, its other settings the config's or the task's.
  void SetFdirEnabled(bool enabled);
  bool fdir_enabled() const;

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

// Option `option` ("--fdir") = "on" or "off" sets the method's thruster fault detection; ""
// leaves its config's. Throws InputError naming the option for any other word.
void ApplyFdirOption(const std::string& option, const std::string& value, DockingMethod* method);

// The `faults` section of the file given to option `option` ("--faults"), read and validated
// (tanker_faults.h). Throws InputError naming the option and the file.
dynamics::FaultsSpec LoadFaultsOption(const std::string& option, const std::string& path);

// A comma-separated list of fill fractions in (0, 1) given to option `option` ("--fill");
// `default_fill` alone when `text` is empty. Throws InputError naming the option and the item.
std::vector<double> ParseFillList(const std::string& option, const std::string& text,
                                  double default_fill);

}  // namespace sloshdock::eval
