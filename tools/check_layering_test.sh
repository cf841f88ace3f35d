#!/usr/bin/env bash
# The layering check must fail on each kind of violation and pass on a clean tree.
set -u
checker="$(cd "$(dirname "$0")" && pwd)/check_layering.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0
expect() {  # expected-exit, description, file, include
  rm -rf "$tmp"/*
  mkdir -p "$tmp"/{core,calib,reconstruct,ik,similarity,sim,apps}
  [[ -n $3 ]] && echo "#include \"$4\"" > "$tmp/$3"
  "$checker" "$tmp" >/dev/null
  local got=$?
  if [[ $got != "$1" ]]; then echo "FAIL: $2 (exit $got, expected $1)"; status=1; else echo "ok: $2"; fi
}
expect 0 "clean tree passes" "" ""
expect 0 "a stage may include core" calib/a.cc core/camera.h
expect 1 "calib including reconstruct fails" calib/a.cc reconstruct/triangulation.h
expect 1 "similarity including ik fails" similarity/a.h ik/ik.h
expect 1 "sim including a stage fails" sim/a.cc calib/wand.h
expect 1 "core including sim fails" core/a.cc sim/rig.h
exit $status
