#!/usr/bin/env bash
# The installed program copied elsewhere with the prefix's lib/ (nothing else of the build or
# source tree reachable) runs every subcommand, `design` included: the optimiser module is found
# relative to the program (design/optimizer.cc, LoadSolvers).
set -euo pipefail
prefix=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/opt/bin"
cp "$prefix/bin/adaptune" "$work/opt/bin/"
cp -r "$prefix/lib" "$work/opt/"
cp -r "$src/data/examples" "$work/examples"
cd "$work"
unset ADAPTUNE_SOLVERS_MODULE
a=$work/opt/bin/adaptune
run() { echo "+ adaptune $*"; "$a" "$@" > out.txt 2>&1 || { cat out.txt; echo "FAILED: $*"; exit 1; }; }
run --version
run simulate examples/w1_rt_sim.yaml
run poles examples/emps_quintic_pd.yaml --at 0.5
run observer examples/observer_app_e.yaml
run simulate examples/identify_xy_table_sim.yaml -o examples/xy_table_log.csv
run identify examples/identify_xy_table_idim.yaml -o fitted.yaml
run design examples/design_xy_flex_weighting.yaml -o designed.yaml -q \
    --set optimizer.max_evaluations=10
grep -q "cobyla" out.txt || { cat out.txt; echo "design did not run the NLopt backend"; exit 1; }
run emit designed.yaml --format header -o gains.h
run pipeline examples/pipeline_xy_table.yaml -d pipe
# The Python module copied with lib/ finds the optimiser module relative to itself.
if ls opt/lib/python3/dist-packages/adaptune*.so > /dev/null 2>&1; then
  echo "+ python3: import adaptune; simulate, poles, design"
  PYTHONPATH=$work/opt/lib/python3/dist-packages /usr/bin/python3 - > out.txt 2>&1 <<'PY' ||
import adaptune
assert adaptune.simulate("examples/w1_rt_sim.yaml")["status"] == "ok"
assert adaptune.poles("examples/emps_quintic_pd.yaml", at=0.5)["stable"]
d = adaptune.design("examples/design_xy_flex_weighting.yaml", set=["optimizer.max_evaluations=10"])
assert d["optimizer"]["algorithm"] == "cobyla" and d["usable"], d["optimizer"]
print(adaptune.__file__)
PY
    { cat out.txt; echo "FAILED: the installed Python module"; exit 1; }
fi
echo "relocated install ran every subcommand"
