#!/usr/bin/env bash
# allpairs_mpi_test.sh MOCAP DATA DIR: `mocap allpairs` on a motion database (DATA/motion/hdm05-cut-11, every
# 4th frame: 30 Hz) in one process and under `mpirun -np 2`, and the two distances.bin byte for byte equal
# (each pair's distance is computed by the same code on the same frames, whichever process takes it, and the
# gather adds only zeros to it). Also checks the report's split: both processes have work, and their cells sum
# to the total. Skips (77) loudly without mpirun or the data.
set -u
mocap=$1 data=$2 dir=$3
fail() { echo "FAIL: $*"; exit 1; }
db=$data/motion/hdm05-cut-11
command -v mpirun >/dev/null || { echo "SKIP: no mpirun (./run.sh deps installs openmpi-bin): MPI NOT tested"; exit 77; }
[[ -d $db ]] || { echo "SKIP: no $db: allpairs NOT tested"; exit 77; }
rm -rf "$dir" && mkdir -p "$dir"
# OpenMPI refuses root unless told; shared memory and loopback TCP only, on this machine.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader,tcp OMPI_MCA_btl_tcp_if_include=lo
"$mocap" allpairs "$db" --subsample 4 --out "$dir/one" >"$dir/one.log" 2>&1 || { cat "$dir/one.log"; fail "one process"; }
mpirun -np 2 "$mocap" allpairs "$db" --subsample 4 --out "$dir/two" >"$dir/two.log" 2>&1 ||
  { cat "$dir/two.log"; fail "mpirun -np 2"; }
cat "$dir/one.log" "$dir/two.log"
cmp "$dir/one/distances.bin" "$dir/two/distances.bin" || fail "the matrices differ"
cmp "$dir/one/clips.csv" "$dir/two/clips.csv" || fail "the clip lists differ"
grep -q '"process_group": "MPI' "$dir/two/report.json" || fail "the mpirun run did not use MPI"
node -e '
  const r = JSON.parse(require("fs").readFileSync(process.argv[1]));
  const cells = r.processes.map(p => p.cells);
  if (r.processes.length !== 2 || cells.some(c => c <= 0)) { console.log("FAIL: split " + cells); process.exit(1); }
  if (cells[0] + cells[1] !== r.cells) { console.log("FAIL: cells " + cells + " vs " + r.cells); process.exit(1); }
  if (r.clips !== 188) { console.log("FAIL: " + r.clips + " clips"); process.exit(1); }
  console.log("split " + cells.map(c => (c / r.cells * 100).toFixed(2) + "%").join(" / ") +
              ", compute " + r.processes.map(p => p.compute_s.toFixed(2) + " s").join(" / "));
' "$dir/two/report.json" || fail "report"
echo "ok: 188 clips, the single-process and mpirun -np 2 matrices are equal"
