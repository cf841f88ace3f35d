#!/usr/bin/env bash
# Runs every reader's libFuzzer target (tests/fuzz/) for SECONDS each, two at a time, after replaying its
# regression inputs. Usage: tools/fuzz.sh [SECONDS] [TARGET...]   (./run.sh fuzz builds the targets first)
#
# Corpora: the committed seeds (tests/fuzz/corpus/<target>/, read only), the regression inputs, and seeds
# copied at run time from the real data ($MOCAP_TEST_DATA, default ../shared/data) into a temporary folder,
# which also receives what the run discovers. Crashes go to build/fuzz/artifacts/<target>/; the script exits
# 1 after printing each reproducer's path. Environment: MOCAP_FUZZ_BUILD (default build/fuzz),
# MOCAP_FUZZ_JOBS (targets at a time, default 2), MOCAP_FUZZ_RUNS=N stops a target after N executions
# (SECONDS still bounds it; the long runs of docs/RELIABILITY.md), MOCAP_FUZZ_MAX_LEN=BYTES caps the input
# length (libFuzzer's -max_len; by default the largest seed's), MOCAP_FUZZ_KEEP=1 keeps the temporary
# corpora.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
seconds=${1:-30}
shift || true
build=${MOCAP_FUZZ_BUILD:-build/fuzz}
jobs=${MOCAP_FUZZ_JOBS:-2}
data=${MOCAP_TEST_DATA:-../shared/data}
targets=("$@")
if ((${#targets[@]} == 0)); then
  targets=(c3d bvh asf amc trc rig_json model_json scenario_json take markers_csv angles_csv qualisys toml
           openpose osim index_bin template_json png_blobs)
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/mocap-fuzz.XXXXXX")
[[ ${MOCAP_FUZZ_KEEP:-0} == 1 ]] || trap 'rm -rf "$work"' EXIT

# Real-data seeds: files of the target's format; readers of several files get them joined by a NUL byte.
join_nul() { local first=1; for f in "$@"; do ((first)) || printf '\0'; cat "$f"; first=0; done; }
seed_from_data() {
  local target=$1 out=$2 d=$data
  [[ -d $d ]] || return 0
  case $target in
    c3d) find "$d" -name '*.c3d' -exec cp -t "$out" {} + ;;
    trc) find "$d" -name '*.trc' -exec cp -t "$out" {} + ;;
    bvh) find "$d" -name '*.bvh' -exec cp -t "$out" {} + ;;
    asf) find "$d" -name '*.asf' -exec cp -t "$out" {} + ;;
    amc)
      local amc asf n=0
      [[ -f $d/motion/cmu-35-asfamc/35.asf ]] && join_nul "$d"/motion/cmu-35-asfamc/{35.asf,35_01.amc} >"$out/cmu35"
      [[ -f $d/motion/cmu-backflip-asfamc/backflip.asf ]] &&
        join_nul "$d"/motion/cmu-backflip-asfamc/{backflip.asf,backflip.amc} >"$out/backflip"
      for amc in $(find "$d/motion/hdm05-cut-11" -name '*.amc' 2>/dev/null | sort | head -n 12); do
        asf=$d/motion/hdm05-cut-11/skeletons/HDM_$(basename "$amc" | cut -d_ -f2).asf
        [[ -f $asf ]] && join_nul "$asf" "$amc" >"$out/hdm05_$((n++))"
      done ;;
    qualisys) find "$d" -name '*.qca.txt' -exec cp -t "$out" {} + ;;
    toml) find "$d" -name '*.toml' -exec cp -t "$out" {} + ;;
    osim) find "$d" -name '*.osim' -exec cp -t "$out" {} + ;;
    openpose)
      local cam
      for cam in "$d"/calib/pose2sim-demo-qualisys4cam/pose-associated/*/; do
        [[ -d $cam ]] || continue
        join_nul $(find "$cam" -name '*.json' | sort | head -n 3) >"$out/$(basename "$cam")"
      done ;;
  esac
  # The project's own data files (data/) seed the model reader.
  [[ $target == model_json ]] && cp "$root"/data/models/*.json "$out" || true
}

# One target: replay the regression inputs (each must pass), then fuzz. Prints "target rc" on exit.
run_target() {
  local target=$1 bin=$build/bin/fuzz_$1 seeds=$work/seeds/$1 grown=$work/corpus/$1 art=$build/artifacts/$1
  mkdir -p "$seeds" "$grown" "$art"
  local log=$work/$target.log regressions=tests/fuzz/regressions/$target
  seed_from_data "$target" "$seeds"
  local flags=(-rss_limit_mb=2048 -timeout=10 -artifact_prefix="$art/")
  [[ -n ${MOCAP_FUZZ_RUNS:-} ]] && flags+=(-runs="$MOCAP_FUZZ_RUNS")
  [[ -n ${MOCAP_FUZZ_MAX_LEN:-} ]] && flags+=(-max_len="$MOCAP_FUZZ_MAX_LEN")
  [[ -f tests/fuzz/dict/$target.dict ]] && flags+=(-dict=tests/fuzz/dict/$target.dict)
  if [[ -d $regressions ]] && [[ -n $(ls -A "$regressions") ]]; then
    if ! "$bin" "${flags[@]}" -runs=0 "$regressions"/* >"$log.replay" 2>&1; then
      echo "fuzz_$target: a regression input fails again:"; grep -E 'ERROR|threw|Running' "$log.replay" | tail -n 5
      return 1
    fi
  fi
  local dirs=("$grown" tests/fuzz/corpus/"$target" "$seeds")
  [[ -d $regressions ]] && dirs+=("$regressions")
  local rc=0
  "$bin" "${flags[@]}" -max_total_time="$seconds" -print_final_stats=1 "${dirs[@]}" >"$log" 2>&1 || rc=$?
  local stats
  stats=$(grep -E '^#[0-9]+.*(DONE|cov:)' "$log" | tail -n 1 || true)
  local runs
  runs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}' || true)
  printf '%-14s rc=%d executions=%s %s\n' "$target" "$rc" "${runs:-?}" "$stats"
  if ((rc != 0)); then
    grep -E 'ERROR|threw|SUMMARY' "$log" | head -n 5 || true
    find "$art" -type f -newer "$log.start" -printf '  reproducer: %p\n' 2>/dev/null || true
    return 1
  fi
}

for target in "${targets[@]}"; do
  [[ -x $build/bin/fuzz_$target ]] || { echo "fuzz.sh: no $build/bin/fuzz_$target (./run.sh fuzz builds it)" >&2; exit 2; }
done
status=0
running=0
declare -A pids
for target in "${targets[@]}"; do
  mkdir -p "$work"; touch "$work/$target.log.start"
  run_target "$target" &
  pids[$target]=$!
  running=$((running + 1))
  if ((running >= jobs)); then
    wait -n || status=1
    running=$((running - 1))
  fi
done
while ((running > 0)); do
  wait -n || status=1
  running=$((running - 1))
done
((status == 0)) && echo "fuzz: ${#targets[@]} targets, ${seconds} s each, no crash" || echo "fuzz: crashes found (see above)"
exit $status
