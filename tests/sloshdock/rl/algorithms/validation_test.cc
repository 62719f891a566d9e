// Periodic validation during training: the episode routine against a hand count on a small task
// with a "success" info, the progress.csv columns for PPO and SAC (empty where no validation ran,
// an empty success ratio on Pendulum, which has no success info), the last validation equal to the
// exported policy's evaluation, training untouched by validation, and the schedule continued across
// a resume.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/types.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/rl/algorithms/ppo_args.h"
#include "sloshdock/rl/algorithms/sac_args.h"
#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/rl/algorithms/validation.h"
#include "sloshdock/tasks/pendulum_task.h"
#include "sloshdock/tasks/vector_env.h"
#include "train_test_util.h"

namespace sloshdock::rl {
namespace {

using ::testing::HasSubstr;
using train_test::PolicyActor;
using train_test::QuietOptions;
using train_test::RunFolderTest;

constexpr double kInf = std::numeric_limits<double>::infinity();

// A 1-D reach task: x0 ~ U(-1, 1), x += 0.1 a with a in [-1, 1], reward -|x|. The episode
// terminates with success on the first step that ends with |x| < 0.1 and is truncated after 20
// steps otherwise.
class ReachTask : public tasks::Task {
 public:
  ReachTask()
      : observation_space_{Eigen::VectorXd::Constant(1, -kInf), Eigen::VectorXd::Constant(1, kInf)},
        action_space_{Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)} {}
  std::string name() const override { return "reach"; }
  const tasks::BoxSpace& observation_space() const override { return observation_space_; }
  const tasks::BoxSpace& action_space() const override { return action_space_; }
  const std::vector<std::string>& info_names() const override { return info_names_; }
  int max_episode_steps() const override { return 20; }
  void Reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXd> observation) override {
    if (seed) rng_ = Rng(*seed);
    x_ = rng_.Uniform(-1.0, 1.0);
    steps_ = 0;
    observation[0] = x_;
  }
  tasks::StepOutcome Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                          Eigen::Ref<Eigen::VectorXd> observation,
                          Eigen::Ref<Eigen::VectorXd> info) override {
    x_ += 0.1 * std::clamp(action[0], -1.0, 1.0);
    ++steps_;
    tasks::StepOutcome outcome;
    outcome.reward = -std::abs(x_);
    outcome.terminated = std::abs(x_) < 0.1;
    outcome.truncated = !outcome.terminated && steps_ >= max_episode_steps();
    observation[0] = x_;
    info[0] = outcome.terminated ? 1.0 : 0.0;
    return outcome;
  }
  std::string SaveState() const override {
    std::ostringstream out;
    out.precision(17);
    out << x_ << ' ' << steps_ << ' ' << rng_.SaveState();
    return out.str();
  }
  void LoadState(const std::string& state) override {
    std::istringstream in(state);
    in >> x_ >> steps_;
    in.get();
    std::string rest;
    std::getline(in, rest, '\0');
    rng_.LoadState(rest);
  }
  std::unique_ptr<Task> Clone() const override { return std::make_unique<ReachTask>(*this); }

 private:
  tasks::BoxSpace observation_space_, action_space_;
  std::vector<std::string> info_names_ = {"success"};
  Rng rng_{0};
  double x_ = 0.0;
  int steps_ = 0;
};

void ZeroAction(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> action) {
  action.setZero();
}

// ---- The episode routine and the schedule.

TEST(ValidationEpisodes, SuccessRatioReturnAndLengthMatchAHandCount) {
  const ReachTask prototype;
  const int episodes = 100;
  const std::uint64_t seed = 777;
  // With the zero action an episode succeeds exactly when it starts within 0.1 of the origin
  // (on its first step, return -|x0|); otherwise it lasts 20 steps with return -20 |x0|.
  int successes = 0;
  double return_sum = 0.0, length_sum = 0.0;
  for (int k = 0; k < episodes; ++k) {
    ReachTask probe;
    Eigen::VectorXd observation(1);
    probe.Reset(tasks::DeriveSeed(seed, k), observation);
    const bool success = std::abs(observation[0]) < 0.1;
    successes += success ? 1 : 0;
    return_sum += (success ? 1.0 : 20.0) * -std::abs(observation[0]);
    length_sum += success ? 1.0 : 20.0;
  }
  ASSERT_GT(successes, 0);
  ASSERT_LT(successes, episodes);
  const ValidationResult result = Validate(ZeroAction, prototype, episodes, seed, 4096);
  EXPECT_EQ(result.step, 4096);
  EXPECT_EQ(result.episodes, episodes);
  EXPECT_DOUBLE_EQ(result.success_ratio, successes / static_cast<double>(episodes));
  EXPECT_NEAR(result.return_mean, return_sum / episodes, 1e-12);
  EXPECT_DOUBLE_EQ(result.length_mean, length_sum / episodes);

  // Steering to the origin at full speed reaches it within 10 steps from anywhere in [-1, 1].
  auto steer = [](const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> a) {
    a[0] = std::clamp(-10.0 * x[0], -1.0, 1.0);
  };
  const EpisodeBatch batch = RunDeterministicEpisodes(steer, prototype, episodes, seed);
  ASSERT_EQ(batch.successes.size(), static_cast<std::size_t>(episodes));
  for (int k = 0; k < episodes; ++k) {
    EXPECT_EQ(batch.successes[k], 1);
    EXPECT_LE(batch.lengths[k], 10);
  }
  EXPECT_EQ(Validate(steer, prototype, episodes, seed, 0).success_ratio, 1.0);
  // The same seeds give the same episodes every time.
  EXPECT_EQ(Validate(ZeroAction, prototype, episodes, seed, 0).return_mean, result.return_mean);
}

TEST(ValidationEpisodes, WithoutSuccessInfoTheRatioIsNaNAndItsCellEmpty) {
  const ValidationResult result = Validate(ZeroAction, tasks::PendulumTask(), 3, 777, 512);
  EXPECT_TRUE(std::isnan(result.success_ratio));
  EXPECT_EQ(result.length_mean, 200.0);
  EXPECT_LT(result.return_mean, 0.0);
  EXPECT_GE(result.return_mean, train_test::kWorstPendulumEpisodeReturn);
  EXPECT_TRUE(RunDeterministicEpisodes(ZeroAction, tasks::PendulumTask(), 2, 1).successes.empty());

  const std::vector<std::optional<double>> cells = ValidationCells(result);
  ASSERT_EQ(cells.size(), ValidationColumns().size());
  EXPECT_EQ(cells[0], 512.0);
  EXPECT_FALSE(cells[1].has_value());
  EXPECT_EQ(cells[2], result.return_mean);
  EXPECT_EQ(cells[3], 200.0);
  for (const std::optional<double>& cell : ValidationCells(std::nullopt)) EXPECT_FALSE(cell);
}

TEST(ValidationSchedule, DueWhenAMultipleOfEveryIsReached) {
  EXPECT_FALSE(ValidationDue(0, 256, 512));
  EXPECT_TRUE(ValidationDue(256, 512, 512));
  EXPECT_FALSE(ValidationDue(512, 768, 512));
  EXPECT_TRUE(ValidationDue(1000, 1030, 512));  // 1024 lies inside the step
  EXPECT_FALSE(ValidationDue(0, 1000000, 0));   // off
}

TEST(BestValidation, HigherSuccessWinsThenHigherReturnAndTheEarliestOnATie) {
  BestValidation best;
  EXPECT_TRUE(best.empty());
  EXPECT_EQ(best.step(), -1);
  EXPECT_TRUE(best.Offer({100, 10, 0.2, 50.0, 10.0}));   // the first always
  EXPECT_FALSE(best.Offer({200, 10, 0.1, 900.0, 10.0}));  // lower success, higher return
  EXPECT_TRUE(best.Offer({300, 10, 0.2, 60.0, 10.0}));    // same success, higher return
  EXPECT_FALSE(best.Offer({400, 10, 0.2, 60.0, 10.0}));   // a tie keeps the earlier
  EXPECT_TRUE(best.Offer({500, 10, 0.9, -100.0, 10.0}));  // higher success, lower return
  EXPECT_EQ(best.step(), 500);
  // Without success info (NaN ratios): by return alone.
  BestValidation returns;
  const double nan = std::nan("");
  EXPECT_TRUE(returns.Offer({100, 1, nan, -900.0, 200.0}));
  EXPECT_TRUE(returns.Offer({200, 1, nan, -300.0, 200.0}));
  EXPECT_FALSE(returns.Offer({300, 1, nan, -400.0, 200.0}));
  EXPECT_EQ(returns.step(), 200);
}

TEST(BestValidation, StateRoundTripsBitForBitAndBadTextIsRefused) {
  BestValidation best;
  best.Offer({4096, 10, 0.7, 1.0 / 3.0, 10.0});
  BestValidation copy;
  copy.LoadState(best.SaveState());
  EXPECT_EQ(copy.step(), 4096);
  EXPECT_EQ(copy.SaveState(), best.SaveState());
  EXPECT_FALSE(copy.Offer({8192, 10, 0.7, 1.0 / 3.0, 10.0}));  // exactly equal: a tie
  BestValidation empty;
  copy.LoadState(empty.SaveState());
  EXPECT_TRUE(copy.empty());
  EXPECT_THROW(copy.LoadState("garbage"), InputError);
  EXPECT_THROW(copy.LoadState("-5 0x0p+0 0x0p+0"), InputError);
}

// ---- progress.csv of training runs.

// progress.csv with its cells as text (empty cells kept).
struct TextCsv {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  int Column(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    EXPECT_NE(it, columns.end()) << "no column " << name;
    return static_cast<int>(it - columns.begin());
  }
  double Number(std::size_t row, const std::string& name) const {
    return std::stod(rows.at(row).at(Column(name)));
  }
  bool Empty(std::size_t row, const std::string& name) const {
    return rows.at(row).at(Column(name)).empty();
  }
  // Every row without the timing and validation columns (what validation must not change).
  std::vector<std::string> TrainingCells() const {
    std::vector<std::string> out;
    for (const std::vector<std::string>& row : rows) {
      std::string kept;
      for (std::size_t i = 0; i < columns.size(); ++i) {
        const std::string& c = columns[i];
        if (c == "steps_per_second" || c == "wall_seconds" || c.rfind("validation_", 0) == 0) {
          continue;
        }
        kept += row[i] + ",";
      }
      out.push_back(kept);
    }
    return out;
  }
};

std::vector<std::string> SplitKeepingEmpty(const std::string& line) {
  std::vector<std::string> cells(1);
  for (char ch : line) {
    if (ch == ',') {
      cells.emplace_back();
    } else {
      cells.back() += ch;
    }
  }
  return cells;
}

TextCsv ReadTextCsv(const std::string& path) {
  TextCsv csv;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::string line;
  if (std::getline(in, line)) csv.columns = SplitKeepingEmpty(line);
  while (std::getline(in, line)) {
    csv.rows.push_back(SplitKeepingEmpty(line));
    EXPECT_EQ(csv.rows.back().size(), csv.columns.size()) << path << ": " << line;
  }
  return csv;
}

// The four validation columns come right before the timing columns.
void ExpectValidationColumns(const TextCsv& csv) {
  const int first = csv.Column("validation_step");
  EXPECT_EQ(csv.Column("validation_success_ratio"), first + 1);
  EXPECT_EQ(csv.Column("validation_return_mean"), first + 2);
  EXPECT_EQ(csv.Column("validation_length_mean"), first + 3);
  EXPECT_EQ(csv.Column("steps_per_second"), first + 4);
}

// The rows of a Pendulum run: a validation (with an empty success ratio, a return within
// Pendulum's bounds and 200 steps per episode) exactly at the rows whose step is a multiple of
// `every`, all four cells empty elsewhere. Returns the number of validations.
int ExpectPendulumValidationRows(const TextCsv& csv, std::int64_t every) {
  int validations = 0;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const double steps = csv.Number(k, "steps");
    if (static_cast<std::int64_t>(steps) % every == 0) {
      ++validations;
      EXPECT_EQ(csv.Number(k, "validation_step"), steps);
      EXPECT_TRUE(csv.Empty(k, "validation_success_ratio")) << "row " << k;
      const double r = csv.Number(k, "validation_return_mean");
      EXPECT_LT(r, 0.0);
      EXPECT_GE(r, train_test::kWorstPendulumEpisodeReturn);
      EXPECT_EQ(csv.Number(k, "validation_length_mean"), 200.0);
    } else {
      for (const std::string& column : ValidationColumns()) {
        EXPECT_TRUE(csv.Empty(k, column)) << column << " at row " << k;
      }
    }
  }
  return validations;
}

PpoArgs SmallPpo() {
  PpoArgs args = train_test::SmallPpoArgs();
  args.final_eval_episodes = 0;
  return args;
}

SacArgs SmallSac() {
  SacArgs args = train_test::SmallSacArgs();
  args.final_eval_episodes = 0;
  return args;
}

class ValidationTrainTest : public RunFolderTest {};

TEST_F(ValidationTrainTest, PpoValidatesOnScheduleWithoutChangingTheTraining) {
  PpoArgs args = SmallPpo();
  args.validation_every = 512;
  args.validation_episodes = 2;
  TrainPpo(args, tasks::PendulumTask(), QuietOptions(Folder("on")));
  const TextCsv on = ReadTextCsv(Folder("on") + "/progress.csv");
  ExpectValidationColumns(on);
  ASSERT_EQ(on.rows.size(), 8u);
  EXPECT_EQ(ExpectPendulumValidationRows(on, 512), 4);

  // The last validation (step 2048, the end) played the exported policy: its mean return is the
  // evaluation of policy.pt on the validation seeds (to the 9 digits of the CSV).
  const EvaluationResult eval = EvaluatePolicy(Policy::Load(Folder("on") + "/policy.pt"),
                                               tasks::PendulumTask(), 2, args.validation_seed);
  EXPECT_NEAR(on.Number(7, "validation_return_mean"), eval.mean, 1e-8 * std::abs(eval.mean));
  // Training moved the policy between validations (otherwise the curve shows nothing).
  EXPECT_NE(on.Number(1, "validation_return_mean"), on.Number(7, "validation_return_mean"));

  // Validation off: the same losses, episodes and networks, and empty validation cells.
  args.validation_every = 0;
  TrainPpo(args, tasks::PendulumTask(), QuietOptions(Folder("off")));
  const TextCsv off = ReadTextCsv(Folder("off") + "/progress.csv");
  EXPECT_EQ(off.columns, on.columns);
  EXPECT_EQ(on.TrainingCells(), off.TrainingCells());
  EXPECT_EQ(ExpectPendulumValidationRows(off, 1 << 30), 0);
  EXPECT_TRUE(torch::equal(PolicyActor(Folder("on") + "/policy.pt"),
                           PolicyActor(Folder("off") + "/policy.pt")));
  using train_test::CheckpointTensor;
  EXPECT_TRUE(torch::equal(CheckpointTensor(Folder("on") + "/checkpoint.pt", "agent"),
                           CheckpointTensor(Folder("off") + "/checkpoint.pt", "agent")));
}

TEST_F(ValidationTrainTest, PpoResumeContinuesTheValidationSchedule) {
  PpoArgs full = SmallPpo();
  full.validation_every = 768;  // iterations 3 and 6, one on each side of the resume
  full.validation_episodes = 1;
  TrainPpo(full, tasks::PendulumTask(), QuietOptions(Folder("full")));
  PpoArgs half = full;
  half.total_steps = 1024;  // 4 iterations
  TrainPpo(half, tasks::PendulumTask(), QuietOptions(Folder("resumed")));
  TrainPpo(full, tasks::PendulumTask(), QuietOptions(Folder("resumed"), /*resume=*/true));
  const TextCsv csv = ReadTextCsv(Folder("resumed") + "/progress.csv");
  ASSERT_EQ(csv.rows.size(), 8u);
  EXPECT_EQ(ExpectPendulumValidationRows(csv, 768), 2);
  // Validation cells included: the resumed run's log equals the uninterrupted one.
  train_test::ExpectSameRun(Folder("full"), Folder("resumed"), {"agent"});
}

TEST_F(ValidationTrainTest, SacValidatesOnScheduleWithoutChangingTheTraining) {
  SacArgs args = SmallSac();
  args.validation_every = 200;
  args.validation_episodes = 1;
  TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("on")));
  args.validation_every = 0;
  TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("off")));
  const TextCsv on = ReadTextCsv(Folder("on") + "/progress.csv");
  const TextCsv off = ReadTextCsv(Folder("off") + "/progress.csv");
  ExpectValidationColumns(on);
  ASSERT_EQ(on.rows.size(), 6u);
  EXPECT_EQ(ExpectPendulumValidationRows(on, 200), 3);
  EXPECT_EQ(on.TrainingCells(), off.TrainingCells());
  EXPECT_TRUE(torch::equal(PolicyActor(Folder("on") + "/policy.pt"),
                           PolicyActor(Folder("off") + "/policy.pt")));
  const EvaluationResult eval = EvaluatePolicy(Policy::Load(Folder("on") + "/policy.pt"),
                                               tasks::PendulumTask(), 1, args.validation_seed);
  EXPECT_NEAR(on.Number(5, "validation_return_mean"), eval.mean, 1e-8 * std::abs(eval.mean));

  // A validation between log rows gets a row of its own; the training stays the same.
  args.validation_every = 150;
  TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("between")));
  const TextCsv between = ReadTextCsv(Folder("between") + "/progress.csv");
  ASSERT_EQ(between.rows.size(), 8u);  // 100 150 200 300 400 450 500 600
  EXPECT_EQ(ExpectPendulumValidationRows(between, 150), 4);
  EXPECT_EQ(between.Number(1, "steps"), 150.0);
  EXPECT_TRUE(torch::equal(PolicyActor(Folder("between") + "/policy.pt"),
                           PolicyActor(Folder("off") + "/policy.pt")));
}

TEST_F(ValidationTrainTest, SacResumeContinuesTheValidationSchedule) {
  SacArgs full = SmallSac();
  full.validation_every = 200;
  full.validation_episodes = 1;
  TrainSac(full, tasks::PendulumTask(), QuietOptions(Folder("full")));
  SacArgs half = full;
  half.total_steps = 300;
  TrainSac(half, tasks::PendulumTask(), QuietOptions(Folder("resumed")));
  TrainSac(full, tasks::PendulumTask(), QuietOptions(Folder("resumed"), /*resume=*/true));
  const TextCsv csv = ReadTextCsv(Folder("resumed") + "/progress.csv");
  ASSERT_EQ(csv.rows.size(), 6u);
  EXPECT_EQ(ExpectPendulumValidationRows(csv, 200), 3);
  train_test::ExpectSameRun(Folder("full"), Folder("resumed"), {"actor", "critic"});
}

TEST_F(ValidationTrainTest, SacKeepBestValidationExportsThePolicyOfTheBestValidation) {
  SacArgs args = SmallSac();
  args.validation_every = 100;
  args.validation_episodes = 1;
  args.keep_best_validation = true;
  TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("best")));
  // Pendulum has no success info: the best validation is the highest return, the earliest
  // on a tie.
  const TextCsv csv = ReadTextCsv(Folder("best") + "/progress.csv");
  double best_return = -std::numeric_limits<double>::infinity();
  std::int64_t best_step = -1;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    if (csv.rows[r][csv.Column("validation_step")].empty()) continue;
    const double value = csv.Number(r, "validation_return_mean");
    if (value > best_return) {
      best_return = value;
      best_step = static_cast<std::int64_t>(csv.Number(r, "validation_step"));
    }
  }
  ASSERT_GT(best_step, 0);
  std::ifstream summary_file(Folder("best") + "/summary.json");
  const std::string summary((std::istreambuf_iterator<char>(summary_file)),
                            std::istreambuf_iterator<char>());
  EXPECT_NE(summary.find("\"policy_step\": " + std::to_string(best_step)), std::string::npos)
      << summary;
  // The same training stopped at that step exports the same actor (validation leaves the
  // training alone); the run to the end exports another one unless the best was the last.
  SacArgs stopped = args;
  stopped.keep_best_validation = false;
  stopped.total_steps = best_step;
  TrainSac(stopped, tasks::PendulumTask(), QuietOptions(Folder("stopped")));
  EXPECT_TRUE(torch::equal(PolicyActor(Folder("best") + "/policy.pt"),
                           PolicyActor(Folder("stopped") + "/policy.pt")));
  SacArgs last = args;
  last.keep_best_validation = false;
  TrainSac(last, tasks::PendulumTask(), QuietOptions(Folder("last")));
  EXPECT_EQ(torch::equal(PolicyActor(Folder("best") + "/policy.pt"),
                         PolicyActor(Folder("last") + "/policy.pt")),
            best_step == args.total_steps);
  // A resumed run keeps the same best.
  SacArgs half = args;
  half.total_steps = 300;
  TrainSac(half, tasks::PendulumTask(), QuietOptions(Folder("resumed")));
  TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("resumed"), /*resume=*/true));
  EXPECT_TRUE(torch::equal(PolicyActor(Folder("best") + "/policy.pt"),
                           PolicyActor(Folder("resumed") + "/policy.pt")));
  // Without validations the option is refused with the field's name.
  args.validation_every = 0;
  try {
    TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("none")));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("validation_every"));
  }
}

TEST_F(ValidationTrainTest, TaskWithSuccessInfoLogsARatioAndAProgressLine) {
  PpoArgs args = SmallPpo();
  args.total_steps = 1024;
  args.validation_every = 256;
  args.validation_episodes = 40;
  RunOptions options = QuietOptions(Folder("run"));
  options.progress = true;
  ::testing::internal::CaptureStderr();
  TrainPpo(args, ReachTask(), options);
  const std::string progress = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(progress, HasSubstr("ppo  validation at step 256: success "));
  EXPECT_THAT(progress, HasSubstr("ppo  validation at step 1024: success "));
  const TextCsv csv = ReadTextCsv(Folder("run") + "/progress.csv");
  ASSERT_EQ(csv.rows.size(), 4u);
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    EXPECT_EQ(csv.Number(k, "validation_step"), 256.0 * (k + 1));
    const double ratio = csv.Number(k, "validation_success_ratio");
    EXPECT_GE(ratio, 0.0);
    EXPECT_LE(ratio, 1.0);
    EXPECT_DOUBLE_EQ(ratio * 40, std::round(ratio * 40));  // a count out of 40 episodes
    const double length = csv.Number(k, "validation_length_mean");
    EXPECT_GE(length, 1.0);
    EXPECT_LE(length, 20.0);
  }
  // The last one, recounted by hand from the exported policy's episodes (in this task an
  // episode succeeds exactly when it terminates).
  const Policy policy = Policy::Load(Folder("run") + "/policy.pt");
  int successes = 0;
  for (int k = 0; k < 40; ++k) {
    ReachTask task;
    Eigen::VectorXd x(1), a(1), info(1);
    task.Reset(tasks::DeriveSeed(args.validation_seed, k), x);
    for (;;) {
      policy.Act(x, a);
      const tasks::StepOutcome outcome = task.Step(a, x, info);
      if (outcome.terminated) ++successes;
      if (outcome.terminated || outcome.truncated) break;
    }
  }
  EXPECT_GT(successes, 0);
  EXPECT_LT(successes, 40);
  EXPECT_DOUBLE_EQ(csv.Number(3, "validation_success_ratio"), successes / 40.0);
}

}  // namespace
}  // namespace sloshdock::rl
