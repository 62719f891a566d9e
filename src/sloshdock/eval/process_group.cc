#include "sloshdock/eval/process_group.h"

#include <cstdlib>

#include "sloshdock/common/error.h"

#if defined(SLOSHDOCK_HAVE_MPI)
#include <mpi.h>
#endif

namespace sloshdock::eval {

namespace {

#if defined(SLOSHDOCK_HAVE_MPI)
// The calls go to the MPI profiling names (PMPI_*), which every MPI library defines: Debian's
// sequential MUMPS (linked through Ipopt) defines stand-ins for MPI_Init, MPI_Comm_rank and
// MPI_Finalize, and the dynamic linker would bind our calls to those (every rank then reads
// rank 0).

// Open MPI, MPICH and PMIx launchers each name the rank in the environment.
bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

void FinalizeMpi() {
  int finalized = 0;
  PMPI_Finalized(&finalized);
  if (!finalized) PMPI_Finalize();
}
#endif

}  // namespace

ProcessGroup& ProcessGroup::Get() {
  static ProcessGroup group;
  return group;
}

ProcessGroup::ProcessGroup() {
#if defined(SLOSHDOCK_HAVE_MPI)
  if (!LaunchedByMpi()) return;
  int provided = 0;
  PMPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  std::atexit(FinalizeMpi);
  PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  PMPI_Comm_size(MPI_COMM_WORLD, &size_);
  mpi_ = true;
#endif
}

void ProcessGroup::OnWriter(const std::function<void()>& step) {
  if (!mpi_) {
    step();
    return;
  }
  std::string error;
  if (is_writer()) {
    try {
      step();
    } catch (const InputError& e) {
      error = e.what();
    }
  }
  error = Broadcast(error);
  if (!error.empty()) throw InputError(error);
}

std::string ProcessGroup::Broadcast(const std::string& text) {
#if defined(SLOSHDOCK_HAVE_MPI)
  if (mpi_) {
    long long length = static_cast<long long>(text.size());
    PMPI_Bcast(&length, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    std::string out = is_writer() ? text : std::string(static_cast<std::size_t>(length), '\0');
    if (length > 0) PMPI_Bcast(out.data(), static_cast<int>(length), MPI_CHAR, 0, MPI_COMM_WORLD);
    return out;
  }
#endif
  return text;
}

std::vector<std::string> ProcessGroup::Gather(const std::string& text) {
#if defined(SLOSHDOCK_HAVE_MPI)
  if (mpi_) {
    // Sizes first, then the texts (each rank's share of an evaluation is far below 2 GiB).
    int length = static_cast<int>(text.size());
    std::vector<int> lengths(is_writer() ? size_ : 0);
    PMPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<int> offsets(lengths.size(), 0);
    long long all = 0;
    for (std::size_t r = 0; r < lengths.size(); ++r) {
      offsets[r] = static_cast<int>(all);
      all += lengths[r];
    }
    std::string buffer(static_cast<std::size_t>(all), '\0');
    PMPI_Gatherv(text.data(), length, MPI_CHAR, buffer.data(), lengths.data(), offsets.data(), MPI_CHAR, 0,
                MPI_COMM_WORLD);
    std::vector<std::string> texts;
    for (std::size_t r = 0; r < lengths.size(); ++r) texts.push_back(buffer.substr(offsets[r], lengths[r]));
    return texts;
  }
#endif
  return {text};
}

void ProcessGroup::AbortAll(int status) {
#if defined(SLOSHDOCK_HAVE_MPI)
  if (mpi_ && size_ > 1) PMPI_Abort(MPI_COMM_WORLD, status);
#endif
  std::exit(status);
}

}  // namespace sloshdock::eval
