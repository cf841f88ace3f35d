#!/usr/bin/env bash
# mocap calibrate --chessboard on OpenCV's real left chessboard images (13 of 640x480, 9x6, 25 mm): a rig.json
# that mocap info reads, a report.json with 13 views and an RMS near OpenCV's own 0.41 px; a bad board size is a
# usage error; the figures are drawn unless --no-figures; --floor-frame sets the world from a board (and names a frame without one). Usage: calibrate_chessboard_test.sh MOCAP DATA_DIR SCRATCH_DIR ($MOCAP_TEST_DATA overrides
# DATA_DIR). Exits 77 (skipped) when the real data is absent.
set -u
mocap=$1 data=${MOCAP_TEST_DATA:-$2} dir=$3
images=$data/calib/opencv-stereo-chessboard
if [[ ! -f $images/left01.jpg ]]; then echo "real test data not found under $data"; exit 77; fi
rm -rf "$dir" && mkdir -p "$dir"
status=0
if ! out=$("$mocap" calibrate --chessboard 9x6 --square 0.025 --images "$images/left*.jpg" --cameras left \
             --fix-aspect-ratio --out "$dir/calib" 2>&1); then
  echo "FAIL: calibrate: $out"; status=1
fi
echo "$out"
"$mocap" info "$dir/calib/rig.json" >/dev/null || { echo "FAIL: rig.json unreadable"; status=1; }
report=$(tr -d ' \n' <"$dir/calib/report.json")
grep -q '"termination":"converged"' <<<"$report" || { echo "FAIL: not converged"; status=1; }
grep -q '"num_views":13' <<<"$report" || { echo "FAIL: not 13 views: $report"; status=1; }
# The top-level rms_reprojection_px (keys are sorted: it follows residual_sigma_px).
rms=$(grep -o '"residual_sigma_px":[0-9.e-]*,"rms_reprojection_px":[0-9.e-]*' <<<"$report" | sed 's/.*://')
# OpenCV 4.6's calibrateCamera with a fixed aspect ratio gives 0.409 px on these images.
awk -v r="$rms" 'BEGIN { exit !(r > 0.35 && r < 0.45) }' || { echo "FAIL: RMS $rms px outside [0.35, 0.45]"; status=1; }
[[ $(wc -l <"$dir/calib/observations.csv") -eq $((13 * 54 + 1)) ]] || { echo "FAIL: observations.csv rows"; status=1; }
for f in camera_layout.png reprojection_histograms.png; do
  [[ $(head -c 4 "$dir/calib/$f" 2>/dev/null | tail -c 3) == PNG ]] || { echo "FAIL: no $f"; status=1; }
done
# The detected corners through --targets: the same calibration from observations and an object file.
{ echo "point_id,x_m,y_m,z_m"; for r in 0 1 2 3 4 5; do for c in 0 1 2 3 4 5 6 7 8; do
    echo "$((r * 9 + c)),$(awk -v c=$c 'BEGIN { print c * 0.025 }'),$(awk -v r=$r 'BEGIN { print r * 0.025 }'),0"
  done; done; } >"$dir/object.csv"
if ! out=$("$mocap" calibrate --targets "$dir/calib/observations.csv" --object "$dir/object.csv" \
             --image-size 640x480 --fix-aspect-ratio --no-figures --out "$dir/targets" 2>&1); then
  echo "FAIL: calibrate --targets: $out"; status=1
fi
ls "$dir/targets"/*.png >/dev/null 2>&1 && { echo "FAIL: --no-figures drew figures"; status=1; }
grep -q '"figures"' "$dir/targets/report.json" && { echo "FAIL: --no-figures lists figures"; status=1; }
grep -q "left: 13 views, 702 points, RMS 0.4088 px" <<<"$out" || { echo "FAIL: --targets differs: $out"; status=1; }
# --floor-frame: the board of the first image sets the world; the camera is on the board's side that is up.
if ! out=$("$mocap" calibrate --targets "$dir/calib/observations.csv" --object "$dir/object.csv" \
             --image-size 640x480 --fix-aspect-ratio --no-figures --floor-frame 0 --out "$dir/floor" 2>&1); then
  echo "FAIL: calibrate --floor-frame 0: $out"; status=1
fi
grep -q "the target's on the floor at frame 0" "$dir/floor/report.json" ||
  { echo "FAIL: --floor-frame 0: the report's world is not the target's"; status=1; }
# The rig is in that world: the camera, in the first camera's frame at the origin, is now above the floor
# (the board was held 0.3-0.5 m from it).
height=$("$mocap" info "$dir/floor/rig.json" | grep -o '"centre_in_world_m":\[[^]]*' | cut -d, -f2)
awk -v y="$height" 'BEGIN { exit !(y > 0.1) }' || { echo "FAIL: --floor-frame 0: the camera is at y = $height m"; status=1; }
"$mocap" calibrate --targets "$dir/calib/observations.csv" --object "$dir/object.csv" --image-size 640x480 \
  --floor-frame 99 --no-figures --out "$dir/bad" >"$dir/floor99.log" 2>&1
[[ $? -eq 2 ]] || { echo "FAIL: --floor-frame 99 (no such frame) does not exit 2"; status=1; }
grep -q "floor-frame 99: no observation" "$dir/floor99.log" || { echo "FAIL: frame not named: $(cat "$dir/floor99.log")"; status=1; }
# A frame seen, but by no usable view (3 corners): exit 1, report.json saying so, no rig.json.
{ cat "$dir/calib/observations.csv"; sed -n '2,4p' "$dir/calib/observations.csv" | sed 's/^[0-9]*,/50,/'; } >"$dir/obs50.csv"
"$mocap" calibrate --targets "$dir/obs50.csv" --object "$dir/object.csv" --image-size 640x480 \
  --floor-frame 50 --no-figures --out "$dir/floor50" >"$dir/floor50.log" 2>&1
[[ $? -eq 1 ]] || { echo "FAIL: --floor-frame 50 (no usable view) does not exit 1"; status=1; }
grep -q "floor-frame 50: no camera has a usable view" "$dir/floor50/report.json" ||
  { echo "FAIL: report.json does not say why: $(cat "$dir/floor50.log")"; status=1; }
[[ -e $dir/floor50/rig.json ]] && { echo "FAIL: a rig.json without its world"; status=1; }
err=$("$mocap" calibrate --targets "$dir/calib/observations.csv" --object "$dir/object.csv" --image-size 640x480 \
        --lframe "$dir" --out "$dir/bad" 2>&1)
[[ $? -eq 2 ]] || { echo "FAIL: --lframe with --targets does not exit 2"; status=1; }
grep -q -- "--lframe: only with --wand" <<<"$err" || { echo "FAIL: --lframe not named: $err"; status=1; }
{ head -3 "$dir/calib/observations.csv"; echo "0,left,7,12.5"; } >"$dir/truncated.csv"
err=$("$mocap" calibrate --targets "$dir/truncated.csv" --object "$dir/object.csv" --image-size 640x480 \
        --out "$dir/bad" 2>&1)
[[ $? -eq 1 ]] || { echo "FAIL: a truncated observations file does not exit 1"; status=1; }
grep -q "truncated.csv:line 4" <<<"$err" || { echo "FAIL: no file and line: $err"; status=1; }
"$mocap" calibrate --chessboard 9by6 --square 0.025 --images "$images/left*.jpg" --out "$dir/bad" 2>/dev/null
[[ $? -eq 2 ]] || { echo "FAIL: a bad --chessboard does not exit 2"; status=1; }
"$mocap" calibrate --chessboard 9x6 --square 0.025 --images "$dir/none/*.png" --out "$dir/bad" 2>/dev/null
[[ $? -eq 2 ]] || { echo "FAIL: a glob matching nothing does not exit 2"; status=1; }
exit $status
