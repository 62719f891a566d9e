// The job of `sloshdock eval` (RunEvaluation, evaluation.h): the Monte Carlo of the paper's Table V (--task docking) and of the lab
// test (--task planar_lab). Every method flies the same random episodes: for docking seed
// S + i at every fill (docs/physics.md 5), for the planar lab seed S + i (docs/physics.md 6); the
// MPC-only controller and the shipped policies of models/<task>/<method>/. Outputs
// episodes.csv (one row per method and episode), summary.json, table.md, timing.json and
// histories/ (one episode per method, its full time history, for the report's figures).
// Docking only: --slosh-table FILE gives every method's vehicle that equivalent-pendulum table.
// The episodes run on worker threads and, under mpirun, over the ranks (monte_carlo.h).
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sloshdock/eval/data_paths.h"
#include "sloshdock/eval/docking_aggregate.h"
#include "sloshdock/eval/docking_episode_csv.h"
#include "sloshdock/eval/docking_method.h"
#include "sloshdock/eval/docking_setup.h"
#include "sloshdock/eval/evaluation.h"
#include "sloshdock/eval/monte_carlo.h"
#include "sloshdock/eval/planar_runs.h"
#include "sloshdock/eval/process_group.h"
#include "sloshdock/eval/table_statistics.h"
#include "sloshdock/common/content_hash.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/common/parallel_items.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"

namespace sloshdock::eval {

namespace {

namespace fs = std::filesystem;


// The docking methods, in the order of the tables, with their labels and the paper's Table V
// numbers (docs/physics.md 9; "" where the paper has none).
struct MethodInfo {
  const char* name;
  const char* label;
  const char* paper_success;
  const char* paper_position;
  const char* paper_attitude;
  const char* paper_effort;
};
constexpr MethodInfo kDockingMethods[] = {
    {"mpc", "MPC-only", "", "", "", ""},
    {"ppo", "PPO", "78", "0.06 +- 0.03", "0.5 +- 0.2", "115 +- 15"},
    {"sac", "SAC", "81", "0.05 +- 0.02", "0.5 +- 0.15", "114 +- 10"},
    {"ppo_mpc", "PPO-MPC", "92", "0.03 +- 0.01", "0.3 +- 0.1", "86 +- 8"},
    {"sac_mpc", "SAC-MPC", "96", "0.02 +- 0.01", "0.2 +- 0.08", "79 +- 5"},
    {"residual_sac_mpc", "residual SAC-MPC (ours)", "", "", "", ""},
};

// The planar lab methods (docs/physics.md 6; the paper reports them in figures only).
constexpr MethodInfo kPlanarMethods[] = {
    {"mpc", "MPC-only", "", "", "", ""},           {"ppo", "PPO", "", "", "", ""},
    {"sac", "SAC", "", "", "", ""},                {"ppo_mpc", "PPO-MPC", "", "", "", ""},
    {"sac_mpc", "SAC-MPC", "", "", "", ""},
};
// What `--methods` means when it is not given: every shipped model of the task.
constexpr const char* kDefaultDockingMethods = "mpc,ppo,sac,ppo_mpc,sac_mpc,residual_sac_mpc";
constexpr const char* kDefaultPlanarMethods = "mpc,ppo,ppo_mpc,sac_mpc";
constexpr const char* kDefaultFills = "0.1,0.3,0.5,0.7,0.9";

template <std::size_t N>
std::vector<const MethodInfo*> ParseMethods(const std::string& text, const MethodInfo (&table)[N],
                                            const std::string& task) {
  std::vector<const MethodInfo*> methods;
  std::stringstream in(text);
  std::string item;
  std::string allowed;
  for (const MethodInfo& m : table) allowed += (allowed.empty() ? "" : ", ") + std::string(m.name);
  while (std::getline(in, item, ',')) {
    const MethodInfo* method = nullptr;
    for (const MethodInfo& m : table) {
      if (item == m.name) method = &m;
    }
    if (method == nullptr) {
      throw InputError("option '--methods': unknown method '" + item + "' for --task " + task +
                       ": allowed " + allowed);
    }
    if (std::find(methods.begin(), methods.end(), method) != methods.end()) {
      throw InputError("option '--methods' lists '" + item + "' twice");
    }
    methods.push_back(method);
  }
  if (methods.empty()) throw InputError("option '--methods' lists no method: allowed " + allowed);
  return methods;
}

// The shipped model of `method` for `task` (docking or planar_lab), which must exist.
std::string ModelPath(const std::string& models_dir, const std::string& task, const char* method) {
  const std::string policy = models_dir + "/" + task + "/" + method + "/policy.pt";
  if (!fs::exists(policy)) {
    throw InputError("method '" + std::string(method) + "': model file '" + policy +
                     "' is missing (train it with tools/train_all " + task + "/" + method +
                     ", or point --models at a folder holding " + task + "/" + method + "/policy.pt)");
  }
  return policy;
}

// The items of `groups` blocks of `size` (method-major) visited one of each block in turn, so
// that the methods' very different episode costs mix (items of a method at a time would make
// the progress rate of the cheap ones promise an ETA the hovering ones break).
std::vector<int> Interleaved(int groups, int size) {
  std::vector<int> order;
  for (int i = 0; i < size; ++i) {
    for (int g = 0; g < groups; ++g) order.push_back(g * size + i);
  }
  return order;
}

// The Monte Carlo job of `methods` (flown by `flown`, runs each, method-major): its identity is
// `episodes` (the task, runs, seed and fills) plus every method's resolved settings and model
// bytes, so that --resume refuses a state file of another job; the items are interleaved.
template <typename Method>
MonteCarloJob EvaluationJob(const EvalOptions& options, const std::string& episodes,
                            const std::vector<const MethodInfo*>& methods, const std::vector<Method>& flown,
                            int threads) {
  MonteCarloJob mc;
  mc.fingerprint = episodes;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const std::string model =
        flown[m].is_policy() ? ReadTextFile(flown[m].source(), "model file") : std::string();
    mc.fingerprint += fmt::format(" | {} {} {}", methods[m]->name, ContentHash(flown[m].ResolvedConfigYaml()), ContentHash(model));
  }
  mc.total = static_cast<int>(methods.size()) * options.runs;
  mc.threads = threads;
  mc.out_dir = options.out_dir;
  mc.resume = options.resume;
  mc.quiet = options.quiet;
  mc.order = Interleaved(static_cast<int>(methods.size()), options.runs);
  return mc;
}

// One episode per method re-flown with its full time history, in parallel: histories/<method>.csv
// and histories/index.json. `fly(m, &csv)` returns the record line of method m's episode, which
// must equal the Monte Carlo's (`expected`, both without timings): the history is of that very
// episode.
struct HistoryEpisode {
  std::string method;
  double fill = std::nan("");  // NaN: no fill (the planar lab)
  std::uint64_t seed = 0;
  std::string outcome;
  bool success = false;
  std::string expected;
};
void WriteHistories(const std::string& out_dir, const std::vector<HistoryEpisode>& episodes, int threads,
                    const std::function<std::string(std::size_t m, std::string* csv)>& fly) {
  std::vector<std::string> csv(episodes.size()), records(episodes.size());
  ParallelItems items;
  items.count = static_cast<int>(episodes.size());
  items.threads = threads;
  items.work = [&](int m) { records[m] = fly(m, &csv[m]); };
  items.name = [&](int m) {
    return "history episode " + episodes[m].method +
           (std::isfinite(episodes[m].fill) ? fmt::format(" at fill {:.0f} %", 100.0 * episodes[m].fill) : "") +
           ", seed " + std::to_string(episodes[m].seed);
  };
  RunParallelItems(items);
  CreateDirectories(out_dir + "/histories");
  nlohmann::json index;
  index["episodes"] = nlohmann::json::array();
  for (std::size_t m = 0; m < episodes.size(); ++m) {
    const HistoryEpisode& e = episodes[m];
    if (records[m] != e.expected) {
      throw InputError("internal error: the history episode of '" + e.method + "' (seed " +
                       std::to_string(e.seed) + ") did not reproduce its Monte Carlo row");
    }
    WriteFileAtomically(out_dir + "/histories/" + e.method + ".csv", csv[m]);
    nlohmann::json entry = {{"method", e.method}, {"seed", e.seed}, {"outcome", e.outcome},
                            {"success", e.success}, {"file", e.method + ".csv"}};
    if (std::isfinite(e.fill)) entry["fill"] = e.fill;
    index["episodes"].push_back(entry);
  }
  WriteFileAtomically(out_dir + "/histories/index.json", index.dump(2) + "\n");
}

}  // namespace

namespace {

std::string RunDockingEvaluation(const EvalOptions& options, const std::string& slosh_table) {
  const std::vector<const MethodInfo*> methods =
      ParseMethods(options.methods.empty() ? kDefaultDockingMethods : options.methods, kDockingMethods,
                   options.task);
  const std::vector<double> fills =
      ParseFillList("--fill", options.fills.empty() ? kDefaultFills : options.fills, 0.5);
  RequireInRange("--runs", options.runs, 1, 100000000);
  RequireInRange("--threads", options.threads, 1, 64);
  if (options.runs % static_cast<int>(fills.size()) != 0) {
    throw InputError(fmt::format("option '--runs' = {} is not a multiple of the {} fill levels: "
                                 "each fill gets runs / fills episodes",
                                 options.runs, fills.size()));
  }
  const int per_fill = options.runs / static_cast<int>(fills.size());

  // Every method is loaded before anything is flown, so that a missing or corrupt model fails
  // at once and nothing is written.
  const std::string models_dir =
      options.models_dir.empty() ? ShippedDataDirectory() + "/models" : options.models_dir;
  const DockingSetup mpc_setup = LoadDockingSetup("", std::nullopt);
  // The option's table file is read here, once for the whole job.
  const SloshTableOption table_option =
      slosh_table.empty() ? SloshTableOption() : ResolveSloshTableOption("--slosh-table", slosh_table);
  const std::string& table_path = table_option.path;
  const dynamics::FaultsSpec faults =
      options.faults.empty() ? dynamics::FaultsSpec() : LoadFaultsOption("--faults", options.faults);
  std::vector<DockingMethod> flown;
  for (const MethodInfo* m : methods) {
    if (std::string(m->name) == "mpc") {
      flown.push_back(DockingMethod::Mpc(mpc_setup, kBuiltInMpcDockingName, false));
    } else {
      flown.push_back(DockingMethod::Policy(ModelPath(models_dir, "docking", m->name), ""));
    }
    if (!table_path.empty()) flown.back().SetSloshTable(table_option);
    if (!options.faults.empty()) flown.back().SetFaults(faults);
    ApplyFdirOption("--fdir", options.fdir, &flown.back());
  }
  std::string episodes = fmt::format("task {} runs {} seed {} fills", options.task, options.runs, options.seed);
  for (double fill : fills) episodes += fmt::format(" {:a}", fill);
  // A method's table file by path and content, so that --resume cannot mix models (nothing is
  // added for the built-in table: the fingerprints of earlier runs stay valid).
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const std::string table = flown[m].slosh_table();
    if (table.empty()) continue;
    episodes += fmt::format(" | {} slosh_table {} {}", methods[m]->name, table,
                            ContentHash(flown[m].slosh_table_text()));
  }
  // The faults are in each method's resolved config; a truth table file by its content too.
  if (!faults.slosh.table.empty()) {
    episodes += fmt::format(" | faults slosh table {} {}", faults.slosh.table,
                            ContentHash(dynamics::SpherePendulumTable::SourceText(faults.slosh.table)));
  }

  // Work items in table order (method-major, then fill, then seed); results by index, so the
  // files do not depend on the thread or rank count.
  const int per_method = options.runs;
  const int total = static_cast<int>(methods.size()) * per_method;
  auto episode_of = [&](int index, int* m, double* fill, std::uint64_t* seed) {
    *m = index / per_method;
    *fill = fills[(index % per_method) / per_fill];
    *seed = options.seed + static_cast<std::uint64_t>(index % per_fill);
  };
  bool all_thread_safe = true;
  for (const DockingMethod& m : flown) all_thread_safe = all_thread_safe && m.thread_safe();
  ProcessGroup& group = ProcessGroup::Get();
  if (!options.quiet && group.is_writer()) {
    std::fprintf(stderr, "eval: %zu methods x %d runs (%d per fill at %zu fills, seeds %llu-%llu) on %d thread%s%s\n",
                 methods.size(), options.runs, per_fill, fills.size(),
                 static_cast<unsigned long long>(options.seed),
                 static_cast<unsigned long long>(options.seed + per_fill - 1),
                 all_thread_safe ? options.threads : 1, all_thread_safe && options.threads > 1 ? "s" : "",
                 group.size() > 1 ? fmt::format(" x {} ranks", group.size()).c_str() : "");
  }
  MonteCarloJob mc = EvaluationJob(options, episodes, methods, flown, all_thread_safe ? options.threads : 1);
  mc.fly = [&](int index) {
    int m = 0;
    double fill = 0.0;
    std::uint64_t seed = 0;
    episode_of(index, &m, &fill, &seed);
    return SerializeDockingEpisodeRecord(flown[m].Fly(fill, seed, nullptr));
  };
  mc.describe = [&](int index) {
    int m = 0;
    double fill = 0.0;
    std::uint64_t seed = 0;
    episode_of(index, &m, &fill, &seed);
    return fmt::format("episode {} at fill {:.0f} %, seed {}", methods[m]->name, 100.0 * fill, seed);
  };
  mc.is_record = [](const std::string& line) {
    DockingEpisodeRecord record;
    return ParseDockingEpisodeRecord(line, &record);
  };
  const MonteCarloResult run = RunMonteCarlo(mc);
  if (!group.is_writer()) return "";
  std::vector<DockingEpisodeRecord> records(total);
  for (int index = 0; index < total; ++index) ParseDockingEpisodeRecord(run.records[index], &records[index]);
  const double wall_seconds = run.wall_seconds;
  const int threads = run.threads;

  // histories/: the first seed at the fill nearest 50 % of every method.
  std::size_t history_fill = 0;
  for (std::size_t f = 0; f < fills.size(); ++f) {
    if (std::fabs(fills[f] - 0.5) < std::fabs(fills[history_fill] - 0.5)) history_fill = f;
  }
  std::vector<HistoryEpisode> histories;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const int index = static_cast<int>(m) * per_method + static_cast<int>(history_fill) * per_fill;
    const DockingEpisodeRecord& r = records[index];
    std::string row;
    AppendDockingEpisodeCsvRow(r, &row, false);
    histories.push_back({methods[m]->name, fills[history_fill], options.seed,
                         ToString(r.result.metrics.outcome), r.result.success, row});
  }
  WriteHistories(options.out_dir, histories, mc.threads, [&](std::size_t m, std::string* csv) {
    std::string row;
    AppendDockingEpisodeCsvRow(flown[m].Fly(fills[history_fill], options.seed, csv), &row, false);
    return row;
  });

  // episodes.csv: the method, then dock's columns without the timings (the timings go to
  // timing.json), so that the results do not depend on the machine or the thread count.
  std::string csv = "method," + DockingEpisodeCsvHeader(false);
  for (int index = 0; index < total; ++index) {
    csv += std::string(methods[index / per_method]->name) + ",";
    AppendDockingEpisodeCsvRow(records[index], &csv, false);
  }

  // Aggregates per method and fill, and over all fills.
  std::vector<std::vector<DockingAggregate>> by_fill(methods.size());
  std::vector<DockingAggregate> overall;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::vector<const DockingEpisodeRecord*> all;
    for (std::size_t f = 0; f < fills.size(); ++f) {
      std::vector<const DockingEpisodeRecord*> group;
      for (int i = 0; i < per_fill; ++i) group.push_back(&records[m * per_method + f * per_fill + i]);
      all.insert(all.end(), group.begin(), group.end());
      by_fill[m].push_back(AggregateDocking(group));
    }
    overall.push_back(AggregateDocking(all));
  }
  const auto mpc = std::find_if(methods.begin(), methods.end(),
                                [](const MethodInfo* m) { return std::string(m->name) == "mpc"; });
  const int mpc_index = mpc == methods.end() ? -1 : static_cast<int>(mpc - methods.begin());

  // summary.json (results only) and timing.json (the machine's share).
  nlohmann::json summary;
  summary["task"] = options.task;
  summary["runs_per_method"] = options.runs;
  summary["episodes_per_fill"] = per_fill;
  summary["fills"] = fills;
  summary["first_seed"] = options.seed;
  const dynamics::DockingScenarioSpec& scenario = mpc_setup.scenario;
  summary["scenario"] = {{"target_port", {scenario.target_port.x(), scenario.target_port.y(), scenario.target_port.z()}},
                         {"zone_min", {scenario.zone_min.x(), scenario.zone_min.y(), scenario.zone_min.z()}},
                         {"zone_max", {scenario.zone_max.x(), scenario.zone_max.y(), scenario.zone_max.z()}},
                         {"keep_out_radius", scenario.keep_out_radius},
                         {"corridor_half_angle_deg", scenario.corridor_half_angle_deg}};
  // The vehicle's slosh table, only when --slosh-table replaced the built-in one (so that the
  // summaries of runs without it stay as they were).
  if (!table_path.empty()) summary["scenario"]["slosh_table"] = table_path;
  if (!options.faults.empty()) summary["scenario"]["faults"] = options.faults;
  if (!options.fdir.empty()) summary["scenario"]["fdir"] = options.fdir;
  nlohmann::json timing;
  timing["wall_seconds"] = wall_seconds;
  timing["threads"] = threads;
  timing["ranks"] = run.ranks;
  timing["resumed_episodes"] = run.resumed;
  std::string breakdown =
      "| method | fill | success (95 % CI) | docked precisely (95 % CI) | lateral misalignment (m) | "
      "attitude error (deg) | control effort (N s) | effort / floor | effort / MPC-only | "
      "slosh force RMS last 100 s (N) | docked / safe abort / unsafe (%) | passive-safe share | "
      "faults detected / isolated | failures |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t m = 0; m < methods.size(); ++m) {
    nlohmann::json entry;
    entry["source"] = flown[m].source();
    if (!flown[m].slosh_table().empty()) entry["slosh_table"] = flown[m].slosh_table();
    entry["all_fills"] = overall[m].ToJson(false);
    for (std::size_t f = 0; f < fills.size(); ++f) {
      const DockingAggregate& a = by_fill[m][f];
      nlohmann::json fill_entry = a.ToJson(false);
      fill_entry["fill"] = fills[f];
      entry["by_fill"].push_back(fill_entry);
      const double ratio = mpc_index >= 0 ? a.control_effort.mean / by_fill[mpc_index][f].control_effort.mean
                                          : std::nan("");
      breakdown += fmt::format(
          "| {} | {:.0f} % | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
          methods[m]->label, 100.0 * fills[f],
          FormatRatio(a.success_ratio(), a.success_low, a.success_high),
          FormatRatio(a.precise_ratio(), a.precise_low, a.precise_high),
          FormatMeanStd(a.lateral_misalignment, 4), FormatMeanStd(a.attitude_error_deg, 3),
          FormatMeanStd(a.control_effort, 1), FormatMeanStd(a.effort_over_floor, 2),
          std::isfinite(ratio) ? fmt::format("{:.2f}", ratio) : "-",
          FormatMeanStd(a.slosh_force_rms, 3), a.OutcomeClassText(), FormatMeanStd(a.passive_safe_share, 3),
          a.FaultText(), a.FailureText());
    }
    summary["methods"][methods[m]->name] = entry;
    // Over every episode of the method (a resumed run's earlier ones included).
    double seconds = 0.0;
    for (int i = 0; i < per_method; ++i) seconds += records[m * per_method + i].result.wall_time_s;
    timing["episodes_per_second_one_thread"][methods[m]->name] = seconds > 0 ? per_method / seconds : 0.0;
  }

  // Table V: metrics down, methods across, the paper's value in brackets.
  std::string table = "# Table V: docking Monte Carlo\n\n" +
                      fmt::format("{} runs per method ({} at each of {} fills), seeds {}-{} at every "
                                  "fill, the same episodes for every method.\n\n",
                                  options.runs, per_fill, fills.size(), options.seed,
                                  options.seed + per_fill - 1);
  table += "| metric |";
  for (const MethodInfo* m : methods) table += fmt::format(" {} |", m->label);
  table += "\n|---|";
  for (std::size_t m = 0; m < methods.size(); ++m) table += "---|";
  table += "\n";
  auto paper = [](const char* value) { return *value ? fmt::format(" (paper {})", value) : std::string(); };
  table += "| success ratio (95 % CI) |";
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const DockingAggregate& a = overall[m];
    table += fmt::format(" {:.1f} % ({:.1f}-{:.1f}){} |", 100.0 * a.success_ratio(), 100.0 * a.success_low,
                         100.0 * a.success_high,
                         *methods[m]->paper_success ? fmt::format(" (paper {} %)", methods[m]->paper_success) : "");
  }
  table += "\n| docked precisely (95 % CI) |";
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const DockingAggregate& a = overall[m];
    table += " " + FormatRatio(a.precise_ratio(), a.precise_low, a.precise_high) + " |";
  }
  table += "\n| position error at contact (m) |";
  for (std::size_t m = 0; m < methods.size(); ++m) {
    table += " " + FormatMeanStd(overall[m].lateral_misalignment, 4) + paper(methods[m]->paper_position) + " |";
  }
  table += "\n| attitude error at contact (deg) |";
  for (std::size_t m = 0; m < methods.size(); ++m) {
    table += " " + FormatMeanStd(overall[m].attitude_error_deg, 3) + paper(methods[m]->paper_attitude) + " |";
  }
  table += "\n| control effort (N s) |";
  for (std::size_t m = 0; m < methods.size(); ++m) {
    table += " " + FormatMeanStd(overall[m].control_effort, 1) + paper(methods[m]->paper_effort) + " |";
  }
  table += "\n| fuel floor (N s) |";
  for (std::size_t m = 0; m < methods.size(); ++m) table += " " + FormatMeanStd(overall[m].fuel_floor, 1) + " |";
  table += "\n| effort / fuel floor |";
  for (std::size_t m = 0; m < methods.size(); ++m) table += " " + FormatMeanStd(overall[m].effort_over_floor, 2) + " |";
  table += "\n| closing speed at contact (m/s) |";
  for (std::size_t m = 0; m < methods.size(); ++m) table += " " + FormatMeanStd(overall[m].closing_speed, 4) + " |";
  table += "\n| time to dock (s) |";
  for (std::size_t m = 0; m < methods.size(); ++m) table += " " + FormatMeanStd(overall[m].time_to_dock, 0) + " |";
  table += "\n| slosh force RMS, last 100 s (N) |";
  for (std::size_t m = 0; m < methods.size(); ++m) table += " " + FormatMeanStd(overall[m].slosh_force_rms, 3) + " |";
  table += "\n| docked / safe abort / unsafe (%) |";
  for (std::size_t m = 0; m < methods.size(); ++m) table += " " + overall[m].OutcomeClassText() + " |";
  table += "\n| passive-safe share of the approach |";
  for (std::size_t m = 0; m < methods.size(); ++m) table += " " + FormatMeanStd(overall[m].passive_safe_share, 3) + " |";
  table += "\n| faults detected / isolated (episodes) |";
  for (std::size_t m = 0; m < methods.size(); ++m) table += " " + overall[m].FaultText() + " |";
  table += "\n| failures |";
  for (std::size_t m = 0; m < methods.size(); ++m) table += " " + overall[m].FailureText() + " |";
  table += std::string("\n\n") + kDockingTableFootnote + "\n## By fill level\n\n" + breakdown;

  WriteFileAtomically(options.out_dir + "/episodes.csv", csv);
  WriteFileAtomically(options.out_dir + "/summary.json", summary.dump(2) + "\n");
  WriteFileAtomically(options.out_dir + "/table.md", table);
  WriteFileAtomically(options.out_dir + "/timing.json", timing.dump(2) + "\n");
  if (!options.quiet) {
    std::fprintf(stderr, "eval: %.1f min on %d thread%s; episodes per second on one thread:", wall_seconds / 60.0,
                 threads, threads == 1 ? "" : "s");
    for (std::size_t m = 0; m < methods.size(); ++m) {
      std::fprintf(stderr, " %s %.2f", methods[m]->name,
                   timing["episodes_per_second_one_thread"][methods[m]->name].get<double>());
    }
    std::fprintf(stderr, "\n");
  }
  return table;
}

#if defined(SLOSHDOCK_HAVE_RL)
std::string RunPlanarEvaluation(const EvalOptions& options, const std::string& slosh_table) {
  const std::vector<const MethodInfo*> methods =
      ParseMethods(options.methods.empty() ? kDefaultPlanarMethods : options.methods, kPlanarMethods,
                   options.task);
  if (!options.fills.empty()) {
    throw InputError("option '--fill' does not apply to --task planar_lab (the lab platform has no tank)");
  }
  if (!slosh_table.empty()) {
    throw InputError("option '--slosh-table' does not apply to --task planar_lab (the lab platform "
                     "has no tank)");
  }
  if (!options.faults.empty()) {
    throw InputError("option '--faults' applies to --task docking only (the lab platform's "
                     "effects are its task config's lab section)");
  }
  if (!options.fdir.empty()) {
    throw InputError("option '--fdir' applies to --task docking only (the lab platform has no "
                     "thruster fault detection)");
  }
  RequireInRange("--runs", options.runs, 1, 100000000);
  RequireInRange("--threads", options.threads, 1, 64);
  const std::string models_dir =
      options.models_dir.empty() ? ShippedDataDirectory() + "/models" : options.models_dir;
  std::vector<PlanarMethod> flown;
  for (const MethodInfo* m : methods) {
    if (std::string(m->name) == "mpc") {
      flown.push_back(PlanarMethod::Mpc(""));
    } else {
      flown.push_back(PlanarMethod::Policy(ModelPath(models_dir, "planar_lab", m->name), ""));
    }
  }
  const int per_method = options.runs;
  const int total = static_cast<int>(methods.size()) * per_method;
  ProcessGroup& group = ProcessGroup::Get();
  if (!options.quiet && group.is_writer()) {
    std::fprintf(stderr, "eval: %zu planar lab methods x %d runs (seeds %llu-%llu) on %d thread%s%s\n",
                 methods.size(), options.runs, static_cast<unsigned long long>(options.seed),
                 static_cast<unsigned long long>(options.seed + per_method - 1), options.threads,
                 options.threads > 1 ? "s" : "",
                 group.size() > 1 ? fmt::format(" x {} ranks", group.size()).c_str() : "");
  }
  MonteCarloJob mc = EvaluationJob(
      options, fmt::format("task {} runs {} seed {}", options.task, options.runs, options.seed), methods, flown,
      options.threads);
  mc.fly = [&](int index) {
    return SerializePlanarEpisodeRecord(
        flown[index / per_method].Fly(options.seed + static_cast<std::uint64_t>(index % per_method), nullptr));
  };
  mc.describe = [&](int index) {
    return fmt::format("episode {}, seed {}", methods[index / per_method]->name,
                       options.seed + static_cast<std::uint64_t>(index % per_method));
  };
  // A record of this job holds the task's pushes (the CSV rows below read that many).
  const int pushes = flown.front().pushes();
  mc.is_record = [pushes](const std::string& line) {
    PlanarEpisodeRecord record;
    return ParsePlanarEpisodeRecord(line, &record) && static_cast<int>(record.push_time.size()) == pushes;
  };
  const MonteCarloResult run = RunMonteCarlo(mc);
  if (!group.is_writer()) return "";
  std::vector<PlanarEpisodeRecord> records(total);
  for (int index = 0; index < total; ++index) ParsePlanarEpisodeRecord(run.records[index], &records[index]);

  // histories/: every method's first episode (seed S).
  std::vector<HistoryEpisode> histories;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const PlanarEpisodeRecord& r = records[m * per_method];
    std::string row;
    AppendPlanarEpisodeCsvRow(r, flown[m].pushes(), &row, false);
    histories.push_back({methods[m]->name, std::nan(""), options.seed,
                         r.success ? "stable after every push" : r.terminated ? "left the floor" : "not stabilised",
                         r.success, row});
  }
  WriteHistories(options.out_dir, histories, mc.threads, [&](std::size_t m, std::string* csv) {
    std::string row;
    AppendPlanarEpisodeCsvRow(flown[m].Fly(options.seed, csv), flown[m].pushes(), &row, false);
    return row;
  });

  // episodes.csv (no timings), the aggregates, summary.json and timing.json.
  std::string csv = "method," + PlanarEpisodeCsvHeader(pushes, false);
  std::vector<PlanarAggregate> aggregates;
  nlohmann::json summary;
  summary["task"] = options.task;
  summary["runs_per_method"] = options.runs;
  summary["first_seed"] = options.seed;
  nlohmann::json timing;
  timing["wall_seconds"] = run.wall_seconds;
  timing["threads"] = run.threads;
  timing["ranks"] = run.ranks;
  timing["resumed_episodes"] = run.resumed;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::vector<const PlanarEpisodeRecord*> group_records;
    double seconds = 0.0;
    for (int i = 0; i < per_method; ++i) {
      const PlanarEpisodeRecord& r = records[m * per_method + i];
      csv += std::string(methods[m]->name) + ",";
      AppendPlanarEpisodeCsvRow(r, pushes, &csv, false);
      group_records.push_back(&r);
      seconds += r.wall_time_s;
    }
    aggregates.push_back(AggregatePlanar(group_records, pushes));
    nlohmann::json entry;
    entry["source"] = flown[m].source();
    entry["task"] = flown[m].task_name();
    entry["all"] = aggregates.back().ToJson(false);
    summary["methods"][methods[m]->name] = entry;
    timing["episodes_per_second_one_thread"][methods[m]->name] = seconds > 0 ? per_method / seconds : 0.0;
  }

  // The table: metrics down, methods across.
  const auto mpc = std::find_if(methods.begin(), methods.end(),
                                [](const MethodInfo* m) { return std::string(m->name) == "mpc"; });
  const int mpc_index = mpc == methods.end() ? -1 : static_cast<int>(mpc - methods.begin());
  std::string table = "# Planar lab: push recovery Monte Carlo\n\n" +
                      fmt::format("{} test episodes per method (random start, 100 s, {} random pushes; "
                                  "docs/physics.md 6), seeds {}-{}, the same episodes for every method.\n\n",
                                  options.runs, pushes, options.seed, options.seed + per_method - 1);
  table += "| metric |";
  for (const MethodInfo* m : methods) table += fmt::format(" {} |", m->label);
  table += "\n|---|";
  for (std::size_t m = 0; m < methods.size(); ++m) table += "---|";
  table += "\n| stable after every push (95 % CI) |";
  for (const PlanarAggregate& a : aggregates) {
    table += fmt::format(" {:.1f} % ({:.1f}-{:.1f}) |", 100.0 * a.success_ratio(), 100.0 * a.success_low,
                         100.0 * a.success_high);
  }
  for (int p = 0; p < pushes; ++p) {
    table += fmt::format("\n| re-stabilise after push {} (s; recovered) |", p + 1);
    for (const PlanarAggregate& a : aggregates) {
      table += fmt::format(" {} ({}/{}) |", FormatMeanStd(a.restabilise[p], 1), a.restabilise[p].count, a.episodes);
    }
  }
  table += "\n| position error, episode mean (m) |";
  for (const PlanarAggregate& a : aggregates) table += " " + FormatMeanStd(a.position_error, 4) + " |";
  table += "\n| rotation error, episode mean (deg) |";
  for (const PlanarAggregate& a : aggregates) table += " " + FormatMeanStd(a.rotation_error, 3) + " |";
  table += "\n| thruster impulse (N s) |";
  for (const PlanarAggregate& a : aggregates) table += " " + FormatMeanStd(a.impulse, 2) + " |";
  table += "\n| impulse / MPC-only |";
  for (const PlanarAggregate& a : aggregates) {
    table += mpc_index >= 0 ? fmt::format(" {:.2f} |", a.impulse.mean / aggregates[mpc_index].impulse.mean) : " - |";
  }
  table += "\n| left the floor |";
  for (std::size_t m = 0; m < methods.size(); ++m) {
    int terminated = 0;
    for (int i = 0; i < per_method; ++i) terminated += records[m * per_method + i].terminated ? 1 : 0;
    table += fmt::format(" {} |", terminated);
  }
  table += "\n\nMeans +- sample std over every episode (re-stabilisation over the pushes recovered "
           "from); stable = position within 0.05 m, speed within 0.1 m/s, rotation within 5 deg "
           "and rate below 1 deg/s (docs/physics.md 6).\n";

  WriteFileAtomically(options.out_dir + "/episodes.csv", csv);
  WriteFileAtomically(options.out_dir + "/summary.json", summary.dump(2) + "\n");
  WriteFileAtomically(options.out_dir + "/table.md", table);
  WriteFileAtomically(options.out_dir + "/timing.json", timing.dump(2) + "\n");
  if (!options.quiet) {
    std::fprintf(stderr, "eval: %.1f min on %d thread%s\n", run.wall_seconds / 60.0, run.threads,
                 run.threads == 1 ? "" : "s");
  }
  return table;
}
#endif  // SLOSHDOCK_HAVE_RL

}  // namespace

std::string RunEvaluation(const EvalOptions& options) {
  if (options.task == "docking") return RunDockingEvaluation(options, options.slosh_table);
#if defined(SLOSHDOCK_HAVE_RL)
  if (options.task == "planar_lab") return RunPlanarEvaluation(options, options.slosh_table);
#endif
  throw InputError("option '--task' = '" + options.task + "' is not allowed: allowed docking, planar_lab");
}

}  // namespace sloshdock::eval
