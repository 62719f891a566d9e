// Issue 8 acceptance 2, full size (label "long", `scripts/test --long`): 100 episodes per fill
// level 10/30/50/70/90 % (seeds 1000-1099); the MPC-only controller flying to contact must dock
// (contact within every tolerance, PHYSICS.md 5) in at least 99 % of the episodes at every fill
// with no constraint violation. The same table is produced by
// `sloshdock dock --controller mpc --fill 0.1,0.3,0.5,0.7,0.9 --episodes 100 --seed 1000`.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "mpc_test_support.h"

namespace sloshdock::mpc {
namespace {

TEST(MpcDockingControllerLong, DocksInNinetyNinePercentOfHundredEpisodesPerFill) {
  const dynamics::DockingScenarioSpec scenario;
  for (double fill : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    dynamics::TankerSpec spec;
    spec.slosh.fill = fill;
    const dynamics::TankerModel model = dynamics::BuildTankerModel(spec);
    constexpr int kEpisodes = 100;
    std::vector<dynamics::DockingEpisodeResult> results(kEpisodes);
    std::atomic<int> next{0};
    auto worker = [&]() {
      for (int i = next++; i < kEpisodes; i = next++) {
        results[i] = testing::RunSeededMpcEpisode(model, scenario, 1000 + i).result;
      }
    };
    std::thread a(worker), b(worker);
    a.join();
    b.join();
    int successes = 0, violations = 0;
    for (const auto& r : results) {
      successes += r.success ? 1 : 0;
      violations += r.metrics.violated ? 1 : 0;
    }
    EXPECT_GE(successes, 99) << "fill " << fill;
    EXPECT_EQ(violations, 0) << "fill " << fill;
    RecordProperty("fill_" + std::to_string(static_cast<int>(100 * fill)) + "_successes",
                   std::to_string(successes));
  }
}

}  // namespace
}  // namespace sloshdock::mpc
