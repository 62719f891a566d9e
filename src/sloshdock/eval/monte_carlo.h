// The episode engine of `eval`: flies the work items of a Monte Carlo on worker threads and,
// under mpirun, over the ranks of the job; keeps every finished item in a state file, so that an
// interrupted run resumes with only the missing items; and hands rank 0 every record, by index,
// so that the results depend neither on the thread count nor on the rank count.
//
// A record is one line of exact text (hex floats) made by the task's Fly function.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace sloshdock::eval {

struct MonteCarloJob {
  std::string label = "eval";  // the progress lines' prefix
  // The job's identity (one line): what is flown on which episodes. A state file of another
  // job is not resumed.
  std::string fingerprint;
  int total = 0;           // work items 0 .. total - 1
  int threads = 1;         // worker threads per process
  std::string out_dir;     // holds the state file eval_state.txt ("" = none: no resume)
  bool resume = false;     // continue from out_dir's state file
  bool quiet = false;      // no progress on stderr
  // The order in which the items are flown (a permutation of 0 .. total - 1; empty: by index).
  // Mixing costly and cheap items keeps the progress bar's rate and ETA honest; the results do
  // not depend on it.
  std::vector<int> order;
  // The record of item `index` (one line, no newline). Called from worker threads.
  std::function<std::string(int index)> fly;
  // What an error message calls item `index` ("episode ppo at fill 10 %, seed 5003"); empty:
  // "episode <index>". A failed item's exception reaches RunMonteCarlo's caller under this name.
  std::function<std::string(int index)> describe;
  // True for a line that is a record (the state file's check on --resume).
  std::function<bool(const std::string& line)> is_record;
};

struct MonteCarloResult {
  std::vector<std::string> records;  // by index, on the writer (rank 0); empty elsewhere
  int resumed = 0;                   // items read back from the state file
  int threads = 1;
  int ranks = 1;
  double wall_seconds = 0.0;         // of this run (not of the resumed part)
};

// Throws InputError before anything is flown or written when --resume finds no state file, a
// state file of another job or a corrupt one, or when out_dir cannot be written.
MonteCarloResult RunMonteCarlo(const MonteCarloJob& job);

// The --resume reader: parses the text of a state file (`path` names it in messages) into
// records and have (each of job.total items, filled where the file holds the item) and returns
// the number of items read. Throws InputError when the text is not a state file, is another
// job's (fingerprint) or has a corrupt line (an index out of range or repeated, or a record
// job.is_record refuses).
int ParseEvalState(const MonteCarloJob& job, const std::string& text, const std::string& path,
                   std::vector<std::string>* records, std::vector<char>* have);

}  // namespace sloshdock::eval
