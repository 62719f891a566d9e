// `sloshdock eval` run as a user would run it: every method on the same episodes, results that
// do not depend on the thread count, rows that `sloshdock dock` replays exactly by seed, and a
// one-line error with nothing written for bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using sloshdock::testing::ReadFile;
using ::testing::HasSubstr;

class EvalCommand : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = sloshdock::testing::FreshTestFolder("sloshdock_eval_"); }
  void TearDown() override { fs::remove_all(dir_); }

  int Run(const std::string& arguments) { return sloshdock::testing::RunCli(dir_, arguments); }
  std::string Stderr() { return ReadFile(dir_ / "stderr"); }
  std::string Models() { return std::string(SLOSHDOCK_SOURCE_DIR) + "/models"; }

  // Runs a small evaluation (MPC-only, the residual agent and standalone SAC, 2 episodes at
  // each of 2 fills) into `out`.
  int SmallEval(const std::string& out, int threads) {
    return Run("eval --methods mpc,residual_sac_mpc,sac --runs 4 --fill 0.3,0.8 --seed 5000 "
               "--quiet --threads " + std::to_string(threads) + " --models " + Models() +
               " --out " + (dir_ / out).string());
  }

  fs::path dir_;
};

std::vector<std::vector<std::string>> Rows(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream cells_in(line);
    std::string cell;
    while (std::getline(cells_in, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST_F(EvalCommand, EveryMethodFliesTheSameEpisodesAndThreadsDoNotChangeTheFiles) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  ASSERT_EQ(SmallEval("one", 1), 0) << Stderr();
  ASSERT_EQ(SmallEval("two", 2), 0) << Stderr();
  for (const char* file : {"episodes.csv", "summary.json", "table.md"}) {
    EXPECT_EQ(ReadFile(dir_ / "one" / file), ReadFile(dir_ / "two" / file)) << file;
  }
  EXPECT_TRUE(fs::exists(dir_ / "one" / "timing.json"));
  const auto rows = Rows(ReadFile(dir_ / "one" / "episodes.csv"));
  ASSERT_EQ(rows.size(), 1u + 3 * 4);
  EXPECT_EQ(rows[0][0], "method");
  std::map<std::string, std::set<std::pair<std::string, std::string>>> episodes;
  for (std::size_t i = 1; i < rows.size(); ++i) episodes[rows[i][0]].insert({rows[i][1], rows[i][2]});
  ASSERT_EQ(episodes.size(), 3u);
  const std::set<std::pair<std::string, std::string>> expected = {
      {"0.3", "5000"}, {"0.3", "5001"}, {"0.8", "5000"}, {"0.8", "5001"}};
  for (const auto& [method, set] : episodes) EXPECT_EQ(set, expected) << method;
  const std::string table = ReadFile(dir_ / "one" / "table.md");
  EXPECT_THAT(table, HasSubstr("| metric | MPC-only | residual SAC-MPC (ours) | SAC |"));
  EXPECT_THAT(table, HasSubstr("(paper 81 %)"));
  EXPECT_THAT(table, HasSubstr("## By fill level"));
}

// The result files do not depend on the processor's kernels: OpenBLAS forced to its oldest
// x86-64 kernels and glibc's libm denied its AVX2 and FMA variants give the same bytes as the
// default choice (docs/reproducibility.md). PPO is in the set because its
// libtorch forward was the one that moved.
TEST_F(EvalCommand, ResultFilesDoNotDependOnTheKernelsTheProcessorSelects) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  const std::string job = "eval --methods mpc,ppo,sac_mpc --runs 4 --fill 0.3,0.8 --seed 5000 --quiet --threads 2 "
                          "--models " + Models() + " --out ";
  ASSERT_EQ(Run(job + (dir_ / "default").string()), 0) << Stderr();
  ASSERT_EQ(sloshdock::testing::RunCli(dir_, job + (dir_ / "old_kernels").string(),
                                       "OPENBLAS_CORETYPE=Prescott GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA"),
            0)
      << Stderr();
  for (const char* file : {"episodes.csv", "summary.json", "table.md", "histories/index.json", "histories/mpc.csv",
                           "histories/ppo.csv", "histories/sac_mpc.csv"}) {
    const std::string reference = ReadFile(dir_ / "default" / file);
    EXPECT_FALSE(reference.empty()) << file;
    EXPECT_EQ(ReadFile(dir_ / "old_kernels" / file), reference) << file;
  }
}

TEST_F(EvalCommand, DockReplaysAnEvaluationRowBySeed) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  ASSERT_EQ(SmallEval("eval", 2), 0) << Stderr();
  const auto rows = Rows(ReadFile(dir_ / "eval" / "episodes.csv"));
  const std::vector<std::string>& header = rows[0];
  // Three rows: MPC-only, the residual agent and SAC, each replayed by `dock`.
  for (const std::size_t pick : {std::size_t{2}, std::size_t{7}, std::size_t{12}}) {
    const std::vector<std::string>& row = rows[pick];
    const std::string method = row[0];
    // By the method's name, as the row gives it (and the models folder of the evaluation).
    const std::string controller = "--method " + method + " --models " + Models();
    const fs::path out = dir_ / ("replay_" + std::to_string(pick));
    ASSERT_EQ(Run("dock " + controller + " --fill " + row[1] + " --seed " + row[2] + " --out " +
                  out.string()), 0) << Stderr();
    const auto replay = Rows(ReadFile(out / "episodes.csv"));
    ASSERT_EQ(replay.size(), 2u);
    // Every column of the evaluation row by name (dock has the timing columns besides).
    for (std::size_t c = 1; c < header.size(); ++c) {
      const auto at = std::find(replay[0].begin(), replay[0].end(), header[c]);
      ASSERT_NE(at, replay[0].end()) << header[c];
      EXPECT_EQ(replay[1][at - replay[0].begin()], row[c]) << method << " " << header[c];
    }
  }
}

TEST_F(EvalCommand, BadInputIsOneLineAndWritesNothing) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  const std::string out = (dir_ / "bad").string();
  struct Case {
    std::string arguments;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"--methods mpc,dqn", "unknown method 'dqn' for --task docking: allowed mpc, ppo, sac, ppo_mpc, sac_mpc, residual_sac_mpc"},
      {"--methods mpc --runs 0", "'--runs' = 0 is out of range"},
      {"--methods mpc --runs 7 --fill 0.1,0.5", "not a multiple of the 2 fill levels"},
      {"--methods mpc --fill 0.5,1.2", "'--fill' = 1.2 is out of range"},
      {"--methods mpc,sac --models " + dir_.string(), "model file '" + dir_.string() +
                                                           "/docking/sac/policy.pt' is missing"},
      {"--task rover", "'--task' = 'rover' is not allowed: allowed docking, planar_lab"},
      {"--task planar_lab --methods mpc,residual_sac_mpc",
       "unknown method 'residual_sac_mpc' for --task planar_lab: allowed mpc, ppo, sac, ppo_mpc, sac_mpc"},
      {"--task planar_lab --methods mpc --fill 0.5", "'--fill' does not apply to --task planar_lab"},
      {"--task planar_lab --methods mpc,ppo --models " + dir_.string(),
       "model file '" + dir_.string() + "/planar_lab/ppo/policy.pt' is missing"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(Run("eval " + c.arguments + " --out " + out), 2) << c.arguments;
    const std::string error = Stderr();
    EXPECT_THAT(error, HasSubstr(c.message)) << c.arguments;
    EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << error;
    EXPECT_FALSE(fs::exists(out)) << c.arguments;
  }
  // An output folder that cannot be written.
  std::ofstream(dir_ / "file") << "x";
  EXPECT_EQ(Run("eval --methods mpc --runs 1 --fill 0.5 --out " + (dir_ / "file" / "sub").string()), 2);
  EXPECT_THAT(Stderr(), HasSubstr("sloshdock: error:"));
}

TEST_F(EvalCommand, HistoriesHoldOneReplayedEpisodePerMethodWithTheThrusters) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  ASSERT_EQ(SmallEval("eval", 2), 0) << Stderr();
  const fs::path histories = dir_ / "eval" / "histories";
  const std::string index = ReadFile(histories / "index.json");
  for (const char* method : {"mpc", "residual_sac_mpc", "sac"}) {
    EXPECT_THAT(index, HasSubstr(std::string("\"file\": \"") + method + ".csv\"")) << method;
    const auto rows = Rows(ReadFile(histories / (std::string(method) + ".csv")));
    ASSERT_GT(rows.size(), 2u) << method;
    // Thruster on-times, then the pendulum direction (for `cfd replay`).
    const std::size_t first_thruster = std::find(rows[0].begin(), rows[0].end(), "thruster_1") - rows[0].begin();
    ASSERT_EQ(rows[0].size(), first_thruster + 15) << method;
    EXPECT_EQ(rows[0][first_thruster + 11], "thruster_12") << method;
    EXPECT_EQ(rows[0].back(), "pendulum_uz") << method;
    // One row per 1 s control step of the first seed at the fill nearest 50 % (here 30 %), as
    // long as its Monte Carlo row says the episode lasted.
    const auto episodes = Rows(ReadFile(dir_ / "eval" / "episodes.csv"));
    const std::vector<std::string>& header = episodes[0];
    const std::size_t steps = std::find(header.begin(), header.end(), "time_to_dock_s") - header.begin();
    for (std::size_t i = 1; i < episodes.size(); ++i) {
      if (episodes[i][0] == method && episodes[i][1] == "0.3" && episodes[i][2] == "5000") {
        EXPECT_EQ(rows.size() - 1, static_cast<std::size_t>(std::stod(episodes[i][steps]) + 0.5)) << method;
      }
    }
    for (std::size_t i = 1; i < rows.size(); ++i) {
      for (std::size_t c = first_thruster; c < first_thruster + 12; ++c) {
        const double on = std::stod(rows[i][c]);
        ASSERT_TRUE(on >= 0.0 && on <= 1.0 + 1e-12) << method << " row " << i << " " << rows[0][c];
      }
    }
  }
  EXPECT_THAT(ReadFile(dir_ / "eval" / "summary.json"), HasSubstr("\"keep_out_radius\""));
}

TEST_F(EvalCommand, PlanarLabMethodsFlyTheSameEpisodesAndThreadsDoNotChangeTheFiles) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  const std::string job = "eval --task planar_lab --methods mpc,sac_mpc --runs 4 --seed 6000 --quiet --models " +
                          Models();
  ASSERT_EQ(Run(job + " --threads 1 --out " + (dir_ / "one").string()), 0) << Stderr();
  ASSERT_EQ(Run(job + " --threads 2 --out " + (dir_ / "two").string()), 0) << Stderr();
  for (const char* file : {"episodes.csv", "summary.json", "table.md", "histories/index.json",
                           "histories/mpc.csv", "histories/sac_mpc.csv"}) {
    EXPECT_EQ(ReadFile(dir_ / "one" / file), ReadFile(dir_ / "two" / file)) << file;
  }
  const auto rows = Rows(ReadFile(dir_ / "one" / "episodes.csv"));
  ASSERT_EQ(rows.size(), 1u + 2 * 4);
  EXPECT_EQ(rows[0][1], "seed");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][1], std::to_string(6000 + (i - 1) % 4)) << i;
  }
  const std::string table = ReadFile(dir_ / "one" / "table.md");
  EXPECT_THAT(table, HasSubstr("| metric | MPC-only | SAC-MPC |"));
  EXPECT_THAT(table, HasSubstr("| re-stabilise after push 4 (s; recovered) |"));
  // The planar episodes are the ones `stabilize` flies for the same seeds.
  ASSERT_EQ(Run("stabilize --episodes 4 --seed 6000 --out " + (dir_ / "stabilize").string()), 0) << Stderr();
  const auto stabilize = Rows(ReadFile(dir_ / "stabilize" / "episodes.csv"));
  for (std::size_t i = 1; i <= 4; ++i) {
    for (std::size_t c = 0; c + 1 < stabilize[0].size(); ++c) {  // all but the wall time
      EXPECT_EQ(rows[i][c + 1], stabilize[i][c]) << stabilize[0][c];
    }
  }
  const auto history = Rows(ReadFile(dir_ / "one" / "histories" / "mpc.csv"));
  EXPECT_EQ(history[0].back(), "thruster_8");
  EXPECT_EQ(history.size(), 1u + 1000);  // 100 s at 0.1 s
}

#if defined(SLOSHDOCK_TEST_MPIRUN)
// `mpirun -np K sloshdock eval` writes the files of a single process, for K = 1 and 2.
TEST_F(EvalCommand, MpiRanksWriteTheFilesOfOneProcess) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  const std::string mpirun = std::string(SLOSHDOCK_TEST_MPIRUN) + " --oversubscribe" +
                             (::geteuid() == 0 ? " --allow-run-as-root" : "");
  for (const std::string task : {"docking", "planar_lab"}) {
    const std::string job = task == "docking"
                                ? "eval --methods mpc,residual_sac_mpc,sac --runs 4 --fill 0.3,0.8 --seed 5000"
                                : "eval --task planar_lab --methods mpc,sac_mpc --runs 5 --seed 6000";
    const std::string args = job + " --quiet --threads 1 --models " + Models() + " --out ";
    ASSERT_EQ(Run(args + (dir_ / (task + "_alone")).string()), 0) << Stderr();
    for (const int ranks : {1, 2}) {
      const fs::path out = dir_ / (task + "_np" + std::to_string(ranks));
      const std::string command = mpirun + " -np " + std::to_string(ranks) + " " + SLOSHDOCK_CLI_PATH + " " +
                                  args + out.string() + " > " + (dir_ / "stdout").string() + " 2> " +
                                  (dir_ / "stderr").string();
      ASSERT_EQ(std::system(command.c_str()), 0) << Stderr();
      for (const auto& entry : fs::recursive_directory_iterator(dir_ / (task + "_alone"))) {
        const fs::path relative = fs::relative(entry.path(), dir_ / (task + "_alone"));
        if (entry.is_directory() || relative == "timing.json" || relative == "eval_state.txt") continue;
        EXPECT_EQ(ReadFile(out / relative), ReadFile(entry.path())) << task << " -np " << ranks << " " << relative;
      }
      EXPECT_THAT(ReadFile(out / "timing.json"), HasSubstr("\"ranks\": " + std::to_string(ranks)));
    }
  }
}
#endif

TEST_F(EvalCommand, SloshTableReplacesTheVehiclesPendulumAndNamesItself) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  // A table whose slosh mass fraction (0.1) is far from the built-in one (0.58 at half fill).
  const fs::path table = dir_ / "light_slosh.csv";
  std::ofstream(table) << "fill_height,volume_fraction,freq_param,slosh_mass_fraction,pendulum_length_over_R\n"
                          "0.05,0.0072,1.034,0.10,0.967\n"
                          "0.50,0.5000,1.560,0.10,0.641\n"
                          "0.90,0.9720,4.322,0.10,0.231\n";
  const std::string job = "eval --methods mpc --runs 5 --fill 0.5 --seed 5000 --quiet";
  ASSERT_EQ(Run(job + " --out " + (dir_ / "built_in").string()), 0) << Stderr();
  ASSERT_EQ(Run(job + " --slosh-table " + table.string() + " --out " + (dir_ / "table").string()), 0)
      << Stderr();
  const std::string built_in = ReadFile(dir_ / "built_in" / "episodes.csv");
  const std::string with_table = ReadFile(dir_ / "table" / "episodes.csv");
  ASSERT_EQ(Rows(with_table).size(), 6u);
  EXPECT_NE(with_table, built_in);
  // Each run names its table: the given file, or the docking default.
  EXPECT_THAT(ReadFile(dir_ / "table" / "summary.json"),
              HasSubstr("\"slosh_table\": \"" + table.string() + "\""));
  EXPECT_THAT(ReadFile(dir_ / "built_in" / "summary.json"), HasSubstr("\"slosh_table\": \"builtin:cfd\""));
  // A resumed run cannot mix the two models.
  EXPECT_EQ(Run(job + " --slosh-table " + table.string() + " --out " + (dir_ / "built_in").string() +
                " --resume"), 2);
  EXPECT_THAT(Stderr(), HasSubstr("was written by another job"));
  // The planar lab has no tank: one line, exit status 2, nothing written.
  const fs::path planar = dir_ / "planar";
  EXPECT_EQ(Run("eval --task planar_lab --methods mpc --slosh-table " + table.string() + " --out " +
                planar.string()), 2);
  const std::string error = Stderr();
  EXPECT_THAT(error, HasSubstr("'--slosh-table' does not apply to --task planar_lab"));
  EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << error;
  EXPECT_FALSE(fs::exists(planar));
  // A bad table file is refused before anything is flown.
  EXPECT_EQ(Run(job + " --slosh-table " + (dir_ / "missing.csv").string() + " --out " +
                (dir_ / "bad").string()), 2);
  EXPECT_THAT(Stderr(), HasSubstr("option '--slosh-table'"));
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

TEST_F(EvalCommand, FaultsFlyTheTruthAreTheJobsIdentityAndAreRefusedFieldByField) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  // Every thruster at 80 % and a failed one: the MPC-only controller and a policy still fly the
  // episodes, on other efforts than the nominal truth's; `dock --faults` replays an eval row.
  const fs::path faults = dir_ / "weak.yaml";
  std::ofstream(faults) << "faults:\n  thrusters:\n    thrust_scale: 0.8\n"
                           "  navigation: {position_noise: 0.002, attitude_bias_deg: 0.02}\n";
  const std::string job = "eval --methods mpc,residual_sac_mpc --runs 2 --fill 0.5 --seed 5000 --quiet --models " + Models();
  ASSERT_EQ(Run(job + " --out " + (dir_ / "nominal").string()), 0) << Stderr();
  ASSERT_EQ(Run(job + " --faults " + faults.string() + " --out " + (dir_ / "faulty").string()), 0) << Stderr();
  const auto nominal = Rows(ReadFile(dir_ / "nominal" / "episodes.csv"));
  const auto faulty = Rows(ReadFile(dir_ / "faulty" / "episodes.csv"));
  ASSERT_EQ(nominal.size(), faulty.size());
  ASSERT_EQ(nominal[0], faulty[0]);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(nominal[0].begin(), nominal[0].end(), name) - nominal[0].begin());
  };
  for (std::size_t r = 1; r < nominal.size(); ++r) {
    EXPECT_NE(nominal[r][column("control_effort_N_s")], faulty[r][column("control_effort_N_s")]) << "row " << r;
  }
  EXPECT_THAT(ReadFile(dir_ / "faulty" / "summary.json"), HasSubstr("\"faults\": \"" + faults.string() + "\""));
  // The faults are part of the job: a resume with other faults is refused.
  EXPECT_EQ(Run(job + " --out " + (dir_ / "faulty").string() + " --resume"), 2);
  EXPECT_THAT(Stderr(), HasSubstr("was written by another job"));
  // dock re-flies the faulty MPC-only row of seed 5000.
  ASSERT_EQ(Run("dock --controller mpc --fill 0.5 --seed 5000 --faults " + faults.string() + " --out " +
                (dir_ / "dock").string()), 0) << Stderr();
  const auto dock = Rows(ReadFile(dir_ / "dock" / "episodes.csv"));
  ASSERT_GE(dock.size(), 2u);
  const std::size_t dock_effort = static_cast<std::size_t>(
      std::find(dock[0].begin(), dock[0].end(), "control_effort_N_s") - dock[0].begin());
  EXPECT_EQ(dock[1][dock_effort], faulty[1][column("control_effort_N_s")]);
  // A bad value names its field and the option; nothing is written.
  const fs::path bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "faults:\n  thrusters:\n    failed_off: [{thruster: 12, from: 0}]\n";
  EXPECT_EQ(Run(job + " --faults " + bad.string() + " --out " + (dir_ / "bad").string()), 2);
  const std::string error = Stderr();
  EXPECT_THAT(error, HasSubstr("option '--faults'"));
  EXPECT_THAT(error, HasSubstr("faults.thrusters.failed_off[0].thruster"));
  EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << error;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
  EXPECT_EQ(Run("eval --task planar_lab --methods mpc --faults " + faults.string() + " --out " +
                (dir_ / "planar").string()), 2);
  EXPECT_THAT(Stderr(), HasSubstr("'--faults' applies to --task docking only"));
}

TEST_F(EvalCommand, AnInterruptedEvaluationResumesWithOnlyTheMissingEpisodes) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  const std::string job = "eval --methods mpc,sac --runs 4 --fill 0.3,0.8 --seed 5000 --quiet --models " + Models();
  ASSERT_EQ(Run(job + " --out " + (dir_ / "full").string()), 0) << Stderr();
  // An interrupted run: its state file holds the first 3 of the 8 episodes.
  fs::create_directories(dir_ / "part");
  {
    std::istringstream in(ReadFile(dir_ / "full" / "eval_state.txt"));
    std::ofstream out(dir_ / "part" / "eval_state.txt");
    std::string line;
    for (int k = 0; k < 5 && std::getline(in, line); ++k) out << line << "\n";
  }
  ASSERT_EQ(Run(job + " --threads 1 --out " + (dir_ / "part").string() + " --resume"), 0) << Stderr();
  for (const char* file : {"episodes.csv", "summary.json", "table.md"}) {
    EXPECT_EQ(ReadFile(dir_ / "part" / file), ReadFile(dir_ / "full" / file)) << file;
  }
  // Another job, a corrupt state file and no state file are refused with one line.
  EXPECT_EQ(Run("eval --methods mpc,sac --runs 8 --fill 0.3,0.8 --seed 5000 --models " + Models() +
                " --out " + (dir_ / "part").string() + " --resume"), 2);
  EXPECT_THAT(Stderr(), HasSubstr("was written by another job"));
  std::string state = ReadFile(dir_ / "part" / "eval_state.txt");
  state.replace(state.rfind(' '), std::string::npos, " zz\n");
  std::ofstream(dir_ / "part" / "eval_state.txt") << state;
  EXPECT_EQ(Run(job + " --out " + (dir_ / "part").string() + " --resume"), 2);
  EXPECT_THAT(Stderr(), HasSubstr("line 10 is corrupt"));
  EXPECT_EQ(Run(job + " --out " + (dir_ / "none").string() + " --resume"), 2);
  EXPECT_THAT(Stderr(), HasSubstr("nothing to resume"));
  EXPECT_FALSE(fs::exists(dir_ / "none"));
}

// Found by fuzz/fuzz_eval_state (fuzz/regressions/fuzz_eval_state/): a state file's record whose
// counter (here the episode's step count) does not fit its integer was resumed with the counter
// wrapped or saturated; it is a corrupt line. And a seed above 2^63 (a valid --seed) is read back
// as written, not saturated.
TEST_F(EvalCommand, AResumedRecordMustHoldItsCountersAndSeedExactly) {
  const std::string job = "eval --methods mpc --runs 1 --fill 0.5 --quiet --models " + Models();
  const std::string big_seed = " --seed 18446744073709551000";
  ASSERT_EQ(Run(job + big_seed + " --out " + (dir_ / "full").string()), 0) << Stderr();
  const std::string state = ReadFile(dir_ / "full" / "eval_state.txt");
  // The complete state resumes to the same files.
  fs::create_directories(dir_ / "again");
  std::ofstream(dir_ / "again" / "eval_state.txt") << state;
  ASSERT_EQ(Run(job + big_seed + " --out " + (dir_ / "again").string() + " --resume"), 0) << Stderr();
  EXPECT_EQ(ReadFile(dir_ / "again" / "episodes.csv"), ReadFile(dir_ / "full" / "episodes.csv"));
  // Line 3 is "0 fill seed success outcome contact violated elapsed steps ...": steps is the 9th
  // item.
  for (const std::string steps : {"4294967296", "99999999999999999999"}) {
    std::istringstream in(state);
    std::string header, fingerprint, record;
    std::getline(in, header);
    std::getline(in, fingerprint);
    std::getline(in, record);
    std::istringstream items_in(record);
    std::vector<std::string> items;
    for (std::string item; items_in >> item;) items.push_back(item);
    ASSERT_GT(items.size(), 8u);
    items[8] = steps;
    std::string corrupt = header + "\n" + fingerprint + "\n";
    for (std::size_t i = 0; i < items.size(); ++i) corrupt += (i ? " " : "") + items[i];
    fs::create_directories(dir_ / "corrupt");
    std::ofstream(dir_ / "corrupt" / "eval_state.txt") << corrupt << "\n";
    EXPECT_EQ(Run(job + big_seed + " --out " + (dir_ / "corrupt").string() + " --resume"), 2) << steps;
    EXPECT_THAT(Stderr(), HasSubstr("line 3 is corrupt")) << steps;
  }
}

// The outcome classes, the passive-safe share and the fault report reach every output of a
// docking evaluation; a state file written before the records carried them (its lines end at the
// wall time, 33 fields after the index) is refused by --resume, naming the line, not resumed
// with made-up values.
TEST_F(EvalCommand, OutcomeClassesReachEveryOutputAndAnEarlierStateFileIsRefused) {
  const std::string job = "eval --methods mpc --runs 2 --fill 0.5 --seed 5000 --quiet --models " + Models();
  ASSERT_EQ(Run(job + " --out " + (dir_ / "full").string()), 0) << Stderr();
  const std::string episodes = ReadFile(dir_ / "full" / "episodes.csv");
  EXPECT_THAT(episodes.substr(0, episodes.find('\n')),
              HasSubstr(",max_slack,outcome_class,fault_detected_s,isolated_thruster,isolation_mode,"
                        "isolated_s,passive_safe_share,fault_thruster,fault_mode,fault_onset_s,fault_first_firing_s"));
  // MPC-only docks both from these starts; no fault flies, so none is detected.
  EXPECT_THAT(episodes, HasSubstr(",docked,nan,-1,none,nan,"));
  const std::string table = ReadFile(dir_ / "full" / "table.md");
  EXPECT_THAT(table, HasSubstr("| docked / safe abort / unsafe (%) | 100.0 / 0.0 / 0.0 |"));
  EXPECT_THAT(table, HasSubstr("| faults detected / isolated (episodes) | 0 / 0 |"));
  EXPECT_THAT(table, HasSubstr("| passive-safe share of the approach |"));
  EXPECT_THAT(ReadFile(dir_ / "full" / "summary.json"), HasSubstr("\"outcome_class_shares\""));

  const std::string state = ReadFile(dir_ / "full" / "eval_state.txt");
  std::istringstream in(state);
  std::string header, fingerprint, earlier;
  std::getline(in, header);
  std::getline(in, fingerprint);
  for (std::string line; std::getline(in, line);) {
    std::istringstream items_in(line);
    std::vector<std::string> items;
    for (std::string item; items_in >> item;) items.push_back(item);
    ASSERT_EQ(items.size(), 46u) << line;
    for (std::size_t i = 0; i < 34; ++i) earlier += (i ? " " : "") + items[i];
    earlier += "\n";
  }
  fs::create_directories(dir_ / "earlier");
  std::ofstream(dir_ / "earlier" / "eval_state.txt") << header << "\n" << fingerprint << "\n" << earlier;
  EXPECT_EQ(Run(job + " --out " + (dir_ / "earlier").string() + " --resume"), 2);
  EXPECT_THAT(Stderr(), HasSubstr("line 3 is corrupt or of an older record format"));
  EXPECT_FALSE(fs::exists(dir_ / "earlier" / "episodes.csv"));
}

// Found by review beside fuzz_eval_state's finding (planar evaluation exists only with the RL
// layer, which the fuzz build has not): a planar record with another push count than the task's
// passed the resume check, and its CSV row then read push times past the record's end.
TEST_F(EvalCommand, AResumedPlanarRecordMustHoldTheTasksPushes) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  const std::string job = "eval --task planar_lab --methods mpc --runs 1 --seed 6000 --quiet --models " + Models();
  ASSERT_EQ(Run(job + " --out " + (dir_ / "full").string()), 0) << Stderr();
  std::istringstream in(ReadFile(dir_ / "full" / "eval_state.txt"));
  std::string header, fingerprint, record;
  std::getline(in, header);
  std::getline(in, fingerprint);
  std::getline(in, record);
  // "0 seed success terminated pushes (push_time restabilise_time) x pushes ...": no pushes.
  std::istringstream items_in(record);
  std::vector<std::string> items;
  for (std::string item; items_in >> item;) items.push_back(item);
  ASSERT_EQ(items.size(), 5u + 8u + 7u);
  ASSERT_EQ(items[4], "4");
  items[4] = "0";
  items.erase(items.begin() + 5, items.begin() + 13);
  std::string corrupt = header + "\n" + fingerprint + "\n";
  for (std::size_t i = 0; i < items.size(); ++i) corrupt += (i ? " " : "") + items[i];
  fs::create_directories(dir_ / "corrupt");
  std::ofstream(dir_ / "corrupt" / "eval_state.txt") << corrupt << "\n";
  EXPECT_EQ(Run(job + " --out " + (dir_ / "corrupt").string() + " --resume"), 2);
  EXPECT_THAT(Stderr(), HasSubstr("line 3 is corrupt"));
}

}  // namespace
