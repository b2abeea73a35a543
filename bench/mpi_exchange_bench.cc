// The communication cost of one design evaluation across MPI ranks: MpiBatchExecutor::Run with
// tasks that do nothing but carry a result of a given size, so the time is that of packing, the
// all-gathers and unpacking (docs/benchmarks.md, "Scaling across ranks").
//
//   mpirun -n 2 bench_mpi_exchange [REPETITIONS]
//
// Prints, on rank 0, the median and the fastest time of an exchange for a few batch shapes.
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mpi/mpi_executor.h"

namespace {

struct Timing {
  double median_s, min_s;
};

// Per Run of `tasks` tasks of `bytes` result bytes each: the median and the fastest of
// `repetitions` (each Run timed on its own; rank 0's clock).
Timing TimeExchange(adaptune::MpiBatchExecutor* executor, int tasks, int bytes, int repetitions) {
  // Each result as one string of `bytes` bytes (a real result is a few dozen fields).
  std::vector<std::string> slots(static_cast<std::size_t>(tasks),
                                 std::string(static_cast<std::size_t>(bytes), 'x'));
  adaptune::BatchTasks batch;
  batch.count = tasks;
  batch.run = [](int) {};
  batch.save = [&](int i, adaptune::BatchWriter* w) { w->Put(slots[static_cast<std::size_t>(i)]); };
  batch.load = [&](int i, adaptune::BatchReader* in) {
    in->Get(&slots[static_cast<std::size_t>(i)]);
  };
  for (int k = 0; k < 10; ++k) executor->Run(batch);  // warm-up
  std::vector<double> times;
  for (int k = 0; k < repetitions; ++k) {
    const double t0 = MPI_Wtime();
    executor->Run(batch);
    times.push_back(MPI_Wtime() - t0);
  }
  std::sort(times.begin(), times.end());
  return {times[times.size() / 2], times.front()};
}

}  // namespace

int main(int argc, char** argv) {
  const int repetitions = argc > 1 ? std::atoi(argv[1]) : 2000;
  adaptune::MpiSession session;
  if (!session.active()) {
    std::fprintf(stderr, "bench_mpi_exchange: start it with mpirun -n N\n");
    return 2;
  }
  adaptune::MpiBatchExecutor executor(session, 1);
  struct Shape {
    const char* what;
    int tasks, bytes;
  };
  // A W1 evaluation: 6 scenario results (~0.5 kB) and 4 pole checks (~2 kB); a single-scenario
  // point; a 1000-draw Monte-Carlo point.
  const Shape shapes[] = {{"W1 point: 10 tasks x 1 kB", 10, 1024},
                          {"1 task x 512 B", 1, 512},
                          {"Monte-Carlo point: 1000 tasks x 512 B", 1000, 512}};
  for (const Shape& s : shapes) {
    const int reps = s.tasks >= 1000 ? repetitions / 20 : repetitions;
    const Timing t = TimeExchange(&executor, s.tasks, s.bytes, reps);
    if (session.rank() == 0)
      std::printf("%d ranks, %-40s median %9.2f us, fastest %9.2f us (%d exchanges)\n",
                  session.size(), s.what, t.median_s * 1e6, t.min_s * 1e6, reps);
  }
  return 0;
}
