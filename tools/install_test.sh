#!/usr/bin/env bash
# install_test.sh BUILD_DIR SCRATCH: installs the build into a fresh prefix and runs the installed binary from a
# folder outside both trees, so that built-in scenarios must find their data in PREFIX/share/mocap.
set -uo pipefail
build=$1 scratch=$2
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$scratch" && mkdir -p "$scratch/elsewhere" "$scratch/empty" || fail "cannot create $scratch"
prefix=$scratch/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null || fail "cmake --install failed"
mocap=$prefix/bin/mocap
[[ -x $mocap ]] || fail "no $mocap"
[[ -f $prefix/share/mocap/models/fullbody.json ]] || fail "data/ not installed to $prefix/share/mocap"
cd "$scratch/elsewhere" || fail "cd"
unset MOCAP_DATA_DIR MOCAP_SOURCE_DIR

# The installed data comes before the build tree's.
version=$("$mocap" --version) || fail "--version: $version"
grep -qxF "data: $prefix/share/mocap" <<<"$version" || fail "--version does not name the installed data: $version"

# Built-in scenarios read only that data: with MOCAP_DATA_DIR pointing at an empty folder they cannot run.
output=$(MOCAP_DATA_DIR=$scratch/empty "$mocap" simulate --scenario hops --out hidden 2>&1)
code=$?
[[ $code == 1 ]] || fail "simulate with empty MOCAP_DATA_DIR: exit $code, expected 1: $output"
grep -qF "$scratch/empty/models/fullbody.json" <<<"$output" || fail "the error does not name the data folder: $output"

output=$("$mocap" simulate --scenario hops --out sim 2>&1) || fail "simulate: $output"
[[ -s sim/takes/hops/obs.csv && -s sim/truth/model.json ]] || fail "simulate wrote no take"
output=$("$mocap" demo --out demo 2>&1) || fail "demo: $output"
grep -qE "pipeline: [0-9]+ stages, 0 failed" <<<"$output" || fail "demo: $output"
[[ -s demo/compare/walk_fast__walk_slow_quat/cost.png ]] || fail "demo wrote no cost.png"
echo "ok"
