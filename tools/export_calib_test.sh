#!/usr/bin/env bash
# mocap export-calib on the rig imported from the real Qualisys export: TOML out and back in keeps 4 cameras
# and cam_01's focal length; OpenCV YAML has the FileStorage header and 4 camera matrices; a missing rig
# exits 1, a bad --format exits 2.
# Usage: export_calib_test.sh MOCAP DATA_DIR SCRATCH_DIR ($MOCAP_TEST_DATA overrides DATA_DIR). Exits 77
# (skipped) when the real data is absent.
set -u
mocap=$1 data=${MOCAP_TEST_DATA:-$2} dir=$3
qca=$data/calib/pose2sim-demo-qualisys4cam/Calib.qca.txt
if [[ ! -f $qca ]]; then echo "real test data not found under $data"; exit 77; fi
rm -rf "$dir" && mkdir -p "$dir"
status=0
field() { "$mocap" info --json "$1" | sed -n "s/^  \"$2\": \([0-9.]*\),\{0,1\}$/\1/p"; }
check() {  # description, expected, actual
  if [[ $2 == "$3" ]]; then echo "ok: $1 ($3)"; else echo "FAIL: $1: expected $2, got $3"; status=1; fi
}
"$mocap" import-calib "$qca" --out "$dir/rig.json" --up z || status=1
"$mocap" export-calib "$dir/rig.json" --format toml --up z --out "$dir/rig.toml" || status=1
check "the TOML has 4 camera matrices" 4 "$(grep -c '^matrix = ' "$dir/rig.toml")"
"$mocap" import-calib "$dir/rig.toml" --up z --out "$dir/back.json" || status=1
check "TOML -> rig.json keeps 4 cameras" 4 "$(field "$dir/back.json" num_cameras)"
check "TOML -> rig.json keeps cam_01's fx" 1 "$(grep -c '"fx_px": 1681.244873046875' "$dir/back.json")"
"$mocap" export-calib "$dir/rig.json" --format opencv --out "$dir/rig.yaml" || status=1
check "the YAML is a FileStorage file" "%YAML:1.0" "$(head -n 1 "$dir/rig.yaml")"
check "the YAML has 4 camera matrices" 4 "$(grep -c 'camera_matrix: !!opencv-matrix' "$dir/rig.yaml")"
"$mocap" export-calib "$dir/no_such_rig.json" --format toml --out "$dir/x.toml" 2>/dev/null
check "a missing rig exits 1" 1 $?
"$mocap" export-calib "$dir/rig.json" --format xml --out "$dir/x.xml" 2>/dev/null
check "a bad --format exits 2" 2 $?
exit $status
