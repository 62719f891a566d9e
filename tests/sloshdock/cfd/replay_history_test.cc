// The reader of `cfd replay`'s recorded run (history.csv and resolved_config.yaml): what it
// accepts and the one-line errors of what it refuses.
#include "sloshdock/cfd/replay_history.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "sloshdock/common/error.h"

namespace sloshdock::cfd {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr const char* kConfig = "orbit:\n  model: inertial\ntank:\n  fill: 0.5\n";
constexpr const char* kHeader =
    "time,x_rsw,y_rsw,z_rsw,vx_rsw,vy_rsw,vz_rsw,qx,qy,qz,q4,wx_body,wy_body,wz_body,fs_x,fs_y,fs_z,"
    "taus_x,taus_y,taus_z,pendulum_ux,pendulum_uy,pendulum_uz\n";

// Rows at t = 0, 1, 2 at rest, the attitude `q` (qx,qy,qz,q4) and the pendulum direction `u`
// on the middle row.
std::string History(const std::string& q, const std::string& u) {
  std::string text = kHeader;
  for (int k = 0; k < 3; ++k) {
    text += std::to_string(k) + ",0,0,0,0,0,0," + (k == 1 ? q : "0,0,0,1") + ",0,0,0,0,0,0,0,0,0," +
            (k == 1 ? u : "-1,0,0") + "\n";
  }
  return text;
}

TEST(ReplayHistory, ReadsUnitAttitudesAndDirections) {
  const ReplayHistory history = ParseReplayHistory("run", History("0,0,0.6,0.8", "0,0.6,-0.8"), kConfig);
  ASSERT_EQ(history.rows.size(), 3u);
  EXPECT_DOUBLE_EQ(history.control_step, 1.0);
  EXPECT_DOUBLE_EQ(history.rows[1].q_rsw_body.z(), 0.6);
  EXPECT_DOUBLE_EQ(history.rows[1].pendulum_direction_body.z(), -0.8);
}

// Found by fuzz/fuzz_replay_history (fuzz/regressions/fuzz_replay_history/): a zero pendulum
// direction (or attitude quaternion) was accepted and left zero by the normalisation, so the
// replay flew a tank without a direction; such rows are refused, naming the line.
TEST(ReplayHistory, RefusesRowsWhoseAttitudeOrDirectionIsNotAUnitVector) {
  EXPECT_THAT([] { ParseReplayHistory("run", History("0,0,0,1", "0,0,0"), kConfig); },
              ThrowsMessage<InputError>(HasSubstr(
                  "run/history.csv line 3: the pendulum direction (pendulum_ux, pendulum_uy, pendulum_uz) has "
                  "norm 0: a unit vector is required")));
  EXPECT_THAT([] { ParseReplayHistory("run", History("0,0,0,0", "-1,0,0"), kConfig); },
              ThrowsMessage<InputError>(HasSubstr("line 3: the attitude quaternion (qx, qy, qz, q4) has norm 0")));
  EXPECT_THAT([] { ParseReplayHistory("run", History("0,0,0,1", "0.5,0,0"), kConfig); },
              ThrowsMessage<InputError>(HasSubstr("has norm 0.5")));
  EXPECT_THAT([] { ParseReplayHistory("run", History("0,0,0,2", "-1,0,0"), kConfig); },
              ThrowsMessage<InputError>(HasSubstr("has norm 2")));
}

}  // namespace
}  // namespace sloshdock::cfd
