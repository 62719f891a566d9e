// The description texts of a policy file (rl::ReadPolicyMetadata, what rl::Policy::Load parses
// itself): a shipped policy's texts read back, and every corrupt field refused with an
// InputError naming it.
#include "sloshdock/rl/io/policy_metadata.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "sloshdock/common/error.h"

namespace sloshdock::rl {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// models/pendulum/ppo_pendulum_seed1/policy.pt's meta text with `field` set to `value`.
std::string Meta(const std::string& field = "", const std::string& value = "") {
  std::string meta =
      R"({"action_high":[2.0],"action_low":[-2.0],"activation":"tanh","algorithm":"ppo","ensemble":1,)"
      R"("hidden":[64,64],"input_dim":3,"normalize_observations":true,"output_dim":1,"squash":"clip",)"
      R"("task":"pendulum"})";
  if (!field.empty()) {
    const std::size_t at = meta.find("\"" + field + "\":") + field.size() + 3;
    meta.replace(at, meta.find_first_of(",}", meta[at] == '[' ? meta.find(']', at) : at) - at, value);
  }
  return meta;
}

// Its normaliser state (3 observations).
constexpr const char* kNormalizer =
    "normalizer 3 4696832267602697074 4621819117588971520 4604759694248566680 4599460048094992239 "
    "4582809875127215500 4594344149567294852 4590641474932251568 4613918956282998691";

TEST(PolicyMetadata, ReadsAShippedPolicysDescription) {
  const PolicyMetadata d = ReadPolicyMetadata(Meta(), kNormalizer, "policy.pt");
  EXPECT_EQ(d.algorithm, "ppo");
  EXPECT_EQ(d.task, "pendulum");
  EXPECT_EQ(d.Widths(), (std::vector<int>{3, 64, 64, 1}));
  EXPECT_EQ(d.action_low.size(), 1);
  EXPECT_DOUBLE_EQ(d.action_high[0], 2.0);
  EXPECT_TRUE(d.normalize_observations);
  EXPECT_EQ(d.normalizer.dim(), 3);
  EXPECT_DOUBLE_EQ(d.normalizer.clip(), 10.0);
  EXPECT_THAT([] { ReadPolicyMetadata(Meta("squash", "\"none\""), kNormalizer, "p.pt"); },
              ThrowsMessage<InputError>(HasSubstr("policy file 'p.pt' describes an invalid actor")));
  EXPECT_THAT([] { ReadPolicyMetadata(Meta().substr(0, 40), kNormalizer, "p.pt"); },
              ThrowsMessage<InputError>(HasSubstr("policy file 'p.pt' has a corrupt description")));
}

// Found by fuzz/fuzz_policy_metadata (fuzz/regressions/fuzz_policy_metadata/): "ensemble":
// 11e300 was converted to int (undefined behaviour; UBSan's float-cast-overflow). With it, the
// widths are bounded before use: a width of 2^31 - 1 overflowed the parameter count's int
// arithmetic, and an input_dim of 10^8 allocated a normaliser of 1.6 GB before the state check.
TEST(PolicyMetadata, NumbersThatAreNotWholeWidthsInRangeAreRefusedByName) {
  EXPECT_THAT([] { ReadPolicyMetadata(Meta("ensemble", "11e300"), kNormalizer, "p.pt"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "policy file 'p.pt' has a corrupt description (field 'ensemble' = 1.1e+301: allowed a whole "
                  "number in [1, 1])")));
  EXPECT_THAT([] { ReadPolicyMetadata(Meta("input_dim", "3.5"), kNormalizer, "p.pt"); },
              ThrowsMessage<InputError>(HasSubstr("field 'input_dim' = 3.5: allowed a whole number in [1, 1024]")));
  EXPECT_THAT([] { ReadPolicyMetadata(Meta("input_dim", "100000000"), kNormalizer, "p.pt"); },
              ThrowsMessage<InputError>(HasSubstr("field 'input_dim' = 100000000: allowed")));
  EXPECT_THAT([] { ReadPolicyMetadata(Meta("hidden", "[64,2147483647]"), kNormalizer, "p.pt"); },
              ThrowsMessage<InputError>(HasSubstr("field 'hidden[1]' = 2147483647: allowed")));
  EXPECT_THAT([] { ReadPolicyMetadata(Meta("output_dim", "-1"), kNormalizer, "p.pt"); },
              ThrowsMessage<InputError>(HasSubstr("field 'output_dim' = -1: allowed")));
  EXPECT_THAT([] { ReadPolicyMetadata(Meta("hidden", "64"), kNormalizer, "p.pt"); },
              ThrowsMessage<InputError>(HasSubstr("field 'hidden' = 64: allowed a list of layer widths")));
}

}  // namespace
}  // namespace sloshdock::rl
