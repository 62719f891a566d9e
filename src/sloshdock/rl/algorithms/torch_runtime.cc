#include "sloshdock/rl/algorithms/torch_runtime.h"

#include <dlfcn.h>
#include <malloc.h>
#include <torch/utils.h>

#include <mutex>

namespace sloshdock::rl {

void ConfigureTorchRuntime() {
  static std::once_flag once;
  std::call_once(once, [] {
    torch::set_num_threads(1);
    // OpenBLAS is reached through torch; its setter is looked up at run time so that sloshdock
    // does not link to a particular BLAS.
    using SetThreads = void (*)(int);
    if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) {
      set(1);
    }
    mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  });
}

}  // namespace sloshdock::rl
