#!/usr/bin/env bash
# `mpirun -np 2 evomesh refine` as a user runs it: the gathered mesh and the report's "partitions"
# and "partition_elements"; the serial command's report says 1; a failure on rank 0 (a missing file,
# a refused option) ends every rank with rank 0's status and leaves no file; a tetrahedral mesh on 3
# ranks; adapt on 2 ranks.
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
# A request refused on rank 0 before any distributed work (Voronoi points in 3D): exit 2, no file.
expect_failure 2 "planar only" "$T/never3.msh" refine "$DATA/core3d/two_halves.msh" "$T/never3.msh" --size 0.3 --method voronoi

# A tetrahedral mesh of two volumes: refused without --experimental-distributed-3d (exit 2, no file);
# with it, on 3 ranks: valid, both regions, the report.
expect_failure 2 "experimental" "$T/never3.msh" refine "$DATA/core3d/two_volumes.msh" "$T/never3.msh" --size 0.15
run -np 3 "$E" refine "$DATA/core3d/two_volumes.msh" "$T/out3.msh" --size 0.15 --report "$T/r3.json" --quiet --experimental-distributed-3d
python3 - "$T/r3.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["partitions"] == 3 and len(r["partition_elements"]) == 3
assert r["final"]["valid"] and r["final"]["min_dihedral_deg"] >= 9, r["final"]["min_dihedral_deg"]
assert sorted(r["final"]["regions"]) == ["10", "11"], r["final"]["regions"]
PY
# adapt under mpirun: an error field made with meshio (Debian's, /usr/bin/python3), eqs 1-4 across the
# ranks, the serial pass's count within 3%, 30 degrees, E carried, nothing of the base rho left.
if /usr/bin/python3 -c "import meshio" 2> /dev/null; then
  "$E" refine "$DATA/core2d/two_regions.msh" "$T/base.vtu" --size 0.05 --quiet
  /usr/bin/python3 - "$T/base.vtu" "$T/withE.vtu" <<'PY'
import sys, meshio, numpy as np
m = meshio.read(sys.argv[1])
x, y = m.points[:, 0], m.points[:, 1]
m.point_data["E"] = np.exp(-((x - 1.3) ** 2 + (y - 0.5) ** 2) / 0.05)
m.write(sys.argv[2])
PY
  "$E" adapt "$T/withE.vtu" "$T/as.vtu" --error E --report "$T/as.json" --quiet
  run -np 2 "$E" adapt "$T/withE.vtu" "$T/am.vtu" --error E --report "$T/am.json" --quiet
  python3 - "$T/as.json" "$T/am.json" <<'PY'
import json, sys
s, m = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert m["partitions"] == 2 and len(m["partition_elements"]) == 2
assert abs(m["final"]["elements"] / s["final"]["elements"] - 1) <= 0.03, (m["final"]["elements"], s["final"]["elements"])
assert m["final"]["valid"] and m["final"]["min_angle_deg"] >= 30 - 1e-9
assert [f["name"] for f in m["final"]["fields"]] == ["E"], m["final"]["fields"]
PY
fi

# move under mpirun: an inclusion moved 3 cycles with the Jacobi scheme across 2 ranks: the report's
# cycles, the serial command's count within 3%, 30 degrees; what a distributed move does not do yet
# is refused (exit 2, no file).
run -np 2 "$E" move "$DATA/core2d/inclusion.msh" "$T/moved.msh" --tag 5 --translate 0.3,0 --cycles 3 --size 0.03 --report "$T/m.json" --quiet
"$E" move "$DATA/core2d/inclusion.msh" "$T/moved_serial.msh" --tag 5 --translate 0.3,0 --cycles 3 --size 0.03 --report "$T/ms.json" --quiet
python3 - "$T/m.json" "$T/ms.json" <<'PY'
import json, sys
r, s = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert r["partitions"] == 2 and len(r["partition_elements"]) == 2, r["partition_elements"]
assert [c["cycle"] for c in r["cycles"]] == [1, 2, 3] and not any(c["move_failed"] for c in r["cycles"])
assert r["cycles"][-1]["elements"] == r["final"]["elements"]
assert r["final"]["valid"] and r["final"]["min_angle_deg"] >= 30 - 1e-9, r["final"]["min_angle_deg"]
assert abs(r["final"]["elements"] / s["final"]["elements"] - 1) <= 0.03, (r["final"]["elements"], s["final"]["elements"])
assert sorted(r["final"]["regions"]) == ["10", "11"], r["final"]["regions"]
PY
"$E" info "$T/moved.msh" > /dev/null
# Laplace and elasticity across the ranks (CG over MPI): valid, 30 degrees, both regions.
for scheme in laplace elastic; do
  run -np 2 "$E" move "$DATA/core2d/inclusion.msh" "$T/moved_$scheme.msh" --tag 5 --translate 0.3,0 --cycles 3 --size 0.03 --scheme $scheme --report "$T/m_$scheme.json" --quiet
  python3 - "$T/m_$scheme.json" $scheme <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["scheme"] == sys.argv[2] and r["partitions"] == 2 and len(r["cycles"]) == 3
assert not any(c["move_failed"] for c in r["cycles"])
assert r["final"]["valid"] and r["final"]["min_angle_deg"] >= 30 - 1e-9, r["final"]["min_angle_deg"]
assert sorted(r["final"]["regions"]) == ["10", "11"], r["final"]["regions"]
PY
done
expect_failure 2 "not available under mpirun" "$T/never5.msh" move "$DATA/core2d/inclusion.msh" "$T/never5.msh" --tag 5 --translate 0.3,0 --out "$T/frames"
[ ! -e "$T/frames" ]
echo ok
