#!/usr/bin/env bash
# reconstruct_labelling_test.sh MOCAP DIR: mocap reconstruct --model --static on a simulated session (static
# and a short walk, 8 cameras, ghosts on, true rig): exit 0, every model marker named, subject.json written;
# a static take at another frame rate, and one in which the left hand's markers were never seen, exit 1 with
# a message naming the problem (the rate; the markers it could not place), and write no trajectories.
set -u
mocap=$1 dir=$2
here=$(dirname "$0")
model=$(dirname "$here")/data/models/fullbody.json
rm -rf "$dir"
mkdir -p "$dir"
cat >"$dir/scenario.json" <<'JSON'
{"format": "mocap-scenario/1", "name": "labelling-test", "seed": 4,
 "rig": {"num_cameras": 8},
 "observation": {"noise_px": 0.2, "ghost_rate": 0.02},
 "wand": {"enabled": false}, "lframe": {"enabled": false},
 "takes": [{"name": "static", "motion": {"type": "static", "duration_s": 1}},
           {"name": "walk", "motion": {"type": "walk", "num_steps": 2}}]}
JSON
"$mocap" simulate --scenario "$dir/scenario.json" --out "$dir/session" >/dev/null || { echo "FAIL: simulate"; exit 1; }
rig=$dir/session/truth/rig.json take=$dir/session/takes/walk static=$dir/session/takes/static
status=0
out=$("$mocap" reconstruct --rig "$rig" --obs "$take" --model "$model" --static "$static" --out "$dir/out" 2>&1) ||
  { echo "FAIL: reconstruct: $out"; exit 1; }
echo "$out" | tail -2
for f in markers.csv markers.c3d markers.trc report.json subject.json; do
  [[ -s $dir/out/$f ]] || { echo "FAIL: no $f"; status=1; }
done
grep -q '"mode": "model"' "$dir/out/report.json" || { echo "FAIL: report mode"; status=1; }
grep -q '"never_named": \[\]' "$dir/out/report.json" || { echo "FAIL: markers never named"; status=1; }
names=$(tail -n +2 "$dir/out/markers.csv" | cut -d, -f2 | sort -u | wc -l)
[[ $names == 40 ]] || { echo "FAIL: $names marker names in markers.csv, expected the model's 40"; status=1; }
grep -q '"mocap-model/1"' "$dir/out/subject.json" || { echo "FAIL: subject.json is not a model"; status=1; }
# ghosts.csv: the samples of the tracks left unnamed (the reconstruction fills none), as the report counts them.
ghost_rows=$(($(wc -l <"$dir/out/ghosts.csv") - 1))
unnamed=$(grep -o '"num_unnamed_samples": *[0-9]*' "$dir/out/report.json" | grep -o '[0-9]*$')
[[ $ghost_rows == "$unnamed" ]] || { echo "FAIL: ghosts.csv has $ghost_rows rows, the report $unnamed unnamed samples"; status=1; }
echo "ghosts.csv: $ghost_rows samples of unnamed tracks"
# A static take at another frame rate.
mkdir -p "$dir/rate" && cp "$static/obs.csv" "$dir/rate/" && sed 's/"frame_rate_hz": 120.0/"frame_rate_hz": 100.0/' "$static/take.json" >"$dir/rate/take.json"
"$here/expect_exit.sh" 1 "frame rate" "$mocap" reconstruct --rig "$rig" --obs "$take" --model "$model" --static "$dir/rate" --out "$dir/x" >/dev/null ||
  { echo "FAIL: static frame rate"; status=1; }
[[ ! -e $dir/x/markers.csv ]] || { echo "FAIL: markers.csv written after a bad static"; status=1; }
# A static take without the left hand's markers: the blobs whose truth is LWRA, LWRB or LFIN removed.
mkdir -p "$dir/hand" && cp "$static/take.json" "$dir/hand/"
paste -d'|' "$static/obs.csv" "$static/truth/blobs.csv" | awk -F'|' '{split($2, t, ","); if (t[6] != "LWRA" && t[6] != "LWRB" && t[6] != "LFIN") print $1}' >"$dir/hand/obs.csv"
"$here/expect_exit.sh" 1 "LFIN" "$mocap" reconstruct --rig "$rig" --obs "$take" --model "$model" --static "$dir/hand" --out "$dir/y" >/dev/null ||
  { echo "FAIL: unplaced markers not named"; status=1; }
[[ ! -e $dir/y/markers.csv ]] || { echo "FAIL: markers.csv written after an unfittable static"; status=1; }
"$here/expect_exit.sh" 2 "together" "$mocap" reconstruct --rig "$rig" --obs "$take" --model "$model" --out "$dir/z" >/dev/null ||
  { echo "FAIL: --model without --static"; status=1; }
exit $status
