#include "sloshdock/eval/docking_job.h"

#include <fmt/format.h>

#include "sloshdock/common/content_hash.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"

namespace sloshdock::eval {

std::string DockingHistoryFileName(int total, double fill, std::uint64_t seed) {
  return total == 1 ? "history.csv" : fmt::format("history_fill{:.0f}_seed{}.csv", 100.0 * fill, seed);
}

DockingJobResult FlyDockingJob(const DockingMethod& method, const DockingJobOptions& options) {
  SLOSHDOCK_ASSERT(!options.fills.empty(), "a docking job flies at least one fill");
  RequireInRange("--episodes", options.episodes_per_fill, 1, 1000000);
  RequireInRange("--threads", options.threads, 1, 64);
  if (options.histories && options.out_dir.empty()) {
    throw InputError("histories need an output folder");
  }
  const int per_fill = options.episodes_per_fill;
  const int total = static_cast<int>(options.fills.size()) * per_fill;
  auto fill_of = [&](int index) { return options.fills[index / per_fill]; };
  auto seed_of = [&](int index) { return options.seed + static_cast<std::uint64_t>(index % per_fill); };

  // The job's identity: the episodes, the method's resolved settings, its model's bytes, its
  // slosh table's and its truth table's text.
  MonteCarloJob mc;
  mc.label = options.label;
  mc.fingerprint = fmt::format("docking job: episodes {} seed {} fills", per_fill, options.seed);
  for (double fill : options.fills) mc.fingerprint += fmt::format(" {:a}", fill);
  const std::string model = method.is_policy() ? ReadTextFile(method.source(), "model file") : std::string();
  mc.fingerprint += fmt::format(" | {} {} {}", method.is_policy() ? "policy" : "mpc",
                                ContentHash(method.ResolvedConfigYaml()), ContentHash(model));
  if (!method.slosh_table().empty()) {
    mc.fingerprint += fmt::format(" | slosh_table {} {}", method.slosh_table(),
                                  ContentHash(method.slosh_table_text()));
  }
  if (!method.faults().slosh.table.empty()) {
    mc.fingerprint += fmt::format(" | faults slosh table {} {}", method.faults().slosh.table,
                                  ContentHash(dynamics::SpherePendulumTable::SourceText(method.faults().slosh.table)));
  }
  mc.total = total;
  mc.threads = method.thread_safe() ? options.threads : 1;
  if (!method.thread_safe() && options.threads > 1 && !options.quiet) {
    std::fprintf(stderr, "%s: mpc.solver ipopt is not thread-safe; running on one thread\n", options.label.c_str());
  }
  mc.out_dir = options.out_dir;
  mc.resume = options.resume;
  mc.quiet = options.quiet;
  mc.fly = [&](int index) {
    std::string history;
    const DockingEpisodeRecord record = method.Fly(fill_of(index), seed_of(index), options.histories ? &history : nullptr);
    if (options.histories) {
      WriteFileAtomically(options.out_dir + "/" + DockingHistoryFileName(total, fill_of(index), seed_of(index)),
                          history);
    }
    return SerializeDockingEpisodeRecord(record);
  };
  mc.describe = [&](int index) {
    return fmt::format("episode at fill {:.0f} %, seed {}", 100.0 * fill_of(index), seed_of(index));
  };
  mc.is_record = [](const std::string& line) {
    DockingEpisodeRecord record;
    return ParseDockingEpisodeRecord(line, &record);
  };
  DockingJobResult result;
  result.run = RunMonteCarlo(mc);
  if (result.run.records.empty()) return result;  // not the writer
  result.records.resize(total);
  for (int index = 0; index < total; ++index) {
    ParseDockingEpisodeRecord(result.run.records[index], &result.records[index]);
  }
  return result;
}

}  // namespace sloshdock::eval
