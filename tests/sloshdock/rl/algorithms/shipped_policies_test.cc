// The trained policies shipped in models/pendulum/ (the runs of configs/rl/*_pendulum*.yaml) load
// with the current code and still swing the pendulum up: their deterministic return over 20 fresh
// episodes stays in the band of the 100-episode evaluation recorded in their summary.json.
#include <gtest/gtest.h>

#include <filesystem>

#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/tasks/pendulum_task.h"

namespace sloshdock::rl {
namespace {

namespace fs = std::filesystem;

TEST(ShippedPendulumPolicies, LoadAndSwingUp) {
  const fs::path models = fs::path(SLOSHDOCK_SOURCE_DIR) / "models" / "pendulum";
  int count = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(models)) {
    const fs::path policy_path = entry.path() / "policy.pt";
    if (!entry.is_directory() || !fs::exists(policy_path)) continue;
    ++count;
    SCOPED_TRACE(policy_path.string());
    const Policy policy = Policy::Load(policy_path.string());
    EXPECT_EQ(policy.task_name(), "pendulum");
    const EvaluationResult result = EvaluatePolicy(policy, tasks::PendulumTask(), 20, 777);
    // Untrained policies score about -1200; the shipped ones about -140 to -180 over 100
    // episodes, with a per-episode spread of about 100, so a 20-episode mean below -300 means
    // the file or the actor code changed meaning.
    EXPECT_GT(result.mean, -300.0);
  }
  EXPECT_EQ(count, 9);
}

}  // namespace
}  // namespace sloshdock::rl
