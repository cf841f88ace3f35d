#!/usr/bin/env bash
# reconstruct_test.sh MOCAP DIR: mocap reconstruct on a simulated walk (6 cameras, ghosts on) with the true
# rig: exit 0, trajectories written and accounted for in report.json; a take with a camera the rig lacks and
# an empty take exit 1 with a message naming the problem.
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
tracks=$(grep -o '"num_tracks": [0-9]*' "$dir/out/report.json" | grep -o '[0-9]*$')
[[ ${tracks:-0} -gt 0 ]] || { echo "FAIL: no tracks"; status=1; }
"$mocap" info "$dir/out/markers.c3d" >/dev/null || { echo "FAIL: markers.c3d unreadable"; status=1; }
# A camera the rig lacks.
mkdir -p "$dir/bad" && sed "s/,cam01,/,camZZ,/" "$take/obs.csv" >"$dir/bad/obs.csv" && sed 's/"cam01"/"camZZ"/' "$take/take.json" >"$dir/bad/take.json"
"$here/expect_exit.sh" 1 "camZZ" "$mocap" reconstruct --rig "$rig" --obs "$dir/bad" --out "$dir/x" >/dev/null ||
  { echo "FAIL: unknown camera not named"; status=1; }
# An empty take.
mkdir -p "$dir/empty" && head -1 "$take/obs.csv" >"$dir/empty/obs.csv" && cp "$take/take.json" "$dir/empty/"
"$here/expect_exit.sh" 1 "no 3-D point" "$mocap" reconstruct --rig "$rig" --obs "$dir/empty" --out "$dir/y" >/dev/null ||
  { echo "FAIL: empty take"; status=1; }
[[ ! -e $dir/y/markers.csv ]] || { echo "FAIL: markers.csv written for an empty take"; status=1; }
exit $status
