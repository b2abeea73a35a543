#!/usr/bin/env bash
# Runs each libFuzzer target (tests/fuzz, docs/testing.md "Fuzzing") for SECONDS (default 60),
# one after the other, from the seeds (tests/fuzz/corpus/<target>/, data/examples/*.yaml for the
# YAML targets) and the kept regression inputs (tests/fuzz/regressions/<target>/). Builds the
# fuzzers first when they are missing (scripts/sanitize.sh --fuzzers-only, clang). New inputs
# and any crashing input go to build-sanitize/fuzz/<target>/; exit 1 when a target found one.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (targets: sim_config identify_spec
#        design_problem csv mat5; default all)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(sim_config identify_spec design_problem csv mat5)
build="${ADAPTUNE_SANITIZE_DIR:-build-sanitize}"

missing=0
for t in "${targets[@]}"; do [ -x "$build/tests/fuzz/fuzz_$t" ] || missing=1; done
if [ "$missing" = 1 ]; then ./scripts/sanitize.sh --fuzzers-only; fi

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
failed=()
for t in "${targets[@]}"; do
  out="$build/fuzz/$t"
  mkdir -p "$out/corpus"
  seeds=()
  for d in "tests/fuzz/corpus/$t" "tests/fuzz/regressions/$t"; do [ -d "$d" ] && seeds+=("$d"); done
  # Inputs up to a few times the largest seed.
  case "$t" in
    sim_config | identify_spec | design_problem) seeds+=(data/examples) max_len=8192 ;;
    csv) max_len=2048 ;;
    *) max_len=4096 ;;
  esac
  # -timeout: one input taking 10 s is a finding (a hang); -rss_limit_mb: so is 2 GB of memory.
  if "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 \
      -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$out/" "$out/corpus" "${seeds[@]}" \
      > "$out/log.txt" 2>&1; then
    status=ok
  else
    status="FAILED (inputs: $out/crash-*, leak-*, timeout-*, oom-*; log: $out/log.txt)"
    failed+=("$t")
  fi
  stats=$(grep -E "^#[0-9]+.*(DONE|pulse|NEW|REDUCE)" "$out/log.txt" | tail -1 || true)
  echo "fuzz $t ${seconds}s: $status; $stats"
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in ${failed[*]}" >&2
  exit 1
fi
