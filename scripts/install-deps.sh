#!/usr/bin/env bash
# Installs mightysim's build and test dependencies from Debian 12 packages.
# Idempotent: packages already present are skipped by apt. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev              # network forward pass (Eigen arrays, vectorised logistic)
  libboost-dev               # Boost.Math headers (distributions, quantiles) for stats/
  libboost-program-options-dev  # INI config files and command line
  libfmt-dev                 # formatting of every text output
  nlohmann-json3-dev         # manifest.json, summary.json, --format json
  libgtest-dev libgmock-dev  # unit tests
  libbenchmark-dev           # benchmark executable
  librsvg2-bin               # rsvg-convert: the SVG figure tests render with it
  chromium fonts-dejavu-core # headless browser of the `browser` test (report/viewer.html)
  clang libclang-rt-14-dev   # libFuzzer targets and sanitizer runtime
  slurm-wlm munge            # a private single-node Slurm for the `slurm` tests (scripts/slurm-local.sh)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
