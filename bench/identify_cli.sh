#!/usr/bin/env bash
# Whole-process timing of `adaptune identify` on the EMPS benchmark (load both .mat files, filter,
# decimate, Ceres solve, cross-test, write the fitted YAML and the report JSON), N runs, median;
# beside it the process start-up alone (`adaptune --version`) and the machine. Results go to
# docs/benchmarks.md ("identify idim").
#   bench/identify_cli.sh [N=20] [BUILD_DIR=build] [DATA_DIR=../shared/data]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
n=${1:-20}
build=${2:-$here/build}
data=${3:-$here/../shared/data}
bin=$build/cli/adaptune
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for f in "$data/emps/DATA_EMPS.mat" "$data/emps/DATA_EMPS_PULSES.mat"; do
  [[ -f $f ]] || { echo "identify_cli.sh: $f not found" >&2; exit 2; }
done
echo "machine: nproc=$(nproc) $(lscpu | grep 'Model name' | sed 's/  */ /g'); load: $(cut -d' ' -f1-3 /proc/loadavg)"
for spec in identify_emps_idim.yaml identify_emps_idim_asymmetric.yaml; do
  printf '%-36s ' "$spec"
  "$here/bench/time_process.sh" "$n" "$bin" identify "$here/data/examples/$spec" \
    --set "runs.0.file=$data/emps/DATA_EMPS.mat" --set "runs.1.file=$data/emps/DATA_EMPS_PULSES.mat" \
    -o "$out/fitted.yaml" --report "$out/report.json"
done
printf '%-36s ' "start-up only (--version)"
"$here/bench/time_process.sh" "$n" "$bin" --version
