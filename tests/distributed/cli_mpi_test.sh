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
# move under mpirun as a solver drives it. (1) The mesh velocity, the motion back and forth, every
# second cycle reported: the report's cycles 1, 2, 4; the inclusion's vertices all at the body's
# velocity to the Jacobi solve's tolerance (-0.1 per cycle over a time step of 0.5: a material quantity on every rank, its rule kept
# through the migrations); the serial command's count within 3%, the inclusion back where it began.
# (2) A displacement field made with meshio: the inclusion where the serial command puts it.
if /usr/bin/python3 -c "import meshio" 2> /dev/null; then
  cat > "$T/inclusion.py" <<'PY'
import meshio, numpy as np
def inclusion(name):  # the mesh, the vertices of region 11 and its centroid
    m = meshio.read(name)
    k = [i for i, c in enumerate(m.cells) if c.type == "triangle"][0]
    tri, region = m.cells[k].data, np.asarray(m.cell_data["tag"][k]).ravel()
    p = m.points[:, :2]
    a = 0.5 * np.abs(np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]]))
    inner = region == 11
    return m, np.unique(tri[inner]), (p[tri[inner]].mean(axis=1) * a[inner, None]).sum(0) / a[inner].sum()
PY
  for np in 1 2; do
    if [ $np = 1 ]; then launch=("$E"); else launch=(run -np 2 "$E"); fi
    "${launch[@]}" move "$DATA/core2d/inclusion.msh" "$T/v$np.vtu" --tag 5 --translate 0.2,0 --cycles 4 --back-and-forth 2 --size 0.03 \
      --mesh-velocity v --time-step 0.5 --report-every 2 --report "$T/v$np.json" --quiet
  done
  /usr/bin/python3 - "$T" <<'PY'
import json, sys, numpy as np
t = sys.argv[1]
sys.path.insert(0, t)
from inclusion import inclusion
serial, parallel = json.load(open(t + "/v1.json")), json.load(open(t + "/v2.json"))
assert parallel["partitions"] == 2 and [c["cycle"] for c in parallel["cycles"]] == [1, 2, 4], parallel["cycles"]
assert abs(parallel["final"]["elements"] / serial["final"]["elements"] - 1) <= 0.03
assert parallel["final"]["valid"] and parallel["final"]["min_angle_deg"] >= 30 - 1e-9
m, inner, centre = inclusion(t + "/v2.vtu")
v = m.point_data["v"]
assert np.abs(v[inner, 0] + 0.2).max() < 1e-6 and np.abs(v[inner, 1]).max() < 1e-6, np.abs(v[inner, 0] + 0.2).max()
assert np.abs(centre - inclusion(t + "/v1.vtu")[2]).max() < 1e-3, centre
PY
  "$E" refine "$DATA/core2d/inclusion.msh" "$T/inc.vtu" --size 0.05 --quiet
  /usr/bin/python3 - "$T/inc.vtu" "$T/incd.vtu" <<'PY'
import sys, meshio, numpy as np
m = meshio.read(sys.argv[1])
x, y = m.points[:, 0], m.points[:, 1]
m.point_data["d"] = np.stack([0.25 + 0.1 * (y - 0.5), 0.05 * np.sin(3 * x)], axis=1)
m.write(sys.argv[2])
PY
  "$E" move "$T/incd.vtu" "$T/d1.vtu" --tag 5 --displacement d --cycles 3 --size 0.05 --quiet
  run -np 2 "$E" move "$T/incd.vtu" "$T/d2.vtu" --tag 5 --displacement d --cycles 3 --size 0.05 --report "$T/d2.json" --quiet
  /usr/bin/python3 - "$T" <<'PY'
import json, sys, numpy as np
t = sys.argv[1]
sys.path.insert(0, t)
from inclusion import inclusion
r = json.load(open(t + "/d2.json"))
assert r["partitions"] == 2 and len(r["cycles"]) == 3 and r["final"]["valid"] and r["final"]["min_angle_deg"] >= 30 - 1e-9
c1, c2 = inclusion(t + "/d1.vtu")[2], inclusion(t + "/d2.vtu")[2]
assert abs(c1[0] - 0.95) < 0.01 and np.abs(c1 - c2).max() < 1e-3, (c1, c2)
PY
  # (3) The same in 3D: the two volumes' inclusion moved back and forth with its mesh velocity on 2
  # ranks: the serial count within 3%, 10 degrees, every vertex of the inclusion at the body's
  # velocity (-0.1 per cycle, a time step of 1).
  "$E" move "$DATA/core3d/two_volumes.msh" "$T/t1.vtu" --tag 5 --translate 0.2,0,0 --cycles 4 --back-and-forth 2 --size 0.15 --mesh-velocity v \
    --report "$T/t1.json" --quiet
  run -np 2 "$E" move "$DATA/core3d/two_volumes.msh" "$T/t2.vtu" --tag 5 --translate 0.2,0,0 --cycles 4 --back-and-forth 2 --size 0.15 \
    --mesh-velocity v --report "$T/t2.json" --quiet --experimental-distributed-3d
  /usr/bin/python3 - "$T" <<'PY'
import json, sys, meshio, numpy as np
t = sys.argv[1]
s, r = json.load(open(t + "/t1.json")), json.load(open(t + "/t2.json"))
assert r["partitions"] == 2 and len(r["cycles"]) == 4 and r["final"]["valid"] and r["final"]["min_dihedral_deg"] >= 10
assert abs(r["final"]["elements"] / s["final"]["elements"] - 1) <= 0.03, (r["final"]["elements"], s["final"]["elements"])
m = meshio.read(t + "/t2.vtu")
k = [i for i, c in enumerate(m.cells) if c.type == "tetra"][0]
inner = np.unique(m.cells[k].data[np.asarray(m.cell_data["tag"][k]).ravel() == 11])
v = m.point_data["v"]
assert len(inner) > 20 and np.abs(v[inner, 0] + 0.1).max() < 1e-9 and np.abs(v[inner, 1:]).max() < 1e-9
PY
fi
# --keep-surfaces under mpirun: the inclusion's interface keeps its 21 edges (2D, on 2 and 4 ranks) or
# its 154 triangles (3D, 2 ranks) and the inclusion its area or volume to rounding, as serially;
# the rest adapts (the count within 3% of the serial run's). Without it the later rounds split the
# interface where a round kept it outside its band (2D, 3 cycles: 38 and 42 edges).
"$E" move "$DATA/core2d/inclusion.msh" "$T/k1.msh" --tag 5 --translate 0.3,0 --cycles 3 --size 0.03 --keep-surfaces --report "$T/k1.json" --quiet
for np in 2 4; do
  run -np $np "$E" move "$DATA/core2d/inclusion.msh" "$T/k$np.msh" --tag 5 --translate 0.3,0 --cycles 3 --size 0.03 --keep-surfaces --report "$T/k$np.json" --quiet
done
run -np 2 "$E" move "$DATA/core3d/two_volumes.msh" "$T/kt2.msh" --tag 5 --translate 0.2,0,0 --cycles 3 --keep-surfaces --report "$T/kt2.json" \
  --quiet --experimental-distributed-3d 2> /dev/null
python3 - "$T" <<'PY'
import json, sys
t = sys.argv[1]
s = json.load(open(t + "/k1.json"))
for name, tags, region, measure in (("k2", 21, "11", 0.1237971732525799), ("k4", 21, "11", 0.1237971732525799),
                                    ("kt2", 154, "11", 0.06076295002662215)):
    r = json.load(open(t + "/" + name + ".json"))
    f = r["final"]
    assert r["partitions"] == int(name[-1]) and f["valid"], name
    assert f["interface_tags"]["5"] == tags, (name, f["interface_tags"])
    assert abs(f["region_measures"][region] - measure) < 1e-12, (name, f["region_measures"])
    if name != "kt2":
        assert abs(f["elements"] / s["final"]["elements"] - 1) <= 0.03, (name, f["elements"], s["final"]["elements"])
        assert f["min_angle_deg"] >= 15, (name, f["min_angle_deg"])  # (serially 21.6: no 30-degree bound beside a kept surface)
    else:
        assert f["min_dihedral_deg"] >= 10, f["min_dihedral_deg"]
PY
# --move-only under mpirun: the movement stages alone, the mesh the input's with its vertices and
# elements in their order, the points within 1e-10 of the serial command's (Jacobi in 2D on 2 and 4
# ranks, Laplace on 2; elasticity in 3D on 3), the report's figures the serial ones. A move that
# cannot be made: exit 3 and no file, as serially.
"$E" move "$DATA/core2d/inclusion.msh" "$T/o1.msh" --tag 5 --translate 0.05,0 --cycles 2 --move-only --report "$T/o1.json" --quiet
"$E" move "$DATA/core2d/inclusion.msh" "$T/ol1.msh" --tag 5 --translate 0.05,0 --cycles 2 --move-only --scheme laplace --quiet
"$E" move "$DATA/core3d/two_volumes.msh" "$T/oe1.msh" --tag 5 --translate 0.05,0,0 --cycles 2 --move-only --scheme elastic --quiet
for np in 2 4; do
  run -np $np "$E" move "$DATA/core2d/inclusion.msh" "$T/o$np.msh" --tag 5 --translate 0.05,0 --cycles 2 --move-only --report "$T/o$np.json" --quiet
done
run -np 2 "$E" move "$DATA/core2d/inclusion.msh" "$T/ol2.msh" --tag 5 --translate 0.05,0 --cycles 2 --move-only --scheme laplace --quiet
run -np 3 "$E" move "$DATA/core3d/two_volumes.msh" "$T/oe3.msh" --tag 5 --translate 0.05,0,0 --cycles 2 --move-only --scheme elastic --quiet \
  --experimental-distributed-3d 2> /dev/null
/usr/bin/python3 - "$T" <<'PY'
import json, sys, meshio, numpy as np
t = sys.argv[1]
def cells(m, kind):
    return np.vstack([c.data for c in m.cells if c.type == kind])
for serial, parallel, kind in (("o1", "o2", "triangle"), ("o1", "o4", "triangle"), ("ol1", "ol2", "triangle"), ("oe1", "oe3", "tetra")):
    a, b = meshio.read(t + "/" + serial + ".msh"), meshio.read(t + "/" + parallel + ".msh")
    assert np.array_equal(cells(a, kind), cells(b, kind)), parallel
    assert np.abs(a.points - b.points).max() < 1e-10, (parallel, np.abs(a.points - b.points).max())
s = json.load(open(t + "/o1.json"))
for n in (2, 4):
    r = json.load(open(t + "/o%d.json" % n))
    assert r["partitions"] == n and len(r["partition_elements"]) == n and sum(r["partition_elements"]) == r["final"]["elements"]
    assert r["ok"] and len(r["cycles"]) == 2
    for p, q in zip(r["cycles"], s["cycles"]):
        assert p["counts"] == q["counts"] and abs(p["sigma_min"] - q["sigma_min"]) < 1e-9 and p["reached"] == q["reached"], (p, q)
        assert abs(p["min_angle_deg"] - q["min_angle_deg"]) < 1e-9, (p, q)
PY
expect_failure 3 "movement stage failed" "$T/never5.msh" move "$DATA/core2d/inclusion.msh" "$T/never5.msh" --tag 5 --translate 2,0 --move-only
expect_failure 2 "multigrid solver is serial" "$T/never6.msh" move "$DATA/core2d/inclusion.msh" "$T/never6.msh" --tag 5 --translate 0.3,0 \
  --jacobi-solver multigrid --out "$T/frames"
[ ! -e "$T/frames" ]
echo ok
