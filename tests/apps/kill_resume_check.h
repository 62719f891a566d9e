// The kill-and-resume check shared by kill_resume_test.cc (CI) and kill_resume_long_test.cc.
// Killed runs resume to the same bytes: `sloshdock eval`, `sloshdock train` (PPO and SAC) and
// `sloshdock cfd replay` are killed with SIGKILL at instants spread over their run, resumed
// (eval and train: with --resume once the run has written its state file or checkpoint, else
// run again as a user would; cfd replay: run again, which resumes its case) and must end with
// the files of an uninterrupted run of the same command, byte for byte.
//
// A chain is a fresh run killed once, its resume killed once more, and a last resume to the
// end: two kills per chain, so that the resume of a resumed run is tested too. The first
// instant of chain c of C lies in the c-th of C equal parts of the uninterrupted run's
// duration T, measured here (early: start-up and the first writes; mid-run: the checkpoint and
// state writes; late: the final evaluation and the result files); the second in the T - t1
// left. In every other chain the first kill is at a write instead: as the program's n-th
// rename(2) begins (traced with ptrace; its temporary file written, the file not yet put in
// place), n spread over the renames of an uninterrupted run as the instants are over T. The
// fractions come from a fixed seed; the instants scale with T, so that what is checked does not
// depend on the machine's speed. kill_resume_long_test.cc runs 10 chains (20 kills) per program
// (about 3.5 min for the four on 2 cores, label "long"); kill_resume_test.cc, in CI, 3 chains
// (6 kills) per program.
//
// Left out of the comparison, by name, because they hold wall-clock times or the history of
// the interruptions (every other file of the output folder must be there with the same bytes,
// and no other file, no *.tmp, may be left):
//   eval:  timing.json (wall times); eval_state.txt (each record carries its episode's wall and
//          solver times, for timing.json).
//   train: the columns steps_per_second and wall_seconds of progress.csv; the keys wall_seconds
//          and cpu_seconds of summary.json.
//   cfd replay: the keys wall_time_s, solver_wall_time_s and resumed_from of summary.json;
//          case/log.* (the OpenFOAM logs: dates, process ids, execution times) and
//          case/solver_wall_time_s.txt.
#pragma once

#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <thread>

#include "cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using sloshdock::testing::CliEnd;
using sloshdock::testing::FilesUnder;
using sloshdock::testing::ReadFile;
using sloshdock::testing::StartCli;
using sloshdock::testing::WaitCli;
using sloshdock::testing::Lines;
using sloshdock::testing::OpenFoamInstalled;
using sloshdock::testing::RowsWithoutColumns;
using sloshdock::testing::WithoutKeys;
using Clock = std::chrono::steady_clock;


// A CSV text without the named columns.
std::string WithoutColumns(const std::string& csv, const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& row : RowsWithoutColumns(csv, names)) out += row + "\n";
  return out;
}

// A program under test: its command (writing into `run`, relative to the working folder), how it
// is resumed, and what of its output is compared.
struct Program {
  std::string name;
  std::string arguments;
  // The arguments of the resume of a killed run in `out`.
  std::function<std::string(const fs::path& out)> resume;
  // Whether the resume adds --resume (else a rerun is the resume, as for cfd replay).
  bool resume_flag_used = true;
  // A relative path left out of the comparison.
  std::function<bool(const std::string& path)> excluded;
  // The comparable text of a file (timing columns or keys dropped).
  std::function<std::string(const std::string& path, const std::string& bytes)> comparable;
};

// Every file under `root` (relative path -> comparable bytes), the excluded ones with empty text
// (their presence is still compared).
std::map<std::string, std::string> Files(const fs::path& root, const Program& program) {
  std::map<std::string, std::string> files = FilesUnder(root);
  for (auto& [path, bytes] : files) bytes = program.excluded(path) ? "" : program.comparable(path, bytes);
  return files;
}

Program EvalProgram() {
  Program p;
  p.name = "eval";
  p.arguments = "eval --methods mpc,sac --runs 12 --fill 0.5 --seed 5000 --quiet --threads 1 --models " +
                std::string(SLOSHDOCK_SOURCE_DIR) + "/models --out run";
  p.resume = [arguments = p.arguments](const fs::path& out) {
    return fs::exists(out / "eval_state.txt") ? arguments + " --resume" : arguments;
  };
  p.excluded = [](const std::string& path) { return path == "timing.json" || path == "eval_state.txt"; };
  p.comparable = [](const std::string&, const std::string& bytes) { return bytes; };
  return p;
}

// Tiny Pendulum runs with a checkpoint at every iteration (PPO) or every 25 steps (SAC).
Program TrainProgram(const std::string& algorithm, const fs::path& dir) {
  const fs::path config = dir / (algorithm + ".yaml");
  std::ofstream yaml(config);
  if (algorithm == "ppo") {
    yaml << "total_steps: 7680\nnum_envs: 2\nnum_threads: 1\nrollout_steps: 64\nminibatch_size: 64\n"
            "update_epochs: 2\nactor_hidden: [16]\ncritic_hidden: [16]\nnormalize_observations: true\n"
            "normalize_rewards: true\ncheckpoint_every: 1\nvalidation_every: 1024\nvalidation_episodes: 1\n"
            "final_eval_episodes: 3\n";
  } else {
    yaml << "total_steps: 1200\nnum_envs: 1\nnum_threads: 1\nbatch_size: 32\nlearning_starts: 50\n"
            "actor_hidden: [16, 16]\ncritic_hidden: [16, 16]\nlog_every: 25\ncheckpoint_every: 25\n"
            "validation_every: 400\nvalidation_episodes: 1\nfinal_eval_episodes: 3\n";
  }
  Program p;
  p.name = algorithm;
  p.arguments = "train --task pendulum --algo " + algorithm + " --config " + config.string() + " --quiet --out run";
  p.resume = [arguments = p.arguments](const fs::path& out) {
    return fs::exists(out / "checkpoint.pt") ? arguments + " --resume" : arguments;
  };
  p.excluded = [](const std::string&) { return false; };
  p.comparable = [](const std::string& path, const std::string& bytes) {
    if (path == "progress.csv") return WithoutColumns(bytes, {"steps_per_second", "wall_seconds"});
    if (path == "summary.json") return WithoutKeys(bytes, {"wall_seconds", "cpu_seconds"});
    return bytes;
  };
  return p;
}

// The CI-sized interFoam case of cfd_command_test.cc: 6 s of constant acceleration on the
// coarse mesh, restart points every 2 s.
Program CfdReplayProgram(const fs::path& dir) {
  constexpr double kAcceleration = 0.5;  // [m/s^2], body +x
  const fs::path run = dir / "history";
  fs::create_directories(run);
  std::ofstream(run / "resolved_config.yaml") << "orbit:\n  model: inertial\ntank:\n  fill: 0.5\n";
  std::ofstream history(run / "history.csv");
  history << "time,x_rsw,y_rsw,z_rsw,vx_rsw,vy_rsw,vz_rsw,qx,qy,qz,q4,wx_body,wy_body,wz_body,fs_x,fs_y,fs_z,"
             "taus_x,taus_y,taus_z,pendulum_ux,pendulum_uy,pendulum_uz\n";
  for (int k = 0; k <= 6; ++k) {
    history << k << "," << 0.5 * kAcceleration * k * k << ",0,0," << kAcceleration * k
            << ",0,0,0,0,0,1,0,0,0,0,0,0,0,0,0,-1,0,0\n";
  }
  Program p;
  p.name = "cfd replay";
  p.arguments = "cfd replay --run " + run.string() + " --out run --checkpoint-interval 2 --no-figures --quiet";
  p.resume = [arguments = p.arguments](const fs::path&) { return arguments; };
  p.resume_flag_used = false;
  p.excluded = [](const std::string& path) {
    return path.rfind("case/log.", 0) == 0 || path == "case/solver_wall_time_s.txt";
  };
  p.comparable = [](const std::string& path, const std::string& bytes) {
    if (path == "summary.json") return WithoutKeys(bytes, {"wall_time_s", "solver_wall_time_s", "resumed_from"});
    return bytes;
  };
  return p;
}

class KillResume : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = sloshdock::testing::FreshTestFolder("sloshdock_kill_"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // Runs `arguments` in `folder`, killing it with SIGKILL after `seconds` (none: to its end).
  // Returns how it ended.
  static CliEnd RunAndKill(const fs::path& folder, const std::string& arguments, double seconds) {
    const pid_t pid = StartCli(folder, arguments);
    if (seconds >= 0.0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
      ::kill(pid, SIGKILL);
    }
    return WaitCli(pid);
  }

  // The kill-and-resume chains of `program` against its uninterrupted run.
  void Check(const Program& program, int chains) {
    const fs::path reference = dir_ / "reference";
    fs::create_directories(reference);
    // The uninterrupted run: its duration T and its files. Then once more, traced, for its
    // number of renames R (each puts a written file in place), over which the kills at a write
    // are spread; its files must be the same.
    const auto start = Clock::now();
    const CliEnd uninterrupted = RunAndKill(reference, program.arguments, -1.0);
    const double duration = std::chrono::duration<double>(Clock::now() - start).count();
    ASSERT_TRUE(uninterrupted.exited && uninterrupted.status == 0) << ReadFile(reference / "stderr");
    const fs::path counted = dir_ / "traced";
    fs::create_directories(counted);
    int renames = 0;
    bool traced = false;
    const CliEnd counting =
        sloshdock::testing::RunCliKilledAtRename(counted, program.arguments, 0, &renames, &traced);
    if (traced) {
      ASSERT_TRUE(counting.exited && counting.status == 0) << ReadFile(counted / "stderr");
      EXPECT_TRUE(Files(counted / "run", program) == Files(reference / "run", program)) << program.name;
    } else {
      std::printf("%s: ptrace is not permitted here: every first kill is at an instant\n", program.name.c_str());
    }
    const std::map<std::string, std::string> expected = Files(reference / "run", program);

    std::mt19937_64 random(20261224);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    int kills = 0, kills_at_rename = 0, mid_write = 0, resumes = 0, reruns = 0;
    std::map<std::string, int> written;  // files being written at a kill, by name
    for (int c = 0; c < chains; ++c) {
      const fs::path folder = dir_ / ("chain" + std::to_string(c));
      fs::create_directories(folder);
      const double first = (c + uniform(random)) / chains * duration;
      const double second = uniform(random) * (duration - first);
      // Every other chain's first kill is at a write instead: as its n-th rename begins, n spread
      // over the R renames as the instants are over T.
      const bool at_rename = traced && c % 2 == 1 && renames > 0;
      const int rename = 1 + static_cast<int>(first / duration * renames) % renames;
      std::string arguments = program.arguments;
      std::string history;
      for (int k = 0; k < 3; ++k) {
        CliEnd end;
        if (k == 0 && at_rename) {
          end = sloshdock::testing::RunCliKilledAtRename(folder, arguments, rename, nullptr, nullptr);
          history += "killed at its rename " + std::to_string(rename) + " of " + std::to_string(renames);
        } else {
          const double instant = k == 0 ? first : k == 1 ? second : -1.0;
          end = RunAndKill(folder, arguments, instant);
          if (k < 2) history += std::string(k == 1 ? ", then " : "") + "killed " + std::to_string(instant) + " s into it";
        }
        if (k == 2) {
          ASSERT_TRUE(end.exited && end.status == 0)
              << program.name << " chain " << c << ": the last resume failed: " << ReadFile(folder / "stderr");
          break;
        }
        if (end.signal == SIGKILL) {
          ++kills;
          kills_at_rename += k == 0 && at_rename;
          // A temporary left shows the file that was being written.
          bool writing = false;
          if (fs::exists(folder / "run")) {
            for (const auto& entry : fs::recursive_directory_iterator(folder / "run")) {
              if (entry.path().extension() != ".tmp") continue;
              writing = true;
              ++written[fs::relative(entry.path(), folder / "run").replace_extension().string()];
            }
          }
          mid_write += writing;
        } else {
          // Ended before the instant: it must have ended well.
          ASSERT_TRUE(end.exited && end.status == 0) << program.name << " chain " << c << ": "
                                                     << ReadFile(folder / "stderr");
          history += " (ended first)";
        }
        arguments = program.resume(folder / "run");
        ++(arguments == program.arguments && program.resume_flag_used ? reruns : resumes);
      }
      const std::map<std::string, std::string> found = Files(folder / "run", program);
      for (const auto& [path, text] : expected) {
        const auto it = found.find(path);
        if (it == found.end()) {
          ADD_FAILURE() << program.name << " chain " << c << " (" << history << ", of " << duration
                        << " s): '" << path << "' is missing";
        } else {
          EXPECT_TRUE(it->second == text) << program.name << " chain " << c << " (" << history << ", of "
                                          << duration << " s): '" << path
                                          << "' differs from the uninterrupted run's";
        }
      }
      for (const auto& [path, text] : found) {
        EXPECT_TRUE(expected.count(path)) << program.name << " chain " << c << " (" << history << "): '" << path
                                          << "' is left over (the uninterrupted run has none)";
      }
    }
    // What the chains did (ctest's --output-on-failure and the XML report show it).
    std::string files;
    for (const auto& [name, count] : written) files += " " + name + " x" + std::to_string(count);
    std::printf("%s: %d chains, %d kills landed (%d at a rename, %d left a *.tmp:%s), %d resumes, %d reruns "
                "(killed before its state existed); uninterrupted run %.2f s, %d renames\n",
                program.name.c_str(), chains, kills, kills_at_rename, mid_write, files.c_str(), resumes, reruns,
                duration, renames);
    RecordProperty("kills", kills);
    RecordProperty("kills_at_rename", kills_at_rename);
    RecordProperty("reruns", reruns);
    RecordProperty("kills_mid_write", mid_write);
    RecordProperty("resumes", resumes);
    // Chains whose kills all missed (runs that ended first) would test nothing.
    EXPECT_GT(kills, 0) << program.name;
  }

  fs::path dir_;
};

}  // namespace
