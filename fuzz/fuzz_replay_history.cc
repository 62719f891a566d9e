// `cfd replay --run DIR`'s inputs (cfd::ParseReplayHistory, the reader of ReadReplayHistory):
// the run's resolved_config.yaml, a NUL byte, then its history.csv. An accepted history has
// evenly spaced, increasing times, finite values, unit attitude quaternions and unit pendulum
// directions (what the replay flies the CFD tank along).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "sloshdock/cfd/replay_history.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string config, history;
  sloshdock::fuzz::SplitAt(sloshdock::fuzz::AsString(data, size), std::string(1, '\0'), &config, &history);
  sloshdock::fuzz::RefusingBadInput([&]() {
    const sloshdock::cfd::ReplayHistory replay = sloshdock::cfd::ParseReplayHistory("run", history, config);
    FUZZ_CHECK(replay.rows.size() >= 3, "an accepted history has three rows or more");
    FUZZ_CHECK(replay.control_step > 0.0 && std::isfinite(replay.control_step), "a positive row spacing");
    for (const sloshdock::cfd::ReplayRow& row : replay.rows) {
      FUZZ_CHECK(std::isfinite(row.time), "finite time");
      FUZZ_CHECK(std::fabs(row.q_rsw_body.norm() - 1.0) < 1e-9, "a unit attitude quaternion");
      FUZZ_CHECK(std::fabs(row.pendulum_direction_body.norm() - 1.0) < 1e-9, "a unit pendulum direction");
      FUZZ_CHECK(row.r_rsw.allFinite() && row.v_rsw.allFinite() && row.w_body.allFinite() &&
                     row.slosh_force_body.allFinite() && row.slosh_torque_body.allFinite(),
                 "finite row values");
    }
  });
  return 0;
}
