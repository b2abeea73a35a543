#include "design/batch_executor.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

namespace adaptune {

void ParallelFor(int n, int threads, const std::function<void(int)>& task,
                 std::vector<std::exception_ptr>* errors) {
  threads = std::max(1, std::min(threads, n));
  std::vector<std::exception_ptr> own;
  std::vector<std::exception_ptr>& errs = errors ? *errors : own;
  errs.assign(static_cast<std::size_t>(std::max(n, 0)), nullptr);
  const auto guarded = [&](int i) {
    try {
      task(i);
    } catch (...) {
      errs[static_cast<std::size_t>(i)] = std::current_exception();
    }
  };
  if (threads == 1) {
    for (int i = 0; i < n; ++i) guarded(i);
  } else {
    std::atomic<int> next{0};
    std::vector<std::thread> pool;
    for (int w = 0; w < threads; ++w)
      pool.emplace_back([&] {
        for (int i; (i = next.fetch_add(1)) < n;) guarded(i);
      });
    for (auto& t : pool) t.join();
  }
  if (errors) return;
  for (const auto& e : errs)
    if (e) std::rethrow_exception(e);
}

std::string ThreadBatchExecutor::Describe() const {
  return std::to_string(threads_) + (threads_ == 1 ? " thread" : " threads");
}

}  // namespace adaptune
