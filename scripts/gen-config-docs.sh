#!/usr/bin/env bash
# Regenerates the config reference pages docs/config/NAME.md from the schemas the readers check
# every file against (`adaptune schema NAME --format markdown`). Usage: scripts/gen-config-docs.sh
# [BUILD_DIR] (default build).
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build}/cli/adaptune"
mkdir -p docs/config
for name in $("$bin" schema --help | sed -n 's/.*name TEXT:{\(.*\)}.*/\1/p' | tr ',' ' '); do
  "$bin" schema "$name" --format markdown -o "docs/config/$name.md"
  echo "docs/config/$name.md"
done
