#!/usr/bin/env bash
# mocap calibrate on a simulated capture: the wand wave and L-frame of a 6-camera lab give a rig.json that
# mocap info reads, with an RMS reprojection error near the simulated noise; a wave missing its image size is
# a usage error, and a take folder that does not exist a runtime error. The figures are PNGs of their sizes,
# listed in report.json. Usage: calibrate_test.sh MOCAP SCRATCH_DIR
set -u
mocap=$1 dir=$2
rm -rf "$dir"
"$mocap" simulate --scenario hops --cameras 6 --out "$dir/capture" >/dev/null || { echo "simulate failed"; exit 1; }
status=0
if ! out=$("$mocap" calibrate --wand "$dir/capture/calibration/wand" --lframe "$dir/capture/calibration/lframe" \
             --image-size 1920x1080 --out "$dir/calib" 2>&1); then
  echo "FAIL: calibrate: $out"; status=1
fi
grep -q "world frame: the L-frame's" <<<"$out" || { echo "FAIL: no L-frame world: $out"; status=1; }
"$mocap" info "$dir/calib/rig.json" >/dev/null || { echo "FAIL: rig.json unreadable"; status=1; }
# The simulated noise is 0.2 px per axis: the RMS of the error's norm is about 0.2 sqrt(2) = 0.28 px.
report=$(tr -d ' \n' <"$dir/calib/report.json")
grep -q '"termination":"converged"' <<<"$report" || { echo "FAIL: not converged"; status=1; }
# The top-level rms_reprojection_px (keys are sorted: it follows residual_sigma_px).
rms=$(grep -o '"residual_sigma_px":[0-9.e-]*,"rms_reprojection_px":[0-9.e-]*' <<<"$report" | sed 's/.*://')
awk -v r="$rms" 'BEGIN { exit !(r > 0.25 && r < 0.31) }' || { echo "FAIL: RMS $rms px"; status=1; }
echo "rms $rms px"
# PNG signature and the IHDR width and height (big-endian, bytes 16-23).
png_size() { [[ $(head -c 4 "$1" | tail -c 3) == PNG ]] &&
               od -An -tu1 -j16 -N8 "$1" | awk '{ print $3 * 256 + $4 "x" $7 * 256 + $8 }'; }
[[ $(png_size "$dir/calib/camera_layout.png") == 1600x800 ]] || { echo "FAIL: camera_layout.png"; status=1; }
# 6 cameras: a 3 x 2 grid of 400 x 300 px panels.
[[ $(png_size "$dir/calib/reprojection_histograms.png") == 1200x600 ]] ||
  { echo "FAIL: reprojection_histograms.png"; status=1; }
grep -q '"figures":\["camera_layout.png","reprojection_histograms.png"\]' <<<"$report" ||
  { echo "FAIL: report.json does not list the figures"; status=1; }
# Without --image-size and --intrinsics the sizes come from take.json; a take.json without them is a usage error.
mkdir -p "$dir/nosize" && cp "$dir/capture/calibration/wand/obs.csv" "$dir/nosize/"
awk '/"image_size_px"/ { skip = 1 } !skip { print } skip && /^  }/ { skip = 0 }' \
  "$dir/capture/calibration/wand/take.json" >"$dir/nosize/take.json"
if grep -q image_size_px "$dir/nosize/take.json"; then echo "FAIL: could not strip the image sizes"; status=1; fi
"$mocap" calibrate --wand "$dir/nosize" --out "$dir/x" >/dev/null 2>&1
[[ $? == 2 ]] || { echo "FAIL: missing image size is not a usage error"; status=1; }
"$mocap" calibrate --wand "$dir/no-such-take" --image-size 1920x1080 --out "$dir/x" >/dev/null 2>&1
[[ $? == 1 ]] || { echo "FAIL: a missing take is not a runtime error"; status=1; }
exit $status
