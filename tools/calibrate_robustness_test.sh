#!/usr/bin/env bash
# mocap calibrate on broken wand waves, through the binary: a camera that shares no wand frame with the others
# is an error naming it (exit 1, no rig.json); a camera left with a few dozen wand points is a warning naming
# it in report.json and on the console (exit 0), and one left with 21, too few frames for an essential
# matrix, is placed by resection with warnings naming it (exit 0); a wave stopped by --max-iterations 1 says
# no_convergence in report.json and exits 1. The waves are one simulated 6-camera wave (no ghosts, so that every camera frame
# holding three blobs holds the wand), edited with awk. Usage: calibrate_robustness_test.sh MOCAP SCRATCH_DIR
set -u
mocap=$1 dir=$2
rm -rf "$dir"
mkdir -p "$dir"
cat >"$dir/scenario.json" <<'EOF'
{"seed": 5, "rig": {"num_cameras": 6}, "observation": {"noise_px": 0.2}, "wand": {"num_frames": 300},
 "lframe": {"enabled": false}, "takes": []}
EOF
"$mocap" simulate --scenario "$dir/scenario.json" --out "$dir/capture" >/dev/null ||
  { echo "simulate failed"; exit 1; }
wand=$dir/capture/calibration/wand
status=0
fail() { echo "FAIL: $*"; status=1; }

# A copy of the wave with obs.csv filtered by an awk program (the header always kept).
edited() {
  local name=$1 program=$2
  mkdir -p "$dir/$name"
  cp "$wand/take.json" "$dir/$name/"
  awk -F, "NR == 1 || ($program)" "$wand/obs.csv" >"$dir/$name/obs.csv"
  echo "$dir/$name"
}

# 1. cam06 sees the wand only in the second half of the wave, every other camera only in the first: cam06
# shares no frame with the others.
take=$(edited disconnected '($2 == "cam06") == ($1 >= 150)')
out=$("$mocap" calibrate --wand "$take" --image-size 1920x1080 --out "$dir/disconnected-out" 2>&1)
code=$?
[[ $code == 1 ]] || fail "disconnected camera: exit $code, expected 1: $out"
grep -q "not connected: cam06" <<<"$out" || fail "disconnected camera: cam06 not named: $out"
[[ ! -e $dir/disconnected-out/rig.json ]] || fail "disconnected camera: rig.json written"
grep -q '"termination": *"failed"' "$dir/disconnected-out/report.json" || fail "disconnected camera: report"

# 2. cam06 keeps the wand in its first 17 frames holding exactly three blobs (51 points; a pair of cameras
# needs 15 shared frames for its initial pose), and nothing else.
keep=17
awk -F, -v keep=$keep 'NR > 1 && $2 == "cam06" { n[$1]++ }
  END { for (f in n) if (n[f] == 3) print f }' "$wand/obs.csv" | sort -n | head -n $keep >"$dir/frames.txt"
take=$dir/sparse
mkdir -p "$take" && cp "$wand/take.json" "$take/"
awk -F, 'FNR == NR { keep[$1] = 1; next } FNR == 1 || $2 != "cam06" || keep[$1]' "$dir/frames.txt" \
  "$wand/obs.csv" >"$take/obs.csv"
points=$(awk -F, '$2 == "cam06"' "$take/obs.csv" | wc -l)
out=$("$mocap" calibrate --wand "$take" --image-size 1920x1080 --out "$dir/sparse-out" 2>&1)
code=$?
[[ $code == 0 ]] || fail "sparse camera: exit $code, expected 0: $out"
grep -q "warning: cam06: only [0-9]* wand points" <<<"$out" || fail "sparse camera: no console warning: $out"
grep -q '"cam06: only [0-9]* wand points"' "$dir/sparse-out/report.json" ||
  fail "sparse camera: no warning in report.json"
echo "cam06 with $points blobs: $(grep -o 'cam06: only [0-9]* wand points' <<<"$out" | head -1)"

# 2b. The issue's camera with 20 points: cam06 keeps the wand in 7 of those frames, evenly spaced over the
# wave (21 points), too few to share 15 with any camera: it is placed by resection, with warnings naming it.
awk -F, 'NR > 1 && $2 == "cam06" { n[$1]++ } END { for (f in n) if (n[f] == 3) print f }' "$wand/obs.csv" |
  sort -n | awk '{ f[NR] = $1 } END { for (i = 0; i < 7; i++) print f[int((2 * i + 1) * NR / 14) + 1] }' \
  >"$dir/frames7.txt"
take=$dir/resected
mkdir -p "$take" && cp "$wand/take.json" "$take/"
awk -F, 'FNR == NR { keep[$1] = 1; next } FNR == 1 || $2 != "cam06" || keep[$1]' "$dir/frames7.txt" \
  "$wand/obs.csv" >"$take/obs.csv"
points=$(awk -F, '$2 == "cam06"' "$take/obs.csv" | wc -l)
[[ $points == 21 ]] || fail "resected camera: cam06 kept $points blobs, expected 21"
out=$("$mocap" calibrate --wand "$take" --image-size 1920x1080 --out "$dir/resected-out" 2>&1)
code=$?
[[ $code == 0 ]] || fail "resected camera: exit $code, expected 0: $out"
grep -q "warning: cam06: placed by resection from [0-9]* wand points of 21" <<<"$out" ||
  fail "resected camera: no console warning: $out"
grep -q '"cam06: placed by resection from [0-9]* wand points of 21' "$dir/resected-out/report.json" ||
  fail "resected camera: no resection warning in report.json"
grep -q '"cam06: only 21 wand points"' "$dir/resected-out/report.json" ||
  fail "resected camera: no few-points warning in report.json"
[[ -e $dir/resected-out/rig.json ]] || fail "resected camera: no rig.json"
echo "cam06 with $points blobs: $(grep -o 'cam06: placed by resection[^(]*' <<<"$out" | head -1)"

# 3. One iteration per adjustment round from nominal intrinsics: no convergence.
out=$("$mocap" calibrate --wand "$wand" --image-size 1920x1080 --max-iterations 1 --out "$dir/short-out" 2>&1)
code=$?
[[ $code == 1 ]] || fail "--max-iterations 1: exit $code, expected 1: $out"
grep -q '"termination": *"no_convergence"' "$dir/short-out/report.json" ||
  fail "--max-iterations 1: report.json does not say no_convergence: $(cat "$dir/short-out/report.json")"
grep -q "no_convergence" <<<"$out" || fail "--max-iterations 1: the console does not say so: $out"
[[ ! -e $dir/short-out/rig.json ]] || fail "--max-iterations 1: rig.json written"
"$mocap" calibrate --wand "$wand" --image-size 1920x1080 --max-iterations 0 --out "$dir/x" >/dev/null 2>&1
[[ $? == 2 ]] || fail "--max-iterations 0 is not a usage error"
exit $status
