#include "mpi/mpi_executor.h"

#include <mpi.h>

#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "design/optimizer.h"

namespace adaptune {
namespace {

// What a rank sends for one task: kOk and the slot's bytes, or the kind and text of the
// exception the task threw.
enum class TaskOutcome : std::uint8_t { kOk, kInvalidArgument, kSolverModule, kError };

// The kind and text of an exception.
TaskOutcome Classify(const std::exception_ptr& error, std::string* what) {
  try {
    std::rethrow_exception(error);
  } catch (const std::invalid_argument& e) {
    *what = e.what();
    return TaskOutcome::kInvalidArgument;
  } catch (const SolverModuleError& e) {
    *what = e.what();
    return TaskOutcome::kSolverModule;
  } catch (const std::exception& e) {
    *what = e.what();
  } catch (...) {
    *what = "unknown exception";
  }
  return TaskOutcome::kError;
}

std::exception_ptr MakeError(TaskOutcome kind, const std::string& what) {
  switch (kind) {
    case TaskOutcome::kInvalidArgument:
      return std::make_exception_ptr(std::invalid_argument(what));
    case TaskOutcome::kSolverModule:
      return std::make_exception_ptr(SolverModuleError(what));
    default:
      return std::make_exception_ptr(std::runtime_error(what));
  }
}

void Check(int code, const char* call) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(std::string("design: ") + call +
                           " failed: " + std::string(text, static_cast<std::size_t>(length)));
}

// Test hook (tests/mpi): ADAPTUNE_TEST_MPI_KILL_RANK=R makes rank R kill itself (SIGKILL, as the
// out-of-memory killer or a failed node would) when the second batch starts, in the middle of a
// run.
void MaybeDieForTest(int rank, long run) {
  const char* kill_rank = std::getenv("ADAPTUNE_TEST_MPI_KILL_RANK");
  if (run == 1 && kill_rank && *kill_rank && std::atoi(kill_rank) == rank) std::raise(SIGKILL);
}

void SaveOutcome(const BatchTasks& tasks, int i, const std::exception_ptr& error, BatchWriter* w) {
  if (!error) {
    w->Put(TaskOutcome::kOk);
    tasks.save(i, w);
    return;
  }
  std::string what;
  w->Put(Classify(error, &what));
  w->Put(what);
}

// Reads one task's outcome into its slot; returns the exception the task threw (empty if none).
std::exception_ptr LoadOutcome(const BatchTasks& tasks, int i, BatchReader* in) {
  TaskOutcome outcome = TaskOutcome::kOk;
  in->Get(&outcome);
  if (outcome == TaskOutcome::kOk) {
    tasks.load(i, in);
    return nullptr;
  }
  std::string what;
  in->Get(&what);
  return MakeError(outcome, what);
}

// The tasks of `rank` out of `size` ranks: rank, rank + size, rank + 2 size, ... below n.
int NumTasksOf(int n, int rank, int size) { return n > rank ? (n - rank + size - 1) / size : 0; }
int TaskOf(int j, int rank, int size) { return rank + j * size; }

}  // namespace

bool LaunchedByMpiLauncher() {
  // OpenMPI's mpirun, PMIx launchers (srun --mpi=pmix, prterun), PMI-1/2 (srun --mpi=pmi2, MPICH).
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    const char* v = std::getenv(name);
    if (v && *v) return true;
  }
  return false;
}

MpiSession::MpiSession() {
  if (!LaunchedByMpiLauncher()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised) throw std::logic_error("MpiSession: MPI is already initialised");
  int provided = 0;
  Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

void MpiSession::RethrowFirstError(const std::exception_ptr& error) const {
  if (!active_) {
    if (error) std::rethrow_exception(error);
    return;
  }
  const int mine = error ? rank_ : size_;
  int first = size_;
  Check(MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD), "MPI_Allreduce");
  if (first == size_) return;
  BatchWriter w;
  if (rank_ == first) {
    std::string what;
    w.Put(Classify(error, &what));
    w.Put(what);
  }
  int bytes = static_cast<int>(w.bytes().size());
  Check(MPI_Bcast(&bytes, 1, MPI_INT, first, MPI_COMM_WORLD), "MPI_Bcast");
  w.bytes().resize(static_cast<std::size_t>(bytes));
  Check(MPI_Bcast(w.bytes().data(), bytes, MPI_CHAR, first, MPI_COMM_WORLD), "MPI_Bcast");
  if (rank_ == first) std::rethrow_exception(error);
  BatchReader in(w.bytes().data(), w.bytes().size());
  TaskOutcome kind = TaskOutcome::kError;
  std::string what;
  in.Get(&kind);
  in.Get(&what);
  std::rethrow_exception(MakeError(
      kind, "rank " + std::to_string(first) + " of " + std::to_string(size_) + ": " + what));
}

void MpiSession::Barrier() const {
  if (active_) Check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
}

MpiBatchExecutor::MpiBatchExecutor(const MpiSession& session, int threads)
    : rank_(session.rank()), size_(session.size()), threads_(threads) {
  if (!session.active()) throw std::logic_error("MpiBatchExecutor: no active MPI session");
}

void MpiBatchExecutor::Run(const BatchTasks& tasks) {
  MaybeDieForTest(rank_, runs_++);
  const int n = tasks.count;
  const int mine_n = NumTasksOf(n, rank_, size_);
  // This rank's tasks, in threads.
  std::vector<std::exception_ptr> local_errors;
  ParallelFor(
      mine_n, threads_, [&](int j) { tasks.run(TaskOf(j, rank_, size_)); }, &local_errors);
  BatchWriter mine;
  for (int j = 0; j < mine_n; ++j)
    SaveOutcome(tasks, TaskOf(j, rank_, size_), local_errors[static_cast<std::size_t>(j)], &mine);
  // Every rank's results to every rank.
  const double t0 = MPI_Wtime();
  const int my_bytes = static_cast<int>(mine.bytes().size());
  std::vector<int> counts(static_cast<std::size_t>(size_)), offsets(counts.size());
  Check(MPI_Allgather(&my_bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
        "MPI_Allgather");
  std::int64_t total = 0;
  for (int r = 0; r < size_; ++r) {
    offsets[static_cast<std::size_t>(r)] = static_cast<int>(total);
    total += counts[static_cast<std::size_t>(r)];
  }
  if (total > INT32_MAX)
    throw std::runtime_error("design: one batch's results are " + std::to_string(total) +
                             " bytes; expected at most 2 GiB (fewer scenarios per batch)");
  std::vector<char> all(static_cast<std::size_t>(total));
  Check(MPI_Allgatherv(mine.bytes().data(), my_bytes, MPI_CHAR, all.data(), counts.data(),
                       offsets.data(), MPI_CHAR, MPI_COMM_WORLD),
        "MPI_Allgatherv");
  exchange_s_ += MPI_Wtime() - t0;
  ++exchanges_;
  // The other ranks' slots; the exception of the lowest task index wins.
  std::exception_ptr first;
  int first_index = n;
  for (int r = 0; r < size_; ++r) {
    BatchReader in(all.data() + offsets[static_cast<std::size_t>(r)],
                   static_cast<std::size_t>(counts[static_cast<std::size_t>(r)]));
    for (int j = 0; j < NumTasksOf(n, r, size_); ++j) {
      const int i = TaskOf(j, r, size_);
      std::exception_ptr error =
          r == rank_ ? local_errors[static_cast<std::size_t>(j)] : LoadOutcome(tasks, i, &in);
      if (error && i < first_index) {
        first = error;
        first_index = i;
      }
    }
  }
  if (first) std::rethrow_exception(first);
}

int MpiBatchExecutor::AgreeStop(int flags) {
  int all = 0;
  Check(MPI_Allreduce(&flags, &all, 1, MPI_INT, MPI_BOR, MPI_COMM_WORLD), "MPI_Allreduce");
  return all;
}

std::string MpiBatchExecutor::Describe() const {
  return std::to_string(size_) + (size_ == 1 ? " MPI rank x " : " MPI ranks x ") +
         std::to_string(threads_) + (threads_ == 1 ? " thread" : " threads") +
         " (each evaluation's tasks dealt out to the ranks in turn, results all-gathered)";
}

}  // namespace adaptune
