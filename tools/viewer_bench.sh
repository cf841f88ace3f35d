#!/usr/bin/env bash
# viewer_bench.sh MOCAP DIR: the viewer on a 72,000-frame, 40-marker take (10 minutes at 120 Hz, the issue's
# long take): the small session's walk_b markers (TRC, from the pipeline) repeated end to end, served by
# `mocap view`, played in headless Chromium (tools/viewer_bench.mjs). Prints the server's load time, the time
# to the first frame drawn and the frames drawn per second while playing. A benchmark: it asserts nothing
# about time.
set -eu
mocap=$1 dir=$2
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
if [[ ! -s $dir/out/takes/walk_b/reconstruct/markers.trc ]]; then
  grep -v '"name": "rom"' "$here/small_session_scenario.json" >"$dir/scenario.json"
  "$mocap" simulate --scenario "$dir/scenario.json" --out "$dir/session" >/dev/null
  "$mocap" pipeline --session "$dir/session" --out "$dir/out" >"$dir/pipeline.log" 2>&1
fi
# 72,000 frames: the take's rows again and again, renumbered (Frame# and Time).
awk -v n=72000 -F'\t' -v OFS='\t' '
  NR <= 5 { header[NR] = $0; next }
  NF > 2 { rows[++count] = $0 }
  END {
    split(header[3], h, "\t"); h[3] = n; h[8] = n  # NumFrames, OrigNumFrames
    header[3] = h[1]; for (k = 2; k <= 8; ++k) header[3] = header[3] "\t" h[k]
    for (i = 1; i <= 5; ++i) print header[i]
    for (f = 0; f < n; ++f) { split(rows[f % count + 1], v, "\t"); v[1] = f + 1; v[2] = f / 120
      line = v[1]; for (k = 2; k <= length(v); ++k) line = line "\t" v[k]; print line }
  }' "$dir/out/takes/walk_b/reconstruct/markers.trc" >"$dir/long.trc"
start=$(date +%s.%N)
"$mocap" view "$dir/long.trc" --port 0 >"$dir/view.log" 2>&1 &
server=$!
trap 'kill $server 2>/dev/null' EXIT
until grep -q 'http://127' "$dir/view.log"; do
  kill -0 $server 2>/dev/null || { cat "$dir/view.log"; exit 1; }
  sleep 0.1
done
echo "server: $(wc -c <"$dir/long.trc") bytes of TRC loaded in $(echo "$(date +%s.%N) - $start" | bc) s"
address=$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$dir/view.log")
node "$here/viewer_bench.mjs" "$address"
