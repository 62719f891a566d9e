// The Args field visitors: YAML round trip, range and type checks, help text, and the shipped
// configs/rl files (which must mirror the struct defaults for the paper files). Torch-free.
#include "sloshdock/rl/io/args_fields.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <variant>

#include "sloshdock/common/error.h"
#include "sloshdock/rl/algorithms/ppo_args.h"
#include "sloshdock/rl/algorithms/sac_args.h"

namespace sloshdock::rl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Every field's name, doc and value, gathered independently of the visitors under test.
struct Field {
  std::string name;
  std::string doc;
  std::variant<std::int64_t, double, bool, std::string, std::vector<int>> value;
};

class FieldCollector {
 public:
  void Int(const char* name, std::int64_t* value, double, double, const char* doc) {
    fields.push_back({name, doc, *value});
  }
  void Int(const char* name, int* value, double, double, const char* doc) {
    fields.push_back({name, doc, static_cast<std::int64_t>(*value)});
  }
  void Real(const char* name, double* value, double, double, const char* doc) {
    fields.push_back({name, doc, *value});
  }
  void Bool(const char* name, bool* value, const char* doc) { fields.push_back({name, doc, *value}); }
  void Choice(const char* name, std::string* value, const std::vector<std::string>&,
              const char* doc) {
    fields.push_back({name, doc, *value});
  }
  void IntList(const char* name, std::vector<int>* value, double, double, const char* doc) {
    fields.push_back({name, doc, *value});
  }
  std::vector<Field> fields;
};

template <class Args>
std::vector<Field> Fields(Args args) {
  FieldCollector collector;
  args.VisitFields(collector);
  return collector.fields;
}

// Compares two structs field by field (exact equality, doubles included).
template <class Args>
void ExpectSameFields(const Args& expected, const Args& actual) {
  const std::vector<Field> a = Fields(expected), b = Fields(actual);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_TRUE(a[i].value == b[i].value) << "field " << a[i].name << " differs";
  }
}

// Every field of `changed` differs from the default, so that a round trip tests each one.
template <class Args>
void ExpectEveryFieldChanged(const Args& changed) {
  const std::vector<Field> defaults = Fields(Args{}), values = Fields(changed);
  ASSERT_EQ(defaults.size(), values.size());
  for (std::size_t i = 0; i < defaults.size(); ++i) {
    EXPECT_FALSE(defaults[i].value == values[i].value) << "field " << defaults[i].name
                                                       << " still has its default";
  }
}

PpoArgs NonDefaultPpo() {
  PpoArgs a;
  a.seed = 8999999999999999ULL;  // near the top of the range, still exact as a double
  a.total_steps = 123456789012;
  a.num_envs = 3;
  a.num_threads = 1;
  a.rollout_steps = 2048;
  a.gamma = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits
  a.gae_lambda = 1.0;
  a.learning_rate = 3.0e-7;
  a.anneal_lr = true;
  a.minibatch_size = 64;
  a.update_epochs = 4;
  a.clip_coef = 0.1;
  a.clip_value_loss = true;
  a.value_coef = 1.0 / 3.0;
  a.entropy_coef = 1e-3;
  a.max_grad_norm = 0.0;
  a.target_kl = 0.015;
  a.normalize_advantages = false;
  a.normalize_observations = false;
  a.normalize_rewards = true;
  a.observation_clip = 5.5;
  a.actor_hidden = {32};
  a.critic_hidden = {64, 32, 16, 8};
  a.activation = "relu";
  a.log_std_init = -0.5;
  a.action_squash = "tanh";
  a.guide_pretrain_steps = 300;
  a.guide_pretrain_epochs = 4;
  a.guide_noise = 0.3;
  a.guide_bc_weight = 2.5;
  a.checkpoint_every = 3;
  a.final_eval_episodes = 0;
  a.validation_every = 4096;
  a.validation_episodes = 3;
  a.validation_seed = 8999999999999998ULL;
  return a;
}

SacArgs NonDefaultSac() {
  SacArgs a;
  a.seed = 0;
  a.total_steps = 5000;
  a.num_envs = 4;
  a.num_threads = 2;
  a.buffer_size = 20000;
  a.batch_size = 128;
  a.gamma = 0.995;
  a.reward_scale = 0.25;
  a.tau = 0.01;
  a.actor_lr = 3e-4;
  a.critic_lr = 1e-3;
  a.alpha_lr = 2.5e-4;
  a.learning_starts = 0;
  a.updates_per_step = 0.25;  // a fraction round-trips too
  a.policy_frequency = 2;
  a.autotune_entropy = false;
  a.initial_alpha = 0.2;
  a.target_entropy_per_action = -0.5;
  a.guide_warmup = true;
  a.guide_noise = 0.05;
  a.guide_bc_weight = 3.0;
  a.guide_bc_decay_steps = 4000;
  a.guide_pretrain_updates = 100;
  a.actor_hidden = {64, 64};
  a.critic_hidden = {400, 300};
  a.activation = "relu";
  a.min_std = 0.0;
  a.normalize_observations = false;
  a.observation_clip = 100.0;
  a.checkpoint_replay_buffer = false;
  a.checkpoint_every = 777;
  a.log_every = 50;
  a.final_eval_episodes = 7;
  a.validation_every = 500;
  a.validation_episodes = 1;
  a.validation_seed = 0;
  a.keep_best_validation = true;
  return a;
}

class ArgsFieldsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sloshdock_args_fields_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& text) {
    const fs::path path = dir_ / ("args" + std::to_string(files_++) + ".yaml");
    std::ofstream(path) << text;
    return path.string();
  }

  // The InputError message of loading `text` as Args ("" if it loads).
  template <class Args>
  std::string LoadError(const std::string& text) {
    try {
      LoadArgsFile<Args>(Write(text));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
  int files_ = 0;
};

TEST_F(ArgsFieldsTest, PpoArgsRoundTripThroughYaml) {
  const PpoArgs args = NonDefaultPpo();
  ExpectEveryFieldChanged(args);
  const PpoArgs loaded = LoadArgsFile<PpoArgs>(Write(ArgsToYaml(args)));
  ExpectSameFields(args, loaded);
  EXPECT_EQ(loaded.seed, 8999999999999999ULL);
  EXPECT_EQ(loaded.gamma, 0.1 + 0.2);
  EXPECT_EQ(ArgsToYaml(loaded), ArgsToYaml(args));
}

TEST_F(ArgsFieldsTest, SacArgsRoundTripThroughYaml) {
  const SacArgs args = NonDefaultSac();
  ExpectEveryFieldChanged(args);
  const SacArgs loaded = LoadArgsFile<SacArgs>(Write(ArgsToYaml(args)));
  ExpectSameFields(args, loaded);
  EXPECT_EQ(loaded.critic_hidden, (std::vector<int>{400, 300}));
  EXPECT_EQ(ArgsToYaml(loaded), ArgsToYaml(args));
}

TEST_F(ArgsFieldsTest, WriterGivesOneCommentedLinePerField) {
  const std::vector<Field> fields = Fields(PpoArgs{});
  std::istringstream lines(ArgsToYaml(PpoArgs{}));
  std::string line;
  std::size_t i = 0;
  for (; std::getline(lines, line); ++i) {
    ASSERT_LT(i, fields.size()) << line;
    EXPECT_EQ(line.rfind(fields[i].name + ": ", 0), 0u) << line;
    EXPECT_THAT(line, HasSubstr("  # " + fields[i].doc));
  }
  EXPECT_EQ(i, fields.size());
  const std::string yaml = ArgsToYaml(PpoArgs{});
  EXPECT_THAT(yaml, HasSubstr("\nactor_hidden: [128, 64]  #"));
  EXPECT_THAT(yaml, HasSubstr("\nlearning_rate: 1e-04  #"));
  EXPECT_THAT(yaml, HasSubstr("\nanneal_lr: false  #"));
  EXPECT_THAT(yaml, HasSubstr("\nactivation: tanh  #"));
}

TEST_F(ArgsFieldsTest, AbsentKeysKeepTheirDefaults) {
  const PpoArgs loaded = LoadArgsFile<PpoArgs>(Write("num_envs: 2\n# only a comment\n"));
  PpoArgs expected;
  expected.num_envs = 2;
  ExpectSameFields(expected, loaded);
  ExpectSameFields(SacArgs{}, LoadArgsFile<SacArgs>(Write("")));
}

TEST_F(ArgsFieldsTest, UnknownKeyIsNamed) {
  const std::string message = LoadError<PpoArgs>("gamma: 0.9\ntarget_kll: 0.01\n");
  EXPECT_THAT(message, HasSubstr("unknown key 'target_kll'"));
  // A key of the other algorithm is unknown too.
  EXPECT_THAT(LoadError<PpoArgs>("tau: 0.01\n"), HasSubstr("unknown key 'tau'"));
}

TEST_F(ArgsFieldsTest, OutOfRangeValuesNameFieldValueAndRange) {
  EXPECT_EQ(LoadError<PpoArgs>("gamma: 1.5\n"),
            "field 'gamma' = 1.5 is out of range: allowed [0, 1]");
  EXPECT_EQ(LoadError<PpoArgs>("num_envs: 0\n"),
            "field 'num_envs' = 0 is out of range: allowed [1, 4096]");
  EXPECT_THAT(LoadError<SacArgs>("total_steps: 1e13\n"),
              HasSubstr("field 'total_steps' = 1e+13 is out of range: allowed [1, 1e+12]"));
  EXPECT_THAT(LoadError<SacArgs>("tau: -0.1\n"), HasSubstr("field 'tau' = -0.1"));
  EXPECT_THAT(LoadError<PpoArgs>("seed: -1\n"), HasSubstr("field 'seed' = -1 is out of range"));
}

TEST_F(ArgsFieldsTest, NonWholeIntegersAreRejected) {
  EXPECT_EQ(LoadError<PpoArgs>("num_envs: 2.5\n"),
            "field 'num_envs' = 2.5 must be a whole number in [1, 4096]");
  EXPECT_EQ(LoadError<SacArgs>("buffer_size: 1000.5\n"),
            "field 'buffer_size' = 1000.5 must be a whole number in [1, 1e+09]");
  EXPECT_THAT(LoadError<SacArgs>("actor_hidden: [64, 32.5]\n"),
              HasSubstr("field 'actor_hidden[1]' = 32.5 must be a whole number in [1, 65536]"));
  EXPECT_THAT(LoadError<PpoArgs>("rollout_steps: many\n"), HasSubstr("'rollout_steps'"));
}

TEST_F(ArgsFieldsTest, ListsMustBeNonEmptyAndInRange) {
  EXPECT_EQ(LoadError<PpoArgs>("actor_hidden: []\n"),
            "field 'actor_hidden' is an empty list: allowed one or more whole numbers in [1, 65536]");
  EXPECT_THAT(LoadError<SacArgs>("critic_hidden: [64, 0]\n"),
              HasSubstr("field 'critic_hidden[1]' = 0 is out of range: allowed [1, 65536]"));
  EXPECT_THAT(LoadError<PpoArgs>("critic_hidden: 64\n"), HasSubstr("'critic_hidden' must be a list"));
}

TEST_F(ArgsFieldsTest, BadChoicesListTheAllowedOnes) {
  EXPECT_EQ(LoadError<PpoArgs>("activation: sigmoid\n"),
            "field 'activation' = 'sigmoid' is not allowed: allowed tanh, relu");
  EXPECT_THAT(LoadError<PpoArgs>("action_squash: none\n"),
              HasSubstr("field 'action_squash' = 'none' is not allowed: allowed clip, tanh"));
  EXPECT_THAT(LoadError<SacArgs>("autotune_entropy: maybe\n"),
              HasSubstr("field 'autotune_entropy' = 'maybe' is not a boolean"));
}

// The validator applies the same checks to values set in code (command-line overrides).
TEST_F(ArgsFieldsTest, ValidatorChecksValuesSetInCode) {
  ValidateArgs(PpoArgs{});
  ValidateArgs(SacArgs{});
  ValidateArgs(NonDefaultPpo());
  ValidateArgs(NonDefaultSac());
  auto message = [](auto args) -> std::string {
    try {
      ValidateArgs(args);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  PpoArgs ppo;
  ppo.total_steps = 0;
  EXPECT_EQ(message(ppo), "field 'total_steps' = 0 is out of range: allowed [1, 1e+12]");
  ppo = PpoArgs{};
  ppo.num_threads = 300;
  EXPECT_EQ(message(ppo), "field 'num_threads' = 300 is out of range: allowed [1, 256]");
  ppo = PpoArgs{};
  ppo.learning_rate = std::nan("");
  EXPECT_THAT(message(ppo), HasSubstr("field 'learning_rate' = nan"));
  ppo = PpoArgs{};
  ppo.activation = "gelu";
  EXPECT_EQ(message(ppo), "field 'activation' = 'gelu' is not allowed: allowed tanh, relu");
  ppo = PpoArgs{};
  ppo.critic_hidden = {};
  EXPECT_THAT(message(ppo), HasSubstr("field 'critic_hidden' is an empty list"));
  SacArgs sac;
  sac.seed = 9000000000000001ULL;
  EXPECT_THAT(message(sac), HasSubstr("field 'seed' = 9000000000000001 is out of range: allowed [0, 9e+15]"));
  sac = SacArgs{};
  sac.actor_hidden = {64, -3};
  EXPECT_THAT(message(sac), HasSubstr("field 'actor_hidden[1]' = -3 is out of range"));

  // The prefix is prepended to each field name.
  ArgsValidator validator("sac.");
  sac = SacArgs{};
  sac.tau = 2.0;
  try {
    sac.VisitFields(validator);
    ADD_FAILURE() << "tau = 2 was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("field 'sac.tau' = 2 is out of range: allowed [0, 1]"));
  }
}

TEST_F(ArgsFieldsTest, HelpListsEveryFieldWithDefaultRangeAndDoc) {
  const std::string ppo_help = ArgsHelp(PpoArgs{});
  for (const Field& field : Fields(PpoArgs{})) {
    EXPECT_THAT(ppo_help, HasSubstr("  " + field.name + " ")) << field.name;
    EXPECT_THAT(ppo_help, HasSubstr(field.doc)) << field.name;
  }
  const std::string sac_help = ArgsHelp(SacArgs{});
  for (const Field& field : Fields(SacArgs{})) {
    EXPECT_THAT(sac_help, HasSubstr("  " + field.name + " ")) << field.name;
    EXPECT_THAT(sac_help, HasSubstr(field.doc)) << field.name;
  }
  EXPECT_THAT(ppo_help, HasSubstr("(default 0.001; range [0, 1000])"));
  EXPECT_THAT(ppo_help, HasSubstr("(default tanh; one of tanh|relu)"));
  EXPECT_THAT(ppo_help, HasSubstr("(default [128, 64, 8]; each in [1, 65536])"));
  EXPECT_THAT(sac_help, HasSubstr("(default true; true|false)"));
  // One line per field; the docs start in the same column on every line.
  std::istringstream lines(ppo_help);
  std::string line;
  std::size_t count = 0, doc_column = std::string::npos;
  const std::vector<Field> fields = Fields(PpoArgs{});
  for (; std::getline(lines, line); ++count) {
    ASSERT_LT(count, fields.size());
    const std::size_t column = line.rfind(fields[count].doc);
    if (doc_column == std::string::npos) doc_column = column;
    EXPECT_EQ(column, doc_column) << line;
  }
  EXPECT_EQ(count, fields.size());
}

// Every shipped file in configs/rl loads into the struct its name says (ppo_*, sac_*).
TEST_F(ArgsFieldsTest, ShippedConfigsLoad) {
  const fs::path folder = fs::path(SLOSHDOCK_SOURCE_DIR) / "configs" / "rl";
  int loaded = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    if (name.rfind("ppo_", 0) == 0) {
      EXPECT_NO_THROW(ValidateArgs(LoadArgsFile<PpoArgs>(entry.path().string())));
    } else if (name.rfind("sac_", 0) == 0) {
      EXPECT_NO_THROW(ValidateArgs(LoadArgsFile<SacArgs>(entry.path().string())));
    } else {
      ADD_FAILURE() << "configs/rl/" << name << " starts with neither ppo_ nor sac_";
    }
    ++loaded;
  }
  EXPECT_GE(loaded, 2);
}

// The paper files hold exactly the struct defaults (docs/design.md rule 8: the files mirror the code).
TEST_F(ArgsFieldsTest, PaperConfigsMirrorTheDefaults) {
  const fs::path folder = fs::path(SLOSHDOCK_SOURCE_DIR) / "configs" / "rl";
  EXPECT_EQ(ArgsToYaml(LoadArgsFile<PpoArgs>((folder / "ppo_paper.yaml").string())),
            ArgsToYaml(PpoArgs{}));
  EXPECT_EQ(ArgsToYaml(LoadArgsFile<SacArgs>((folder / "sac_paper.yaml").string())),
            ArgsToYaml(SacArgs{}));
}

}  // namespace
}  // namespace sloshdock::rl
