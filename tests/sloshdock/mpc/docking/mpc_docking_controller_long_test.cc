// The MPC-only controller at full size (label "long", `scripts/test --long`): 100 episodes per fill
// level 10/30/50/70/90 % (seeds 1000-1099) with the default planner, the fuel-optimal guidance
// (mpc.input_cost l1). At every fill it must dock (capture envelope) and dock precisely (precision
// envelope, docs/physics.md 5) in at least 99 % of the episodes with no constraint violated, spend
// on average at most 1.5 times the mean fuel floor of its episodes (docs/physics.md 5a), and take
// on average at most 1.25 times the quadratic planner's time to dock on the same episodes. With the
// nonlinear two-body truth model it must still dock in at least 99 % of the episodes. The tables of
// these figures are made by `tools/make_mpc_fuel` (results/mpc_fuel.md).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "mpc_test_support.h"
#include "sloshdock/mpc/docking/fuel_floor.h"

namespace sloshdock::mpc {
namespace {

constexpr int kEpisodes = 100;

std::vector<testing::SeededEpisode> FlyFill(const dynamics::TankerSpec& tanker,
                                            const dynamics::DockingScenarioSpec& scenario,
                                            const MpcSpec& mpc) {
  const dynamics::TankerModel model = dynamics::BuildTankerModel(tanker);
  std::vector<testing::SeededEpisode> episodes(kEpisodes);
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int i = next++; i < kEpisodes; i = next++) {
      episodes[i] = testing::RunSeededMpcEpisode(model, scenario, 1000 + i, mpc);
    }
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  return episodes;
}

double MeanTimeToDock(const std::vector<testing::SeededEpisode>& episodes) {
  double sum = 0.0;
  int count = 0;
  for (const auto& e : episodes) {
    if (!e.result.success) continue;
    sum += e.result.metrics.elapsed_time;
    ++count;
  }
  return count > 0 ? sum / count : std::nan("");
}

TEST(MpcDockingControllerLong, FuelGuidanceMeetsTheTargetsAtEveryFill) {
  const dynamics::DockingScenarioSpec scenario;
  MpcSpec quadratic;
  PinPreFuelGuidanceDefaults(&quadratic);
  for (double fill : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    dynamics::TankerSpec tanker;
    tanker.slosh.fill = fill;
    const dynamics::TankerModel model = dynamics::BuildTankerModel(tanker);
    const std::vector<testing::SeededEpisode> episodes = FlyFill(tanker, scenario, MpcSpec());
    int successes = 0, precise = 0, violations = 0;
    double effort = 0.0, floor = 0.0;
    for (const testing::SeededEpisode& e : episodes) {
      const dynamics::DockingEpisodeMetrics& m = e.result.metrics;
      successes += e.result.success ? 1 : 0;
      precise += m.docked_precisely ? 1 : 0;
      violations += m.violated ? 1 : 0;
      if (!e.result.success) continue;
      Vector6 start;
      start << e.start.r_rsw, e.start.v_rsw;
      const FuelFloorResult least = ComputeFuelFloor(DockingFuelFloorProblem(
          scenario, start, model.total_mass, model.orbit.mean_motion, m.elapsed_time,
          MpcSpec().contact_speed));
      ASSERT_EQ(least.status, QpStatus::kSolved) << "fill " << fill << " seed " << e.result.seed;
      effort += m.control_effort;
      floor += least.impulse;
    }
    const double time = MeanTimeToDock(episodes);
    const double quadratic_time = MeanTimeToDock(FlyFill(tanker, scenario, quadratic));
    EXPECT_GE(successes, 99) << "fill " << fill;
    EXPECT_GE(precise, 99) << "fill " << fill;
    EXPECT_EQ(violations, 0) << "fill " << fill;
    EXPECT_LE(effort / floor, 1.5) << "fill " << fill << ": mean effort / mean floor";
    EXPECT_LE(time, 1.25 * quadratic_time) << "fill " << fill;
    const std::string tag = "fill_" + std::to_string(static_cast<int>(100 * fill));
    RecordProperty(tag + "_successes", std::to_string(successes));
    RecordProperty(tag + "_precise", std::to_string(precise));
    RecordProperty(tag + "_effort_over_floor", std::to_string(effort / floor));
    RecordProperty(tag + "_time_over_quadratic", std::to_string(time / quadratic_time));
  }
}

TEST(MpcDockingControllerLong, FuelGuidanceDocksWithTheTwoBodyTruthModel) {
  const dynamics::DockingScenarioSpec scenario;
  for (double fill : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    dynamics::TankerSpec tanker;
    tanker.slosh.fill = fill;
    tanker.orbit.model = dynamics::OrbitModelKind::kTwoBody;
    int successes = 0;
    for (const auto& e : FlyFill(tanker, scenario, MpcSpec())) successes += e.result.success ? 1 : 0;
    EXPECT_GE(successes, 99) << "fill " << fill;
  }
}

}  // namespace
}  // namespace sloshdock::mpc
