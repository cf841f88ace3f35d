#!/usr/bin/env bash
# viewer_real_data_test.sh MOCAP DATA_DIR DIR: the viewer on real files, c3d.org's sample01 (26 markers, 450
# frames, with gaps; Z up) and CMU's 131_01.bvh, exported by `mocap view A.c3d B.bvh --up z --export` and opened from disk
# in headless Chromium (tools/viewer_browser_test.mjs --real): A's spheres equal the markers present in the
# shown frames (counted in `mocap convert`'s markers.csv of the same C3D), B has the BVH's joints, drawn where
# they project, no console errors. Exits 77 (skipped) when the real data or chromium is absent.
set -u
mocap=$1 data=${MOCAP_TEST_DATA:-$2} dir=$3
here=$(cd "$(dirname "$0")" && pwd)
c3d=$data/c3d/c3dorg-sample01/Eb015pi.c3d
bvh=$data/motion/cmu-131-bvh/131_01.bvh
if [[ ! -f $c3d || ! -f $bvh ]]; then echo "SKIP: real test data not found under $data"; exit 77; fi
if ! command -v chromium >/dev/null; then
  echo "SKIP: chromium is not installed (./run.sh deps installs Debian's chromium): the viewer is NOT tested"
  exit 77
fi
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
"$mocap" convert "$c3d" "$dir/markers.csv" >/dev/null || fail "convert $c3d"
out=$("$mocap" view "$c3d" "$bvh" --up z --export "$dir/page.html" 2>&1) || fail "--export: $out"
timeout 60 node "$here/viewer_browser_test.mjs" --real "$dir/page.html" "$dir/markers.csv" "$bvh" "$dir" ||
  fail "the real files' page"
exit 0
