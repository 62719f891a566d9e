#include "sloshdock/eval/record_fields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace sloshdock::eval {
namespace {

TEST(RecordFields, ReadsTheFieldsInOrder) {
  RecordFields fields("  0x1.8p+1 7\t18446744073709551615  nan ");
  EXPECT_EQ(fields.size(), 4u);
  EXPECT_EQ(fields.Real(), 3.0);
  EXPECT_EQ(fields.Integer(), 7);
  EXPECT_EQ(fields.Seed(), 18446744073709551615ull);
  EXPECT_TRUE(std::isnan(fields.Real(true)));
  EXPECT_TRUE(fields.ok());
}

TEST(RecordFields, AMissingFieldMarksTheRecordBad) {
  RecordFields fields("1");
  fields.Integer();
  EXPECT_TRUE(fields.ok());
  fields.Real();
  EXPECT_FALSE(fields.ok());
}

TEST(RecordFields, RealsMustBeFiniteUnlessNanMarksAMissingValue) {
  for (const std::string text : {"nan", "inf", "-inf", "1e999"}) {
    RecordFields fields(text);
    fields.Real();
    EXPECT_FALSE(fields.ok()) << text;
  }
  RecordFields missing("nan");
  missing.Real(true);
  EXPECT_TRUE(missing.ok());
  RecordFields infinite("inf");
  infinite.Real(true);
  EXPECT_FALSE(infinite.ok());
  RecordFields any("-inf");
  EXPECT_EQ(any.RealOrNonFinite(), -INFINITY);
  EXPECT_TRUE(any.ok());
}

TEST(RecordFields, ANumberMustFillItsField) {
  for (const std::string text : {"1.5x", "0x", "--1", "1,5"}) {
    RecordFields fields(text);
    fields.RealOrNonFinite();
    EXPECT_FALSE(fields.ok()) << text;
  }
}

TEST(RecordFields, IntegersAreWholeAndInRange) {
  auto accepted = [](const std::string& text, long long max) {
    RecordFields fields(text);
    fields.Integer(max);
    return fields.ok();
  };
  EXPECT_TRUE(accepted("0", 5));
  EXPECT_TRUE(accepted("5", 5));
  EXPECT_FALSE(accepted("6", 5));
  EXPECT_FALSE(accepted("-1", 5));
  EXPECT_FALSE(accepted("1.0", 5));
  EXPECT_TRUE(accepted("2147483647", 2147483647));
  EXPECT_FALSE(accepted("2147483648", 2147483647));
  // strtoll saturates at LLONG_MAX with ERANGE: refused, not read as the maximum.
  EXPECT_FALSE(accepted("99999999999999999999", 9223372036854775807LL));
  EXPECT_TRUE(accepted("9223372036854775807", 9223372036854775807LL));
}

TEST(RecordFields, SignedIntegersAreWholeAndInTheirRange) {
  auto accepted = [](const std::string& text) {
    RecordFields fields(text);
    fields.SignedInteger(-1, 11);
    return fields.ok();
  };
  EXPECT_TRUE(accepted("-1"));
  EXPECT_TRUE(accepted("0"));
  EXPECT_TRUE(accepted("11"));
  EXPECT_FALSE(accepted("-2"));
  EXPECT_FALSE(accepted("12"));
  EXPECT_FALSE(accepted("-1.0"));
  EXPECT_FALSE(accepted("-"));
}

TEST(RecordFields, SeedsAreUnsignedDigitsOnly) {
  auto accepted = [](const std::string& text) {
    RecordFields fields(text);
    fields.Seed();
    return fields.ok();
  };
  EXPECT_TRUE(accepted("0"));
  EXPECT_TRUE(accepted("9223372036854775808"));  // 2^63: beyond a signed read
  EXPECT_FALSE(accepted("18446744073709551616"));  // 2^64
  EXPECT_FALSE(accepted("-1"));  // strtoull would wrap it around
  EXPECT_FALSE(accepted("+1"));
  EXPECT_FALSE(accepted("12a"));
}

TEST(RecordFields, ACallerCheckCanRefuseTheRecord) {
  RecordFields fields("3");
  fields.Require(fields.Integer() < 3);
  EXPECT_FALSE(fields.ok());
}

}  // namespace
}  // namespace sloshdock::eval
