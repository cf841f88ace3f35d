#!/usr/bin/env bash
# mocap convert on real files, checked with mocap info: C3D -> TRC -> CSV keeps the marker and frame counts,
# ASF/AMC -> BVH keeps the frame count, bad input exits 1, a usage error exits 2.
# Usage: convert_test.sh MOCAP DATA_DIR SCRATCH_DIR ($MOCAP_TEST_DATA overrides DATA_DIR). Exits 77 (skipped) when the real data is absent.
set -u
mocap=$1 data=${MOCAP_TEST_DATA:-$2} dir=$3
c3d=$data/c3d/c3dorg-sample01/Eb015pi.c3d
amc=$data/motion/cmu-35-asfamc/35_01.amc
if [[ ! -f $c3d || ! -f $amc ]]; then echo "real test data not found under $data"; exit 77; fi
rm -rf "$dir" && mkdir -p "$dir"
status=0
field() { "$mocap" info --json "$1" | sed -n "s/^  \"$2\": \([0-9.]*\),\{0,1\}$/\1/p"; }
check() {  # description, expected, actual
  if [[ $2 == "$3" ]]; then echo "ok: $1 ($3)"; else echo "FAIL: $1: expected $2, got $3"; status=1; fi
}
"$mocap" convert "$c3d" "$dir/sample01.trc" || status=1
"$mocap" convert "$dir/sample01.trc" "$dir/sample01.csv" || status=1
check "C3D -> TRC keeps 26 markers" 26 "$(field "$dir/sample01.trc" num_markers)"
check "C3D -> TRC keeps 450 frames" 450 "$(field "$dir/sample01.trc" num_frames)"
check "TRC -> CSV keeps 26 markers" 26 "$(field "$dir/sample01.csv" num_markers)"
"$mocap" convert "$dir/sample01.csv" "$dir/back.c3d" --rate 50 || status=1
check "CSV -> C3D keeps 450 frames" 450 "$(field "$dir/back.c3d" num_frames)"
"$mocap" convert "$amc" "$dir/35_01.bvh" || status=1
check "ASF/AMC -> BVH keeps 358 frames" 358 "$(field "$dir/35_01.bvh" num_frames)"
head -c 300 "$c3d" > "$dir/truncated.c3d"
"$mocap" convert "$dir/truncated.c3d" "$dir/x.trc" 2>/dev/null
check "a truncated C3D exits 1" 1 $?
"$mocap" convert "$c3d" 2>/dev/null
check "a missing argument exits 2" 2 $?
exit $status
