#!/usr/bin/env bash
# Builds and runs every test under AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --test
cmake --preset asan
cmake --build --preset asan -j "$(nproc)"
# Slow dataset tests (label *_slow_*) run in the plain build only: 3-5x slower here.
ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS="suppressions=$(pwd)/scripts/lsan.supp:print_suppressions=0" \
  UBSAN_OPTIONS=print_stacktrace=1 ctest --preset asan -j "$(nproc)" \
  -LE "_slow_"
