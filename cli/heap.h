// Process-wide heap settings for the short-lived, buffer-heavy subcommands.
#ifndef ADAPTUNE_CLI_HEAP_H_
#define ADAPTUNE_CLI_HEAP_H_

namespace adaptune::cli {

// Prepares the process heap for many signal-sized (0.1-1 MB) buffers (glibc only; elsewhere a
// no-op): one arena for all threads, such buffers from the heap rather than from fresh mmap-ed
// pages, freed memory kept for reuse instead of returned, and the heap grown in one 64 MB step
// whose 2 MB-aligned part is marked for transparent huge pages (MADV_HUGEPAGE; without effect
// where the system disables them). First touches of fresh memory then cost one fault per 2 MB
// instead of one per 4 KB page, which dominates the CPU time of a whole `identify` run on a
// virtual machine (docs/benchmarks.md). Affects the whole process; call once, early: main() does
// for the `identify` subcommand only.
void PrepareHeapForSignalBuffers();

}  // namespace adaptune::cli

#endif  // ADAPTUNE_CLI_HEAP_H_
