// The processes of one `adaptune design` run: one, or the ranks of an MPI job when the program was
// built with MPI (CMake option ADAPTUNE_MPI, mpi/) and started by mpirun or srun
// (docs/design.md, "Running across ranks").
#pragma once

#include <exception>
#include <memory>

#include "design/batch_executor.h"

namespace adaptune::cli {

class DesignRanks {
 public:
  // Starts MPI when built with it and launched by an MPI launcher; else a single process.
  DesignRanks();
  ~DesignRanks();
  DesignRanks(const DesignRanks&) = delete;
  DesignRanks& operator=(const DesignRanks&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // The executor of the design evaluations with `threads` threads per process; empty (the
  // default, threads of this process) for a single process.
  std::shared_ptr<BatchExecutor> Executor(int threads) const;
  // After a phase whose errors may differ between processes: rethrows on every process the error
  // of the lowest failing one (mpi/mpi_executor.h, MpiSession::RethrowFirstError); a single
  // process rethrows its own.
  void RethrowFirstError(const std::exception_ptr& error) const;
  // Waits for every process (nothing for a single process). Collective.
  void Barrier() const;

 private:
  struct Mpi;
  std::unique_ptr<Mpi> mpi_;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace adaptune::cli
