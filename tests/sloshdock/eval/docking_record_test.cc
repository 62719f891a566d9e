// A docking episode's record as eval_state.txt holds it (SerializeDockingEpisodeRecord and
// ParseDockingEpisodeRecord): the passive-safety metrics and the fault detector's report come back
// exactly, a line of the format before them is refused, and so are values out of their range.
// Its CSV row carries the outcome class and those fields in the columns the header names.
#include "sloshdock/eval/docking_record.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "sloshdock/eval/docking_episode_csv.h"

namespace sloshdock::eval {
namespace {

std::vector<std::string> Fields(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, separator)) {
    if (separator != ' ' || !field.empty()) fields.push_back(field);
  }
  return fields;
}

std::string Join(const std::vector<std::string>& fields) {
  std::string line;
  for (const std::string& f : fields) line += (line.empty() ? "" : " ") + f;
  return line;
}

// A time-limited episode held passively safe, whose detector isolated thruster 7 stuck on.
DockingEpisodeRecord SafeAbortWithIsolatedFault() {
  DockingEpisodeRecord r;
  r.fill = 0.3;
  r.result.seed = 5001;
  dynamics::DockingEpisodeMetrics& m = r.result.metrics;
  m.outcome = dynamics::DockingOutcome::kTimeLimit;
  m.elapsed_time = 10000.0;
  m.steps = 10000;
  m.control_effort = 123.25;
  m.passive_safe_share = 0.1 + 0.2;  // not a short decimal: the hex text must keep every bit
  m.ended_passively_safe = true;
  r.fdir.detected = true;
  r.fdir.detected_s = 412.5;
  r.fdir.isolated = true;
  r.fdir.thruster = 7;
  r.fdir.mode = fdir::ThrusterFaultMode::kStuckOn;
  r.fdir.isolated_s = 414.0;
  r.truth_fault.thruster = 7;
  r.truth_fault.stuck_on = true;
  r.truth_fault.onset_s = 411.0;
  r.truth_fault.first_firing_s = 411.0;
  return r;
}

TEST(DockingRecord, PassiveSafetyAndTheFaultReportComeBackExactly) {
  const DockingEpisodeRecord r = SafeAbortWithIsolatedFault();
  const std::string line = SerializeDockingEpisodeRecord(r);
  DockingEpisodeRecord back;
  ASSERT_TRUE(ParseDockingEpisodeRecord(line, &back)) << line;
  EXPECT_EQ(back.result.metrics.passive_safe_share, r.result.metrics.passive_safe_share);
  EXPECT_TRUE(back.result.metrics.ended_passively_safe);
  EXPECT_TRUE(back.fdir.detected);
  EXPECT_EQ(back.fdir.detected_s, 412.5);
  EXPECT_TRUE(back.fdir.isolated);
  EXPECT_EQ(back.fdir.thruster, 7);
  EXPECT_EQ(back.fdir.mode, fdir::ThrusterFaultMode::kStuckOn);
  EXPECT_EQ(back.fdir.isolated_s, 414.0);
  EXPECT_EQ(back.truth_fault.thruster, 7);
  EXPECT_TRUE(back.truth_fault.stuck_on);
  EXPECT_EQ(back.truth_fault.onset_s, 411.0);
  EXPECT_EQ(back.truth_fault.first_firing_s, 411.0);
  EXPECT_EQ(SerializeDockingEpisodeRecord(back), line);

  // Nothing detected, no step outside the sphere: the missing values stay missing.
  DockingEpisodeRecord quiet;
  DockingEpisodeRecord quiet_back;
  ASSERT_TRUE(ParseDockingEpisodeRecord(SerializeDockingEpisodeRecord(quiet), &quiet_back));
  EXPECT_TRUE(std::isnan(quiet_back.result.metrics.passive_safe_share));
  EXPECT_FALSE(quiet_back.fdir.detected);
  EXPECT_TRUE(std::isnan(quiet_back.fdir.detected_s));
  EXPECT_EQ(quiet_back.fdir.thruster, -1);
  EXPECT_EQ(quiet_back.fdir.mode, fdir::ThrusterFaultMode::kNone);
  EXPECT_EQ(quiet_back.truth_fault.thruster, -1);
  EXPECT_TRUE(std::isnan(quiet_back.truth_fault.first_firing_s));
}

// A line of the earlier formats (33 fields, ending with the wall time; 41, ending with the
// detector's report) is not read as a record with default values: it is refused, and --resume
// reports the line.
TEST(DockingRecord, ALineOfTheEarlierFormatIsRefused) {
  const std::vector<std::string> fields = Fields(SerializeDockingEpisodeRecord(SafeAbortWithIsolatedFault()), ' ');
  ASSERT_EQ(fields.size(), 45u);
  DockingEpisodeRecord record;
  EXPECT_FALSE(ParseDockingEpisodeRecord(Join({fields.begin(), fields.begin() + 33}), &record));
  EXPECT_FALSE(ParseDockingEpisodeRecord(Join({fields.begin(), fields.begin() + 41}), &record));
  EXPECT_TRUE(ParseDockingEpisodeRecord(Join(fields), &record));
}

TEST(DockingRecord, NewFieldsOutOfRangeAreRefused) {
  const std::vector<std::string> good = Fields(SerializeDockingEpisodeRecord(SafeAbortWithIsolatedFault()), ' ');
  // Field index (0-based) and a value it may not hold.
  const std::vector<std::pair<int, std::string>> bad = {
      {33, "0x1.8p+0"},  // passive_safe_share 1.5
      {33, "-0x1p-1"},   // -0.5
      {33, "inf"},
      {34, "2"},         // ended_passively_safe
      {35, "-1"},        // detected
      {36, "inf"},       // detected_s
      {38, "12"},        // thruster
      {38, "-2"},
      {39, "3"},         // mode
      {41, "12"},        // the truth's faulty thruster
      {42, "2"},         // its mode
      {43, "inf"},       // its onset
  };
  for (const auto& [index, text] : bad) {
    std::vector<std::string> fields = good;
    fields[index] = text;
    DockingEpisodeRecord record;
    EXPECT_FALSE(ParseDockingEpisodeRecord(Join(fields), &record)) << "field " << index << " = " << text;
  }
}

TEST(DockingRecord, CsvRowCarriesTheOutcomeClassAndTheFaultReport) {
  for (bool timings : {true, false}) {
    const std::vector<std::string> names = Fields(DockingEpisodeCsvHeader(timings).substr(0, DockingEpisodeCsvHeader(timings).size() - 1), ',');
    std::string row;
    AppendDockingEpisodeCsvRow(SafeAbortWithIsolatedFault(), &row, timings);
    ASSERT_EQ(row.back(), '\n');
    const std::vector<std::string> cells = Fields(row.substr(0, row.size() - 1), ',');
    ASSERT_EQ(cells.size(), names.size());
    auto cell = [&](const std::string& name) {
      for (std::size_t c = 0; c < names.size(); ++c) {
        if (names[c] == name) return cells[c];
      }
      ADD_FAILURE() << "no column " << name;
      return std::string();
    };
    EXPECT_EQ(cell("outcome"), "time_limit");
    EXPECT_EQ(cell("outcome_class"), "safe_abort");
    EXPECT_EQ(cell("fault_detected_s"), "412.5");
    EXPECT_EQ(cell("isolated_thruster"), "7");
    EXPECT_EQ(cell("isolation_mode"), "stuck_on");
    EXPECT_EQ(cell("isolated_s"), "414");
    EXPECT_EQ(cell("passive_safe_share"), "0.3");
    EXPECT_EQ(cell("fault_thruster"), "7");
    EXPECT_EQ(cell("fault_mode"), "stuck_on");
    EXPECT_EQ(cell("fault_onset_s"), "411");
  }
  // The missing values: nan, -1 and none.
  std::string row;
  AppendDockingEpisodeCsvRow(DockingEpisodeRecord(), &row, false);
  EXPECT_NE(row.find(",unsafe,nan,-1,none,nan,nan,-1,none,nan,nan\n"), std::string::npos) << row;
}

}  // namespace
}  // namespace sloshdock::eval
