#!/usr/bin/env bash
# README command 1: install the dependencies, build (Release) and run the main job on the built-in
# example: the whole commissioning loop on the actual XY-table, with no external data
# (synthesised logged run -> identify -> design -> emit -> poles; data/examples/pipeline_xy_table.yaml).
# The outputs land in build/demo/ (fitted.yaml, controller.yaml, controller.ros2.yaml, ...).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target adaptune >/dev/null
./build/cli/adaptune pipeline data/examples/pipeline_xy_table.yaml -d build/demo
