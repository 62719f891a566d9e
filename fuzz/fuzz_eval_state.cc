// `eval --resume`'s state file (eval_state.txt, eval/monte_carlo.h ParseEvalState), read as a
// job of 6 items with the fingerprint "fuzz" by the record checks of both tasks: docking
// (ParseDockingEpisodeRecord) and, in builds with the RL layer (where `eval --task planar_lab`
// exists), planar (ParsePlanarEpisodeRecord). A record the reader
// accepts is then used as `eval` uses it: parsed, written as a CSV row, and serialised again,
// which must parse again.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "sloshdock/eval/docking_episode_csv.h"
#include "sloshdock/eval/docking_record.h"
#include "sloshdock/eval/monte_carlo.h"
#include "sloshdock/eval/planar_runs.h"  // planar eval exists only with the RL layer

namespace {

namespace eval = sloshdock::eval;

constexpr int kItems = 6;

void ReadAsDocking(const std::string& text) {
  eval::MonteCarloJob job;
  job.fingerprint = "fuzz";
  job.total = kItems;
  job.is_record = [](const std::string& line) {
    eval::DockingEpisodeRecord record;
    return eval::ParseDockingEpisodeRecord(line, &record);
  };
  std::vector<std::string> records(kItems);
  std::vector<char> have(kItems, 0);
  eval::ParseEvalState(job, text, "eval_state.txt", &records, &have);
  for (int i = 0; i < kItems; ++i) {
    if (!have[i]) continue;
    eval::DockingEpisodeRecord record;
    FUZZ_CHECK(eval::ParseDockingEpisodeRecord(records[i], &record), "an accepted record parses");
    std::string row;
    eval::AppendDockingEpisodeCsvRow(record, &row, false);
    eval::DockingEpisodeRecord again;
    FUZZ_CHECK(eval::ParseDockingEpisodeRecord(eval::SerializeDockingEpisodeRecord(record), &again),
               "a serialised docking record parses");
  }
}

#if defined(SLOSHDOCK_HAVE_RL)
void ReadAsPlanar(const std::string& text) {
  eval::MonteCarloJob job;
  job.fingerprint = "fuzz";
  job.total = kItems;
  job.is_record = [](const std::string& line) {
    eval::PlanarEpisodeRecord record;
    return eval::ParsePlanarEpisodeRecord(line, &record);
  };
  std::vector<std::string> records(kItems);
  std::vector<char> have(kItems, 0);
  eval::ParseEvalState(job, text, "eval_state.txt", &records, &have);
  for (int i = 0; i < kItems; ++i) {
    if (!have[i]) continue;
    eval::PlanarEpisodeRecord record;
    FUZZ_CHECK(eval::ParsePlanarEpisodeRecord(records[i], &record), "an accepted record parses");
    std::string row;
    eval::AppendPlanarEpisodeCsvRow(record, 4, &row, false);
    eval::PlanarEpisodeRecord again;
    FUZZ_CHECK(eval::ParsePlanarEpisodeRecord(eval::SerializePlanarEpisodeRecord(record), &again),
               "a serialised planar record parses");
  }
}
#endif

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = sloshdock::fuzz::AsString(data, size);
  sloshdock::fuzz::RefusingBadInput([&]() { ReadAsDocking(text); });
#if defined(SLOSHDOCK_HAVE_RL)
  sloshdock::fuzz::RefusingBadInput([&]() { ReadAsPlanar(text); });
#endif
  return 0;
}
