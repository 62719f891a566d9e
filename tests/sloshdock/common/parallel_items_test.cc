// The one worker loop: every item runs once whatever the thread count, and a worker's exception
// reaches the caller under the item's name, of the same kind, without a hang.
#include "sloshdock/common/parallel_items.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "sloshdock/common/error.h"

namespace sloshdock {
namespace {

using ::testing::HasSubstr;

TEST(ParallelItems, EveryItemRunsOnceAndFinishesUnderTheLock) {
  for (int threads : {1, 2, 7}) {
    std::vector<int> runs(50, 0);
    int finished = 0;  // under the lock: a plain int
    ParallelItems items;
    items.count = 50;
    items.threads = threads;
    items.work = [&](int i) { ++runs[i]; };
    items.finished = [&](int) { ++finished; };
    RunParallelItems(items);
    EXPECT_EQ(finished, 50) << threads << " threads";
    for (int i = 0; i < 50; ++i) EXPECT_EQ(runs[i], 1) << "item " << i << ", " << threads << " threads";
  }
}

TEST(ParallelItems, AWorkersInputErrorReachesTheCallerWithTheItemsName) {
  for (int threads : {1, 2}) {
    std::atomic<int> started{0};
    ParallelItems items;
    items.count = 1000;
    items.threads = threads;
    items.work = [&](int i) {
      ++started;
      if (i == 3) throw InputError("field 'x' = 7 is out of range");
    };
    items.name = [](int i) { return "episode of seed " + std::to_string(5000 + i); };
    EXPECT_THAT([&] { RunParallelItems(items); },
                ::testing::ThrowsMessage<InputError>("episode of seed 5003: field 'x' = 7 is out of range"))
        << threads << " threads";
    // One worker claims in order and stops at the failure: items 4 .. 999 never run. With two
    // workers the other one may finish every cheap item while the exception unwinds, so only the
    // message is asserted there (the stop itself is asserted below, where it is deterministic).
    if (threads == 1) EXPECT_EQ(started.load(), 4);
  }
}

TEST(ParallelItems, AfterAFailureTheOtherWorkersClaimNothingMore) {
  // Item 0 fails; the other worker holds item 1 until the failing worker asks for item 0's name,
  // which it does only after it has closed the claims. So the other worker finishes item 1 (if it
  // had claimed it at all) and finds nothing left: at most two items ever start, whatever the
  // scheduling.
  std::atomic<bool> failure_named{false};
  std::atomic<int> started{0};
  ParallelItems items;
  items.count = 1000;
  items.threads = 2;
  items.work = [&](int i) {
    ++started;
    if (i == 0) throw InputError("no");
    while (!failure_named.load()) std::this_thread::yield();
  };
  items.name = [&](int i) {
    failure_named = true;
    return "item " + std::to_string(i);
  };
  EXPECT_THROW(RunParallelItems(items), InputError);
  EXPECT_LE(started.load(), 2);
}

TEST(ParallelItems, OtherExceptionsStayRuntimeErrorsAndAFailedFinishStopsTheJob) {
  ParallelItems items;
  items.count = 10;
  items.threads = 2;
  items.work = [](int i) {
    if (i == 4) throw std::logic_error("bad state");
  };
  try {
    RunParallelItems(items);
    FAIL() << "no exception";
  } catch (const InputError&) {
    FAIL() << "a logic_error became an InputError";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("item 4: bad state"));
  }
  ParallelItems saving;
  saving.count = 10;
  saving.threads = 2;
  saving.work = [](int) {};
  saving.finished = [](int i) {
    if (i >= 0) throw InputError("writing output file 'x': no space left on device");
  };
  EXPECT_THAT([&] { RunParallelItems(saving); },
              ::testing::ThrowsMessage<InputError>("writing output file 'x': no space left on device"));
}

TEST(ParallelItems, EveryItemFailingDoesNotHang) {
  ParallelItems items;
  items.count = 100;
  items.threads = 4;
  items.work = [](int) { throw InputError("no"); };
  EXPECT_THROW(RunParallelItems(items), InputError);
}

}  // namespace
}  // namespace sloshdock
