#!/usr/bin/env bash
# report_test.sh MOCAP DIR: mocap pipeline --session on a small simulated session (as pipeline_test.sh) writes
# OUT/report.html and report.md; the page opens in headless Chromium (Debian's chromium, installed by
# ./run.sh deps), whose DOM after load has the page's own check in <pre id="report-status">: every figure
# decoded (naturalWidth > 0) and no window or console errors. A screenshot of the page is kept as the test's
# artefact: DIR/report.png (build/release/test-scratch/report/report.png from ctest). Without chromium the test
# fails: it is a dependency, not an option.
set -u
mocap=$1 dir=$2
fail() { echo "FAIL: $*"; exit 1; }
chromium=$(command -v chromium || command -v chromium-browser) ||
  fail "chromium is not installed (./run.sh deps installs Debian's chromium)"
rm -rf "$dir"
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
cp "$(dirname "$0")/small_session_scenario.json" "$dir/scenario.json"
"$mocap" simulate --scenario "$dir/scenario.json" --out "$dir/session" >/dev/null || fail "simulate"
"$mocap" pipeline --session "$dir/session" --out "$dir/out" >"$dir/pipeline.log" 2>&1 ||
  fail "pipeline: $(tail -20 "$dir/pipeline.log")"
page=$dir/out/report.html
[[ -s $page && -s $dir/out/report.md ]] || fail "no report.html or report.md"
grep -qE '^report +0 ' "$dir/pipeline.log" || fail "the report stage is not in the pipeline's table"
# Calibration (2), coverage (4 takes), joint angles (3 takes), cost matrices (2), self-similarity (2).
figures=$(grep -o '<img ' "$page" | wc -l)
((figures >= 13)) || fail "only $figures figures in the page"
[[ $(grep -c '](report/' "$dir/out/report.md") == "$figures" ]] || fail "report.md links another number of figures"
grep -q 'src="report/\|src="http\|src="file:' "$page" && fail "the page loads a file beside it or from the network"
# The viewer's page of the results, linked per take (4) and per comparison (2); the links open it on them
# (tools/viewer_browser_test.mjs checks #take= and #compare=).
[[ -s $dir/out/viewer.html ]] || fail "the pipeline wrote no viewer.html"
links=$(grep -o 'href="viewer.html#\(take\|compare\)=[^"]*"' "$page" | sort -u | wc -l)
((links == 6)) || fail "$links links into viewer.html, expected 4 takes and 2 comparisons"
grep -q 'href="viewer.html#compare=walk_a__walk_b_points"' "$page" || fail "no link to the points comparison"
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --hide-scrollbars)
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
dom=$(timeout 60 "$chromium" "${flags[@]}" --user-data-dir="$profile" --dump-dom "file://$page" 2>"$dir/chromium.log") ||
  fail "chromium --dump-dom: $(tail -5 "$dir/chromium.log")"
status=$(grep -o '<pre id="report-status"[^>]*>[^<]*</pre>' <<<"$dom")
echo "report-status: $status"
[[ $status == *">ok: all $figures figures rendered, no errors<"* ]] || fail "the page says: $status"
timeout 60 "$chromium" "${flags[@]}" --user-data-dir="$profile" --window-size=1280,4000 \
  --screenshot="$dir/report.png" "file://$page" 2>>"$dir/chromium.log" >/dev/null ||
  fail "chromium --screenshot: $(tail -5 "$dir/chromium.log")"
[[ -s $dir/report.png ]] || fail "no screenshot"
echo "screenshot: $dir/report.png"
exit 0
