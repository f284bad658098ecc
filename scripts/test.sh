#!/usr/bin/env bash
# README command 2: install what is missing, build, and run everything CI checks:
#   1. the whole test suite on the Release build, with the `portable` build (-march=x86-64-v2,
#      only the mightysim binary) made first: the test labelled `portable` compares its study
#      files with the Release build's;
#   2. the suite again under AddressSanitizer + UndefinedBehaviorSanitizer (the `asan` preset),
#      skipping the tests labelled `long` (the long end-to-end study runs) and `portable`;
#   3. the bounded fuzz runs: each libFuzzer target for 30 s (label `fuzz`, the `fuzz` preset;
#      MIGHTYSIM_FUZZ_SECONDS changes the time).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)

bash scripts/install-deps.sh

echo "== Release build and test suite"
cmake --preset release
cmake --build --preset release -j "$jobs"
echo "== Portable build (x86-64-v2, the mightysim binary only)"
cmake --preset portable
cmake --build --preset portable -j "$jobs"
ctest --preset release -j "$jobs" --timeout 600

echo "== ASan + UBSan build and test suite (labels 'long' and 'portable' skipped)"
cmake --preset asan
cmake --build --preset asan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --preset asan -j "$jobs" --timeout 900

echo "== libFuzzer targets, each run for ${MIGHTYSIM_FUZZ_SECONDS:-30} s (label 'fuzz')"
# clang, ASan + UBSan; the seed corpora are fuzz/corpus/<target>/, new inputs go to
# build/fuzz/fuzz/fuzz-work/<target>/ (docs/reliability.md).
cmake --preset fuzz -DMIGHTYSIM_FUZZ_SECONDS="${MIGHTYSIM_FUZZ_SECONDS:-30}"
cmake --build --preset fuzz -j "$jobs"
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --preset fuzz -j "$jobs" --timeout 600
