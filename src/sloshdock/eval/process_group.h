// The processes of one evaluation: an MPI job started by `mpirun -np K sloshdock ...` in builds
// with SLOSHDOCK_WITH_MPI, else this process alone (rank 0 of 1). Rank 0 is the writer: it
// reads the resume state, writes every output file and prints; the other ranks fly episodes.
//
// MPI is initialised on first use only when the process was launched by an MPI launcher (its
// environment names a rank), so a plain `sloshdock eval` never starts the MPI runtime.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace sloshdock::eval {

class ProcessGroup {
 public:
  static ProcessGroup& Get();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool is_writer() const { return rank_ == 0; }

  // Runs `step` on rank 0 only; an InputError it throws is thrown on every rank, with the same
  // message, so that all ranks stop together. A single process just runs it.
  void OnWriter(const std::function<void()>& step);
  // `text` of rank 0, on every rank.
  std::string Broadcast(const std::string& text);
  // Every rank's `text`, in rank order, on rank 0 (empty elsewhere).
  std::vector<std::string> Gather(const std::string& text);
  // Ends the whole job at once after an error on one rank (MPI_Abort); a no-op alone.
  [[noreturn]] void AbortAll(int status);

 private:
  ProcessGroup();
  int rank_ = 0;
  int size_ = 1;
  bool mpi_ = false;
};

}  // namespace sloshdock::eval
