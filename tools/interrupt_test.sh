#!/usr/bin/env bash
# interrupt_test.sh MOCAP DIR: outputs survive SIGKILL and SIGINT, and a killed pipeline resumes.
#  1. SIGKILL at random points of `mocap simulate` (a small session, about 55 files) while it writes its
#     outputs (from its first file on), until 50 kills have stopped it part-way: every output file present is
#     complete, i.e. byte for byte the file of an uninterrupted run (the simulator is deterministic), and
#     only the temporary file being written (PATH.tmp-<pid>) may be left behind.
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

# The reference run, and the time it spends writing: from its first output file to its end (the shorter of
# two runs, the first of which may load the binary and its libraries from disk).
first_file_ms() {  # first_file_ms PID DIR: ms until DIR holds a file (or PID has ended), polled every 10 ms.
  local start=$(date +%s%N)
  while kill -0 "$1" 2>/dev/null && [[ -z $(find "$2" -type f -print -quit 2>/dev/null) ]]; do sleep 0.01; done
  echo $((($(date +%s%N) - start) / 1000000))
}
duration_ms=0 writing_ms=0
for run in 1 2; do
  rm -rf ref
  start=$(date +%s%N)
  "$mocap" simulate --scenario scenario.json --out ref >/dev/null 2>&1 &
  pid=$!
  first_ms=$(first_file_ms $pid ref)
  wait $pid || { echo "FAIL: simulate"; exit 1; }
  ms=$((($(date +%s%N) - start) / 1000000))
  ((run == 1 || ms - first_ms < writing_ms)) && writing_ms=$((ms - first_ms)) && duration_ms=$ms
done
((writing_ms > 0)) || writing_ms=1
echo "simulate takes $duration_ms ms, writing for the last $writing_ms ms"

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
# random_delay MS: a random delay within MS milliseconds, in seconds.
random_delay() { printf '0.%03d' $((RANDOM % 1000)) | awk -v d="$1" '{printf "%.3f", $1 * d / 1000}'; }

# 1. SIGKILL, each after the run's first output file, until 50 kills have landed while the outputs were
# written (a kill after the end of a run that wrote faster than the reference does not count), in at most
# 150 runs.
kills=0 partial_runs=0 runs=0
while ((partial_runs < 50 && runs < 150)); do
  runs=$((runs + 1))
  rm -rf kill
  "$mocap" simulate --scenario scenario.json --out kill >/dev/null 2>&1 &
  pid=$!
  first_file_ms $pid kill >/dev/null
  sleep "$(random_delay "$writing_ms")"
  kill -KILL "$pid" 2>/dev/null && kills=$((kills + 1))
  wait "$pid" 2>/dev/null
  [[ -d kill ]] && [[ $(find kill -type f ! -name '*.tmp-*' | wc -l) -lt $(find ref -type f | wc -l) ]] &&
    partial_runs=$((partial_runs + 1))
  bad=$(check_complete kill) || fail "SIGKILL run $runs: $bad is not complete"
  leftovers=$(find kill -name '*.tmp-*' 2>/dev/null | wc -l)
  ((leftovers <= 1)) || fail "SIGKILL run $runs: $leftovers temporary files (at most the one being written)"
done
echo "SIGKILL: $kills of $runs runs killed, $partial_runs stopped part-way; every file present complete"
((partial_runs >= 50)) || fail "only $partial_runs of $runs SIGKILLs landed while the outputs were written"

# 2. SIGINT.
for i in $(seq 1 10); do
  rm -rf int
  "$mocap" simulate --scenario scenario.json --out int >int.log 2>&1 &
  pid=$!
  sleep "$(random_delay "$duration_ms")"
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
