#!/usr/bin/env bash
# AddressSanitizer and UndefinedBehaviorSanitizer: builds everything instrumented in build-asan/
# (clang, RelWithDebInfo: GCC 12 with -fsanitize=undefined does not take the effect table's
# compile-time tests of its function pointers as constant expressions) and runs the test labels in $LABELS (default: unit, cli, validation,
# regression, dem; the CLI tests run the instrumented program). Any report fails the run. Not in
# CI: about 25 minutes on two cores.
#
#   bash scripts/sanitize.sh                 # the default labels
#   LABELS=sph JOBS=1 bash scripts/sanitize.sh
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${JOBS:-2}"
bash scripts/install-deps.sh --tests clang libomp-dev
CC=clang CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPENDULAR_SANITIZE=ON -DPENDULAR_BUILD_BENCH=OFF
cmake --build build-asan -j"$jobs"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
# AddressSanitizer reserves terabytes of shadow address space, so the test under `ulimit -v` cannot
# start instrumented; it runs in the plain build
ctest --test-dir build-asan -L "${LABELS:-unit|cli|validation|regression|dem}" -E WorkBeyondTheMemory \
  --output-on-failure -j"$jobs"
