#include "sloshdock/common/parallel_items.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "sloshdock/common/error.h"

namespace sloshdock {

void RunParallelItems(const ParallelItems& items) {
  SLOSHDOCK_ASSERT(static_cast<bool>(items.work), "RunParallelItems needs a work function");
  std::atomic<int> next{0};
  std::mutex mutex;
  std::string error;
  bool input_error = false;
  // Records the first failure (under `mutex`; the failing worker has closed the claims).
  auto stop = [&](const std::string& message, bool is_input_error) {
    if (error.empty()) {
      error = message;
      input_error = is_input_error;
    }
  };
  auto worker = [&]() {
    for (int item = next++; item < items.count; item = next++) {
      try {
        items.work(item);
      } catch (const std::exception& e) {
        next = items.count;  // first of all: the other workers claim nothing more
        const std::string name = items.name ? items.name(item) : "item " + std::to_string(item);
        std::lock_guard<std::mutex> lock(mutex);
        stop(name + ": " + e.what(), dynamic_cast<const InputError*>(&e) != nullptr);
        return;
      }
      if (!items.finished) continue;
      std::lock_guard<std::mutex> lock(mutex);
      if (!error.empty()) return;
      try {
        items.finished(item);
      } catch (const std::exception& e) {
        next = items.count;
        stop(e.what(), dynamic_cast<const InputError*>(&e) != nullptr);
        return;
      }
    }
  };
  const int threads = std::max(1, std::min(items.threads, items.count));
  if (threads == 1) {
    worker();  // on the caller's thread (no thread for a serial job)
  } else {
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
    for (std::thread& thread : pool) thread.join();
  }
  if (error.empty()) return;
  if (input_error) throw InputError(error);
  throw std::runtime_error(error);
}

}  // namespace sloshdock
