#!/usr/bin/env bash
# reconstruct_test.sh MOCAP DIR: mocap reconstruct on a simulated walk (6 cameras, ghosts on) with the true
# rig: exit 0, trajectories written and accounted for in report.json (per camera the blobs used, flagged
# merged and rejected, adding up); a take with a camera the rig lacks exits 1 naming the camera and the file;
# an empty take (no observations, or zero frames) exits 1 with a message naming the problem and writes no
# markers.
set -u
mocap=$1 dir=$2
here=$(dirname "$0")
rm -rf "$dir"
mkdir -p "$dir"
cat >"$dir/scenario.json" <<'JSON'
{"format": "mocap-scenario/1", "name": "reconstruct-test", "seed": 3,
 "rig": {"num_cameras": 6},
 "observation": {"noise_px": 0.2, "ghost_rate": 0.02},
 "wand": {"enabled": false}, "lframe": {"enabled": false},
 "takes": [{"name": "walk", "motion": {"type": "walk", "num_steps": 2}}]}
JSON
"$mocap" simulate --scenario "$dir/scenario.json" --out "$dir/session" >/dev/null || { echo "FAIL: simulate"; exit 1; }
rig=$dir/session/truth/rig.json take=$dir/session/takes/walk
status=0
out=$("$mocap" reconstruct --rig "$rig" --obs "$take" --out "$dir/out" 2>&1) || { echo "FAIL: reconstruct: $out"; exit 1; }
echo "$out" | head -3
for f in markers.csv markers.c3d markers.trc report.json; do
  [[ -s $dir/out/$f ]] || { echo "FAIL: no $f"; status=1; }
done
grep -q '"mode": "unlabelled"' "$dir/out/report.json" || { echo "FAIL: report mode"; status=1; }
grep -q '"gaps": {' "$dir/out/report.json" || { echo "FAIL: no gap figures"; status=1; }
# Per camera the blobs used, flagged merged and rejected, and the totals; ghosts are on: some are rejected.
grep -q '"merged": [0-9]' "$dir/out/report.json" || { echo "FAIL: no merged figure per camera"; status=1; }
totals=$(sed -n '/"blobs": {/,/}/p' "$dir/out/report.json")
rejected=$(grep -o '"rejected": [0-9]*' <<<"$totals" | grep -o '[0-9]*$')
total=$(grep -o '"total": [0-9]*' <<<"$totals" | grep -o '[0-9]*$')
[[ ${rejected:-0} -gt 0 && ${rejected:-0} -lt ${total:-0} ]] ||
  { echo "FAIL: blob totals (rejected ${rejected:-none} of ${total:-none})"; status=1; }
tracks=$(grep -o '"num_tracks": [0-9]*' "$dir/out/report.json" | grep -o '[0-9]*$')
[[ ${tracks:-0} -gt 0 ]] || { echo "FAIL: no tracks"; status=1; }
"$mocap" info "$dir/out/markers.c3d" >/dev/null || { echo "FAIL: markers.c3d unreadable"; status=1; }
# A camera the rig lacks.
mkdir -p "$dir/bad" && sed "s/,cam01,/,camZZ,/" "$take/obs.csv" >"$dir/bad/obs.csv" && sed 's/"cam01"/"camZZ"/' "$take/take.json" >"$dir/bad/take.json"
"$here/expect_exit.sh" 1 "bad/take.json.*camZZ" "$mocap" reconstruct --rig "$rig" --obs "$dir/bad" --out "$dir/x" >/dev/null ||
  { echo "FAIL: unknown camera not named"; status=1; }
# A merged-blob factor that would flag every blob is a usage error.
"$here/expect_exit.sh" 2 "merged_diameter_factor" "$mocap" reconstruct --rig "$rig" --obs "$take" --out "$dir/w" \
  --merged-diameter-factor 0.5 >/dev/null || { echo "FAIL: bad merged factor accepted"; status=1; }
# An empty take.
mkdir -p "$dir/empty" && head -1 "$take/obs.csv" >"$dir/empty/obs.csv" && cp "$take/take.json" "$dir/empty/"
"$here/expect_exit.sh" 1 "no 3-D point.*no observations" "$mocap" reconstruct --rig "$rig" --obs "$dir/empty" --out "$dir/y" >/dev/null ||
  { echo "FAIL: empty take"; status=1; }
[[ ! -e $dir/y/markers.csv ]] || { echo "FAIL: markers.csv written for an empty take"; status=1; }
# A take of zero frames.
mkdir -p "$dir/zero" && head -1 "$take/obs.csv" >"$dir/zero/obs.csv" &&
  sed -E 's/"num_frames": *[0-9]+/"num_frames": 0/' "$take/take.json" >"$dir/zero/take.json"
grep -q '"num_frames": 0' "$dir/zero/take.json" || { echo "FAIL: zero-frame take not made"; status=1; }
"$here/expect_exit.sh" 1 "no 3-D point.*no frames" "$mocap" reconstruct --rig "$rig" --obs "$dir/zero" --out "$dir/z" >/dev/null ||
  { echo "FAIL: zero-frame take"; status=1; }
[[ ! -e $dir/z/markers.csv ]] || { echo "FAIL: markers.csv written for a zero-frame take"; status=1; }
exit $status
