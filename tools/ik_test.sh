#!/usr/bin/env bash
# ik_test.sh MOCAP DIR: mocap calibrate-subject and mocap ik on a simulated session's true markers (static,
# a short range of motion, a walk): exit 0, subject.json and the IK outputs written and accounted for in
# report.json; a static trial in which the subject walks exits 1 naming the markers; a markers.csv without
# --rate and a file of another kind exit 2; a model whose marker names a segment the chain lacks exits 1 naming it.
set -u
mocap=$1 dir=$2
here=$(dirname "$0")
model=$(dirname "$here")/data/models/fullbody.json
rm -rf "$dir"
mkdir -p "$dir"
cat >"$dir/scenario.json" <<'JSON'
{"format": "mocap-scenario/1", "name": "ik-test", "seed": 5,
 "rig": {"num_cameras": 4},
 "wand": {"enabled": false}, "lframe": {"enabled": false},
 "takes": [{"name": "static", "motion": {"type": "static", "duration_s": 1}},
           {"name": "rom", "motion": {"type": "rom", "seconds_per_axis": 1.0, "joints": ["l_knee", "r_knee", "l_elbow", "r_elbow"]}},
           {"name": "walk", "motion": {"type": "walk", "num_steps": 2}}]}
JSON
"$mocap" simulate --scenario "$dir/scenario.json" --out "$dir/session" >/dev/null || { echo "FAIL: simulate"; exit 1; }
takes=$dir/session/takes
status=0
out=$("$mocap" calibrate-subject --model "$model" --static "$takes/static/truth/markers.c3d" \
  --rom "$takes/rom/truth/markers.c3d" --out "$dir/subject" 2>&1) || { echo "FAIL: calibrate-subject: $out"; exit 1; }
echo "$out" | head -2
grep -q '"scale_factors"' "$dir/subject/report.json" || { echo "FAIL: no scale_factors"; status=1; }
grep -q '"mocap-model/1"' "$dir/subject/subject.json" || { echo "FAIL: subject.json is not a model"; status=1; }
out=$("$mocap" ik --model "$dir/subject/subject.json" --markers "$takes/walk/truth/markers.c3d" --out "$dir/ik" 2>&1) ||
  { echo "FAIL: ik: $out"; exit 1; }
echo "$out" | head -2
for f in motion.bvh angles.csv root.csv euler_angles.csv model_markers.csv report.json; do
  [[ -s $dir/ik/$f ]] || { echo "FAIL: no $f"; status=1; }
done
grep -q '"worst_marker"' "$dir/ik/report.json" || { echo "FAIL: no per-frame errors"; status=1; }
"$mocap" info "$dir/ik/motion.bvh" >/dev/null || { echo "FAIL: motion.bvh unreadable"; status=1; }
# Euler angles: a hinge about x (the knee) is all angle1 in the order xzy, flexion up to tens of degrees.
head -1 "$dir/ik/euler_angles.csv" | grep -qx 'frame,joint,order,angle1_deg,angle2_deg,angle3_deg' ||
  { echo "FAIL: euler_angles.csv header"; status=1; }
awk -F, '$2 == "l_knee" { n++; if ($3 != "xzy") bad++; a = $4 < 0 ? -$4 : $4; if (a > m1) m1 = a;
  for (k = 5; k <= 6; k++) { b = $k < 0 ? -$k : $k; if (b > m2) m2 = b } }
  END { exit !(n > 0 && !bad && m1 > 20 && m2 < 1e-6) }' "$dir/ik/euler_angles.csv" ||
  { echo "FAIL: the knee's Euler angles"; status=1; }
"$here/expect_exit.sh" 2 "euler-order" "$mocap" ik --model "$dir/subject/subject.json" --markers "$takes/walk/truth/markers.c3d" --euler-order xxz --out "$dir/e" >/dev/null ||
  { echo "FAIL: a bad --euler-order"; status=1; }
"$here/expect_exit.sh" 2 "no joint" "$mocap" ik --model "$dir/subject/subject.json" --markers "$takes/walk/truth/markers.c3d" --euler-order no_joint=xyz --out "$dir/e" >/dev/null ||
  { echo "FAIL: --euler-order of an unknown joint"; status=1; }
# Exact truth markers: the fit is to a fraction of a millimetre (the report's marker RMS, metres).
rms=$(grep -o '"marker_rms_m": [0-9.e-]*' "$dir/ik/report.json" | head -1 | grep -o '[0-9.e-]*$')
awk -v r="$rms" 'BEGIN { exit !(r < 0.002) }' || { echo "FAIL: marker RMS $rms m"; status=1; }
"$here/expect_exit.sh" 1 "subject moves: .*LHEE" "$mocap" calibrate-subject --model "$model" --static "$takes/walk/truth/markers.c3d" --out "$dir/x" >/dev/null ||
  { echo "FAIL: a moving static"; status=1; }
"$here/expect_exit.sh" 2 "rate" "$mocap" ik --model "$dir/subject/subject.json" --markers "$takes/walk/truth/markers.csv" --out "$dir/y" >/dev/null ||
  { echo "FAIL: markers.csv without --rate"; status=1; }
"$here/expect_exit.sh" 2 "not a marker file" "$mocap" ik --model "$dir/subject/subject.json" --markers "$dir/scenario.json" --out "$dir/z" >/dev/null ||
  { echo "FAIL: not a marker file"; status=1; }
# A marker set naming a segment the chain lacks.
sed 's/"segment": "pelvis"/"segment": "no_such_segment"/' "$model" >"$dir/bad_model.json"
"$here/expect_exit.sh" 1 "no_such_segment" "$mocap" ik --model "$dir/bad_model.json" --markers "$takes/walk/truth/markers.c3d" --out "$dir/w" >/dev/null ||
  { echo "FAIL: a marker on a segment the chain lacks"; status=1; }
exit $status
