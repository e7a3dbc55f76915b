#!/usr/bin/env bash
# libFuzzer on the input readers: builds the targets with clang (AddressSanitizer and
# UndefinedBehaviorSanitizer on) in build-fuzz/ and runs each for $SECONDS_EACH seconds (default
# 600) from its seed corpus in fuzz/corpus/<target>; what it finds grows build-fuzz/corpus/<target>,
# a crash leaves its input as build-fuzz/crash-*. Prints each target's executions and coverage.
# Not in CI.
#
#   bash scripts/fuzz.sh                                  # all four, 10 minutes each
#   SECONDS_EACH=60 TARGETS="case_reader" bash scripts/fuzz.sh
set -euo pipefail
cd "$(dirname "$0")/.."
targets="${TARGETS:-case_reader measured_data track_reader design_reader}"
bash scripts/install-deps.sh --tests clang libomp-dev
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPENDULAR_FUZZ=ON \
  -DBUILD_TESTING=OFF -DPENDULAR_BUILD_BENCH=OFF
cmake --build build-fuzz -j"${JOBS:-2}" --target $(for t in $targets; do printf 'fuzz_%s ' "$t"; done)
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cd build-fuzz
for t in $targets; do
  mkdir -p "corpus/$t"
  echo "== fuzz_$t: ${SECONDS_EACH:-600} s"
  "fuzz/fuzz_$t" -max_total_time="${SECONDS_EACH:-600}" -max_len=8192 -rss_limit_mb=2048 -print_final_stats=1 \
    -close_fd_mask=3 "corpus/$t" "../fuzz/corpus/$t" 2>&1 | grep -E "^#[0-9]+.*DONE|stat::number_of_executed_units|cov:|ERROR|SUMMARY" | tail -4
done
