// Loaded copies of one exported policy, one per episode in flight: an episode borrows a copy
// (loading it when none is free) and gives it back, so the file is read once per worker thread,
// not once per episode. Shared by the docking and planar methods (docking_method.h, planar_runs.h).
//
// Exists only in builds with the RL layer (SLOSHDOCK_HAVE_RL).
#pragma once

#if defined(SLOSHDOCK_HAVE_RL)

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sloshdock/rl/algorithms/policy.h"

namespace sloshdock::eval {

class PolicyPool {
 public:
  explicit PolicyPool(std::string path = "") : path_(std::move(path)) {}

  // A loaded copy (nullptr when the pool has no path: no policy to fly). Throws InputError
  // when the file cannot be loaded.
  std::unique_ptr<rl::Policy> Borrow() {
    if (path_.empty()) return nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        std::unique_ptr<rl::Policy> policy = std::move(free_.back());
        free_.pop_back();
        return policy;
      }
    }
    return std::make_unique<rl::Policy>(rl::Policy::Load(path_));
  }
  void Return(std::unique_ptr<rl::Policy> policy) {
    if (policy == nullptr) return;
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(policy));
  }

 private:
  std::string path_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<rl::Policy>> free_;
};

}  // namespace sloshdock::eval

#endif  // SLOSHDOCK_HAVE_RL
