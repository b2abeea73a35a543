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
# No build-tree path may remain in the installed program's RUNPATH.
if readelf -d "$prefix/bin/adaptune" | grep -E 'R(UN)?PATH' | grep -q "$build"; then
  readelf -d "$prefix/bin/adaptune" | grep -E 'R(UN)?PATH'
  echo "the installed adaptune still has a build-tree RUNPATH"; exit 1
fi
echo "installed into $prefix"
