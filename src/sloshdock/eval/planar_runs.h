// A planar lab method flown on the test protocol of docs/physics.md 6 (random start, 100 s, four
// random pushes), shared by `stabilize` and `eval --task planar_lab`: the planar MPC on its own
// or a trained planar_lab / planar_lab_mpc policy, one episode per seed, its per-episode CSV
// row, its exact one-line record (the eval state file) and the aggregates of a group.
//
// Exists only in builds with the RL layer (SLOSHDOCK_HAVE_RL): the task lives in sloshdock::tasks.
#pragma once

#if defined(SLOSHDOCK_HAVE_RL)

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sloshdock/eval/table_statistics.h"

namespace sloshdock::eval {

// One test episode, reduced to its metrics.
struct PlanarEpisodeRecord {
  std::uint64_t seed = 0;
  bool success = false;                  // stable again after every push (the task's "success")
  bool terminated = false;               // left the floor / non-finite
  std::vector<double> push_time;         // [s], NaN: the push never came (terminated first)
  std::vector<double> restabilise_time;  // from the push to the first stable instant [s], NaN: never
  double first_stable_time = 0.0;        // first stable instant after the start [s], NaN: never
  double mean_position_error = 0.0;      // over all control instants [m]
  double mean_rotation_error_deg = 0.0;  // [deg]
  double impulse = 0.0;                  // total thruster impulse [N s]
  double episode_return = 0.0;
  int steps = 0;
  double wall_time_s = 0.0;
};

class PlanarMethod {
 public:
  // The planar MPC alone, on task planar_lab_mpc with the settings of `task_config_path` ("" =
  // the defaults).
  static PlanarMethod Mpc(const std::string& task_config_path);
  // A trained planar_lab or planar_lab_mpc policy on its own task with the settings of
  // `task_config_path`, else the task_config.yaml beside the policy, else the defaults. Throws
  // InputError for a missing or corrupt file, a policy of another task or settings that do not
  // fit it.
  static PlanarMethod Policy(const std::string& policy_path, const std::string& task_config_path);

  PlanarMethod(PlanarMethod&&) noexcept;
  PlanarMethod& operator=(PlanarMethod&&) noexcept;
  ~PlanarMethod();

  bool is_policy() const;
  std::string task_name() const;    // planar_lab or planar_lab_mpc
  std::string algorithm() const;    // mpc, ppo or sac
  std::string task_config() const;  // the settings file used ("" = the defaults)
  std::string source() const;       // the policy file, or "planar MPC"
  int pushes() const;               // pushes per test episode
  std::string ResolvedConfigYaml() const;

  // Flies the test episode of `seed`; with `history`, writes its per-step CSV (time, pose, its
  // errors, the push flags and each thruster's on-time as a fraction of the control step).
  // Safe to call from several threads at once.
  PlanarEpisodeRecord Fly(std::uint64_t seed, std::string* history) const;

 private:
  struct Impl;
  explicit PlanarMethod(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The per-episode CSV of `pushes` pushes: header (with its newline) and one row per episode.
// Without `timings` the wall time column is left out.
std::string PlanarEpisodeCsvHeader(int pushes, bool timings = true);
void AppendPlanarEpisodeCsvRow(const PlanarEpisodeRecord& record, int pushes, std::string* csv,
                               bool timings = true);

// One record as one line of exact text (hex floats), and back. Parse returns false for a line
// that is not such a record.
std::string SerializePlanarEpisodeRecord(const PlanarEpisodeRecord& record);
bool ParsePlanarEpisodeRecord(const std::string& line, PlanarEpisodeRecord* record);

// Aggregates of a group of episodes: the fraction stable after every push (with its 95 %
// Wilson interval), the re-stabilisation time per push over the pushes recovered from, and
// means +- sample std of the errors and the impulse over every episode.
struct PlanarAggregate {
  int episodes = 0;
  int successes = 0;
  double success_low = 0.0, success_high = 0.0;
  std::vector<MeanStd> restabilise;  // per push
  MeanStd position_error, rotation_error, impulse, wall_time;
  long steps = 0;

  double success_ratio() const { return episodes > 0 ? static_cast<double>(successes) / episodes : 0.0; }
  // stabilize's summary.json fields (`timings` adds the wall time per episode).
  nlohmann::json ToJson(bool timings = true) const;
};
PlanarAggregate AggregatePlanar(const std::vector<const PlanarEpisodeRecord*>& records, int pushes);

}  // namespace sloshdock::eval

#endif  // SLOSHDOCK_HAVE_RL
