#!/usr/bin/env bash
# README command 1: install the dependencies, build (Release) and run the main job on the built-in
# example: the RT-robot of thesis ch. 3, PD against Slotine-Li adaptive control (omega_m = 25 rad/s).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target adaptune >/dev/null
./build/cli/adaptune simulate \
  data/examples/rt_robot_ch3_case1_pd.yaml \
  data/examples/rt_robot_ch3_case2_adaptive_0pct.yaml \
  data/examples/rt_robot_ch3_case3_adaptive_70pct.yaml
