#!/usr/bin/env bash
# `mpirun -np 2 evomesh refine` as a user runs it: the gathered mesh and the report's "partitions"
# and "partition_elements"; the serial command's report says 1; a failure on rank 0 (a missing file,
# a 3D mesh) ends every rank with rank 0's status and leaves no file.
# usage: cli_mpi_test.sh EVOMESH MPIRUN DATA_DIR
set -euo pipefail
E=$1 MPIRUN=$2 DATA=$3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
run() { "$MPIRUN" --allow-run-as-root --oversubscribe "$@"; }

run -np 2 "$E" refine "$DATA/core2d/two_regions.msh" "$T/out.msh" --size 0.03 --report "$T/r.json" --quiet
"$E" refine "$DATA/core2d/two_regions.msh" "$T/serial.msh" --size 0.03 --report "$T/s.json" --quiet
python3 - "$T/r.json" "$T/s.json" <<'PY'
import json, sys
r, s = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert r["partitions"] == 2, r["partitions"]
assert len(r["partition_elements"]) == 2 and sum(r["partition_elements"]) == r["final"]["elements"], r["partition_elements"]
mean = r["final"]["elements"] / 2
assert all(0.5 * mean <= n <= 1.5 * mean for n in r["partition_elements"])
assert r["final"]["valid"] and r["final"]["min_angle_deg"] >= 30 - 1e-9, r["final"]["min_angle_deg"]
assert abs(r["final"]["elements"] / s["final"]["elements"] - 1) <= 0.03, (r["final"]["elements"], s["final"]["elements"])
assert len(r["distributed"]["rounds"]) >= 2
assert s["partitions"] == 1 and s["partition_elements"] == [s["final"]["elements"]]
PY
"$E" info "$T/out.msh" > /dev/null

# expect_failure STATUS PATTERN OUT ARGS...: mpirun -np 2 evomesh ARGS exits STATUS, says PATTERN, writes no OUT.
expect_failure() {
  local want=$1 pattern=$2 out=$3 status
  shift 3
  set +e
  run -np 2 "$E" "$@" > "$T/log" 2>&1
  status=$?
  set -e
  [ "$status" -eq "$want" ] || { cat "$T/log"; echo "expected exit $want, got $status"; exit 1; }
  grep -q "$pattern" "$T/log"
  [ ! -e "$out" ]
}
# A missing input: rank 0's exit status 1, the workers released, no file.
expect_failure 1 "missing.msh" "$T/never.msh" refine "$T/missing.msh" "$T/never.msh" --size 0.03
# A tetrahedral mesh is not distributed yet: exit 2 with the reason, no file.
expect_failure 2 "not implemented yet" "$T/never3.msh" refine "$DATA/core3d/two_halves.msh" "$T/never3.msh" --size 0.3
echo ok
