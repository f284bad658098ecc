#!/usr/bin/env bash
# README command 2: install what is missing, build, and run everything CI checks:
#   1. the whole test suite on the Release build, with the `portable` build (-march=x86-64-v2,
#      only the mightysim binary) made first: the test labelled `portable` compares its study
#      files with the Release build's;
#      the tests labelled `slurm` run there too (a private single-node Slurm started and
#      stopped by scripts/slurm-local.sh, about a minute);
#   2. the suite again under AddressSanitizer + UndefinedBehaviorSanitizer (the `asan` preset),
#      the `long` study tests included with smaller budgets; not the tests labelled scale,
#      release-only, slurm, browser, package or portable;
#   3. the tests labelled `concurrency` (study runner, locks, shards, resume, fault injection)
#      under ThreadSanitizer (the `tsan` preset builds only the binary and their programs);
#   4. the bounded fuzz runs: each libFuzzer target for 30 s (label `fuzz`, the `fuzz` preset;
#      MIGHTYSIM_FUZZ_SECONDS changes the time).
# A test that is skipped fails the run, unless tests/allowed-skips.txt names it with a reason.
# Each pass prints its time.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
root=$(pwd)

bash scripts/install-deps.sh

# Fails when a test of the JUnit file $1 did not run (skipped, disabled) unless
# tests/allowed-skips.txt names it (a line NAME<TAB>REASON).
check_no_skips() {
  local junit=$1 allowed skipped name bad=0
  allowed=$(grep -v '^#' tests/allowed-skips.txt | grep -v '^$' || true)
  if grep -v $'\t.' <<<"$allowed" | grep -q .; then
    echo "tests/allowed-skips.txt: every line must be NAME<TAB>REASON" >&2
    return 1
  fi
  skipped=$(grep -oE '<testcase name="[^"]*"[^>]*status="(notrun|disabled)"' "$junit" |
    sed -E 's/^<testcase name="([^"]*)".*/\1/' || true)
  while IFS= read -r name; do
    [[ -z $name ]] && continue
    if cut -f1 <<<"$allowed" | grep -qxF -- "$name"; then
      echo "skipped, allowed by tests/allowed-skips.txt: $name"
    else
      echo "error: skipped test (not in tests/allowed-skips.txt): $name" >&2
      bad=1
    fi
  done <<<"$skipped"
  return $bad
}

# run_pass NAME COMMAND...: runs the pass and prints how long it took.
run_pass() {
  local name=$1 start
  shift
  start=$(date +%s)
  echo "== $name"
  "$@"
  echo "== $name: $(($(date +%s) - start)) s"
}

release_pass() {
  cmake --preset release
  cmake --build --preset release -j "$jobs"
  # The test labelled `portable` compares this build's study files with the portable build's.
  cmake --preset portable
  cmake --build --preset portable -j "$jobs"
  ctest --preset release -j "$jobs" --timeout 600 --output-junit "$root/build/release/junit.xml"
  check_no_skips build/release/junit.xml
}

asan_pass() {
  cmake --preset asan
  cmake --build --preset asan -j "$jobs"
  ctest --preset asan -j "$jobs" --timeout 1800 --output-junit "$root/build/asan/junit.xml"
  check_no_skips build/asan/junit.xml
}

tsan_pass() {
  cmake --preset tsan
  cmake --build --preset tsan -j "$jobs"
  # ThreadSanitizer's memory layout needs a fixed address space on kernels with many bits of
  # mmap randomisation; setarch -R turns randomisation off for the tests and their children.
  local fixed=()
  if setarch "$(uname -m)" -R true 2>/dev/null; then fixed=(setarch "$(uname -m)" -R); fi
  "${fixed[@]}" ctest --preset tsan -j "$jobs" --timeout 1800 \
    --output-junit "$root/build/tsan/junit.xml"
  check_no_skips build/tsan/junit.xml
}

fuzz_pass() {
  # clang, ASan + UBSan; the seed corpora are fuzz/corpus/<target>/, new inputs go to
  # build/fuzz/fuzz/fuzz-work/<target>/ (docs/reliability.md).
  cmake --preset fuzz -DMIGHTYSIM_FUZZ_SECONDS="${MIGHTYSIM_FUZZ_SECONDS:-30}"
  cmake --build --preset fuzz -j "$jobs"
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --preset fuzz -j "$jobs" --timeout 600 \
    --output-junit "$root/build/fuzz/junit.xml"
  check_no_skips build/fuzz/junit.xml
}

started=$(date +%s)
run_pass "Release build and test suite" release_pass
run_pass "ASan + UBSan build and test suite (long study tests with small budgets)" asan_pass
run_pass "ThreadSanitizer build and the tests labelled concurrency" tsan_pass
run_pass "libFuzzer targets, each run for ${MIGHTYSIM_FUZZ_SECONDS:-30} s (label 'fuzz')" fuzz_pass
echo "== all passes: $(($(date +%s) - started)) s"
