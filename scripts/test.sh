#!/usr/bin/env bash
# README command (b): the whole test suite, warnings as errors, then the unit tests once more
# under AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
jobs=$(nproc)

echo "== build (Release, -Werror)"
"$root/scripts/build.sh" build-ci -DRIPPLES_WERROR=ON
echo "== tests"
ctest --test-dir "$root/build-ci" --output-on-failure -j"$jobs"

echo "== build (ASan + UBSan, -Werror)"
"$root/scripts/build.sh" build-asan -DRIPPLES_WERROR=ON -DRIPPLES_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DRIPPLES_BUILD_BENCH=OFF
echo "== unit tests under sanitizers"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$root/build-asan" --output-on-failure -j"$jobs" -L unit
