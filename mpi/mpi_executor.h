// `adaptune design` across the processes of an MPI job (OpenMPI; docs/design.md "Running across
// ranks"). Every rank runs the same deterministic optimiser; each evaluation's tasks (the
// scenario simulations and pole checks of its batch of points, DesignEvaluator::EvaluateValues)
// are dealt out to the ranks in turn, and the results are all-gathered, so that every
// rank holds every result bit for bit as a single process computes it and the optimiser takes the
// same path on every rank. The only file of the project that includes <mpi.h> is mpi_executor.cc.
#pragma once

#include <exception>
#include <memory>
#include <string>

#include "design/batch_executor.h"

namespace adaptune {

// True when an MPI launcher (mpirun, mpiexec, srun) started this process: one of the variables it
// sets is in the environment. Without a launcher MPI is not initialised at all and a command runs
// exactly as in a build without MPI.
bool LaunchedByMpiLauncher();

// MPI for the life of one command: MPI_Init_thread (the main thread makes every MPI call) when
// launched by an MPI launcher, MPI_Finalize at the end; inactive (rank 0 of 1) otherwise. One
// session per process.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  // For a phase whose errors may differ between ranks (reading the problem file on each node):
  // every rank calls it with its own outcome (empty for none); when any rank failed, every rank
  // throws the error of the lowest failing rank (the original exception on that rank; an
  // exception of the same kind, std::invalid_argument, SolverModuleError or std::runtime_error,
  // with the message prefixed "rank R of N: " on the others). Collective.
  void RethrowFirstError(const std::exception_ptr& error) const;
  // Waits until every rank has called it (MPI_Barrier). Collective.
  void Barrier() const;
  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
};

// The tasks of a batch dealt out over the ranks of MPI_COMM_WORLD (rank r of P runs tasks r,
// r + P, r + 2P, ...: the scenario simulations of a point are spread over the ranks, and so are
// its cheaper pole checks, which come after them), each rank's tasks in `threads` threads, then
// one MPI_Allgatherv of the results. Needs an active MpiSession.
class MpiBatchExecutor final : public BatchExecutor {
 public:
  MpiBatchExecutor(const MpiSession& session, int threads);
  void Run(const BatchTasks& tasks) override;
  // The union of the flags over the ranks (MPI_Allreduce, bitwise or).
  int AgreeStop(int flags) override;
  std::string Describe() const override;
  int NumProcesses() const override { return size_; }
  // Time spent in the exchanges of Run (the all-gathers, including waiting for the slowest rank)
  // and their count.
  double ExchangeSeconds() const { return exchange_s_; }
  long Exchanges() const { return exchanges_; }

 private:
  int rank_, size_, threads_;
  double exchange_s_ = 0.0;
  long exchanges_ = 0;
  long runs_ = 0;
};

}  // namespace adaptune
