#!/usr/bin/env bash
# interrupt_test.sh MOCAP DIR: outputs survive SIGKILL and SIGINT, and a killed pipeline resumes.
#  1. SIGKILL, 50 times at random points of `mocap simulate` (a small session, about 55 files): every output
#     file present is complete, i.e. byte for byte the file of an uninterrupted run (the simulator is
#     deterministic), and only the temporary file being written (PATH.tmp-<pid>) may be left behind.
#  2. SIGINT, 10 times at random points: exit 130 (or 0 when it finished first), no temporary file left, every
#     output complete.
#  3. The pipeline on that session: SIGINT to the pipeline alone reaches its running stages (no stage process
#     is left, no temporary file), exit 130; SIGKILL of the whole process group at two points, each followed
#     by `--resume`, which removes the leftovers, reuses the finished stages and completes with the outputs of
#     an uninterrupted run (compared byte for byte, reports and logs aside).
set -u
mocap=$(realpath "$1") dir=$2 here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1
cp "$here/small_session_scenario.json" scenario.json
status=0
fail() { echo "FAIL: $*"; status=1; }

start=$(date +%s%N)
"$mocap" simulate --scenario scenario.json --out ref >/dev/null 2>&1 || { echo "FAIL: simulate"; exit 1; }
duration_ms=$((($(date +%s%N) - start) / 1000000))
echo "simulate takes $duration_ms ms"

# Every file under $1 but temporary ones is the same as under ref/ (report.json: but for its wall time);
# prints the first that is not.
check_complete() {
  local out=$1 f
  [[ -d $out ]] || return 0
  while IFS= read -r f; do
    [[ $f == *.tmp-* ]] && continue
    if [[ $f == report.json ]]; then
      cmp -s <(grep -v '"elapsed_s"' "$out/$f") <(grep -v '"elapsed_s"' "ref/$f") || { echo "$f"; return 1; }
      continue
    fi
    cmp -s "$out/$f" "ref/$f" || { echo "$f"; return 1; }
  done < <(cd "$out" && find . -type f | sed 's|^\./||')
  return 0
}
# A random delay within the run, in seconds.
random_delay() { printf '0.%03d' $((RANDOM % 1000)) | awk -v d="$duration_ms" '{printf "%.3f", $1 * d / 1000}'; }

# 1. SIGKILL.
kills=0 partial_runs=0
for i in $(seq 1 50); do
  rm -rf kill
  "$mocap" simulate --scenario scenario.json --out kill >/dev/null 2>&1 &
  pid=$!
  sleep "$(random_delay)"
  kill -KILL "$pid" 2>/dev/null && kills=$((kills + 1))
  wait "$pid" 2>/dev/null
  [[ -d kill ]] && [[ $(find kill -type f | wc -l) -lt $(find ref -type f | wc -l) ]] && partial_runs=$((partial_runs + 1))
  bad=$(check_complete kill) || fail "SIGKILL run $i: $bad is not complete"
  leftovers=$(find kill -name '*.tmp-*' 2>/dev/null | wc -l)
  ((leftovers <= 1)) || fail "SIGKILL run $i: $leftovers temporary files (at most the one being written)"
done
echo "SIGKILL: $kills of 50 runs killed, $partial_runs stopped part-way; every file present complete"
# On a loaded machine fewer kills land inside the run (its start-up takes longer than the run measured
# above): 9 of 50 with a test suite and a fuzzer beside it, 29 on a quiet one. Five show the kills are real.
((partial_runs >= 5)) || fail "only $partial_runs of 50 SIGKILLs landed inside the run"

# 2. SIGINT.
for i in $(seq 1 10); do
  rm -rf int
  "$mocap" simulate --scenario scenario.json --out int >int.log 2>&1 &
  pid=$!
  sleep "$(random_delay)"
  kill -INT "$pid" 2>/dev/null
  wait "$pid"
  code=$?
  [[ $code == 130 || $code == 0 ]] || fail "SIGINT run $i: exit $code, expected 130"
  [[ $code == 130 ]] && ! grep -q "interrupted" int.log && fail "SIGINT run $i: no message"
  [[ -z $(find int -name '*.tmp-*' 2>/dev/null) ]] || fail "SIGINT run $i: temporary files left"
  bad=$(check_complete int) || fail "SIGINT run $i: $bad is not complete"
done

# 3. The pipeline.
"$mocap" pipeline --session ref --out pref --threads 2 >/dev/null 2>&1 || fail "pipeline"
"$mocap" pipeline --session ref --out pint --threads 2 >pint.log 2>&1 &
pid=$!
sleep 4
kill -INT "$pid"
wait "$pid"
code=$?
[[ $code == 130 ]] || fail "pipeline SIGINT: exit $code, expected 130"
sleep 1
pgrep -f -- "--out pint/" >/dev/null && fail "pipeline SIGINT: stage processes left running"
[[ -z $(find pint -name '*.tmp-*') ]] || fail "pipeline SIGINT: temporary files left"

for delay in 3 12; do
  setsid "$mocap" pipeline --session ref --out pkill --threads 2 >/dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  kill -KILL -- "-$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
done
out=$("$mocap" pipeline --session ref --out pkill --threads 2 --resume 2>&1) || fail "resume: $out"
echo "$out" | tail -1
reused=$(echo "$out" | sed -n 's/.* \([0-9]*\) reused.*/\1/p')
[[ -n $reused && $reused -ge 1 ]] || fail "resume reused no stage: $(echo "$out" | tail -1)"
[[ -z $(find pkill -name '*.tmp-*') ]] || fail "resume left temporary files"
while IFS= read -r f; do
  case $f in */report.json | report.json | *.log | *.md | *.html) continue ;; esac
  cmp -s "pkill/$f" "pref/$f" || fail "resumed pipeline: $f differs from an uninterrupted run"
done < <(cd pref && find . -type f | sed 's|^\./||')
grep -q '"num_failures": 0' pkill/report.json || fail "resumed pipeline reports failures"
[[ $status == 0 ]] && echo "PASS"
exit $status
