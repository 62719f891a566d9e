// The shipped controllers (models/docking/*, models/planar_lab/*) and the MPC-only controller
// re-fly the episodes recorded in results/shipped_episodes.csv by tools/make_results: 3 per
// docking method (seed 5000 at 10, 50 and 90 % fill) and 2 per planar method (seeds 6000 and
// 6001). tests/CMakeLists.txt runs this again under other OpenBLAS kernels and with glibc's
// AVX2/FMA variants hidden: the episodes must not depend on the processor. Each must end with the
// recorded outcome and every metric within 1e-6 relative (timing columns excepted), and every
// shipped model (a finished run: summary.json beside policy.pt) must have its recorded episodes.
// A docking row recorded before the columns that episodes.csv appends last (kAppendedDockingColumns)
// holds all the others, and those are compared. Without the RL layer only the MPC-only docking
// episodes are flown (the policies and `stabilize` need it).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using sloshdock::testing::ReadFile;

const fs::path kSource = SLOSHDOCK_SOURCE_DIR;

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

struct RecordedEpisode {
  std::string kind;   // docking | planar
  std::string model;  // method folder name
  std::string fill;   // docking only
  std::string seed;
  std::string row;    // the episodes.csv row of the results run
};

std::vector<RecordedEpisode> ReadRecorded() {
  std::vector<RecordedEpisode> out;
  const std::vector<std::string> lines = Lines(ReadFile(kSource / "results/shipped_episodes.csv"));
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const size_t quote = line.find('"');
    const size_t last = line.rfind('"');
    if (quote == std::string::npos || last <= quote) {
      ADD_FAILURE() << "bad line in results/shipped_episodes.csv: " << line;
      continue;
    }
    const std::vector<std::string> head = SplitCsv(line.substr(0, quote));
    if (head.size() < 4) {
      ADD_FAILURE() << "bad line in results/shipped_episodes.csv: " << line;
      continue;
    }
    out.push_back({head[0], head[1], head[2], head[3], line.substr(quote + 1, last - quote - 1)});
  }
  return out;
}

// The last columns of dock's episodes.csv, added after the shipped episodes were recorded
// (docking_episode_csv.h): a recorded row may end before them.
const std::vector<std::string> kAppendedDockingColumns = {
    "outcome_class", "fault_detected_s", "isolated_thruster", "isolation_mode", "isolated_s", "passive_safe_share",
    "fault_thruster", "fault_mode", "fault_onset_s", "fault_first_firing_s"};

// Columns that measure the machine, not the episode.
bool IsTimingColumn(const std::string& name) {
  return name == "wall_time_s" || name == "mean_qp_ms" || name.find("_ms") != std::string::npos;
}

void ExpectSameEpisode(const std::string& header, const std::string& recorded, const std::string& flown,
                       const std::string& what) {
  const std::vector<std::string> names = SplitCsv(header);
  const std::vector<std::string> want = SplitCsv(recorded);
  const std::vector<std::string> got = SplitCsv(flown);
  ASSERT_EQ(got.size(), names.size()) << what;
  if (want.size() != names.size()) {
    // A row recorded before the appended columns: the header's others, in order.
    const size_t recorded_columns = names.size() - kAppendedDockingColumns.size();
    ASSERT_EQ(want.size(), recorded_columns) << what << ": recorded row does not match the header";
    ASSERT_EQ(std::vector<std::string>(names.begin() + recorded_columns, names.end()), kAppendedDockingColumns)
        << what << ": the header does not end with the appended columns";
  }
  for (size_t c = 0; c < want.size(); ++c) {
    if (IsTimingColumn(names[c])) continue;
    char* end_want = nullptr;
    char* end_got = nullptr;
    const double a = std::strtod(want[c].c_str(), &end_want);
    const double b = std::strtod(got[c].c_str(), &end_got);
    const bool numeric = !want[c].empty() && *end_want == '\0' && !got[c].empty() && *end_got == '\0';
    if (!numeric || std::isnan(a) || std::isnan(b)) {
      EXPECT_EQ(got[c], want[c]) << what << ", column " << names[c];
      continue;
    }
    // 1e-6 relative; solver residues of order 1e-13 (max_slack) get an absolute 1e-12.
    EXPECT_NEAR(b, a, std::max(1e-6 * std::fabs(a), 1e-12)) << what << ", column " << names[c];
  }
}

class ShippedModels : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = sloshdock::testing::FreshTestFolder("sloshdock_shipped_"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ShippedModels, EveryShippedModelHasItsRecordedEpisodes) {
  std::map<std::string, int> count;
  for (const RecordedEpisode& e : ReadRecorded()) ++count[e.kind + "/" + e.model];
  int models = 0;
  for (const auto& [group, kind, expected] :
       {std::tuple<std::string, std::string, int>{"docking", "docking", 3}, {"planar_lab", "planar", 2}}) {
    if (!fs::exists(kSource / "models" / group)) continue;
    for (const fs::directory_entry& entry : fs::directory_iterator(kSource / "models" / group)) {
      // A finished run has its summary.json (an unfinished one only checkpoints).
      if (!fs::exists(entry.path() / "summary.json")) continue;
      ++models;
      EXPECT_EQ(count[kind + "/" + entry.path().filename().string()], expected)
          << entry.path() << ": re-run tools/make_results";
    }
  }
  EXPECT_GT(models, 0) << "no shipped models under models/docking or models/planar_lab";
  // The MPC-only controller's episodes are recorded too (same seeds).
  EXPECT_EQ(count["docking/mpc"], 3) << "re-run tools/make_results docking";
  EXPECT_EQ(count["planar/mpc"], 2) << "re-run tools/make_results planar";
}

TEST_F(ShippedModels, RecordedEpisodesAreReproduced) {
  const std::vector<RecordedEpisode> recorded = ReadRecorded();
  ASSERT_FALSE(recorded.empty());
  int k = 0;
  for (const RecordedEpisode& e : recorded) {
    const std::string what = e.kind + "/" + e.model + " seed " + e.seed + (e.fill.empty() ? "" : " fill " + e.fill);
    SCOPED_TRACE(what);
    const fs::path out = dir_ / ("run" + std::to_string(k++));
    std::string arguments;
    // Model "mpc" is the MPC-only controller (no policy file).
    const bool mpc = e.model == "mpc";
#if !defined(SLOSHDOCK_TEST_HAVE_RL)
    if (!mpc || e.kind != "docking") continue;
#endif
    if (e.kind == "docking") {
      arguments = "dock " +
                  (mpc ? "--controller mpc --config " + (kSource / "configs/mpc_docking.yaml").string()
                       : "--controller policy --policy " + (kSource / "models/docking" / e.model / "policy.pt").string()) +
                  " --fill " + e.fill + " --seed " + e.seed + " --episodes 1 --threads 1 --out " + out.string();
    } else {
      arguments = "stabilize " +
                  (mpc ? std::string("--controller mpc")
                       : "--controller policy --policy " + (kSource / "models/planar_lab" / e.model / "policy.pt").string()) +
                  " --seed " + e.seed + " --episodes 1 --threads 1 --out " + out.string();
    }
    ASSERT_EQ(sloshdock::testing::RunCli(dir_, arguments), 0) << ReadFile(dir_ / "stderr");
    const std::vector<std::string> lines = Lines(ReadFile(out / "episodes.csv"));
    ASSERT_EQ(lines.size(), 2u);
    ExpectSameEpisode(lines[0], e.row, lines[1], what);
  }
}

}  // namespace
