// The Monte Carlo engine: a worker's exception reaches the caller with its episode's name
// (seed), what was flown before it is kept, and --resume flies only the rest; the records do not
// depend on the thread count.
#include "sloshdock/eval/monte_carlo.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <string>

#include "sloshdock/common/error.h"

namespace sloshdock::eval {
namespace {

MonteCarloJob Job(const std::string& out_dir, int threads) {
  MonteCarloJob job;
  job.label = "test";
  job.fingerprint = "monte carlo test job";
  job.total = 40;
  job.threads = threads;
  job.out_dir = out_dir;
  job.quiet = true;
  job.fly = [](int index) { return "record " + std::to_string(index * index); };
  job.describe = [](int index) { return "episode of seed " + std::to_string(5000 + index); };
  job.is_record = [](const std::string& line) { return line.rfind("record ", 0) == 0; };
  return job;
}

std::string TempFolder(const std::string& name) {
  const std::string folder = (std::filesystem::temp_directory_path() / ("sloshdock_" + name)).string();
  std::filesystem::remove_all(folder);
  return folder;
}

TEST(MonteCarlo, RecordsByIndexWhateverTheThreadCount) {
  const MonteCarloResult one = RunMonteCarlo(Job(TempFolder("mc_one"), 1));
  const MonteCarloResult two = RunMonteCarlo(Job(TempFolder("mc_two"), 2));
  const MonteCarloResult none = RunMonteCarlo(Job("", 2));  // no state file
  ASSERT_EQ(one.records.size(), 40u);
  EXPECT_EQ(one.records, two.records);
  EXPECT_EQ(one.records, none.records);
  EXPECT_EQ(one.records[7], "record 49");
}

TEST(MonteCarlo, AFailedEpisodeReachesTheCallerWithItsSeedAndResumeFliesTheRest) {
  const std::string folder = TempFolder("mc_fail");
  MonteCarloJob failing = Job(folder, 2);
  failing.fly = [](int index) -> std::string {
    if (index == 23) throw InputError("the policy file is corrupt");
    return "record " + std::to_string(index * index);
  };
  EXPECT_THAT([&] { RunMonteCarlo(failing); },
              ::testing::ThrowsMessage<InputError>("episode of seed 5023: the policy file is corrupt"));
  // The state file holds what was flown; a resumed run flies only the missing episodes.
  std::atomic<int> flown{0};
  MonteCarloJob resumed = Job(folder, 2);
  resumed.resume = true;
  resumed.fly = [&](int index) {
    ++flown;
    return "record " + std::to_string(index * index);
  };
  const MonteCarloResult result = RunMonteCarlo(resumed);
  EXPECT_GT(result.resumed, 0);
  EXPECT_EQ(result.resumed + flown.load(), 40);
  EXPECT_EQ(result.records, RunMonteCarlo(Job("", 1)).records);
}

}  // namespace
}  // namespace sloshdock::eval
