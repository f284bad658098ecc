#!/usr/bin/env bash
# README command 1: install what is missing, build (Release), and run the main job on its
# default config: the paper's whole study (configs/paper.ini), ending with its report.
# Extra arguments go to `mightysim study` (e.g. --threads 4, or --pso.generations 100).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j "$(nproc 2>/dev/null || echo 2)" --target mightysim
out=${MIGHTYSIM_OUT:-results/paper}
if [[ -f $out/manifest.json ]]; then
  exec build/release/apps/mightysim study --resume "$out" "$@"
fi
exec build/release/apps/mightysim study --config configs/paper.ini --out "$out" "$@"
