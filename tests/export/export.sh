#!/usr/bin/env bash
# mightysim export --format iohprofiler (issue 14, item 1) on real studies, checked by the
# independent reader iohprofiler_reader.py, plus its refusals (exit 2, nothing written).
# Usage: export.sh BINARY SOURCE_DIR WORK_DIR
set -euo pipefail
binary=$1 source=$2 work=$3
here="$source/tests/export"
rm -rf "$work"
mkdir -p "$work"

fail() {
  echo "export test: $*" >&2
  exit 1
}

# The registry order, as `fitness --list` prints it (one unindented name per function).
ids=$("$binary" fitness --list | grep -E '^[a-z_]+$' | awk '{printf "%s%s=%d", (NR > 1 ? "," : ""), $1, NR}')
[[ $ids == two_phase=1,* ]] || fail "unexpected registry listing: $ids"
dimension=112 # docs/formats.md: 6 x 14 + 14 x 2, the feed-forward 6x14x2 network's weights

"$binary" study --config "$source/configs/quick.ini" --out "$work/quick" --quiet --no-report
"$binary" export --format iohprofiler "$work/quick" --out "$work/quick-ioh"
/usr/bin/python3 "$here/iohprofiler_reader.py" "$work/quick-ioh" "$work/quick" "$dimension" "$ids"

# Another function of the registry, whose id is not 1.
"$binary" study --config "$source/configs/quick.ini" --fitness.function battery \
  --fitness.horizon 600 --study.runs 2 --pso.generations 3 --out "$work/battery" --quiet --no-report
"$binary" export --format iohprofiler "$work/battery" --out "$work/battery-ioh"
/usr/bin/python3 "$here/iohprofiler_reader.py" "$work/battery-ioh" "$work/battery" "$dimension" "$ids"

# Refusals: exit 2, a message naming the argument, and no export folder.
refuse() {
  local expect=$1
  shift
  local status=0
  "$binary" export "$@" >"$work/out.txt" 2>"$work/err.txt" || status=$?
  [[ $status == 2 ]] || fail "export $* exited $status, not 2"
  grep -qF -- "$expect" "$work/err.txt" || fail "export $*: message lacks '$expect': $(cat "$work/err.txt")"
}
refuse "--format is required" "$work/quick" --out "$work/none1"
refuse "'csv'" --format csv "$work/quick" --out "$work/none2"
refuse "results folder DIR is required" --format iohprofiler --out "$work/none3"
refuse "--out X is required" --format iohprofiler "$work/quick"
refuse "not an empty folder" --format iohprofiler "$work/quick" --out "$work/quick-ioh"
refuse "manifest.json" --format iohprofiler "$work/quick-ioh" --out "$work/none4"
refuse "unexpected argument" --format iohprofiler "$work/quick" extra --out "$work/none5"
for none in none1 none2 none3 none4 none5; do
  [[ ! -e $work/$none ]] || fail "a refused export wrote $work/$none"
done

# An incomplete trial is left out and named; the rest is exported.
cp -r "$work/quick" "$work/partial"
rm "$work/partial/trials/td1/run1/summary.json"
"$binary" export --format iohprofiler "$work/partial" --out "$work/partial-ioh" 2>"$work/err.txt"
grep -q "td1/run1" "$work/err.txt" || fail "the incomplete trial is not named: $(cat "$work/err.txt")"
runs=$(/usr/bin/python3 -c 'import json, sys; print(len(json.load(open(sys.argv[1]))["scenarios"][0]["runs"]))' \
  "$work/partial-ioh/td1/IOHprofiler_f1_two_phase.json")
[[ $runs == 2 ]] || fail "td1 holds $runs runs, not the 2 complete ones"
echo "export test: passed"
