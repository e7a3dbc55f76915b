#!/usr/bin/env bash
# Installs the Debian 12 packages pendular needs, if any is missing. Idempotent; uses sudo when
# not run as root.
#
#   bash scripts/install-deps.sh            what the program, the library and the Python module
#                                           need to build and to run the main job (README command 1)
#   bash scripts/install-deps.sh --tests    that and what only the tests, the benchmarks and the
#                                           peers need (README command 2): GoogleTest, Google
#                                           Benchmark, pytest, OpenMPI, LIGGGHTS, PySPH
#
# Further arguments are packages to add (the sanitizer and fuzzing scripts add clang).
set -euo pipefail
main_packages=(
  build-essential cmake pkg-config git
  libsundials-dev libgsl-dev libeigen3-dev libhdf5-dev hdf5-tools
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev libssl-dev
  libopencv-imgproc-dev libopencv-imgcodecs-dev
  gnuplot-nox
  python3-dev python3-numpy pybind11-dev
)
test_packages=(
  libgtest-dev libbenchmark-dev python3-pytest
  libopenmpi-dev openmpi-bin
  liggghts python3-pysph
)
packages=("${main_packages[@]}")
if [ "${1:-}" = "--tests" ]; then
  shift
  packages+=("${test_packages[@]}")
fi
packages+=("$@")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
"${as_root[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
