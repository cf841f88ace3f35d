#!/usr/bin/env bash
# mocap import-calib on the real Qualisys export and Pose2Sim's TOML of it, checked with mocap info and the
# written rig.json: 4 cameras, cam_01's focal length (focalLengthU / 64); a truncated file exits 1 naming it,
# an unknown extension, a bad --up or an option of the other format exits 2.
# Usage: import_calib_test.sh MOCAP DATA_DIR SCRATCH_DIR ($MOCAP_TEST_DATA overrides DATA_DIR). Exits 77
# (skipped) when the real data is absent.
set -u
mocap=$1 data=${MOCAP_TEST_DATA:-$2} dir=$3
folder=$data/calib/pose2sim-demo-qualisys4cam
qca=$folder/Calib.qca.txt toml=$folder/Calib_qualisys.toml
if [[ ! -f $qca || ! -f $toml ]]; then echo "real test data not found under $data"; exit 77; fi
rm -rf "$dir" && mkdir -p "$dir"
status=0
field() { "$mocap" info --json "$1" | sed -n "s/^  \"$2\": \([0-9.]*\),\{0,1\}$/\1/p"; }
check() {  # description, expected, actual
  if [[ $2 == "$3" ]]; then echo "ok: $1 ($3)"; else echo "FAIL: $1: expected $2, got $3"; status=1; fi
}
"$mocap" import-calib "$qca" --out "$dir/qca_rig.json" --up z || status=1
check "the QTM export has 4 cameras" 4 "$(field "$dir/qca_rig.json" num_cameras)"
check "cam_01 fx = 107599.671875 / 64" 1 "$(grep -c '"fx_px": 1681.244873046875' "$dir/qca_rig.json")"
"$mocap" import-calib "$toml" --out "$dir/toml_rig.json" --up z || status=1
check "Pose2Sim's TOML has 4 cameras" 4 "$(field "$dir/toml_rig.json" num_cameras)"
head -c 2000 "$qca" > "$dir/truncated.qca.txt"
out=$("$mocap" import-calib "$dir/truncated.qca.txt" --out "$dir/x.json" 2>&1)
check "a truncated QTM file exits 1" 1 $?
check "the error names the file" 1 "$(grep -c "truncated.qca.txt:line" <<<"$out")"
"$mocap" import-calib "$dir/qca_rig.json" --out "$dir/x.json" 2>/dev/null
check "an unknown extension exits 2" 2 $?
"$mocap" import-calib "$qca" --out "$dir/x.json" --up x 2>/dev/null
check "a bad --up exits 2" 2 $?
"$mocap" import-calib "$qca" --out "$dir/x.json" --units mm 2>/dev/null
check "--units on a QTM file exits 2" 2 $?
exit $status
