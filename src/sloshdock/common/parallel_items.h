// The one worker loop of every job that flies many independent items (Monte Carlo episodes,
// the history episodes, CFD replays): up to `threads` workers claim the items 0 .. count - 1
// one at a time, so that costly and cheap items balance.
//
// A worker's exception stops the others from claiming further items and, once every worker has
// stopped, reaches the caller with the item's name in front of its message ("episode ppo at
// fill 10 %, seed 5003: ..."): an InputError stays an InputError, anything else becomes a
// std::runtime_error. Nothing is lost silently and nothing hangs.
#pragma once

#include <functional>
#include <string>

namespace sloshdock {

struct ParallelItems {
  int count = 0;    // items 0 .. count - 1
  int threads = 1;  // workers (at most count are started)
  // The item's work, called from a worker thread without a lock (items touch their own data).
  std::function<void(int item)> work;
  // Called under one lock after each finished item, in the order they finish (progress, saves);
  // may be empty. Its exception stops the job like a failed item, reported without a name.
  std::function<void(int item)> finished;
  // What a failure message calls the item; empty: "item N".
  std::function<std::string(int item)> name;
};

// Runs every item (see above); returns after every worker has stopped.
void RunParallelItems(const ParallelItems& items);

}  // namespace sloshdock
