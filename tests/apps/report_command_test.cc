// `sloshdock report` on a small evaluation: one self-contained HTML page with the tables and
// every figure inlined as a PNG that decodes, the SVG copies beside, and one-line errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using sloshdock::testing::ReadFile;
using ::testing::HasSubstr;

// Standard base64 decoding (no line breaks).
std::string DecodeBase64(const std::string& text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  int bits = 0;
  unsigned buffer = 0;  // only its low `bits` bits are pending; the bits shifted out are spent
  for (char c : text) {
    const int v = value(c);
    if (v < 0) break;
    buffer = (buffer << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((buffer >> bits) & 0xff);
    }
  }
  return out;
}

class ReportCommand : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = sloshdock::testing::FreshTestFolder("sloshdock_report_"); }
  void TearDown() override { fs::remove_all(dir_); }
  int Run(const std::string& arguments) { return sloshdock::testing::RunCli(dir_, arguments); }
  std::string Stderr() { return ReadFile(dir_ / "stderr"); }
  fs::path dir_;
};

TEST_F(ReportCommand, WritesOneHtmlPageWithTablesAndDecodableFigures) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "Debian's python3-matplotlib is not installed (scripts/setup installs it)";
  }
  ASSERT_EQ(Run("eval --methods mpc,sac --runs 2 --fill 0.3,0.8 --quiet --out " +
                (dir_ / "eval").string()), 0) << Stderr();
  ASSERT_EQ(Run("report --in " + (dir_ / "eval").string()), 0) << Stderr();
  const std::string page = ReadFile(dir_ / "eval" / "report.html");
  EXPECT_THAT(page, HasSubstr("<table>"));
  EXPECT_THAT(page, HasSubstr("<th>MPC-only</th>"));
  EXPECT_THAT(page, HasSubstr("git revision"));
  int images = 0;
  const std::string marker = "data:image/png;base64,";
  for (std::size_t at = page.find(marker); at != std::string::npos; at = page.find(marker, at + 1)) {
    const std::string png = DecodeBase64(page.substr(at + marker.size(), 64));
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    ++images;
  }
  // Success and effort by fill, training curves, the sample-efficiency pairs, trajectories, one
  // history per method, and the shipped liquid snapshots of the OpenFOAM replays
  // (results/cfd/snapshots, two).
  EXPECT_EQ(images, 8);
  EXPECT_THAT(page, HasSubstr("Liquid in the tank (OpenFOAM replay)"));
  for (const char* name : {"success_effort_vs_fill", "training_curves", "sample_efficiency", "trajectories", "history_mpc",
                           "history_sac"}) {
    EXPECT_GT(fs::file_size(dir_ / "eval" / "figures" / (std::string(name) + ".png")), 1000u);
    EXPECT_THAT(ReadFile(dir_ / "eval" / "figures" / (std::string(name) + ".svg")), HasSubstr("<svg"));
  }
}

TEST_F(ReportCommand, AFolderWithoutAnEvaluationIsOneLine) {
  EXPECT_EQ(Run("report --in " + (dir_ / "nothing").string()), 2);
  const std::string error = Stderr();
  EXPECT_THAT(error, HasSubstr("holds no summary.json"));
  EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1);
}

TEST_F(ReportCommand, TheMainJobPrintsTheTableAndTheReportPath) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "Debian's python3-matplotlib is not installed (scripts/setup installs it)";
  }
  ASSERT_EQ(Run("run --runs 5 --quiet --out " + (dir_ / "run").string()), 0) << Stderr();
  const std::string out = ReadFile(dir_ / "stdout");
  EXPECT_THAT(out, HasSubstr("| metric | MPC-only | PPO | SAC | PPO-MPC | SAC-MPC | residual SAC-MPC (ours) |"));
  EXPECT_THAT(out, HasSubstr("report: " + (dir_ / "run" / "report.html").string()));
  EXPECT_TRUE(fs::exists(dir_ / "run" / "report.html"));
}

}  // namespace
