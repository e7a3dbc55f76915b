#!/usr/bin/env bash
# Installs what is missing, then configures and builds pendular (Release) into build/.
#
#   bash scripts/build.sh            the program, libpendular and the Python module (README command 1)
#   bash scripts/build.sh --tests    also the tests and benchmarks, with their packages and the
#                                    peers, and with MPI (README command 2)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--tests" ]; then
  bash scripts/install-deps.sh --tests
  # -U: a configuration made before OpenMPI was installed looks for it again
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON -DPENDULAR_BUILD_BENCH=ON -U 'MPI_*'
else
  bash scripts/install-deps.sh
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DPENDULAR_BUILD_BENCH=OFF
fi
cmake --build build -j"$(nproc)"
