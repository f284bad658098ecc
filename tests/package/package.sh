#!/usr/bin/env bash
# The CMake package (issue 14, item 4; test `package_downstream`, label `package`): installs the
# build into a fresh prefix, then configures, builds and runs tests/package/downstream against
# that prefix alone (find_package(mightysim CONFIG REQUIRED)).
#   package.sh CMAKE BUILD_DIR SOURCE_DIR WORK_DIR CXX_COMPILER
set -euo pipefail
cmake=$1 build=$2 source=$3 work=$4 cxx=$5
prefix=$work/prefix
rm -rf "$work"
mkdir -p "$work"

"$cmake" --install "$build" --prefix "$prefix" >"$work/install.log"

fail() {
  echo "package_downstream: $*" >&2
  exit 1
}
config_dir=$prefix/lib/cmake/mightysim
for file in mightysimConfig.cmake mightysimConfigVersion.cmake mightysimTargets.cmake; do
  [[ -f $config_dir/$file ]] || fail "$config_dir/$file was not installed"
done
for target in stats core world results nn pso fitness config sim experiment reports mightysim; do
  grep -q "add_library(mightysim::$target " "$config_dir/mightysimTargets.cmake" ||
    fail "mightysimTargets.cmake exports no mightysim::$target"
done
[[ -f $prefix/include/mightysim/stats/two_sample.hpp ]] || fail "stats' headers were not installed"
[[ -f $prefix/include/mightysim/experiment/training.hpp ]] || fail "lib's headers were not installed"
"$prefix/bin/mightysim" --help >/dev/null || fail "the installed bin/mightysim does not run"
# Neither the exported targets nor their compile options may point into the source tree.
if grep -rqE "$source/(lib|stats|reports|apps)/|-march" "$config_dir"; then
  fail "the installed package names the source tree or -march"
fi

"$cmake" -S "$source/tests/package/downstream" -B "$work/downstream" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON >"$work/configure.log"
found=$(sed -n 's/^mightysim_DIR:PATH=//p' "$work/downstream/CMakeCache.txt")
[[ $found == "$config_dir" ]] || fail "find_package found mightysim in '$found', not $config_dir"
"$cmake" --build "$work/downstream" >"$work/build.log"
if grep -qE "$source/(lib|stats|reports|apps)/" "$work/downstream/compile_commands.json"; then
  fail "the downstream build sees the source tree's include folders"
fi
"$work/downstream/downstream"
