// The config reader: values overwrite defaults, every bad value names its full path, unknown
// keys are found anywhere in the document.
#include "sloshdock/common/config_node.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "sloshdock/common/error.h"

namespace sloshdock {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(ConfigNode, ReadsPresentKeysAndKeepsDefaults) {
  const ConfigNode root = ConfigNode::Parse("a:\n  x: 2.5\n  v: [1, 2, 3]\n  flag: true\n", "t");
  const ConfigNode a = root.Child("a");
  double x = 1.0, y = 7.0;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  bool flag = false;
  a.Read("x", &x);
  a.Read("y", &y);
  a.Read("v", &v);
  a.Read("flag", &flag);
  EXPECT_EQ(x, 2.5);
  EXPECT_EQ(y, 7.0);
  EXPECT_EQ(v, Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(flag);
  EXPECT_NO_THROW(root.RequireAllKeysUsed());
}

TEST(ConfigNode, UnknownKeysAreReportedWithTheirPath) {
  const ConfigNode root =
      ConfigNode::Parse("a:\n  x: 1\n  typo: 2\nlist:\n  - {start: 1, bogus: 3}\n", "cfg.yaml");
  double x = 0;
  root.Child("a").Read("x", &x);
  EXPECT_THAT([&] { root.RequireAllKeysUsed(); },
              ThrowsMessage<InputError>(HasSubstr("cfg.yaml: unknown key 'a.typo'")));
  root.Child("a").Read("typo", &x);
  for (const ConfigNode& item : root.Sequence("list")) item.Read("start", &x);
  EXPECT_THAT([&] { root.RequireAllKeysUsed(); },
              ThrowsMessage<InputError>(HasSubstr("unknown key 'list[0].bogus'")));
}

// Found by fuzz/fuzz_task_config (fuzz/regressions/fuzz_task_config/): a map or a list used as
// a key made the unknown-key check throw yaml-cpp's bad conversion instead of an InputError.
TEST(ConfigNode, KeysThatAreMapsOrListsAreRefused) {
  const ConfigNode root = ConfigNode::Parse("task: {mode: test, {mode: test, pus2}}\n", "task.yaml");
  std::string mode;
  root.Child("task").Read("mode", &mode);
  EXPECT_EQ(mode, "test");
  EXPECT_THAT([&] { root.RequireAllKeysUsed(); },
              ThrowsMessage<InputError>(HasSubstr("task.yaml: a key of 'task' is a map: keys must be names")));
  const ConfigNode top = ConfigNode::Parse("[1, 2]: 3\n", "top.yaml");
  EXPECT_THAT([&] { top.RequireAllKeysUsed(); },
              ThrowsMessage<InputError>(HasSubstr("top.yaml: a key of the top level is a list: keys must be names")));
}

TEST(ConfigNode, BadValuesNameTheFieldAndValue) {
  const ConfigNode root = ConfigNode::Parse(
      "a:\n  n: .nan\n  s: hello\n  v: [1, 2]\n  i: 2.5\n  b: maybe\n  c: blue\n", "t");
  const ConfigNode a = root.Child("a");
  double d = 0;
  int i = 0;
  bool b = false;
  Eigen::Vector3d v;
  std::string c;
  EXPECT_THAT([&] { a.Read("n", &d); }, ThrowsMessage<InputError>(HasSubstr("'a.n' = nan")));
  EXPECT_THAT([&] { a.Read("s", &d); },
              ThrowsMessage<InputError>(HasSubstr("'a.s' = 'hello' is not a number")));
  EXPECT_THAT([&] { a.Read("v", &v); },
              ThrowsMessage<InputError>(HasSubstr("'a.v' has 2 entries: allowed exactly 3")));
  EXPECT_THAT([&] { a.Read("i", &i); }, ThrowsMessage<InputError>(HasSubstr("an integer")));
  EXPECT_THAT([&] { a.Read("b", &b); }, ThrowsMessage<InputError>(HasSubstr("true or false")));
  EXPECT_THAT([&] { a.ReadChoice("c", {"red", "green"}, &c); },
              ThrowsMessage<InputError>(HasSubstr("'a.c' = 'blue' is not allowed: allowed red, green")));
  EXPECT_THAT([&] { root.Child("missing"); }, ThrowsMessage<InputError>(HasSubstr("'missing'")));
}

TEST(ConfigNode, FilesThatAreMissingOrNotYamlAreReported) {
  EXPECT_THAT([] { ConfigNode::LoadFile("/no/such/file.yaml"); },
              ThrowsMessage<InputError>(HasSubstr("'/no/such/file.yaml' cannot be opened")));
  EXPECT_THAT([] { ConfigNode::Parse("a: [1, 2\n", "bad.yaml"); },
              ThrowsMessage<InputError>(HasSubstr("bad.yaml: not valid YAML")));
  EXPECT_THAT([] { ConfigNode::Parse("- 1\n- 2\n", "list.yaml"); },
              ThrowsMessage<InputError>(HasSubstr("top level must be a map")));
}

TEST(Error, RangeChecksFormatFieldValueAndRange) {
  EXPECT_THAT([] { RequirePositive("m", -250.0); },
              ThrowsMessage<InputError>(HasSubstr("field 'm' = -250 is out of range: allowed > 0")));
  EXPECT_THAT([] { RequireInRange("f", 1.5, 0.0, 1.0); },
              ThrowsMessage<InputError>(HasSubstr("allowed [0, 1]")));
  EXPECT_THAT([] { RequireInOpenRange("f", 0.0, 0.0, 1.0); },
              ThrowsMessage<InputError>(HasSubstr("allowed (0, 1)")));
  EXPECT_THROW(RequireNonNegative("x", std::nan("")), InputError);
  EXPECT_NO_THROW(RequireInRange("f", 1.0, 0.0, 1.0));
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(1e-9), "1e-09");
  EXPECT_EQ(FormatNumber(-250.0), "-250");
}

}  // namespace
}  // namespace sloshdock
