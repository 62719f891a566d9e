// A full disk during a run: `sloshdock eval`, `sloshdock train` and `sloshdock cfd replay` run
// under a file size limit (setrlimit RLIMIT_FSIZE in the child, as `ulimit -f`; a write past it
// fails with EFBIG as on a full disk, since the program ignores SIGXFSZ) that a checkpoint, state
// or result write hits. Each must exit with status 2 and one line "sloshdock: error: ..." naming
// the file, and leave the folder it wrote into intact: every file there is the one it held
// before the run (a run of another seed) or a complete file of the new run (the bytes an
// unlimited run of it writes), never a truncated one, and no *.tmp is left. "Complete" for the
// training log progress.csv, rewritten whole after every row, is its header and the first rows
// of the new run's (timing columns aside): the rows logged before the failure. Run again
// without the limit, each then finishes with the files of an unlimited run.
//
// The limits are not typed in: each is a measured size of an unlimited run's files, chosen so
// that every earlier write fits and the targeted one does not.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using sloshdock::testing::CliEnd;
using sloshdock::testing::FilesUnder;
using sloshdock::testing::ReadFile;
using sloshdock::testing::RunCliWithFileSizeLimit;
using sloshdock::testing::StartCli;
using sloshdock::testing::WaitCli;
using sloshdock::testing::Lines;
using sloshdock::testing::OpenFoamInstalled;
using sloshdock::testing::RowsWithoutColumns;
using sloshdock::testing::WithoutKeys;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// Whether `found` is a whole eval state file of the job whose complete state file is
// `complete`: its two header lines, then whole records, each with as many fields as the
// complete file's record of that index (the records' timings differ from run to run).
bool WholeStateFile(const std::string& found, const std::string& complete) {
  const std::vector<std::string> lines = Lines(found), all = Lines(complete);
  if (found.empty() || found.back() != '\n' || lines.size() < 2 || lines[0] != all[0] || lines[1] != all[1]) {
    return false;
  }
  auto fields = [](const std::string& line) { return std::count(line.begin(), line.end(), ' '); };
  for (std::size_t i = 2; i < lines.size(); ++i) {
    const std::string index = lines[i].substr(0, lines[i].find(' ') + 1);
    const auto same = std::find_if(all.begin() + 2, all.end(),
                                   [&](const std::string& line) { return line.rfind(index, 0) == 0; });
    if (index.size() < 2 || same == all.end() || fields(*same) != fields(lines[i])) return false;
  }
  return true;
}

// What of a program's output legitimately differs between two runs of one command.
struct Volatile {
  std::vector<std::string> files;        // left out (wall times: timing.json, logs)
  std::vector<std::string> json_keys;    // of summary.json
  std::vector<std::string> csv_columns;  // of progress.csv
};

class DiskFull : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = sloshdock::testing::FreshTestFolder("sloshdock_full_"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // Runs `arguments` (writing into `run`) in a new folder `name` to its end without a limit.
  fs::path RunToEnd(const std::string& name, const std::string& arguments) {
    const fs::path folder = dir_ / name;
    fs::create_directories(folder);
    const CliEnd end = WaitCli(StartCli(folder, arguments));
    EXPECT_TRUE(end.exited && end.status == 0) << arguments << ": " << ReadFile(folder / "stderr");
    return folder;
  }

  // Whether `found`, a file the limited run left at `path`, is what a run may leave there: the
  // file as it was before, or the new run's complete file (`expected`, from an unlimited run).
  static bool Intact(const std::string& path, const std::string& found, const std::string* before,
                     const std::string* expected, const Volatile& v) {
    if (before != nullptr && found == *before) return true;
    if (expected == nullptr) return false;
    const std::string name = fs::path(path).filename().string();
    if (name == "eval_state.txt") return WholeStateFile(found, *expected);
    if (std::find(v.files.begin(), v.files.end(), path) != v.files.end()) return true;
    if (name == "summary.json") return WithoutKeys(found, v.json_keys) == WithoutKeys(*expected, v.json_keys);
    if (name == "progress.csv") {
      // The header and the first rows of the new run's log.
      const std::vector<std::string> rows = RowsWithoutColumns(found, v.csv_columns);
      const std::vector<std::string> all = RowsWithoutColumns(*expected, v.csv_columns);
      return !rows.empty() && rows.size() <= all.size() && std::equal(rows.begin(), rows.end(), all.begin()) &&
             found.back() == '\n';
    }
    return found == *expected;
  }

  // The new run `arguments` over the finished run `before_arguments` in one folder, under the
  // file size limit `limit` [bytes]: exit status 2, one error line naming `failing_file` (the
  // output folder's relative path; `written_once`: a file the run writes once, not a log), the
  // folder intact (Intact; `dropped`: files the program removes by design before it writes),
  // then, run again without the limit, the reference's files. `allowed`: files the limited run
  // may leave (solver work files the next run drops).
  void Check(const std::string& name, const std::string& before_arguments, const std::string& arguments,
             const fs::path& reference, long long limit, const std::string& failing_file, bool written_once,
             const Volatile& v, const std::vector<std::string>& dropped = {},
             const std::function<bool(const std::string&)>& allowed = nullptr) {
    SCOPED_TRACE(name + " (file size limit " + std::to_string(limit) + " bytes)");
    const fs::path folder = RunToEnd(name, before_arguments);
    const std::map<std::string, std::string> before = FilesUnder(folder / "run");
    const std::map<std::string, std::string> expected = FilesUnder(reference / "run");

    const CliEnd end = RunCliWithFileSizeLimit(folder, arguments, limit);
    const std::string error = ReadFile(folder / "stderr");
    EXPECT_TRUE(end.exited) << "killed by signal " << end.signal << ": " << error;
    EXPECT_EQ(end.status, 2) << error;
    EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << error;
    EXPECT_THAT(error, StartsWith("sloshdock: error: "));
    EXPECT_THAT(error, HasSubstr("run/" + failing_file));

    const std::map<std::string, std::string> after = FilesUnder(folder / "run");
    for (const auto& [path, found] : after) {
      EXPECT_NE(fs::path(path).extension(), ".tmp") << path << " is left over";
      if (allowed && allowed(path)) continue;
      const auto b = before.find(path);
      const auto e = expected.find(path);
      EXPECT_TRUE(Intact(path, found, b == before.end() ? nullptr : &b->second,
                         e == expected.end() ? nullptr : &e->second, v))
          << path << " is neither the file of before the run nor the new run's complete one ("
          << found.size() << " bytes)";
    }
    for (const auto& [path, text] : before) {
      EXPECT_TRUE(after.count(path) || std::find(dropped.begin(), dropped.end(), path) != dropped.end())
          << path << " was removed";
    }
    // A file the run writes once holds, where the limit stopped it, what it held before (a log
    // or state file rewritten as the run goes holds the run's last whole version: Intact).
    if (written_once) {
      const auto b = before.find(failing_file);
      const auto a = after.find(failing_file);
      if (b == before.end()) {
        EXPECT_TRUE(a == after.end()) << failing_file << " did not exist before";
      } else {
        EXPECT_TRUE(a != after.end() && a->second == b->second) << failing_file << " is not the file of before";
      }
    }

    // Room again: the run finishes as an unlimited one.
    const CliEnd again = WaitCli(StartCli(folder, arguments));
    ASSERT_TRUE(again.exited && again.status == 0) << ReadFile(folder / "stderr");
    const std::map<std::string, std::string> final_files = FilesUnder(folder / "run");
    for (const auto& [path, text] : expected) {
      if (allowed && allowed(path)) continue;
      const auto f = final_files.find(path);
      EXPECT_TRUE(f != final_files.end() && Intact(path, f->second, nullptr, &text, v) &&
                  (fs::path(path).filename() != "progress.csv" ||
                   Lines(f->second).size() == Lines(text).size()))
          << path << " differs from an unlimited run's after the rerun";
    }
  }

  fs::path dir_;
};

// Each case's limit: the size of the largest file written before the targeted write (so that
// those fit), which must be below the targeted file's size (so that it does not).
long long SizeOf(const fs::path& file) { return static_cast<long long>(fs::file_size(file)); }

std::string Models() { return std::string(SLOSHDOCK_SOURCE_DIR) + "/models"; }

TEST_F(DiskFull, EvalKeepsItsStateAndResultFilesWhole) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  const std::string job = "eval --methods mpc,sac --runs 4 --fill 0.5 --quiet --threads 1 --models " + Models() +
                          " --out run --seed ";
  const std::string before = job + "5000", now = job + "6000";
  const fs::path reference = RunToEnd("reference", now);
  const Volatile v{{"timing.json", "eval_state.txt"}, {}, {}};
  const std::string state = ReadFile(reference / "run" / "eval_state.txt");
  const std::vector<std::string> state_lines = Lines(state);
  ASSERT_GE(state_lines.size(), 3u);
  // The first write: the state file as the run starts.
  Check("start", before, now, reference, 0, "eval_state.txt", false, v);
  // The state file after the first episode (the limit admits its two header lines).
  const long long header = static_cast<long long>(state_lines[0].size() + state_lines[1].size() + 2);
  Check("state", before, now, reference, header, "eval_state.txt", false, v);
  // The result files after every episode is flown: the first of them, the MPC's history, is a
  // byte too long; the state file (its size varies with the timings it holds) is far shorter.
  const long long history = SizeOf(reference / "run" / "histories" / "mpc.csv");
  ASSERT_LT(10 * SizeOf(reference / "run" / "eval_state.txt"), history);
  Check("results", before, now, reference, history - 1, "histories/mpc.csv", true, v);
}

// Tiny Pendulum runs; `checkpoint_every` iterations (PPO) or 25-step log rows (SAC) between
// checkpoints; `extra`: more config lines.
std::string TrainArguments(const fs::path& dir, const std::string& algorithm, int checkpoint_every,
                           const std::string& extra = "") {
  const fs::path config =
      dir / (algorithm + std::to_string(checkpoint_every) + (extra.empty() ? "" : "_extra") + ".yaml");
  std::ofstream yaml(config);
  yaml << extra;
  if (algorithm == "ppo") {
    yaml << "total_steps: 3840\nnum_envs: 2\nnum_threads: 1\nrollout_steps: 64\nminibatch_size: 64\n"
            "update_epochs: 2\nactor_hidden: [16]\ncritic_hidden: [16]\nnormalize_observations: true\n"
            "checkpoint_every: " << checkpoint_every << "\nfinal_eval_episodes: 2\n";
  } else {
    yaml << "total_steps: 600\nnum_envs: 1\nnum_threads: 1\nbatch_size: 32\nlearning_starts: 50\n"
            "actor_hidden: [16, 16]\ncritic_hidden: [16, 16]\nlog_every: 25\ncheckpoint_every: "
         << 25 * checkpoint_every << "\nfinal_eval_episodes: 2\n";
  }
  return "train --task pendulum --algo " + algorithm + " --config " + config.string() + " --quiet --out run --seed ";
}

TEST_F(DiskFull, TrainingKeepsItsCheckpointPolicyAndLogWhole) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  const Volatile v{{}, {"wall_seconds", "cpu_seconds"}, {"steps_per_second", "wall_seconds"}};
  for (const std::string algorithm : {"ppo", "sac"}) {
    const std::string job = TrainArguments(dir_, algorithm, 1);
    const fs::path reference = RunToEnd(algorithm + "_reference", job + "2");
    // The first write: resolved_config.yaml.
    Check(algorithm + "_start", job + "1", job + "2", reference, 0, "resolved_config.yaml", true, v);
    // The first checkpoint: resolved_config.yaml and the first log row fit, the checkpoint not.
    const long long config = SizeOf(reference / "run" / "resolved_config.yaml");
    ASSERT_LT(config, SizeOf(reference / "run" / "checkpoint.pt"));
    Check(algorithm + "_checkpoint", job + "1", job + "2", reference, config, "checkpoint.pt", true, v);
  }
  // The log: one checkpoint at the end, so that progress.csv outgrows the limit first.
  const std::string job = TrainArguments(dir_, "ppo", 1000);
  const fs::path reference = RunToEnd("log_reference", job + "2");
  const long long config = SizeOf(reference / "run" / "resolved_config.yaml");
  ASSERT_LT(config, SizeOf(reference / "run" / "progress.csv"));
  Check("ppo_log", job + "1", job + "2", reference, config, "progress.csv", false, v);
  // The policy file on its own: SAC exporting its best validation's policy at the first
  // validation, before any checkpoint.
  const std::string best =
      TrainArguments(dir_, "sac", 1000, "keep_best_validation: true\nvalidation_every: 25\nvalidation_episodes: 1\n");
  const fs::path best_reference = RunToEnd("policy_reference", best + "2");
  const long long best_config = SizeOf(best_reference / "run" / "resolved_config.yaml");
  ASSERT_LT(best_config, SizeOf(best_reference / "run" / "policy.pt"));
  Check("sac_policy", best + "1", best + "2", best_reference, best_config, "policy.pt", true, v);
}

// A really full disk (ENOSPC rather than the limit's EFBIG): a small tmpfs mounted in a private
// mount namespace (unshare -m; needs the privilege to mount, else skipped) holding the finished
// run of another seed, with about as many free pages as a checkpoint takes, so that the disk
// fills up at one of the first checkpoints. The files left are whole: the checkpoint is the
// one of before, or one of the new run that --resume carries on to the unlimited run's files.
TEST_F(DiskFull, TrainingOnAFullFilesystemKeepsItsCheckpoint) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  const fs::path probe = dir_ / "probe";
  fs::create_directories(probe);
  if (std::system(("unshare -m sh -c 'mount -t tmpfs -o size=64k tmpfs " + probe.string() + "' 2> /dev/null").c_str()) !=
      0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (unshare -m, mount): skipped";
  }
  const Volatile v{{}, {"wall_seconds", "cpu_seconds"}, {"steps_per_second", "wall_seconds"}};
  const std::string job = TrainArguments(dir_, "ppo", 1);
  const fs::path before_folder = RunToEnd("before", job + "1");
  const fs::path reference = RunToEnd("reference", job + "2");
  const std::map<std::string, std::string> before = FilesUnder(before_folder / "run");
  const std::map<std::string, std::string> expected = FilesUnder(reference / "run");
  // The before run's pages, and the checkpoint's less one free.
  const long long page = ::sysconf(_SC_PAGESIZE);
  auto pages = [&](long long bytes) { return (bytes + page - 1) / page; };
  long long used = 0;
  for (const auto& [path, text] : before) used += pages(static_cast<long long>(text.size()));
  const long long free = pages(SizeOf(reference / "run" / "checkpoint.pt")) - 1;
  const fs::path disk = dir_ / "disk", after = dir_ / "after" / "run";
  fs::create_directories(disk);
  fs::create_directories(after.parent_path());
  const std::string inside =
      "mount -t tmpfs -o size=" + std::to_string((used + free) * page) + " tmpfs " + disk.string() + " && cp -a " +
      (before_folder / "run").string() + " " + disk.string() + "/run && cd " + disk.string() + " && " +
      SLOSHDOCK_CLI_PATH + " " + job + "2 > /dev/null 2> " + (dir_ / "stderr").string() + "; echo $? > " +
      (dir_ / "status").string() + "; cp -a " + disk.string() + "/run " + after.string();
  ASSERT_EQ(std::system(("unshare -m sh -c '" + inside + "'").c_str()), 0);
  const std::string error = ReadFile(dir_ / "stderr");
  EXPECT_EQ(ReadFile(dir_ / "status"), "2\n") << error;
  EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << error;
  EXPECT_THAT(error, StartsWith("sloshdock: error: writing output file 'run/"));
  EXPECT_THAT(error, HasSubstr("failed: No space left on device"));
  const std::map<std::string, std::string> left = FilesUnder(after);
  for (const auto& [path, found] : left) {
    EXPECT_NE(fs::path(path).extension(), ".tmp") << path << " is left over";
    if (path == "checkpoint.pt" || path == "policy.pt") continue;  // below
    const auto b = before.find(path);
    const auto e = expected.find(path);
    EXPECT_TRUE(Intact(path, found, b == before.end() ? nullptr : &b->second,
                       e == expected.end() ? nullptr : &e->second, v))
        << path;
  }
  ASSERT_TRUE(left.count("checkpoint.pt") && left.count("policy.pt"));
  if (left.at("checkpoint.pt") == before.at("checkpoint.pt")) {
    EXPECT_EQ(left.at("policy.pt"), before.at("policy.pt"));
  } else {
    // A checkpoint of the new run: resumed with room, the run ends as the unlimited one.
    const CliEnd resumed = WaitCli(StartCli(after.parent_path(), job + "2 --resume"));
    ASSERT_TRUE(resumed.exited && resumed.status == 0) << ReadFile(after.parent_path() / "stderr");
    const std::map<std::string, std::string> final_files = FilesUnder(after);
    for (const auto& [path, text] : expected) {
      const auto f = final_files.find(path);
      EXPECT_TRUE(f != final_files.end() && Intact(path, f->second, nullptr, &text, v) &&
                  (path != "progress.csv" || Lines(f->second).size() == Lines(text).size()))
          << path << " differs from an unlimited run's after the resume";
    }
  }
}

// The CI-sized interFoam case of cfd_command_test.cc (6 s, coarse mesh, restart points every 2 s).
TEST_F(DiskFull, CfdReplayKeepsItsRestartPointsWhole) {
  if (!OpenFoamInstalled()) GTEST_SKIP() << "OpenFOAM is not installed (bash scripts/setup --with-cfd): skipped";
  const fs::path history = dir_ / "history";
  fs::create_directories(history);
  std::ofstream(history / "resolved_config.yaml") << "orbit:\n  model: inertial\ntank:\n  fill: 0.5\n";
  {
    std::ofstream csv(history / "history.csv");
    csv << "time,x_rsw,y_rsw,z_rsw,vx_rsw,vy_rsw,vz_rsw,qx,qy,qz,q4,wx_body,wy_body,wz_body,fs_x,fs_y,fs_z,"
           "taus_x,taus_y,taus_z,pendulum_ux,pendulum_uy,pendulum_uz\n";
    for (int k = 0; k <= 6; ++k) {
      csv << k << "," << 0.25 * k * k << ",0,0," << 0.5 * k << ",0,0,0,0,0,1,0,0,0,0,0,0,0,0,0,-1,0,0\n";
    }
  }
  const std::string job = "cfd replay --run " + history.string() + " --out run --checkpoint-interval 2 --no-figures --quiet";
  const fs::path reference = RunToEnd("reference", job);
  const Volatile v{{}, {"wall_time_s", "solver_wall_time_s", "resumed_from"}, {}};
  auto log_or_timing = [](const std::string& path) {
    return path.rfind("case/log.", 0) == 0 || path == "case/solver_wall_time_s.txt";
  };
  // The results of a finished replay, written again (they go first, by design): the largest,
  // the slice's samples, does not fit.
  const std::vector<std::string> results = {"comparison.csv", "summary.json", "snapshots/slice_alpha.csv",
                                            "snapshots/slice.json"};
  const long long comparison = SizeOf(reference / "run" / "comparison.csv");
  ASSERT_LT(comparison, SizeOf(reference / "run" / "snapshots" / "slice_alpha.csv"));
  Check("results", job, job, reference, comparison, "snapshots/slice_alpha.csv", false, v, results, log_or_timing);

  // The solver's restart point at 6 s of a replay resumed at 4 s: its fields do not fit. The
  // restart point at 4 s stays whole; the half-written time folder 6 is the solver's (no
  // sloshdock_complete in it), dropped by the next run.
  const fs::path partial = RunToEnd("solver", job);
  fs::remove_all(partial / "run" / "case" / "6");
  const std::map<std::string, std::string> before = FilesUnder(partial / "run");
  const long long field = SizeOf(reference / "run" / "case" / "4" / "U");
  const CliEnd end = RunCliWithFileSizeLimit(partial, job, field / 2);
  const std::string error = ReadFile(partial / "stderr");
  EXPECT_TRUE(end.exited && end.status == 2) << error;
  EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << error;
  EXPECT_THAT(error, StartsWith("sloshdock: error: the CFD solver failed (interFoam"));
  EXPECT_FALSE(fs::exists(partial / "run" / "case" / "6" / "sloshdock_complete"));
  // The restart point, the case's identity and what the solver's function objects appended
  // before the restart point (postProcessing/<object>/<start>/, starts 0 and 2 s: the failed run
  // appends into new files of start 4 s, which the next run drops) are as before.
  for (const auto& [path, text] : before) {
    if (path.rfind("case/4/", 0) == 0 || path == "case/sloshdock_replay.txt" ||
        path.find("/0/") != std::string::npos || path.find("/2/") != std::string::npos) {
      EXPECT_TRUE(fs::exists(partial / "run" / path) && ReadFile(partial / "run" / path) == text) << path;
    }
  }
  const CliEnd again = WaitCli(StartCli(partial, job));
  ASSERT_TRUE(again.exited && again.status == 0) << ReadFile(partial / "stderr");
  const std::map<std::string, std::string> expected = FilesUnder(reference / "run");
  const std::map<std::string, std::string> final_files = FilesUnder(partial / "run");
  for (const auto& [path, text] : expected) {
    if (log_or_timing(path)) continue;
    const auto f = final_files.find(path);
    EXPECT_TRUE(f != final_files.end() && Intact(path, f->second, nullptr, &text, v)) << path;
  }
}

}  // namespace
