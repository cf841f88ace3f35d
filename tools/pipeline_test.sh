#!/usr/bin/env bash
# pipeline_test.sh MOCAP DIR: mocap pipeline --session on a small simulated session (8 cameras, a 300-frame wand
# wave, the L-frame, a static, a short range of motion and two short walks): exit 0, every stage's outputs in
# place and report.json listing the stages with their command lines. Then the same session with an extra take
# that has no blobs: that take's reconstruction fails, is named, the other takes complete, exit 1. Then without
# its calibration captures: the calibration is named and exit 1.
set -u
mocap=$1 dir=$2
rm -rf "$dir"
mkdir -p "$dir"
cat >"$dir/scenario.json" <<'JSON'
{"format": "mocap-scenario/1", "name": "pipeline-test", "seed": 6,
 "rig": {"num_cameras": 8},
 "wand": {"num_frames": 300},
 "takes": [{"name": "static", "motion": {"type": "static", "duration_s": 1}},
           {"name": "rom", "motion": {"type": "rom", "seconds_per_axis": 1.0, "joints": ["l_knee", "r_knee", "l_elbow", "r_elbow"]}},
           {"name": "walk_a", "motion": {"type": "walk", "num_steps": 2}},
           {"name": "walk_b", "motion": {"type": "walk", "num_steps": 2, "speed_m_s": 1.0}}]}
JSON
"$mocap" simulate --scenario "$dir/scenario.json" --out "$dir/session" >/dev/null || { echo "FAIL: simulate"; exit 1; }
status=0
out=$("$mocap" pipeline --session "$dir/session" --out "$dir/out" 2>&1) || { echo "FAIL: pipeline: $out"; exit 1; }
echo "$out" | tail -3
for f in calibration/rig.json takes/walk_a/reconstruct/markers.c3d subject/subject.json takes/walk_b/ik/motion.bvh \
         compare/walk_a__walk_b_quat/cost.png compare/walk_a__walk_b_points/path.csv takes/walk_a/selfsim/report.json \
         report.json; do
  [[ -s $dir/out/$f ]] || { echo "FAIL: no $f"; status=1; }
done
grep -q '"command": "mocap calibrate-subject' "$dir/out/report.json" || { echo "FAIL: command lines not reported"; status=1; }
grep -q '"num_failures": 0' "$dir/out/report.json" || { echo "FAIL: failures reported"; status=1; }
# A take with no blobs.
cp -r "$dir/session" "$dir/empty"
mkdir -p "$dir/empty/takes/zz_empty" && head -1 "$dir/session/takes/walk_a/obs.csv" >"$dir/empty/takes/zz_empty/obs.csv"
cp "$dir/session/takes/walk_a/take.json" "$dir/empty/takes/zz_empty/"
out=$("$mocap" pipeline --session "$dir/empty" --out "$dir/out_empty" 2>&1)
code=$?
[[ $code == 1 ]] || { echo "FAIL: exit $code with an empty take"; status=1; }
grep -qE "^reconstruct +zz_empty +1 " <<<"$out" || { echo "FAIL: the empty take is not named: $out"; status=1; }
[[ -s $dir/out_empty/takes/walk_b/ik/motion.bvh ]] || { echo "FAIL: the other takes did not complete"; status=1; }
# No calibration captures and no rig.json.
cp -r "$dir/session" "$dir/nocal" && rm -rf "$dir/nocal/calibration"
out=$("$mocap" pipeline --session "$dir/nocal" --out "$dir/out_nocal" 2>&1)
code=$?
[[ $code == 1 ]] || { echo "FAIL: exit $code without calibration"; status=1; }
grep -qE "^calibrate .*not run: the session has neither rig.json nor calibration/wand" <<<"$out" ||
  { echo "FAIL: the missing calibration is not named: $out"; status=1; }
exit $status
