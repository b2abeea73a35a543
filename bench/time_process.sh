#!/usr/bin/env bash
# Times a whole process N times (wall clock from bash's $EPOCHREALTIME around each run, so no
# extra process is started inside the timed interval; output discarded) and
# prints the median, min and max in seconds. Used by docs/benchmarks.md for the CLI process time:
#   bench/time_process.sh 20 ./build/cli/adaptune simulate data/examples/w1_rt_sim.yaml
set -euo pipefail
if [[ $# -lt 2 ]]; then
  echo "usage: $0 N command [args...]" >&2
  exit 2
fi
n=$1
shift
times=()
for ((i = 0; i < n; ++i)); do
  t0=${EPOCHREALTIME/[.,]/}
  "$@" >/dev/null
  t1=${EPOCHREALTIME/[.,]/}
  times+=($((t1 - t0)))
done
printf '%s\n' "${times[@]}" | sort -n | awk -v n="$n" '
  { v[NR] = $1 }
  END {
    med = (n % 2) ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
    printf "runs=%d median_s=%.6f min_s=%.6f max_s=%.6f\n", n, med / 1e6, v[1] / 1e6, v[n] / 1e6
  }'
