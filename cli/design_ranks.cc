#include "cli/design_ranks.h"

#ifdef ADAPTUNE_WITH_MPI
#include "mpi/mpi_executor.h"
#endif

namespace adaptune::cli {

#ifdef ADAPTUNE_WITH_MPI
struct DesignRanks::Mpi {
  MpiSession session;
};

DesignRanks::DesignRanks() {
  if (!LaunchedByMpiLauncher()) return;
  mpi_ = std::make_unique<Mpi>();
  rank_ = mpi_->session.rank();
  size_ = mpi_->session.size();
}

std::shared_ptr<BatchExecutor> DesignRanks::Executor(int threads) const {
  if (!mpi_ || size_ == 1) return nullptr;
  return std::make_shared<MpiBatchExecutor>(mpi_->session, threads);
}

void DesignRanks::RethrowFirstError(const std::exception_ptr& error) const {
  if (mpi_) mpi_->session.RethrowFirstError(error);
  if (error) std::rethrow_exception(error);
}

void DesignRanks::Barrier() const {
  if (mpi_) mpi_->session.Barrier();
}
#else
void DesignRanks::Barrier() const {}

struct DesignRanks::Mpi {};

void DesignRanks::RethrowFirstError(const std::exception_ptr& error) const {
  if (error) std::rethrow_exception(error);
}

DesignRanks::DesignRanks() = default;

std::shared_ptr<BatchExecutor> DesignRanks::Executor(int) const { return nullptr; }
#endif

DesignRanks::~DesignRanks() = default;

}  // namespace adaptune::cli
