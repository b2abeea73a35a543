#!/usr/bin/env bash
# README command 2: install the dependencies, build (Release) and run every test with ctest.
# ADAPTUNE_WERROR=ON (as CI sets it) turns warnings into errors.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DADAPTUNE_WERROR="${ADAPTUNE_WERROR:-OFF}"
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
