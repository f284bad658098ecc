#!/usr/bin/env bash
# Golden result hashes (issue 15, item 5): runs five small studies and compares the SHA-256 of
# every result file (provenance.jsonl, locks/ and report/ excluded: they hold times and
# process ids) with tests/golden/hashes.txt. A refactor or a speed-up must keep every hash bit
# for bit; a change that alters results by design regenerates them in its own commit:
#
#   tests/golden/golden.sh BINARY SOURCE_DIR WORK_DIR --update
#
# Usage: golden.sh BINARY SOURCE_DIR WORK_DIR [--update | --only NAME]
#
# With MIGHTYSIM_TEST_BUDGET=small (the sanitizer pass) it checks only quick, battery and robust:
# paper30 and listing30 took most of its 200 s under ASan, and the Release pass checks all five.
set -euo pipefail
binary=$1 source=$2 work=$3 mode=${4:-check} only=${5:-}
if [[ "$mode" == check && "${MIGHTYSIM_TEST_BUDGET:-}" == small ]]; then
  mode=--only only="quick battery robust"
fi
expected="$source/tests/golden/hashes.txt"

# name | arguments after `study` (each study small: seconds in the Release build)
studies=(
  "quick|--config $source/configs/quick.ini"
  "paper30|--config $source/configs/paper.ini --pso.generations 30 --study.runs 2"
  "listing30|--config $source/configs/listing.ini --pso.generations 30 --study.runs 2"
  "battery|--config $source/configs/quick.ini --fitness.function battery --fitness.horizon 1500 --study.runs 2 --pso.generations 10"
  "robust|--config $source/configs/quick.ini --fitness.function robust --fitness.episodes 3 --study.runs 2 --pso.generations 10"
)

rm -rf "$work"
mkdir -p "$work"
actual="$work/hashes.txt"
: >"$actual"
for entry in "${studies[@]}"; do
  name=${entry%%|*}
  args=${entry#*|}
  [[ "$mode" == --only && " $only " != *" $name "* ]] && continue
  # shellcheck disable=SC2086  # the arguments are words
  "$binary" study $args --out "$work/$name" --threads 2 --quiet --no-report
  (cd "$work/$name" &&
    find . -type f ! -name provenance.jsonl ! -path './locks/*' ! -path './report/*' -print0 |
    LC_ALL=C sort -z | xargs -0 sha256sum | sed "s|  \./|  $name/|") >>"$actual"
done

if [[ "$mode" == --update ]]; then
  cp "$actual" "$expected"
  echo "golden: wrote $(wc -l <"$expected") hashes to $expected"
  exit 0
fi
compare="$expected"
if [[ "$mode" == --only ]]; then
  compare="$work/expected.txt"
  : >"$compare"
  for name in $only; do grep "  $name/" "$expected" >>"$compare" || true; done
fi
if ! diff -u "$compare" "$actual"; then
  echo "golden: result files differ from $compare (lines above: - expected, + actual)" >&2
  exit 1
fi
echo "golden: $(wc -l <"$actual") result files match"
