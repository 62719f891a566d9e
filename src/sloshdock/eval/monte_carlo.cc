#include "sloshdock/eval/monte_carlo.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <sstream>

#include "sloshdock/eval/process_group.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/common/parallel_items.h"

namespace sloshdock::eval {

namespace {

namespace fs = std::filesystem;

constexpr const char* kStateFile = "eval_state.txt";
constexpr const char* kStateFormat = "sloshdock-eval-state v1";

// Progress on stderr: a bar with the rate and ETA, redrawn in place on a terminal, else a line
// every 5 %.
class ProgressBar {
 public:
  ProgressBar(const std::string& label, int total, bool quiet)
      : label_(label), total_(total), quiet_(quiet || total == 0), tty_(::isatty(2) != 0),
        start_(std::chrono::steady_clock::now()) {}
  void Done(int finished) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const bool last = finished == total_;
    if (tty_) {
      if (!last && std::chrono::duration<double>(now - last_draw_).count() < 0.5) return;
    } else if (!last && finished * 20 / total_ == (finished - 1) * 20 / total_) {
      return;
    }
    last_draw_ = now;
    const double rate = elapsed > 0 ? finished / elapsed : 0.0;
    const double eta = rate > 0 ? (total_ - finished) / rate : 0.0;
    constexpr int kWidth = 30;
    const int filled = kWidth * finished / total_;
    const std::string bar = std::string(filled, '=') + std::string(kWidth - filled, ' ');
    std::fprintf(stderr, "%s%s [%s] %d/%d episodes  %.2f episodes/s  elapsed %s  ETA %s%s",
                 tty_ ? "\r" : "", label_.c_str(), bar.c_str(), finished, total_, rate,
                 Clock(elapsed).c_str(), Clock(eta).c_str(), tty_ && !last ? "" : "\n");
    std::fflush(stderr);
  }

 private:
  static std::string Clock(double seconds) {
    const long s = static_cast<long>(seconds + 0.5);
    return fmt::format("{}:{:02d}:{:02d}", s / 3600, (s / 60) % 60, s % 60);
  }
  std::string label_;
  int total_;
  bool quiet_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

// Reads an interrupted run's state file into records/have; throws InputError.
int ReadState(const MonteCarloJob& job, const std::string& path, std::vector<std::string>* records,
              std::vector<char>* have) {
  if (!fs::exists(path)) {
    throw InputError("option '--resume': nothing to resume, '" + path + "' does not exist");
  }
  return ParseEvalState(job, ReadTextFile(path, "eval state file"), path, records, have);
}

}  // namespace

int ParseEvalState(const MonteCarloJob& job, const std::string& text, const std::string& path,
                   std::vector<std::string>* records, std::vector<char>* have) {
  SLOSHDOCK_ASSERT(static_cast<int>(records->size()) == job.total && static_cast<int>(have->size()) == job.total,
                   "ParseEvalState: records and have hold job.total items");
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != kStateFormat) {
    throw InputError("option '--resume': '" + path + "' is not an eval state file");
  }
  if (!std::getline(in, line) || line != "job " + job.fingerprint) {
    throw InputError("option '--resume': '" + path + "' was written by another job (other "
                     "methods, models, runs, fills or seed); run without --resume to start afresh");
  }
  int resumed = 0;
  for (int number = 3; std::getline(in, line); ++number) {
    const std::size_t space = line.find(' ');
    char* end = nullptr;
    const long index = space == std::string::npos ? -1 : std::strtol(line.c_str(), &end, 10);
    if (space == std::string::npos || end != line.c_str() + space || index < 0 || index >= job.total ||
        (*have)[index] || !job.is_record(line.substr(space + 1))) {
      throw InputError(fmt::format("option '--resume': '{}' line {} is corrupt or of an older "
                                   "record format; run without --resume to start afresh", path, number));
    }
    (*records)[index] = line.substr(space + 1);
    (*have)[index] = 1;
    ++resumed;
  }
  return resumed;
}

MonteCarloResult RunMonteCarlo(const MonteCarloJob& job) {
  ProcessGroup& group = ProcessGroup::Get();
  const std::string state_path = job.out_dir + "/" + kStateFile;
  std::vector<std::string> records(job.total);
  std::vector<char> have(job.total, 0);
  MonteCarloResult result;
  result.ranks = group.size();
  if (!job.order.empty()) {
    std::vector<char> seen(job.total, 0);
    SLOSHDOCK_ASSERT(static_cast<int>(job.order.size()) == job.total, "order is a permutation");
    for (int index : job.order) {
      SLOSHDOCK_ASSERT(index >= 0 && index < job.total && !seen[index], "order is a permutation");
      seen[index] = 1;
    }
  }

  // The state file, rewritten atomically: every item the writer holds, exactly. Kept up to date
  // while cheap (below), so that a killed run loses little.
  double last_save_seconds = 0.0;  // how long the last save took
  auto save_state = [&]() {
    if (job.out_dir.empty()) return;  // a job without a state file
    const auto start = std::chrono::steady_clock::now();
    std::string text = std::string(kStateFormat) + "\njob " + job.fingerprint + "\n";
    for (int index = 0; index < job.total; ++index) {
      if (have[index]) text += std::to_string(index) + " " + records[index] + "\n";
    }
    WriteFileAtomically(state_path, text);
    last_save_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };

  // The writer reads what an interrupted run flew and writes the state file at once (a run
  // killed from here on can be resumed; it also checks that out_dir can be written); an error
  // there stops every rank before the first episode.
  group.OnWriter([&]() {
    if (job.out_dir.empty()) {
      SLOSHDOCK_ASSERT(!job.resume, "a job without out_dir cannot resume");
      return;
    }
    if (job.resume) result.resumed = ReadState(job, state_path, &records, &have);
    CreateDirectories(job.out_dir);
    save_state();
  });
  std::string missing_text;
  if (group.is_writer()) {
    for (int k = 0; k < job.total; ++k) {
      const int index = job.order.empty() ? k : job.order[k];
      if (!have[index]) missing_text += std::to_string(index) + " ";
    }
  }
  std::vector<int> missing;
  {
    std::istringstream in(group.Broadcast(missing_text));
    for (int index; in >> index;) missing.push_back(index);
  }
  // This rank's share: every size-th missing item (neighbouring items cost about the same).
  std::vector<int> mine;
  for (std::size_t k = group.rank(); k < missing.size(); k += group.size()) mine.push_back(missing[k]);

  result.threads = std::max(1, std::min<int>(job.threads, static_cast<int>(mine.size())));
  if (!job.quiet && group.is_writer() && job.resume) {
    std::fprintf(stderr, "%s: resuming: %d of %d episodes already flown\n", job.label.c_str(),
                 result.resumed, job.total);
  }
  const std::string label =
      group.size() > 1 ? fmt::format("{} (rank 0 of {})", job.label, group.size()) : job.label;
  ProgressBar progress(label, static_cast<int>(mine.size()), job.quiet || !group.is_writer());
  int done = 0;
  auto last_save = std::chrono::steady_clock::now();
  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<std::string> flown(mine.size());  // each item's record until it is kept
  ParallelItems items;
  items.count = static_cast<int>(mine.size());
  items.threads = result.threads;
  items.work = [&](int k) { flown[k] = job.fly(mine[k]); };
  items.finished = [&](int k) {
    const int index = mine[k];
    records[index] = std::move(flown[k]);
    have[index] = 1;
    progress.Done(++done);
    const auto now = std::chrono::steady_clock::now();
    // Saved after an item when the last save took at most 0.1 % of the time since, and at
    // least every 5 s: after about every item of a small job (a save of a few kB takes well
    // under a millisecond), every 2 s or so in one of thousands of episodes (a few MB). A failed
    // save (a full disk) stops the run like a failed episode, not the program.
    const double since = std::chrono::duration<double>(now - last_save).count();
    if (group.is_writer() && (since >= 5.0 || since >= 1000.0 * last_save_seconds)) {
      save_state();
      last_save = now;
    }
  };
  items.name = [&](int k) { return job.describe ? job.describe(mine[k]) : "episode " + std::to_string(mine[k]); };
  std::string error;
  bool input_error = true;
  try {
    RunParallelItems(items);
  } catch (const InputError& e) {
    error = e.what();
  } catch (const std::exception& e) {
    error = e.what();
    input_error = false;
  }
  if (!error.empty()) {
    // What was flown is kept for --resume, if it can be written (the error is reported anyway).
    if (group.is_writer()) {
      try {
        save_state();
      } catch (const std::exception&) {
      }
    }
    if (group.size() > 1) {
      std::fprintf(stderr, "sloshdock: error: rank %d: %s\n", group.rank(), error.c_str());
      group.AbortAll(2);
    }
    if (input_error) throw InputError(error);
    throw std::runtime_error(error);
  }

  // Rank 0 gathers the other ranks' records.
  std::string share;
  if (!group.is_writer()) {
    for (int index : mine) share += std::to_string(index) + " " + records[index] + "\n";
  }
  const std::vector<std::string> shares = group.Gather(share);
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (!group.is_writer()) return result;
  for (std::size_t r = 1; r < shares.size(); ++r) {
    std::istringstream in(shares[r]);
    for (std::string line; std::getline(in, line);) {
      const std::size_t space = line.find(' ');
      const int index = std::atoi(line.substr(0, space).c_str());
      records[index] = line.substr(space + 1);
      have[index] = 1;
    }
  }
  save_state();
  result.records = std::move(records);
  return result;
}

}  // namespace sloshdock::eval
