// Checkpoint and policy files: exact round trips, and every kind of bad file (truncated,
// garbage, empty, missing, the other format, a wrongly shaped entry) is an InputError naming
// the path, never a crash. The exported policy acts as the actor it was written from.
#include "sloshdock/rl/io/checkpoint.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/serialize/output-archive.h>
#include <torch/types.h>
#include <torch/utils.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/rl/io/flat_checkpoint.h"
#include "sloshdock/rl/nets/flat_optimizer.h"
#include "sloshdock/rl/nets/linear_stack.h"
#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/rl/io/policy_export.h"
#include "sloshdock/rl/nets/running_normalizer.h"
#include "sloshdock/tasks/pendulum_task.h"

namespace sloshdock::rl {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr const char* kCheckpointFormat = "sloshdock-checkpoint-v1";
constexpr const char* kPolicyFormat = "sloshdock-policy-v1";

class CheckpointFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sloshdock_checkpoint_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // A checkpoint with a few tensors and texts, big enough that half of it is not a valid file.
  std::string WriteSampleCheckpoint(const std::string& name) {
    CheckpointWriter writer(kCheckpointFormat);
    writer.PutTensor("weights", torch::arange(12, torch::kFloat).view({3, 4}));
    writer.PutTensor("big", torch::linspace(0, 1, 4000));
    writer.PutText("note", "hello");
    const std::string path = Path(name);
    writer.Save(path);
    return path;
  }

  // A policy file of a small actor for the 3-dim pendulum observation.
  std::string WriteSamplePolicy(const std::string& name, torch::Tensor* parameters,
                                PolicyDescription* description) {
    PolicyDescription d;
    d.algorithm = "sac";
    d.task = "pendulum";
    d.actor = {1, 3, {8}, 2, Activation::kTanh};
    d.squash = "tanh";
    d.action_low = Eigen::VectorXd::Constant(1, -2.0);
    d.action_high = Eigen::VectorXd::Constant(1, 2.0);
    d.normalize_observations = true;
    d.normalizer = RunningNormalizer(3, 10.0);
    d.normalizer.SetStatistics(Eigen::Vector3d(0.1, -0.2, 0.5), Eigen::Vector3d(0.5, 0.4, 4.0),
                               123.0);
    torch::manual_seed(3);
    *parameters = torch::randn({d.actor.ParameterCount()});
    const std::string path = Path(name);
    ExportPolicy(path, d, *parameters);
    *description = d;
    return path;
  }

  fs::path dir_;
};

// Expects `open` to throw an InputError whose message contains the path and `what`.
void ExpectInputError(const std::function<void()>& open, const std::string& path,
                      const std::string& what) {
  try {
    open();
    ADD_FAILURE() << "no exception for " << path;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr(path), HasSubstr(what)));
  }
}

TEST_F(CheckpointFileTest, RoundTripIsExact) {
  const std::string path = WriteSampleCheckpoint("ok.pt");
  const CheckpointReader reader(path, kCheckpointFormat, "checkpoint");
  EXPECT_TRUE(torch::equal(reader.GetTensor("weights", {3, 4}, "weights"),
                           torch::arange(12, torch::kFloat).view({3, 4})));
  EXPECT_TRUE(torch::equal(reader.GetTensorAnyShape("big"), torch::linspace(0, 1, 4000)));
  EXPECT_EQ(reader.GetText("note"), "hello");
  EXPECT_TRUE(reader.HasTensor("weights"));
  EXPECT_FALSE(reader.HasTensor("absent"));
  EXPECT_EQ(reader.path(), path);
}

TEST_F(CheckpointFileTest, TruncatedFileIsAnInputError) {
  const std::string path = WriteSampleCheckpoint("truncated.pt");
  fs::resize_file(path, fs::file_size(path) / 2);
  ExpectInputError([&] { CheckpointReader(path, kCheckpointFormat, "checkpoint"); }, path,
                   "truncated or corrupt");
}

TEST_F(CheckpointFileTest, FileTruncatedAtManyLengthsIsAnInputErrorOrReadsCorrectly) {
  // Cuts at several points (inside the header, the data, the central directory): each must
  // either fail cleanly or, if the cut left a readable archive, still give correct data.
  const std::string good = WriteSampleCheckpoint("good.pt");
  const auto size = fs::file_size(good);
  for (double fraction : {0.01, 0.1, 0.3, 0.6, 0.9, 0.99}) {
    const std::string path = Path("cut.pt");
    fs::copy_file(good, path, fs::copy_options::overwrite_existing);
    fs::resize_file(path, static_cast<std::uintmax_t>(fraction * size));
    try {
      const CheckpointReader reader(path, kCheckpointFormat, "checkpoint");
      EXPECT_TRUE(torch::equal(reader.GetTensorAnyShape("big"), torch::linspace(0, 1, 4000)));
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(path)) << "fraction " << fraction;
    }
  }
}

TEST_F(CheckpointFileTest, GarbageFileIsAnInputError) {
  const std::string path = Path("garbage.pt");
  std::ofstream(path, std::ios::binary) << std::string(3000, 'x') << "not a torch archive";
  ExpectInputError([&] { CheckpointReader(path, kCheckpointFormat, "checkpoint"); }, path,
                   "truncated or corrupt");
}

TEST_F(CheckpointFileTest, EmptyFileIsAnInputError) {
  const std::string path = Path("empty.pt");
  std::ofstream(path, std::ios::binary).flush();
  ASSERT_TRUE(fs::exists(path));
  ExpectInputError([&] { CheckpointReader(path, kCheckpointFormat, "checkpoint"); }, path,
                   "checkpoint");
}

TEST_F(CheckpointFileTest, MissingFileIsAnInputError) {
  const std::string path = Path("missing.pt");
  ExpectInputError([&] { CheckpointReader(path, kCheckpointFormat, "checkpoint"); }, path,
                   "cannot be opened");
}

TEST_F(CheckpointFileTest, FileOfTheOtherFormatIsAnInputError) {
  torch::Tensor parameters;
  PolicyDescription description;
  const std::string policy = WriteSamplePolicy("policy.pt", &parameters, &description);
  // A policy file opened as a checkpoint names both formats.
  ExpectInputError([&] { CheckpointReader(policy, kCheckpointFormat, "checkpoint"); }, policy,
                   "expected 'sloshdock-checkpoint-v1'");
  ExpectInputError([&] { CheckpointReader(policy, kCheckpointFormat, "checkpoint"); }, policy,
                   "sloshdock-policy-v1");
  // A checkpoint opened as a policy.
  const std::string checkpoint = WriteSampleCheckpoint("checkpoint.pt");
  ExpectInputError([&] { Policy::Load(checkpoint); }, checkpoint,
                   "expected 'sloshdock-policy-v1'");
  // A torch archive without a format entry (not written by sloshdock).
  const std::string foreign = Path("foreign.pt");
  {
    torch::serialize::OutputArchive archive;
    archive.write("x", torch::ones({2}));
    archive.save_to(foreign);
  }
  ExpectInputError([&] { CheckpointReader(foreign, kCheckpointFormat, "checkpoint"); }, foreign,
                   "format");
}

TEST_F(CheckpointFileTest, WrongShapeNamesBothShapes) {
  const std::string path = WriteSampleCheckpoint("shape.pt");
  const CheckpointReader reader(path, kCheckpointFormat, "checkpoint");
  try {
    reader.GetTensor("weights", {4, 3}, "critic parameters");
    ADD_FAILURE() << "no exception for a wrong shape";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr(path), HasSubstr("[3, 4]"), HasSubstr("[4, 3]"),
                                HasSubstr("critic parameters"), HasSubstr("does not match")));
  }
  ExpectInputError([&] { reader.GetTensorAnyShape("absent"); }, path, "absent");
  ExpectInputError([&] { reader.GetText("absent"); }, path, "absent");
  // A text entry asked for as a tensor and the other way round.
  EXPECT_THROW(reader.GetTensorAnyShape("note"), InputError);
  EXPECT_THROW(reader.GetText("weights"), InputError);
}

TEST_F(CheckpointFileTest, NetworkRoundTripWithAdamStateAndSizeMismatch) {
  torch::Tensor parameters = torch::randn({20});
  torch::Tensor gradients = torch::randn({20});
  FlatAdam adam(parameters, gradients, 1e-3);
  adam.Step();
  adam.Step();
  CheckpointWriter writer(kCheckpointFormat);
  SaveNetwork(writer, "net", parameters, &adam);
  const std::string path = Path("net.pt");
  writer.Save(path);
  const CheckpointReader reader(path, kCheckpointFormat, "checkpoint");

  torch::Tensor restored = torch::zeros({20});
  FlatAdam restored_adam(restored, torch::zeros({20}), 1e-3);
  LoadNetwork(reader, "net", "1 x 4-4 tanh", restored, &restored_adam);
  EXPECT_TRUE(torch::equal(restored, parameters));
  EXPECT_TRUE(torch::equal(restored_adam.first_moment(), adam.first_moment()));
  EXPECT_TRUE(torch::equal(restored_adam.second_moment(), adam.second_moment()));
  EXPECT_EQ(restored_adam.steps(), 2);

  torch::Tensor other = torch::zeros({21});
  ExpectInputError([&] { LoadNetwork(reader, "net", "1 x 4-5 tanh", other, nullptr); }, path,
                   "1 x 4-5 tanh");
}

TEST_F(CheckpointFileTest, PolicyFileActsAsTheActorItWasWrittenFrom) {
  torch::Tensor parameters;
  PolicyDescription d;
  const std::string path = WriteSamplePolicy("policy.pt", &parameters, &d);
  const Policy policy = Policy::Load(path);
  EXPECT_EQ(policy.algorithm(), "sac");
  EXPECT_EQ(policy.task_name(), "pendulum");
  EXPECT_EQ(policy.observation_dim(), 3);
  EXPECT_EQ(policy.action_dim(), 1);
  const LinearStack actor(d.actor, parameters, torch::Tensor());
  Rng rng(8);
  for (int k = 0; k < 10; ++k) {
    const Eigen::Vector3d observation(rng.Normal(), rng.Normal(), rng.Normal(0.0, 4.0));
    Eigen::VectorXd action(1);
    policy.Act(observation, action);
    // By hand: normalise, the actor's first output, tanh, scale [-1, 1] -> [-2, 2].
    Eigen::VectorXd normalized(3);
    d.normalizer.Normalize(observation, normalized);
    torch::Tensor input = torch::empty({1, 3});
    for (int i = 0; i < 3; ++i) input[0][i] = normalized[i];
    const double mean = actor.Forward(input)[0][0].item<double>();
    // Float network: 1e-6 on an output of order 1.
    EXPECT_NEAR(action[0], 2.0 * std::tanh(mean), 1e-5);
    EXPECT_LE(std::abs(action[0]), 2.0);
  }
  // The evaluation reports one finite return per episode, within Pendulum's reward bounds.
  const EvaluationResult eval = EvaluatePolicy(policy, tasks::PendulumTask(), 3, 5);
  ASSERT_EQ(eval.returns.size(), 3u);
  for (double r : eval.returns) {
    EXPECT_TRUE(std::isfinite(r));
    EXPECT_LE(r, 0.0);
    EXPECT_GE(r, -200 * (M_PI * M_PI + 0.1 * 64 + 0.001 * 4));
  }
  EXPECT_EQ(eval.lengths, std::vector<int>(3, 200));
}

TEST_F(CheckpointFileTest, BadPolicyFilesAreInputErrors) {
  torch::Tensor parameters;
  PolicyDescription d;
  const std::string path = WriteSamplePolicy("policy.pt", &parameters, &d);
  const std::string truncated = Path("truncated_policy.pt");
  fs::copy_file(path, truncated);
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  ExpectInputError([&] { Policy::Load(truncated); }, truncated, "policy file");
  ExpectInputError([&] { Policy::Load(Path("nope.pt")); }, Path("nope.pt"), "cannot be opened");
  const std::string garbage = Path("garbage_policy.pt");
  std::ofstream(garbage, std::ios::binary) << "PK\x03\x04 garbage that starts like a zip";
  ExpectInputError([&] { Policy::Load(garbage); }, garbage, "policy file");

  // A policy whose stored actor does not fit its description.
  PolicyDescription wrong = d;
  const std::string mismatched = Path("mismatched_policy.pt");
  ExportPolicy(mismatched, wrong, torch::zeros({5}));
  ExpectInputError([&] { Policy::Load(mismatched); }, mismatched, "actor parameters");

  // A policy for another task.
  const Policy policy = Policy::Load(path);
  class WiderTask : public tasks::PendulumTask {
   public:
    WiderTask() {
      space_.low = Eigen::VectorXd::Constant(4, -1.0);
      space_.high = Eigen::VectorXd::Constant(4, 1.0);
    }
    const tasks::BoxSpace& observation_space() const override { return space_; }

   private:
    tasks::BoxSpace space_;
  };
  EXPECT_THROW(EvaluatePolicy(policy, WiderTask(), 1, 0), InputError);
}

}  // namespace
}  // namespace sloshdock::rl
