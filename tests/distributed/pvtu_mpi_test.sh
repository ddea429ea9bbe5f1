#!/usr/bin/env bash
# A .pvtu as a user makes and opens one: `mpirun -np P evomesh refine|move IN OUT.pvtu` writes one
# piece per rank (OUT/OUT_r.vtu, each rank its own part, with GlobalNodeId), the index names them; the
# pieces hold the report's partition_elements; merged they are the mesh the same run writes gathered
# into a .vtu (`evomesh info` prints the same); VTK's own parallel reader (the one ParaView uses)
# opens the index with every piece and the global ids; meshio reads every piece; `move --out` writes a
# .pvtu frame per cycle; a serial run writes
# one piece and reads .pvtu input; a failed run leaves neither the index nor the pieces' folder.
# usage: pvtu_mpi_test.sh EVOMESH MPIRUN DATA_DIR
set -euo pipefail
E=$1 MPIRUN=$2 DATA=$3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
run() { "$MPIRUN" --allow-run-as-root --oversubscribe "$@"; }
cd "$T"

# same_info A B: `evomesh info` of both, but for the file name on the first line, is the same.
same_info() { diff <("$E" info "$1" | tail -n +2) <("$E" info "$2" | tail -n +2); }

# check_pieces INDEX REPORT P: P pieces named by the index, their elements the report's
# partition_elements, their global ids unique per piece, a shared id at the same point in every piece,
# the distinct ids the gathered mesh's vertices.
check_pieces() {
  /usr/bin/python3 - "$@" <<'PY'
import json, os, re, sys
import meshio, numpy as np
index, report, P = sys.argv[1], json.load(open(sys.argv[2])), int(sys.argv[3])
sources = re.findall(r'<Piece Source="([^"]+)"/>', open(index).read())
stem = os.path.splitext(os.path.basename(index))[0]
assert sources == ["%s/%s_%d.vtu" % (stem, stem, k) for k in range(P)], sources
assert report["partitions"] == P
where = {}
for k, s in enumerate(sources):
    m = meshio.read(os.path.join(os.path.dirname(index), s))
    kind = "tetra" if any(c.type == "tetra" for c in m.cells) else "triangle"
    cells = sum(len(c.data) for c in m.cells if c.type == kind)
    assert cells == report["partition_elements"][k], (k, cells, report["partition_elements"])
    ids = m.point_data["GlobalNodeId"]
    assert ids.dtype == np.int64 and len(np.unique(ids)) == len(ids)
    for i, p in zip(ids, m.points):
        assert where.setdefault(int(i), tuple(p)) == tuple(p), i
assert len(where) == report["final"]["vertices"], (len(where), report["final"]["vertices"])
PY
}

# 2D on 3 ranks: two regions, the pieces against the gathered .vtu of the same command.
run -np 3 "$E" refine "$DATA/core2d/two_regions.msh" out.pvtu --size 0.03 --report r.json --quiet
run -np 3 "$E" refine "$DATA/core2d/two_regions.msh" gathered.vtu --size 0.03 --quiet
[ -f out/out_0.vtu ] && [ -f out/out_1.vtu ] && [ -f out/out_2.vtu ] && [ ! -e out/out_3.vtu ]
[ -z "$(ls -A out | grep -v '^out_[0-2]\.vtu$')" ]  # no temporaries left
same_info out.pvtu gathered.vtu
check_pieces out.pvtu r.json 3

# 3D on 2 ranks, binary pieces.
run -np 2 "$E" refine "$DATA/core3d/two_volumes.msh" vol.pvtu --size 0.15 --report r3.json --quiet --binary --experimental-distributed-3d
run -np 2 "$E" refine "$DATA/core3d/two_volumes.msh" vol.vtu --size 0.15 --quiet --experimental-distributed-3d
grep -q 'format="appended"' vol/vol_1.vtu
same_info vol.pvtu vol.vtu
check_pieces vol.pvtu r3.json 2

# The dynamic cycle on 2 ranks: the inclusion moved 2 cycles.
run -np 2 "$E" move "$DATA/core2d/inclusion.msh" moved.pvtu --tag 5 --translate 0.1,0 --cycles 2 --report rm.json --quiet
check_pieces moved.pvtu rm.json 2

# --out frames under mpirun: frame_k.pvtu per cycle (frame 0 the distributed input), one piece per
# rank, move.pvd naming them, report.json; the last frame is the mesh the run writes, its pieces the
# report's partition_elements; --frames none leaves only the report; --frames stage is refused.
run -np 2 "$E" move "$DATA/core2d/inclusion.msh" framed.vtu --tag 5 --translate 0.1,0 --cycles 2 --out frames --quiet
[ -f frames/move.pvd ] && [ -f frames/report.json ] && [ -f frames/frame_0001/frame_0001_1.vtu ] && [ ! -e frames/frame_0003.pvtu ]
[ "$(grep -c 'file="frame_000[0-2].pvtu"' frames/move.pvd)" -eq 3 ]
same_info frames/frame_0002.pvtu framed.vtu
check_pieces frames/frame_0002.pvtu frames/report.json 2
[ "$("$E" info frames/frame_0000.pvtu | grep triangles)" = "$("$E" info "$DATA/core2d/inclusion.msh" | grep triangles)" ]
run -np 2 "$E" move "$DATA/core2d/inclusion.msh" bare.vtu --tag 5 --translate 0.1,0 --cycles 2 --out bare --frames none --quiet
[ "$(ls bare)" = "report.json" ]
set +e
run -np 2 "$E" move "$DATA/core2d/inclusion.msh" staged.vtu --tag 5 --translate 0.1,0 --cycles 2 --out staged --frames stage > log 2>&1
status=$?
set -e
[ "$status" -eq 2 ] && grep -q "one per cycle" log && [ ! -e staged ] && [ ! -e staged.vtu ]

# VTK's XML parallel reader (ParaView's): every piece, the cells, the arrays, the global ids.
/usr/bin/python3 - out.pvtu vol.pvtu moved.pvtu frames/frame_0001.pvtu <<'PY'
import sys
from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader
from vtkmodules.util.numpy_support import vtk_to_numpy
import numpy as np
for name in sys.argv[1:]:
    r = vtkXMLPUnstructuredGridReader()
    r.SetFileName(name)
    r.Update()
    g = r.GetOutput()
    assert r.GetNumberOfPieces() >= 2, name
    ids = g.GetPointData().GetGlobalIds()
    assert ids is not None and ids.GetName() == "GlobalNodeId", name
    types = set(vtk_to_numpy(g.GetCellTypesArray()).tolist())
    assert types in ({5, 3}, {10, 5}), (name, types)  # elements and boundary facets
    arrays = {g.GetCellData().GetArrayName(i) for i in range(g.GetCellData().GetNumberOfArrays())}
    assert {"tag", "shape", "radius_ratio"} <= arrays, (name, arrays)
    assert g.GetPointData().GetArray("rho") is not None, name
    unique = len(np.unique(vtk_to_numpy(ids)))
    assert unique < g.GetNumberOfPoints(), name  # the vertices on the cut are in two pieces
    print(name, r.GetNumberOfPieces(), "pieces,", g.GetNumberOfCells(), "cells,", g.GetNumberOfPoints(), "points,", unique, "distinct")
PY

# Serial: one piece; a .pvtu as input (merged), through refine and convert.
"$E" refine "$DATA/core2d/two_regions.msh" one.pvtu --size 0.05 --quiet
[ -f one/one_0.vtu ] && [ ! -e one/one_1.vtu ]
"$E" refine out.pvtu again.msh --size 0.05 --quiet
"$E" convert out.pvtu merged.msh --quiet
"$E" convert gathered.vtu gathered.msh --quiet
same_info merged.msh gathered.msh
"$E" info again.msh | grep -q "valid            yes"

# Failures: nothing written. A missing input on rank 0 (exit 1); a file where the pieces' folder goes
# (exit 2, before anything runs).
set +e
run -np 2 "$E" refine missing.msh never.pvtu --size 0.03 > log 2>&1
status=$?
set -e
[ "$status" -eq 1 ] && grep -q "missing.msh" log && [ ! -e never.pvtu ] && [ ! -e never ]
touch blocked
set +e
"$E" refine "$DATA/core2d/two_regions.msh" blocked.pvtu --size 0.05 > log 2>&1
status=$?
set -e
[ "$status" -eq 2 ] && grep -q "is a file, not a folder" log && [ ! -e blocked.pvtu ]
echo "pvtu: all checks passed"
