#!/usr/bin/env bash
# Installs the Debian packages adaptune builds and tests with, skipping those already present.
# Idempotent: a second run installs nothing. Needs root (or sudo) only when something is missing.
# --sanitize: also clang and its sanitizer/libFuzzer runtimes (scripts/sanitize.sh, scripts/fuzz.sh).
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev        # models/: linear algebra
  libceres-dev         # identify/: nonlinear least squares, covariance
  libnlopt-cxx-dev     # design/: NLopt optimisers (C++ API)
  coinor-libipopt-dev  # design/: Ipopt interior point
  libcli11-dev         # cli/: argument parsing
  libyaml-cpp-dev      # configs
  nlohmann-json3-dev   # JSON reports
  zlib1g-dev           # MATLAB 5 .mat files (own reader/writer)
  libmatio-dev         # MATLAB 4 and 7.3 .mat files (loaded at run time)
  libboost-dev         # Boost.Odeint adaptive integrators (header-only)
  liburdfdom-dev       # data/: URDF robot descriptions (serial chains, models/serial_chain.h)
  libplplot-dev        # data/plot/: figures (SVG, PNG)
  libopenmpi-dev openmpi-bin  # mpi/: `mpirun -n N adaptune design` (optional: ADAPTUNE_MPI)
  plplot-driver-cairo  # PLplot's svgcairo and pngcairo output drivers
  chromium             # tests: the HTML report rendered headless (skipped when absent)
  libgtest-dev libgmock-dev
  libbenchmark-dev
  pybind11-dev python3-dev  # cli/python/: the Python module (built for /usr/bin/python3)
  python3-numpy             # the module's arrays (run time) and its tests
)
if [ "${1:-}" = "--sanitize" ]; then
  packages+=(clang libclang-rt-14-dev)  # sanitizer build and libFuzzer (docs/testing.md)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
echo "setup-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
