// Where the tasks of one design evaluation run (DesignEvaluator::EvaluateValues: one task per
// scenario simulation and per frozen-time pole check of every point in the batch). The default
// runs them in threads of this process; a distributed executor (mpi/, docs/design.md "Running
// across ranks") runs a share of the tasks on each process and exchanges the results,
// so that every process ends up with every slot filled, bit for bit as one process fills them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace adaptune {

// Appends values as their exact bytes (doubles bit for bit) for a BatchReader on a process of the
// same build.
class BatchWriter {
 public:
  template <class T>
  requires std::is_arithmetic_v<T> || std::is_enum_v<T>
  void Put(T v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void Put(const std::string& s) {
    Put(static_cast<std::uint64_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  template <class T>
  void Put(const std::vector<T>& v) {
    Put(static_cast<std::uint64_t>(v.size()));
    for (const T& x : v) Put(x);
  }
  std::vector<char>& bytes() { return bytes_; }

 private:
  std::vector<char> bytes_;
};

// Reads what a BatchWriter wrote, in the same order; throws std::runtime_error on a short buffer.
class BatchReader {
 public:
  BatchReader(const char* data, std::size_t size) : p_(data), end_(data + size) {}
  template <class T>
  requires std::is_arithmetic_v<T> || std::is_enum_v<T>
  void Get(T* v) {
    Need(sizeof(T));
    std::memcpy(v, p_, sizeof(T));
    p_ += sizeof(T);
  }
  void Get(std::string* s) {
    const std::size_t n = Size();
    Need(n);
    s->assign(p_, n);
    p_ += n;
  }
  template <class T>
  void Get(std::vector<T>* v) {
    v->resize(Size());
    for (T& x : *v) Get(&x);
  }
  const char* position() const { return p_; }

 private:
  std::size_t Size() {
    std::uint64_t n = 0;
    Get(&n);
    return static_cast<std::size_t>(n);
  }
  void Need(std::size_t n) {
    if (static_cast<std::size_t>(end_ - p_) < n)
      throw std::runtime_error(
          "batch executor: a result message ended early (a process of "
          "another build?)");
  }
  const char* p_;
  const char* end_;
};

// The tasks of one batch: run(i) fills slot i (called concurrently for distinct i); save(i) and
// load(i) move slot i between processes (a distributed executor calls save on the process that
// ran the task and load on every other one).
struct BatchTasks {
  int count = 0;
  std::function<void(int)> run;
  std::function<void(int, BatchWriter*)> save;
  std::function<void(int, BatchReader*)> load;
};

class BatchExecutor {
 public:
  virtual ~BatchExecutor() = default;
  // Runs every task; on return every slot is filled on this process. An exception of a task is
  // rethrown after all tasks ran (that of the lowest index, so the outcome does not depend on the
  // number of threads or processes).
  virtual void Run(const BatchTasks& tasks) = 0;
  // Given this process's stop flags (OptimizerOptions::agree_stop), the flags every process acts
  // on; the identity for a single process.
  virtual int AgreeStop(int flags) { return flags; }
  // How the tasks are spread, for the report, e.g. "2 threads" or "2 ranks x 1 thread".
  virtual std::string Describe() const = 0;
  virtual int NumProcesses() const { return 1; }
};

// Runs task(i) for i in [0, n) on `threads` workers of this process; each task writes only its
// own slot. `errors`, when given, receives each task's exception (size n) instead of the lowest
// one being rethrown.
void ParallelFor(int n, int threads, const std::function<void(int)>& task,
                 std::vector<std::exception_ptr>* errors = nullptr);

// The default: the tasks in `threads` threads of this process.
class ThreadBatchExecutor final : public BatchExecutor {
 public:
  explicit ThreadBatchExecutor(int threads) : threads_(threads) {}
  void Run(const BatchTasks& tasks) override { ParallelFor(tasks.count, threads_, tasks.run); }
  std::string Describe() const override;

 private:
  int threads_;
};

}  // namespace adaptune
