// `sloshdock eval`: the Monte Carlo of the paper's Table V. Every method flies the same random
// episodes (seed S + i at every fill, PHYSICS.md 5): the MPC-only controller and the shipped
// docking policies of models/docking/<method>/. Outputs episodes.csv (one row per method, fill
// and seed), summary.json and table.md (the Table V layout, then a breakdown by fill).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "commands.h"
#include "data_paths.h"
#include "docking_runs.h"
#include "docking_setup.h"
#include "evaluation.h"
#include "table_statistics.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"

namespace sloshdock::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* kStateFile = "eval_state.txt";
constexpr const char* kStateFormat = "sloshdock-eval-state v1";

// FNV-1a of a text (the job fingerprint's model and config identities).
std::string Fnv1a(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return fmt::format("{:016x}", hash);
}

// The docking methods, in the order of the tables, with their labels and the paper's Table V
// numbers (PHYSICS.md 9; "" where the paper has none).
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

const MethodInfo* FindMethod(const std::string& name) {
  for (const MethodInfo& m : kDockingMethods) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

std::vector<const MethodInfo*> ParseMethods(const std::string& text) {
  std::vector<const MethodInfo*> methods;
  std::stringstream in(text);
  std::string item;
  std::string allowed;
  for (const MethodInfo& m : kDockingMethods) allowed += (allowed.empty() ? "" : ", ") + std::string(m.name);
  while (std::getline(in, item, ',')) {
    const MethodInfo* method = FindMethod(item);
    if (method == nullptr) {
      throw InputError("option '--methods': unknown method '" + item + "': allowed " + allowed);
    }
    if (std::find(methods.begin(), methods.end(), method) != methods.end()) {
      throw InputError("option '--methods' lists '" + item + "' twice");
    }
    methods.push_back(method);
  }
  if (methods.empty()) throw InputError("option '--methods' lists no method: allowed " + allowed);
  return methods;
}

// Progress on stderr: a bar with the rate and ETA, redrawn in place on a terminal, else a line
// every 5 %.
class ProgressBar {
 public:
  ProgressBar(int total, bool quiet)
      : total_(total), quiet_(quiet), tty_(::isatty(2) != 0), start_(std::chrono::steady_clock::now()) {}
  void Done(int finished) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const bool last = finished == total_;
    if (tty_) {
      if (!last && std::chrono::duration<double>(now - last_draw_).count() < 0.5) return;
    } else if (!last && finished * 20 / total_ == (finished - 1) * 20 / total_) {
      return;
    }
    last_draw_ = now;
    const double rate = elapsed > 0 ? finished / elapsed : 0.0;
    const double eta = rate > 0 ? (total_ - finished) / rate : 0.0;
    constexpr int kWidth = 30;
    const int filled = kWidth * finished / total_;
    const std::string bar = std::string(filled, '=') + std::string(kWidth - filled, ' ');
    std::fprintf(stderr, "%seval [%s] %d/%d episodes  %.2f episodes/s  elapsed %s  ETA %s%s",
                 tty_ ? "\r" : "", bar.c_str(), finished, total_, rate, Clock(elapsed).c_str(),
                 Clock(eta).c_str(), tty_ && !last ? "" : "\n");
    std::fflush(stderr);
  }

 private:
  static std::string Clock(double seconds) {
    const long s = static_cast<long>(seconds + 0.5);
    return fmt::format("{}:{:02d}:{:02d}", s / 3600, (s / 60) % 60, s % 60);
  }
  int total_;
  bool quiet_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace

std::string RunEvaluation(const EvalOptions& options) {
  if (options.task != "docking") {
    throw InputError("option '--task' = '" + options.task +
                     "' is not supported yet: allowed docking (planar_lab: use `sloshdock "
                     "stabilize`)");
  }
  const std::vector<const MethodInfo*> methods = ParseMethods(options.methods);
  const std::vector<double> fills = ParseFillList("--fill", options.fills, 0.5);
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
  std::vector<DockingMethod> flown;
  for (const MethodInfo* m : methods) {
    if (std::string(m->name) == "mpc") {
      flown.push_back(DockingMethod::Mpc(LoadDockingSetup("", std::nullopt), kBuiltInMpcDockingName,
                                         false));
      continue;
    }
    const std::string policy = models_dir + "/docking/" + m->name + "/policy.pt";
    if (!fs::exists(policy)) {
      throw InputError("method '" + std::string(m->name) + "': model file '" + policy +
                       "' is missing (train it with tools/train_all docking/" + m->name +
                       ", or point --models at a folder holding docking/" + m->name + "/policy.pt)");
    }
    flown.push_back(DockingMethod::Policy(policy, ""));
  }
  // The job's identity: what it flies (settings and model bytes) and on which episodes. A state
  // file of another job is not resumed.
  std::string job = fmt::format("task {} runs {} seed {} fills", options.task, options.runs, options.seed);
  for (double fill : fills) job += fmt::format(" {:a}", fill);
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const std::string model =
        flown[m].is_policy() ? ReadTextFile(flown[m].source(), "model file") : std::string();
    job += fmt::format(" | {} {} {}", methods[m]->name, Fnv1a(flown[m].ResolvedConfigYaml()), Fnv1a(model));
  }

  // --resume: the episodes an interrupted run already flew (checked before anything is written).
  const int total = static_cast<int>(methods.size()) * options.runs;
  std::vector<DockingEpisodeRecord> records(total);
  std::vector<char> have(total, 0);
  const std::string state_path = options.out_dir + "/" + kStateFile;
  int resumed = 0;
  if (options.resume) {
    if (!fs::exists(state_path)) {
      throw InputError("option '--resume': nothing to resume, '" + state_path + "' does not exist");
    }
    std::istringstream in(ReadTextFile(state_path, "eval state file"));
    std::string line;
    if (!std::getline(in, line) || line != kStateFormat) {
      throw InputError("option '--resume': '" + state_path + "' is not an eval state file");
    }
    if (!std::getline(in, line) || line != "job " + job) {
      throw InputError("option '--resume': '" + state_path + "' was written by another job "
                       "(other methods, models, runs, fills or seed); run without --resume to "
                       "start afresh");
    }
    for (int number = 3; std::getline(in, line); ++number) {
      const std::size_t space = line.find(' ');
      DockingEpisodeRecord record;
      char* end = nullptr;
      const long index = space == std::string::npos ? -1 : std::strtol(line.c_str(), &end, 10);
      if (space == std::string::npos || end != line.c_str() + space || index < 0 || index >= total ||
          have[index] || !ParseDockingEpisodeRecord(line.substr(space + 1), &record)) {
        throw InputError(fmt::format("option '--resume': '{}' line {} is corrupt; run without "
                                     "--resume to start afresh", state_path, number));
      }
      records[index] = record;
      have[index] = 1;
      ++resumed;
    }
  }
  // The output folder must be writable before the first episode.
  CreateDirectories(options.out_dir);
  {
    const std::string probe = options.out_dir + "/.write_test";
    WriteFileAtomically(probe, "");
    fs::remove(probe);
  }
  // The state file, rewritten atomically (at most every 5 s and at the end): every episode
  // flown so far, exactly.
  auto save_state = [&]() {
    std::string text = std::string(kStateFormat) + "\njob " + job + "\n";
    for (int index = 0; index < total; ++index) {
      if (have[index]) text += std::to_string(index) + " " + SerializeDockingEpisodeRecord(records[index]) + "\n";
    }
    WriteFileAtomically(state_path, text);
  };

  // Work items in table order (method-major, then fill, then seed); results by index, so the
  // files do not depend on the thread count.
  const int per_method = options.runs;
  std::vector<int> missing;
  for (int index = 0; index < total; ++index) {
    if (!have[index]) missing.push_back(index);
  }
  bool all_thread_safe = true;
  for (const DockingMethod& m : flown) all_thread_safe = all_thread_safe && m.thread_safe();
  const int threads = all_thread_safe ? std::max(1, std::min<int>(options.threads, missing.size())) : 1;
  if (!options.quiet) {
    std::fprintf(stderr, "eval: %zu methods x %d runs (%d per fill at %zu fills, seeds %llu-%llu) on %d thread%s\n",
                 methods.size(), options.runs, per_fill, fills.size(),
                 static_cast<unsigned long long>(options.seed),
                 static_cast<unsigned long long>(options.seed + per_fill - 1), threads,
                 threads == 1 ? "" : "s");
    if (options.resume) {
      std::fprintf(stderr, "eval: resuming: %d of %d episodes already flown\n", resumed, total);
    }
  }
  ProgressBar progress(static_cast<int>(missing.size()), options.quiet);
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  const auto wall_start = std::chrono::steady_clock::now();
  auto last_save = std::chrono::steady_clock::now();
  auto worker = [&]() {
    for (int k = next++; k < static_cast<int>(missing.size()); k = next++) {
      const int index = missing[k];
      const int m = index / per_method;
      const int f = (index % per_method) / per_fill;
      const std::uint64_t seed = options.seed + static_cast<std::uint64_t>(index % per_fill);
      DockingEpisodeRecord record = flown[m].Fly(fills[f], seed, nullptr);
      std::lock_guard<std::mutex> lock(progress_mutex);
      records[index] = record;
      have[index] = 1;
      progress.Done(++done);
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_save).count() >= 5.0) {
        save_state();
        last_save = now;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (std::thread& thread : pool) thread.join();
  const double wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  save_state();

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
  nlohmann::json timing;
  timing["wall_seconds"] = wall_seconds;
  timing["threads"] = threads;
  std::string breakdown =
      "| method | fill | success (95 % CI) | lateral misalignment (m) | attitude error (deg) | "
      "control effort (N s) | effort / MPC-only | slosh force RMS last 100 s (N) | failures |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t m = 0; m < methods.size(); ++m) {
    nlohmann::json entry;
    entry["source"] = flown[m].source();
    entry["all_fills"] = overall[m].ToJson(false);
    for (std::size_t f = 0; f < fills.size(); ++f) {
      const DockingAggregate& a = by_fill[m][f];
      nlohmann::json fill_entry = a.ToJson(false);
      fill_entry["fill"] = fills[f];
      entry["by_fill"].push_back(fill_entry);
      const double ratio = mpc_index >= 0 ? a.control_effort.mean / by_fill[mpc_index][f].control_effort.mean
                                          : std::nan("");
      breakdown += fmt::format(
          "| {} | {:.0f} % | {:.1f} % ({:.1f}-{:.1f}) | {} | {} | {} | {} | {} | {} |\n",
          methods[m]->label, 100.0 * fills[f], 100.0 * a.success_ratio(), 100.0 * a.success_low,
          100.0 * a.success_high, FormatMeanStd(a.lateral_misalignment, 4),
          FormatMeanStd(a.attitude_error_deg, 3), FormatMeanStd(a.control_effort, 1),
          std::isfinite(ratio) ? fmt::format("{:.2f}", ratio) : "-",
          FormatMeanStd(a.slosh_force_rms, 3), a.FailureText());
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
  table += "\n| closing speed at contact (m/s) |";
  for (std::size_t m = 0; m < methods.size(); ++m) table += " " + FormatMeanStd(overall[m].closing_speed, 4) + " |";
  table += "\n| time to dock (s) |";
  for (std::size_t m = 0; m < methods.size(); ++m) table += " " + FormatMeanStd(overall[m].time_to_dock, 0) + " |";
  table += "\n| slosh force RMS, last 100 s (N) |";
  for (std::size_t m = 0; m < methods.size(); ++m) table += " " + FormatMeanStd(overall[m].slosh_force_rms, 3) + " |";
  table += "\n| failures |";
  for (std::size_t m = 0; m < methods.size(); ++m) table += " " + overall[m].FailureText() + " |";
  table += "\n\nMeans +- sample std over the successful episodes; success = contact within every "
           "tolerance with no constraint violated (PHYSICS.md 5).\n\n## By fill level\n\n" + breakdown;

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

void RegisterEvalCommand(CLI::App* app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* command = app->add_subcommand(
      "eval", "Monte Carlo of the paper's Table V: every method on the same random docking "
              "episodes; writes episodes.csv, summary.json and table.md");
  command->add_option("--task", options->task, "task: docking")->capture_default_str();
  command->add_option("--methods", options->methods,
                      "comma-separated: mpc (MPC-only) and the shipped policies ppo, sac, ppo_mpc, "
                      "sac_mpc, residual_sac_mpc (models/docking/<method>/policy.pt)")
      ->capture_default_str();
  command->add_option("--runs", options->runs, "episodes per method, split evenly over the fills")
      ->capture_default_str();
  command->add_option("--fill", options->fills, "fill fractions in (0, 1), comma-separated")
      ->capture_default_str();
  command->add_option("--seed", options->seed,
                      "seed of the first episode at each fill; episode i uses seed + i")
      ->capture_default_str();
  command->add_option("--threads", options->threads, "worker threads (results do not depend on it)")
      ->capture_default_str();
  command->add_option("--models", options->models_dir,
                      "folder holding docking/<method>/policy.pt (default: the shipped models/, "
                      "found relative to the program)");
  command->add_option("--out", options->out_dir, "output folder")->capture_default_str();
  command->add_flag("--quiet", options->quiet, "no progress on stderr");
  command->add_flag("--resume", options->resume,
                    "continue an interrupted evaluation of the same job in --out: fly only the "
                    "episodes missing from its eval_state.txt");
  command->callback([options]() {
    std::printf("%s", RunEvaluation(*options).c_str());
    std::printf("wrote %s/{episodes.csv,summary.json,table.md,timing.json}\n",
                options->out_dir.c_str());
  });
}

}  // namespace sloshdock::cli
