#!/usr/bin/env bash
# viewer_test.sh MOCAP DIR: the viewer on a pipeline output folder, in Debian's headless Chromium driven by
# puppeteer-core (tools/viewer_browser_test.mjs). The small session of pipeline_test.sh is simulated and run
# through the pipeline (the demo would take minutes); `mocap view OUT --port 0` serves it on a free port and the
# driver checks: no console errors; as many marker spheres as markers.csv has markers in the shown frames of A
# (with gaps made here) and B; after seeking A to frame k, B's frame is the path's for k; the skeleton's pixels lie where its joints
# project; joint frames where their rotations project, ghosts as ghosts.csv, the overlay after d^p's
# alignment; `..` and a symlink out of the root are refused; the server listens on 127.0.0.1 only. Then
# `mocap view OUT --export page.html` gets the same browser checks from disk, and a limit it exceeds is refused.
# Screenshots are kept in DIR (build/release/test-scratch/viewer from ctest). Skips (77) only without chromium.
set -u
mocap=$1 dir=$2
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "FAIL: $*"; exit 1; }
if ! command -v chromium >/dev/null; then
  echo "SKIP: chromium is not installed (./run.sh deps installs Debian's chromium): the viewer is NOT tested"
  exit 77
fi
[[ -d $here/../viewer/node_modules/puppeteer-core ]] || fail "no viewer/node_modules/puppeteer-core: run ./run.sh deps"
rm -rf "$dir"
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
# The range-of-motion take is not needed here: without it the pipeline takes a quarter less time.
# walk_b walks 60 deg off walk_a's heading and 0.5 m aside, so that the overlay's alignment has a rotation
# and a translation to find (the d^p comparison's path does not change with them).
grep -v '"name": "rom"' "$here/small_session_scenario.json" |
  sed 's/"speed_m_s": 1.0}/"speed_m_s": 1.0, "heading_deg": 60, "centre_x_m": 0.5}/' >"$dir/scenario.json"
grep -q '"heading_deg": 60' "$dir/scenario.json" || fail "walk_b of the small session has changed: no heading set"
"$mocap" simulate --scenario "$dir/scenario.json" --out "$dir/session" >/dev/null || fail "simulate"
"$mocap" pipeline --session "$dir/session" --out "$dir/out" >"$dir/pipeline.log" 2>&1 ||
  fail "pipeline: $(tail -20 "$dir/pipeline.log")"

# Gaps: walk_a's markers from markers.csv (the folder's markers.c3d and .trc removed) with one row in 11
# dropped, so that the number of spheres differs from frame to frame; walk_b keeps its markers.c3d.
rec=$dir/out/takes/walk_a/reconstruct
rm "$rec/markers.c3d" "$rec/markers.trc"
awk 'NR == 1 || (NR * 7919) % 11 != 0' "$rec/markers.csv" >"$rec/gappy.csv" && mv "$rec/gappy.csv" "$rec/markers.csv"
# Ghosts: reconstruct writes ghosts.csv (the unnamed tracks; none on this clean session) beside the markers
# of every take; walk_a's is replaced by frame % 4 points 2.2 m up (above the subject: nothing hides them),
# 0.3 m apart from above the frame's first marker, so that the count differs from frame to frame.
for t in "$dir"/out/takes/*/reconstruct; do
  head -1 "$t/ghosts.csv" 2>/dev/null | grep -q '^frame,marker,x_m,y_m,z_m' || fail "no ghosts.csv with a markers.csv header in $t"
done
awk -F, 'NR == 1 { print "frame,marker,x_m,y_m,z_m"; next }
  $1 != last { last = $1; for (i = 0; i < $1 % 4; ++i) printf "%d,G%d,%.6f,2.2,%.6f\n", $1, i, $3 + 0.3 * i, $5 }' \
  "$rec/markers.csv" >"$rec/ghosts.csv"
rate=$(grep -o '"frame_rate_hz": *[0-9.]*' "$dir/session/takes/walk_a/take.json" | grep -o '[0-9.]*$')

# Bad input: a missing file is exit 1 naming it, a bad option exit 2.
"$mocap" view "$dir/no_such.c3d" >"$dir/missing.log" 2>&1
code=$?
[[ $code == 1 ]] && grep -q "no_such.c3d" "$dir/missing.log" || fail "a missing file: exit $code, $(cat "$dir/missing.log")"
# Two stage folders and a path given on the command line: the comparison is the path's, the takes are
# named by their take folders; a path with cells outside the takes' frames is exit 1 naming it.
compare=$dir/out/compare/walk_a__walk_b_quat
out=$("$mocap" view "$dir/out/takes/walk_a/ik" "$dir/out/takes/walk_b/ik" --bvh-unit cm --path "$compare/path.csv" \
  --export "$dir/path.html" 2>&1) || fail "view with --path: $out"
grep -q '"comparisons":\[{"a":0,"alignment":\[\[[-0-9.e]*,[-0-9.e]*,[-0-9.e]*\],.*"b":1,"cost_png":"data:image/png;base64,' "$dir/path.html" &&
  grep -q '"name":"walk_a"' "$dir/path.html" && grep -q '"name":"walk_b"' "$dir/path.html" ||
  fail "the page of --path has not the comparison of walk_a and walk_b with its overlay alignment and cost.png"
printf 'a_frame,b_frame\n0,0\n100000,0\n' >"$dir/bad_path.csv"
"$mocap" view "$dir/out/takes/walk_a/ik" "$dir/out/takes/walk_b/ik" --path "$dir/bad_path.csv" >"$dir/badpath.log" 2>&1
code=$?
[[ $code == 1 ]] && grep -q "bad_path.csv: cell (100000, 0) is outside the takes' frames" "$dir/badpath.log" || fail "a bad path: exit $code, $(cat "$dir/badpath.log")"
"$mocap" view "$dir/out" --port 70000 >"$dir/badport.log" 2>&1
code=$?
[[ $code == 2 ]] || fail "--port 70000: exit $code, expected 2"

# The exported page, checked from disk below; and a limit that it exceeds.
out=$("$mocap" view "$dir/out" --rate-hz "$rate" --export "$dir/page.html" 2>&1) || fail "--export: $out"
[[ -s $dir/page.html ]] || fail "no page.html"
grep -q 'src="http\|src="/' "$dir/page.html" && fail "the exported page loads something from a server"
out=$("$mocap" view "$dir/out" --export "$dir/small.html" --export-max-mib 0.1 2>&1)
code=$?
[[ $code == 1 && $out == *"MiB, over the limit of 0.1 MiB"* && ! -e $dir/small.html ]] ||
  fail "an export over --export-max-mib: exit $code, $out"

"$mocap" view "$dir/out" --rate-hz "$rate" --port 0 >"$dir/view.log" 2>&1 &
server=$!
trap 'kill $server 2>/dev/null; wait $server 2>/dev/null' EXIT
address=""
for _ in $(seq 100); do
  address=$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$dir/view.log" || true)
  [[ -n $address ]] && break
  kill -0 $server 2>/dev/null || fail "mocap view exited: $(cat "$dir/view.log")"
  sleep 0.1
done
[[ -n $address ]] || fail "mocap view printed no address: $(cat "$dir/view.log")"
echo "serving $address"
timeout 90 node "$here/viewer_browser_test.mjs" "$address" "$dir/page.html" "$dir/out" "$dir" || fail "the viewer"
echo "screenshots: $dir/*.png"
exit 0
