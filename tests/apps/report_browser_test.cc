// The report of a small evaluation, opened in headless Chromium by
// tools/check_report_in_browser.py: every table renders, every figure loads and decodes, the
// console stays clean and a full-page screenshot is written; and the check fails on a page
// with a broken image.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>

#include "cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using sloshdock::testing::ReadFile;
using ::testing::HasSubstr;

// The number after "key": in the checker's JSON line (-1 if absent).
int JsonCount(const std::string& line, const std::string& key) {
  std::smatch match;
  if (!std::regex_search(line, match, std::regex("\"" + key + "\": ([0-9]+)"))) return -1;
  return std::stoi(match[1]);
}

class ReportInBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* program : {"/usr/bin/chromium", "/usr/bin/chromedriver"}) {
      if (!fs::exists(program)) {
        GTEST_SKIP() << program << " is missing: Debian's chromium and chromium-driver "
                     << "(scripts/setup installs them)";
      }
    }
    if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0) {
      GTEST_SKIP() << "Debian's python3-matplotlib is not installed (scripts/setup installs it)";
    }
    dir_ = sloshdock::testing::FreshTestFolder("sloshdock_report_browser_");
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  int Run(const std::string& arguments) { return sloshdock::testing::RunCli(dir_, arguments); }
  std::string Stderr() { return ReadFile(dir_ / "stderr"); }

  // Runs the checker on `page`, writing `screenshot`; returns its exit status (-1 if it did not
  // exit normally). Its stdout and stderr go to checker_stdout and checker_stderr.
  int Check(const fs::path& page, const fs::path& screenshot) {
    const std::string command = std::string("/usr/bin/python3 ") + SLOSHDOCK_SOURCE_DIR +
                                "/tools/check_report_in_browser.py " + page.string() + " " +
                                screenshot.string() + " > " + (dir_ / "checker_stdout").string() +
                                " 2> " + (dir_ / "checker_stderr").string();
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string CheckerOutput() {
    return ReadFile(dir_ / "checker_stdout") + ReadFile(dir_ / "checker_stderr");
  }

  fs::path dir_;
};

TEST_F(ReportInBrowser, TheReportRendersWithEveryFigureDecodedAndNoConsoleError) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  ASSERT_EQ(Run("eval --methods mpc,sac --runs 2 --fill 0.3,0.8 --quiet --out " +
                (dir_ / "eval").string()), 0) << Stderr();
  ASSERT_EQ(Run("report --in " + (dir_ / "eval").string()), 0) << Stderr();
  const fs::path screenshot = dir_ / "screenshot.png";
  ASSERT_EQ(Check(dir_ / "eval" / "report.html", screenshot), 0) << CheckerOutput();

  const std::string line = ReadFile(dir_ / "checker_stdout");
  EXPECT_GE(JsonCount(line, "tables"), 1) << line;
  EXPECT_EQ(JsonCount(line, "tables"), JsonCount(line, "tables_total")) << line;
  EXPECT_GE(JsonCount(line, "images"), 2) << line;
  EXPECT_EQ(JsonCount(line, "images_decoded"), JsonCount(line, "images")) << line;
  EXPECT_THAT(line, HasSubstr("\"console_errors\": []"));
  ASSERT_TRUE(fs::exists(screenshot));
  EXPECT_GT(fs::file_size(screenshot), 10000u);
  EXPECT_EQ(ReadFile(screenshot).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST_F(ReportInBrowser, APageWithABrokenImageFailsTheCheck) {
  const fs::path page = dir_ / "broken.html";
  std::ofstream(page) << "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
                         "<title>broken</title></head><body>"
                         "<table><tr><th>metric</th><td>1</td></tr></table>"
                         "<img alt=\"broken figure\" src=\"data:image/png;base64,AAAA\">"
                         "</body></html>\n";
  EXPECT_EQ(Check(page, dir_ / "screenshot.png"), 1) << CheckerOutput();
  const std::string error = ReadFile(dir_ / "checker_stderr");
  EXPECT_THAT(error, HasSubstr("1 of 1 images did not load or decode: broken figure"));
  EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1);
  EXPECT_THAT(ReadFile(dir_ / "checker_stdout"), HasSubstr("\"images_decoded\": 0"));
}

}  // namespace
