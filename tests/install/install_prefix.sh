#!/usr/bin/env bash
# Installs the build tree BUILD into a fresh PREFIX (`cmake --install`), as a user would.
set -euo pipefail
build=$1 prefix=$2
rm -rf "$prefix"
cmake --install "$build" --prefix "$prefix" > "$prefix.log" 2>&1 || { cat "$prefix.log"; exit 1; }
for f in bin/adaptune lib/adaptune/libadaptune_solvers.so lib/cmake/adaptune/adaptuneConfig.cmake \
         lib/libadaptune_models.a include/adaptune/models/plant.h share/man/man1/adaptune.1.gz \
         share/bash-completion/completions/adaptune share/doc/adaptune/copyright; do
  [ -e "$prefix/$f" ] || { echo "missing $prefix/$f"; exit 1; }
done
# The Python module, when the build has it (ADAPTUNE_BUILD_PYTHON).
installed=("$prefix/bin/adaptune")
if grep -q '^ADAPTUNE_BUILD_PYTHON:BOOL=ON' "$build/CMakeCache.txt"; then
  module=$(ls "$prefix"/lib/python3/dist-packages/adaptune*.so 2>/dev/null || true)
  [ -n "$module" ] || { echo "missing $prefix/lib/python3/dist-packages/adaptune*.so"; exit 1; }
  installed+=("$module")
fi
# No build-tree path may remain in an installed program's or module's RUNPATH.
for f in "${installed[@]}"; do
  if readelf -d "$f" | grep -E 'R(UN)?PATH' | grep -q "$build"; then
    readelf -d "$f" | grep -E 'R(UN)?PATH'
    echo "the installed $f still has a build-tree RUNPATH"; exit 1
  fi
done
echo "installed into $prefix"
