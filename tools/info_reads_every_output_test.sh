#!/usr/bin/env bash
# Every file a simulated capture writes (but images) is readable by the project's own readers: `mocap info` on each
# file and each take folder exits 0. Usage: info_reads_every_output_test.sh MOCAP SCRATCH_DIR
set -u
mocap=$1 dir=$2
rm -rf "$dir"
"$mocap" simulate --scenario warped-walk --cameras 4 --out "$dir" >/dev/null || { echo "simulate failed"; exit 1; }
status=0 count=0
while IFS= read -r -d '' f; do
  count=$((count + 1))
  if ! out=$("$mocap" info "$f" 2>&1); then echo "FAIL: mocap info $f: $out"; status=1; fi
done < <(find "$dir" \( -type f ! -name '*.png' -print0 \) -o \( -type d -exec test -e '{}/take.json' \; -print0 \))
echo "mocap info read $count outputs"
((count > 20)) || { echo "too few outputs ($count)"; status=1; }
exit $status
