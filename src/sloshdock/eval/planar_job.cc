#include "sloshdock/eval/planar_job.h"

#if defined(SLOSHDOCK_HAVE_RL)

#include <fmt/format.h>

#include "sloshdock/common/content_hash.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"

namespace sloshdock::eval {

PlanarJobResult FlyPlanarJob(const PlanarMethod& method, const PlanarJobOptions& options) {
  RequireInRange("--episodes", options.episodes, 1, 1000000);
  RequireInRange("--threads", options.threads, 1, 64);
  auto seed_of = [&](int index) { return options.seed + static_cast<std::uint64_t>(index); };
  MonteCarloJob mc;
  mc.label = options.label;
  const std::string model = method.is_policy() ? ReadTextFile(method.source(), "model file") : std::string();
  mc.fingerprint = fmt::format("planar job: episodes {} seed {} | {} {} {}", options.episodes, options.seed,
                               method.is_policy() ? "policy" : "mpc", ContentHash(method.ResolvedConfigYaml()),
                               ContentHash(model));
  mc.total = options.episodes;
  mc.threads = options.threads;
  mc.out_dir = options.out_dir;
  mc.resume = options.resume;
  mc.quiet = options.quiet;
  mc.fly = [&](int index) { return SerializePlanarEpisodeRecord(method.Fly(seed_of(index), nullptr)); };
  mc.describe = [&](int index) { return fmt::format("episode of seed {}", seed_of(index)); };
  const int pushes = method.pushes();
  mc.is_record = [pushes](const std::string& line) {
    PlanarEpisodeRecord record;
    return ParsePlanarEpisodeRecord(line, &record) && static_cast<int>(record.push_time.size()) == pushes;
  };
  PlanarJobResult result;
  result.run = RunMonteCarlo(mc);
  if (result.run.records.empty()) return result;  // not the writer
  result.records.resize(options.episodes);
  for (int index = 0; index < options.episodes; ++index) {
    ParsePlanarEpisodeRecord(result.run.records[index], &result.records[index]);
  }
  return result;
}

}  // namespace sloshdock::eval

#endif  // SLOSHDOCK_HAVE_RL
