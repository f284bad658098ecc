#!/usr/bin/env bash
# README command 2: install what is missing, build, and run everything CI checks:
#   1. the whole test suite on the Release build;
#   2. the suite again under AddressSanitizer + UndefinedBehaviorSanitizer (the `asan` preset),
#      skipping only the tests labelled `long` (the long end-to-end study runs);
#   3. the bounded fuzz runs, when the fuzz targets exist (label `fuzz`).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)

bash scripts/install-deps.sh

echo "== Release build and test suite"
cmake --preset release
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs" --timeout 600

echo "== ASan + UBSan build and test suite (label 'long' skipped)"
cmake --preset asan
cmake --build --preset asan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --preset asan -j "$jobs" --timeout 900
