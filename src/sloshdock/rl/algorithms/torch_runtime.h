// Process-wide runtime settings for sloshdock's torch code (internal to sloshdock::rl).
#pragma once

namespace sloshdock::rl {

// Called once before training or timing (idempotent):
// - one torch intra-op thread and one OpenBLAS thread: libgomp's and OpenBLAS's busy-waiting
//   make extra BLAS threads several times slower on a 2-core machine for these small matrices
//   (docs/rl.md, "Reference figures of other libraries"); the second core steps environments
//   instead;
// - glibc malloc keeps freed memory instead of returning it to the kernel after every tensor,
//   which otherwise costs a page fault per re-touched page in each update.
void ConfigureTorchRuntime();

}  // namespace sloshdock::rl
