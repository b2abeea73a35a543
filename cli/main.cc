#include <iostream>
#include <string_view>

#include "cli/app.h"
#include "cli/heap.h"

int main(int argc, char** argv) {
  // Process-wide heap tuning for the buffer-heavy identify run only: not when identify runs
  // inside `pipeline` or the in-process tests, whose other steps keep glibc's defaults.
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg(argv[i]);
    if (arg.empty() || arg.front() == '-') continue;
    if (arg == "identify") adaptune::cli::PrepareHeapForSignalBuffers();
    break;
  }
  return adaptune::cli::Run(argc, argv, std::cout, std::cerr);
}
