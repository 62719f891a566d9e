// One field list, three derived uses: a sample spec listed once is read from YAML, validated
// with messages naming the full field path, and written as YAML that reads back to itself.
#include "sloshdock/common/spec_fields.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace sloshdock {
namespace {

using ::testing::ThrowsMessage;

enum class Shape { kRound, kSquare };

struct Stop {
  int index = -1;
  double time = 0.0;
};

struct SampleSpec {
  double mass = 2.5;
  int count = 3;
  bool enabled = true;
  Shape shape = Shape::kRound;
  Eigen::Vector3d offset{0.1, 0.0, -1.0};
  double weights[4] = {1.0, 2.0, 3.0, 4.0};
  double damping = -1.0;   // auto
  double exponent = -1.0;  // auto, left out while auto
  double limit = 0.5;      // in [0, mass)
  std::string mode;        // "", fast or slow
  std::string table;       // a path
  std::vector<Stop> stops;
};

template <class Fields>
void VisitSampleFields(Fields& f, SampleSpec& s) {
  f.Section("body", [&] {
    f.Number("mass", &s.mass, Allowed::Positive());
    f.Number("count", &s.count, Allowed::In(0, 10));
    f.Flag("enabled", &s.enabled);
    f.Choice("shape", &s.shape, {{"round", Shape::kRound}, {"square", Shape::kSquare}});
    f.Vector("offset", &s.offset);
    f.Section("inner", [&] {
      f.List("weights", s.weights, 4, Allowed::NonNegative(), NumberStyle::kShortest, true);
      f.NumberOrAuto("damping", &s.damping);
      f.NumberOrAuto("exponent", &s.exponent, AutoWrite::kOmitted, NumberStyle::kDigits17);
      f.Number("limit", &s.limit, Allowed::InRightOpen(0.0, s.mass, "body.mass"));
    });
    f.Word("mode", &s.mode, {"", "fast", "slow"});
    f.Path("table", &s.table);
    f.Records("stops", &s.stops, Stop{}, [](auto& r, Stop& stop) {
      r.Number("index", &stop.index, Allowed::In(0, 11));
      r.Number("time", &stop.time, Allowed::NonNegative());
    });
  });
}

SampleSpec Read(const std::string& yaml, const std::string& folder = "") {
  SampleSpec spec;
  const ConfigNode root = ConfigNode::Parse(yaml, "test");
  SpecReader reader(root, folder);
  VisitSampleFields(reader, spec);
  root.RequireAllKeysUsed();
  return spec;
}

void Validate(SampleSpec spec) {
  SpecValidator validator;
  VisitSampleFields(validator, spec);
}

std::string Write(SampleSpec spec, NumberStyle style = NumberStyle::kDigits17) {
  SpecYamlWriter writer(style);
  VisitSampleFields(writer, spec);
  return writer.text();
}

TEST(SpecFields, TheWriterPrintsEveryFieldInItsSectionAndFormat) {
  SampleSpec spec;
  spec.stops = {{3, 10.0}, {7, 0.1}};
  EXPECT_EQ(Write(spec),
            "body:\n"
            "  mass: 2.5\n"
            "  count: 3\n"
            "  enabled: true\n"
            "  shape: round\n"
            "  offset: [0.1, 0, -1]\n"
            "  inner:\n"
            "    weights: [1, 2, 3, 4]\n"
            "    damping: auto\n"
            "    limit: 0.5\n"
            "  mode: \"\"\n"
            "  table: \"\"\n"
            "  stops: [{index: 3, time: 10}, {index: 7, time: 0.10000000000000001}]\n");
  spec.damping = 0.1;
  spec.exponent = 0.1;
  spec.limit = 0.1;
  spec.stops.clear();
  const std::string shortest = Write(spec, NumberStyle::kShortest);
  EXPECT_NE(shortest.find("    damping: 0.1\n    exponent: 0.10000000000000001\n    limit: 0.1\n"),
            std::string::npos)
      << shortest;
  EXPECT_NE(shortest.find("  stops: []\n"), std::string::npos) << shortest;
}

TEST(SpecFields, WhatTheWriterWritesReadsBackToTheSameSpec) {
  SampleSpec spec;
  spec.mass = 1.0 / 3.0;
  spec.limit = 0.25;
  spec.count = 9;
  spec.enabled = false;
  spec.shape = Shape::kSquare;
  spec.offset = Eigen::Vector3d(1e-9, -2.0 / 7.0, 3.0);
  spec.damping = 0.7;
  spec.exponent = 0.3;
  spec.mode = "slow";
  spec.table = "/data/table one.csv";
  spec.stops = {{0, 1.0 / 3.0}, {11, 5.0}};
  const SampleSpec back = Read(Write(spec));
  EXPECT_EQ(Write(back), Write(spec));
  EXPECT_EQ(back.mass, spec.mass);
  EXPECT_EQ(back.shape, Shape::kSquare);
  EXPECT_EQ(back.offset, spec.offset);
  EXPECT_EQ(back.table, "/data/table one.csv");
  ASSERT_EQ(back.stops.size(), 2u);
  EXPECT_EQ(back.stops[0].time, 1.0 / 3.0);
  EXPECT_EQ(back.stops[1].index, 11);
}

TEST(SpecFields, TheReaderOverwritesOnlyWhatTheDocumentHolds) {
  const SampleSpec spec = Read("body:\n  count: 7\n  inner:\n    weights: 0.5\n    damping: auto\n"
                               "  table: tables/t.csv\n",
                               "/configs");
  EXPECT_EQ(spec.count, 7);
  EXPECT_EQ(spec.mass, 2.5);  // absent: the default
  for (double w : spec.weights) EXPECT_EQ(w, 0.5);  // one number for every entry
  EXPECT_EQ(spec.damping, -1.0);
  EXPECT_EQ(spec.table, "/configs/tables/t.csv");  // relative paths from the config folder
  EXPECT_EQ(Read("body:\n  table: builtin:cfd\n").table, "builtin:cfd");
  EXPECT_THAT([] { Read("body:\n  shape: oval\n"); }, ThrowsMessage<InputError>(::testing::HasSubstr("body.shape")));
  EXPECT_THAT([] { Read("body:\n  inner:\n    damping: soon\n"); },
              ThrowsMessage<InputError>("field 'body.inner.damping' = 'soon' is not allowed: allowed a number or auto"));
  EXPECT_THAT([] { Read("body:\n  colour: red\n"); }, ThrowsMessage<InputError>(::testing::HasSubstr("body.colour")));
}

TEST(SpecFields, TheValidatorNamesTheFieldItsValueAndTheAllowedRange) {
  EXPECT_NO_THROW(Validate(SampleSpec{}));
  auto message = [](auto change) {
    SampleSpec spec;
    change(spec);
    try {
      Validate(spec);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([](SampleSpec& s) { s.mass = 0.0; }), "field 'body.mass' = 0 is out of range: allowed > 0");
  EXPECT_EQ(message([](SampleSpec& s) { s.count = 11; }), "field 'body.count' = 11 is out of range: allowed [0, 10]");
  EXPECT_EQ(message([](SampleSpec& s) { s.offset(2) = std::nan(""); }),
            "field 'body.offset[2]' = nan is out of range: allowed a finite number");
  EXPECT_EQ(message([](SampleSpec& s) { s.weights[1] = -1.0; }),
            "field 'body.inner.weights[1]' = -1 is out of range: allowed >= 0");
  EXPECT_EQ(message([](SampleSpec& s) { s.limit = 2.5; }),
            "field 'body.inner.limit' = 2.5 is out of range: allowed [0, body.mass = 2.5)");
  EXPECT_EQ(message([](SampleSpec& s) { s.stops = {{3, 1.0}, {12, 1.0}}; }),
            "field 'body.stops[1].index' = 12 is out of range: allowed [0, 11]");
  EXPECT_EQ(message([](SampleSpec& s) { s.stops = {{3, -1.0}}; }),
            "field 'body.stops[0].time' = -1 is out of range: allowed >= 0");
}

TEST(SpecFields, EachAllowedKindAcceptsItsRangeAndRejectsNonFiniteNumbers) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW(Allowed::Any().Check("x", inf));
  EXPECT_THROW(Allowed::Finite().Check("x", inf), InputError);
  EXPECT_NO_THROW(Allowed::InLeftOpen(0.0, 1.0).Check("x", 1.0));
  EXPECT_THAT([] { Allowed::InLeftOpen(0.0, 1.0).Check("x", 0.0); },
              ThrowsMessage<InputError>("field 'x' = 0 is out of range: allowed (0, 1]"));
  EXPECT_NO_THROW(Allowed::InRightOpen(0.0, 1.0).Check("x", 0.0));
  EXPECT_THAT([] { Allowed::InRightOpen(0.0, 1.0).Check("x", 1.0); },
              ThrowsMessage<InputError>("field 'x' = 1 is out of range: allowed [0, 1)"));
  EXPECT_THAT([] { Allowed::InOpen(0.0, 1.0).Check("x", 1.0); },
              ThrowsMessage<InputError>("field 'x' = 1 is out of range: allowed (0, 1)"));
  EXPECT_THROW(Allowed::In(0.0, 1.0).Check("x", std::nan("")), InputError);
}

}  // namespace
}  // namespace sloshdock
