#!/usr/bin/env bash
# mocap detect on `mocap simulate --images` renderings: a 4-camera static take, 3 frames per camera. The blobs
# found are matched to the simulator's per-blob truth (truth/blobs.csv, the centres the renderer drew): the
# centroid RMS of unflagged matches to marker blobs stays within 0.05 px, almost every marker blob is found,
# and bad input exits 1 (missing folder) or 2 (bad --mask). Usage: detect_test.sh MOCAP SCRATCH_DIR
set -u
mocap=$1 dir=$2
rm -rf "$dir"
mkdir -p "$dir"
cat >"$dir/scenario.json" <<'JSON'
{"format": "mocap-scenario/1", "name": "detect-test", "seed": 5, "frame_rate_hz": 100,
 "rig": {"num_cameras": 4},
 "observation": {"noise_px": 0.2, "ghost_rate": 0.5, "merging": true},
 "wand": {"enabled": false}, "lframe": {"enabled": false},
 "images": {"enabled": true, "max_frames": 3},
 "takes": [{"name": "still", "motion": {"type": "static", "duration_s": 0.03}}]}
JSON
"$mocap" simulate --scenario "$dir/scenario.json" --out "$dir/capture" >/dev/null || { echo "simulate failed"; exit 1; }
take=$dir/capture/takes/still
status=0
if ! out=$("$mocap" detect --images "$take/images" --rig "$dir/capture/truth/rig.json" --out "$dir/detected" 2>&1); then
  echo "FAIL: detect: $out"; exit 1
fi
echo "$out"
"$mocap" info "$dir/detected" >/dev/null || { echo "FAIL: detected take unreadable"; status=1; }
# Match each unflagged detection (weight 1) to the nearest truth blob of its frame and camera within 1.5 px.
stats=$(awk -F, '
  FNR == 1 { file++; next }
  file == 1 { n++; tf[n] = $1; tc[n] = $2; tx[n] = $3; ty[n] = $4; next }
  file == 2 { kind[FNR - 1] = $5; next }
  file == 3 {
    detected++
    best = 1e9; bi = 0
    for (i = 1; i <= n; i++) if (tf[i] == $1 && tc[i] == $2) {
      d = ($3 - tx[i]) ^ 2 + ($4 - ty[i]) ^ 2; if (d < best) { best = d; bi = i }
    }
    if (bi && best < 2.25) { found[bi] = 1; if ($6 == 1 && kind[bi] == "marker") { sum += best; m++ } }
  }
  END {
    for (i = 1; i <= n; i++) if (tf[i] <= 2 && kind[i] == "marker") { markers++; hit += (i in found) }
    printf "%d %d %.5f %d %d\n", detected, m, sqrt(sum / m), markers, hit
  }' "$take/obs.csv" "$take/truth/blobs.csv" "$dir/detected/obs.csv")
read -r detected matched rms markers hit <<<"$stats"
echo "detected $detected, isolated marker matches $matched, centroid RMS $rms px, marker blobs found $hit of $markers"
awk -v r="$rms" 'BEGIN { exit !(r <= 0.05) }' || { echo "FAIL: centroid RMS $rms px"; status=1; }
awk -v h="$hit" -v m="$markers" 'BEGIN { exit !(m > 0 && h >= 0.97 * m) }' || { echo "FAIL: found $hit of $markers"; status=1; }
grep -q '"command": "detect"' "$dir/detected/report.json" || { echo "FAIL: no report.json"; status=1; }
"$mocap" detect --images "$dir/no-such" --rig "$dir/capture/truth/rig.json" --frame-rate 100 --out "$dir/x" >/dev/null 2>&1
[[ $? == 1 ]] || { echo "FAIL: a missing folder is not a runtime error"; status=1; }
"$mocap" detect --images "$take/images" --rig "$dir/capture/truth/rig.json" --mask nocamera --out "$dir/x" >/dev/null 2>&1
[[ $? == 2 ]] || { echo "FAIL: a bad --mask is not a usage error"; status=1; }
exit $status
