#!/usr/bin/env bash
# pipeline_test.sh MOCAP DIR: mocap pipeline --session on a small simulated session (8 cameras, a 300-frame wand
# wave, the L-frame, a static, a short range of motion and two short walks): exit 0, every stage's outputs in
# place and report.json listing the stages with their command lines. The same session with every truth/ removed
# (as a real session): exit 0, the outputs, no validation.json. Then with extra takes that cannot be processed
# (one with no blobs, one at another frame rate than the static, one with far fewer markers than the model):
# each is named with its stage on stderr and in report.json, the other takes complete, exit 1. Then without
# its calibration captures: the calibration is named and exit 1. The output is also indexed as a motion
# database (mocap index), in which a walk finds itself.
set -u
mocap=$1 dir=$2
rm -rf "$dir"
mkdir -p "$dir"
cp "$(dirname "$0")/small_session_scenario.json" "$dir/scenario.json"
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
[[ -s $dir/out/validation.json ]] || { echo "FAIL: no validation.json with truth"; status=1; }
grep -q '"walk_a__walk_b"' "$dir/out/validation.json" || { echo "FAIL: the comparison is not validated"; status=1; }
grep -q '"wall_seconds"' "$dir/out/report.json" || { echo "FAIL: no wall time in report.json"; status=1; }
# The pipeline's output as a motion database: every take's IK output (angles.csv with root.csv) and BVH are
# indexed, and walk_a's IK output as the example finds both of walk_a's files first, from their first frame
# at cost 0.
clips=$(($(find "$dir/out/takes" -name angles.csv | wc -l) + $(find "$dir/out/takes" -name '*.bvh' | wc -l)))
"$mocap" index build "$dir/out/takes" --out "$dir/index" >"$dir/index.log" 2>&1 ||
  { echo "FAIL: index build of the output: $(cat "$dir/index.log")"; status=1; }
grep -q "indexed $clips clips" "$dir/index.log" || { echo "FAIL: not $clips clips: $(cat "$dir/index.log")"; status=1; }
"$mocap" index query "$dir/index" --example "$dir/out/takes/walk_a/ik/angles.csv" --out "$dir/query" >/dev/null 2>&1 ||
  { echo "FAIL: index query with walk_a"; status=1; }
[[ $(sed -n '2,3p' "$dir/query/hits.csv" | cut -d, -f1,2,4 | sort | tr '\n' ' ') == "walk_a/ik/angles.csv,0,0 walk_a/ik/motion.bvh,0,0 " ]] ||
  { echo "FAIL: walk_a does not find itself first: $(head -4 "$dir/query/hits.csv")"; status=1; }
# Without truth.
cp -r "$dir/session" "$dir/notruth"
find "$dir/notruth" -name truth -type d -prune -exec rm -rf {} + && rm -rf "$dir/notruth/pairs"
[[ -z $(find "$dir/notruth" -name truth) ]] || { echo "FAIL: truth/ left in the session"; status=1; }
out=$("$mocap" pipeline --session "$dir/notruth" --out "$dir/out_notruth" 2>&1) ||
  { echo "FAIL: pipeline without truth: $out"; status=1; }
for f in takes/walk_b/ik/motion.bvh compare/walk_a__walk_b_points/path.csv takes/walk_b/selfsim/report.json report.json; do
  [[ -s $dir/out_notruth/$f ]] || { echo "FAIL: no $f without truth"; status=1; }
done
[[ ! -e $dir/out_notruth/validation.json ]] || { echo "FAIL: validation.json without truth"; status=1; }
# Takes that cannot be processed: no blobs; another frame rate than the static; far fewer markers.
cp -r "$dir/session" "$dir/bad"
mkdir -p "$dir/bad/takes/zz_empty" && head -1 "$dir/session/takes/walk_a/obs.csv" >"$dir/bad/takes/zz_empty/obs.csv"
cp "$dir/session/takes/walk_a/take.json" "$dir/bad/takes/zz_empty/"
cp -r "$dir/session/takes/walk_a" "$dir/bad/takes/zz_rate" && rm -rf "$dir/bad/takes/zz_rate/truth"
sed -i -E 's/"frame_rate_hz": *[0-9.]+/"frame_rate_hz": 60/' "$dir/bad/takes/zz_rate/take.json"
grep -q '"frame_rate_hz": 60' "$dir/bad/takes/zz_rate/take.json" || { echo "FAIL: zz_rate's rate not set"; status=1; }
cp -r "$dir/session/calibration/wand" "$dir/bad/takes/zz_wand"  # Three markers against the model's dozens.
"$mocap" pipeline --session "$dir/bad" --out "$dir/out_bad" >"$dir/bad.stdout" 2>"$dir/bad.stderr"
code=$?
[[ $code == 1 ]] || { echo "FAIL: exit $code with bad takes"; status=1; }
for take in zz_empty zz_rate zz_wand; do
  grep -qE "^reconstruct +$take +1 " "$dir/bad.stdout" || { echo "FAIL: $take is not named in the table"; status=1; }
  grep -q "mocap pipeline: reconstruct $take: " "$dir/bad.stderr" || { echo "FAIL: $take is not named on stderr"; status=1; }
  tr -d '\n' <"$dir/out_bad/report.json" | sed 's/},/}\n/g' | grep '"stage": "reconstruct"' |
    grep "\"take\": \"$take\"" | grep -q '"exit_code": 1' || { echo "FAIL: $take is not failed in report.json"; status=1; }
done
[[ -s $dir/out_bad/takes/walk_b/ik/motion.bvh && -s $dir/out_bad/compare/walk_a__walk_b_quat/path.csv ]] ||
  { echo "FAIL: the other takes did not complete"; status=1; }
# No calibration captures and no rig.json.
cp -r "$dir/session" "$dir/nocal" && rm -rf "$dir/nocal/calibration"
out=$("$mocap" pipeline --session "$dir/nocal" --out "$dir/out_nocal" 2>&1)
code=$?
[[ $code == 1 ]] || { echo "FAIL: exit $code without calibration"; status=1; }
grep -qE "^calibrate .*not run: the session has neither rig.json nor calibration/wand" <<<"$out" ||
  { echo "FAIL: the missing calibration is not named: $out"; status=1; }
exit $status
