#!/usr/bin/env bash
# Identical results on every x86-64 CPU (issue 15, item 4; docs/architecture.md, "The FMA
# rule"): the `portable` build (-march=x86-64-v2) must write the same result files as the
# default build (-march=native), byte for byte (provenance.jsonl, locks/ and report/ excluded).
#   1. the quick study (configs/quick.ini) with both builds;
#   2. a tiny study with the portable build while glibc is told to use none of its FMA, AVX2 or
#      AVX-512 code (GLIBC_TUNABLES): what a CPU without FMA runs, down to the C library's
#      software fma (about 600 ns a call here, hence the tiny study).
# The portable build is made (or brought up to date) here if scripts/test.sh has not done it.
#
# Usage: portable.sh DEFAULT_BINARY SOURCE_DIR WORK_DIR
set -euo pipefail
native=$1 source=$2 work=$3
portable="$source/build/portable/apps/mightysim"

(cd "$source" && { [[ -f build/portable/CMakeCache.txt ]] || cmake --preset portable >/dev/null; } &&
  cmake --build --preset portable >/dev/null)

rm -rf "$work"
mkdir -p "$work"
same_files() {  # the result files of two folders, compared byte for byte
  diff -r -x provenance.jsonl -x locks -x report "$1" "$2"
}

quick=(--config "$source/configs/quick.ini" --threads 2 --quiet --no-report)
"$native" study "${quick[@]}" --out "$work/quick-native"
"$portable" study "${quick[@]}" --out "$work/quick-portable"
same_files "$work/quick-native" "$work/quick-portable"
echo "portable: the quick study's $(find "$work/quick-native/trials" -type f | wc -l) trial files are identical"

tiny=(--config "$source/configs/quick.ini" --study.runs 1 --pso.generations 1 --threads 2 --quiet
  --no-report --fitness.coverage_steps 150 --fitness.charge_steps 150)
"$native" study "${tiny[@]}" --out "$work/tiny-native"
GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4,-AVX512F,-AVX512VL,-AVX512DQ,-AVX512BW \
  "$portable" study "${tiny[@]}" --out "$work/tiny-no-fma"
same_files "$work/tiny-native" "$work/tiny-no-fma"
echo "portable: without FMA in glibc the tiny study's files are identical too"
