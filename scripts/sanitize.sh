#!/usr/bin/env bash
# The sanitizer stage (docs/testing.md, "Sanitizers"): builds the whole project and every test
# with AddressSanitizer and UndefinedBehaviorSanitizer in build-sanitize/ and runs every test
# (ctest). clang by default, which also builds the libFuzzer programs for scripts/fuzz.sh;
# CXX=g++ for GCC's sanitizers instead (no fuzzers then). ADAPTUNE_WERROR as in scripts/test.sh.
# Usage: scripts/sanitize.sh [--build-only | --fuzzers-only]
#   --build-only    configure and build, run nothing;
#   --fuzzers-only  configure and build only the libFuzzer programs (for scripts/fuzz.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${ADAPTUNE_SANITIZE_DIR:-build-sanitize}"
cxx="${CXX:-clang++}"
fuzzers=OFF
if "$cxx" --version | grep -q clang; then fuzzers=ON; fi

# -O1 with line tables: the usual sanitizer setting (symbolised traces, a third of the compile
# time of -O2 -g).
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  -DADAPTUNE_SANITIZE=address,undefined -DADAPTUNE_BUILD_FUZZERS="$fuzzers" \
  -DADAPTUNE_BUILD_BENCH=OFF -DADAPTUNE_WERROR="${ADAPTUNE_WERROR:-OFF}"
if [ "${1:-}" = "--fuzzers-only" ]; then
  [ "$fuzzers" = ON ] || { echo "sanitize.sh: the fuzzers need clang (CXX=$cxx)" >&2; exit 2; }
  cmake --build "$build" -j"$(nproc)" --target fuzzers
  exit 0
fi
cmake --build "$build" -j"$(nproc)"
if [ "${1:-}" = "--build-only" ]; then exit 0; fi

# Every report ends the test: leaks too (LeakSanitizer), with the suppressions of the libraries
# the project does not own (scripts/lsan.supp).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)"
