"""The Python module over the library: arrays in and out, files, fields, the operators in memory
(the same as the command, vertex for vertex), errors as Python exceptions, meshio interop."""
import os
import re
import subprocess

import numpy as np
import pytest

import evomesh
from conftest import COMMAND, DATA


def square(n=6):
    """An n x n grid of the unit square, two triangles per cell, the boundary tagged 1..4."""
    x, y = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    points = np.column_stack([x.ravel(), y.ravel()])
    index = lambda i, j: j * (n + 1) + i
    elements = []
    for j in range(n):
        for i in range(n):
            a, b, c, d = index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)
            elements += [[a, b, c], [a, c, d]]
    facets, tags = [], []
    for i in range(n):
        facets += [[index(i, 0), index(i + 1, 0)], [index(n, i), index(n, i + 1)], [index(i + 1, n), index(i, n)], [index(0, i + 1), index(0, i)]]
        tags += [1, 2, 3, 4]
    return points, np.array(elements), np.array(facets), np.array(tags)


def test_arrays_round_trip_exactly():
    points, elements, facets, tags = square()
    regions = np.where(points[elements].mean(axis=1)[:, 0] < 0.5, 10, 11)
    mesh = evomesh.TriMesh(points, elements, facets, tags, regions)
    assert mesh.dim == 2 and len(mesh) == len(elements)
    assert np.array_equal(mesh.points, points)
    assert np.array_equal(mesh.elements, elements)
    assert np.array_equal(mesh.regions, regions)
    got = {tuple(sorted(f)): t for f, t in zip(mesh.facets.tolist(), mesh.facet_tags.tolist())}
    assert got == {tuple(sorted(f)): t for f, t in zip(facets.tolist(), tags.tolist())}
    assert mesh.check() == []
    info = mesh.info()
    assert info["elements"] == len(elements) and info["regions"] == {"10": 36, "11": 36} and info["valid"]


def test_a_mesh_without_facets_finds_its_boundary():
    points, elements, _, _ = square(3)
    with pytest.warns(UserWarning, match="tag 0"):
        mesh = evomesh.TriMesh(points, elements)
    assert len(mesh.facets) == 12 and set(mesh.facet_tags.tolist()) == {0}


def test_a_tetrahedral_mesh_from_arrays():
    points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1.0]])
    elements = np.array([[0, 1, 2, 3], [1, 2, 3, 4]])
    with pytest.warns(UserWarning):
        mesh = evomesh.TetMesh(points, elements)
    assert mesh.dim == 3 and len(mesh) == 2 and np.array_equal(mesh.points, points)
    assert mesh.check() == []
    mesh.refine(size=0.3)
    assert len(mesh) > 20 and mesh.check() == []


@pytest.mark.parametrize("change, problem", [
    (lambda p, e: (p[:, :1], e), "points must have shape (n, 2)"),
    (lambda p, e: (p, e.astype(float)), "elements must be an integer array"),
    (lambda p, e: (p, e[:, :2]), "elements must have shape (m, 3)"),
    (lambda p, e: (p, np.where(e == 5, 99, e)), "names vertex 99, which does not exist"),
    (lambda p, e: (p.__setitem__((7, 1), np.nan) or p, e), "points[7] is not finite"),
    (lambda p, e: (p, e[:, ::-1]), "clockwise"),
])
def test_bad_arrays_raise_input_error_naming_the_problem(change, problem):
    points, elements, facets, tags = square(3)
    p, e = change(points.copy(), elements.copy())
    with pytest.raises(evomesh.InputError, match=re.escape(problem)):
        evomesh.TriMesh(p, e)


def test_fields_in_and_out_and_their_rules():
    points, elements, facets, tags = square(8)
    mesh = evomesh.TriMesh(points, elements, facets, tags)
    u = 0.1 * points[:, 0] - 0.3 * points[:, 1] + 0.7
    mesh.vertex_fields["u"] = u
    mesh.vertex_fields["v"] = (np.column_stack([points[:, 1], -points[:, 0]]), "move-with-vertex")
    centroids = points[elements].mean(axis=1)
    mesh.element_fields["density"] = 1 + centroids[:, 0]
    mesh.element_fields["label"] = (np.arange(len(elements), dtype=float), "inject")
    assert np.array_equal(mesh.vertex_fields["u"], u)
    assert mesh.vertex_fields.rule("v") == "move-with-vertex" and mesh.vertex_fields["v"].shape == (len(points), 2)
    assert sorted(mesh.element_fields) == ["density", "label"]
    mass = mesh.info()["fields"][2]["integral"][0]
    report = mesh.refine(size=0.05, field={"density": "conserve-linear"})
    assert mesh.element_fields.rule("density") == "conserve-linear"
    after = [f for f in report["final"]["fields"] if f["name"] == "density"][0]
    assert after["integral"][0] == pytest.approx(mass, rel=1e-12)
    # a linear vertex field stays exact, the centroids' linear density too
    p = mesh.points
    assert np.max(np.abs(mesh.vertex_fields["u"] - (0.1 * p[:, 0] - 0.3 * p[:, 1] + 0.7))) < 1e-12
    c = p[mesh.elements].mean(axis=1)
    assert np.max(np.abs(mesh.element_fields["density"] - (1 + c[:, 0]))) < 1e-12
    assert set(mesh.element_fields["label"].tolist()) <= set(range(len(elements)))
    with pytest.raises(evomesh.InputError, match="one row per vertex"):
        mesh.vertex_fields["w"] = np.zeros(3)
    with pytest.raises(evomesh.InputError, match="not finite"):
        mesh.element_fields["w"] = np.full(len(mesh), np.nan)
    with pytest.raises(evomesh.UsageError, match="unknown element field rule"):
        mesh.element_fields["w"] = (np.zeros(len(mesh)), "interpolate")
    with pytest.raises(KeyError):
        mesh.vertex_fields["nothing"]


def test_the_operators_in_memory_equal_the_command_vertex_for_vertex(tmp_path):
    """refine, then 5 cycles of a moving inclusion, in Python and by the command (through a binary
    file between the two, as the command must; a file numbers the mesh afresh, so Python does the
    same): the same points and elements, bit for bit."""
    source = os.path.join(DATA, "core2d", "inclusion.msh")
    mesh = evomesh.read(source)
    mesh.refine(size=0.04)
    mesh.write(tmp_path / "p.msh", binary=True)
    mesh = evomesh.read(tmp_path / "p.msh")
    report = mesh.move(tag=5, translate=(0.15, 0.05), cycles=5)
    assert len(report["cycles"]) == 5 and report["ok"]
    subprocess.run([COMMAND, "refine", source, str(tmp_path / "a.msh"), "--size", "0.04", "--binary", "--quiet"], check=True)
    subprocess.run([COMMAND, "move", str(tmp_path / "a.msh"), str(tmp_path / "b.msh"), "--tag", "5", "--translate", "0.15,0.05",
                    "--cycles", "5", "--binary", "--quiet"], check=True)
    command = evomesh.read(tmp_path / "b.msh")
    assert np.array_equal(mesh.points, command.points)
    assert np.array_equal(mesh.elements, command.elements)


def test_errors_are_python_exceptions(tmp_path):
    mesh = evomesh.read(os.path.join(DATA, "core2d", "inclusion.msh"))
    with pytest.raises(evomesh.UsageError, match="unknown option --sise"):
        mesh.refine(sise=0.1)
    with pytest.raises(evomesh.UsageError, match="--size H or --size-field NAME is required"):
        mesh.coarsen()
    with pytest.raises(evomesh.UsageError, match="give exactly one of"):
        mesh.move(tag=5)
    # a refused request leaves the mesh as it was (the size guard refuses after rho was computed)
    before = mesh.info()
    with pytest.raises(evomesh.UsageError, match="more than the limit"):
        mesh.refine(size=1e-9)
    assert mesh.info() == before
    mesh.refine()  # the input's own grading, not the refused request's
    assert mesh.check() == [] and len(mesh) < 3 * before["elements"]
    bad = tmp_path / "bad.msh"
    bad.write_text("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2 1 2\n")
    with pytest.raises(evomesh.InputError, match="bad.msh"):
        evomesh.read(bad)
    with pytest.raises(evomesh.InputError):
        evomesh.read(tmp_path / "missing.msh")


@pytest.mark.parametrize("name", ["core2d/inclusion.msh", "core3d/two_volumes.msh"])
def test_meshio_round_trip_with_tags_and_fields(name, tmp_path):
    meshio = pytest.importorskip("meshio")
    mesh = evomesh.read(os.path.join(DATA, name))
    mesh.vertex_fields["u"] = mesh.points[:, 0] * 2
    mesh.element_fields["density"] = np.linspace(1, 2, len(mesh))
    m = mesh.to_meshio()
    meshio.write(tmp_path / "m.vtu", m)
    back = evomesh.from_meshio(meshio.read(tmp_path / "m.vtu"))
    assert type(back) is type(mesh)
    assert np.array_equal(back.points, mesh.points)
    assert np.array_equal(back.elements, mesh.elements)
    assert np.array_equal(back.regions, mesh.regions)
    assert np.array_equal(back.vertex_fields["u"], mesh.vertex_fields["u"])
    assert np.array_equal(back.element_fields["density"], mesh.element_fields["density"])
    assert back.info()["interface_facets"] == mesh.info()["interface_facets"]
    assert back.info()["tags"] == mesh.info()["tags"]


def test_write_and_read_back_every_format(tmp_path):
    mesh = evomesh.read(os.path.join(DATA, "core2d", "two_squares.msh"))
    mesh.element_fields["density"] = np.arange(len(mesh), dtype=float)
    for name, options in [("a.msh", {}), ("b.msh", {"binary": True}), ("c.vtu", {"binary": True}), ("d.vtu", {"ascii": True}), ("e.mesh", {})]:
        mesh.write(tmp_path / name, **options)
        back = evomesh.read(tmp_path / name)
        assert np.array_equal(back.points, mesh.points), name
        if not name.endswith(".mesh"):
            assert np.array_equal(back.element_fields["density"], mesh.element_fields["density"]), name


def test_help_says_what_the_command_does():
    assert "length density rho" in evomesh.TriMesh.refine.__doc__
    assert "conserve" in evomesh.TriMesh.element_fields.__doc__


def test_the_cycle_object_steps_the_same_run_and_reports_each_operation():
    source = os.path.join(DATA, "core2d", "inclusion.msh")
    a, b = evomesh.read(source), evomesh.read(source)
    a.move(tag=5, translate=(0.1, 0.02), cycles=2)
    events = []
    cycle = evomesh.Cycle(b, tag=5, translate=(0.1, 0.02), cycles=2, observer=events.append)
    stages, steps = set(), 0
    while cycle.step() != "done":
        stages.add(cycle.stage)
        steps += 1
    assert not cycle.failed and len(cycle.records) == 2
    assert np.array_equal(a.points, b.points) and np.array_equal(a.elements, b.elements)
    assert {"move", "coarsen", "enrich"} <= stages
    kinds = {e["kind"] for e in events if e["applied"]}
    assert {"collapse", "insertion"} <= kinds, kinds
    assert all(isinstance(e["vertices"], tuple) and len(e["point"]) == 3 for e in events)
    assert sum(r["insertions"] for r in cycle.records) == sum(1 for e in events if e["applied"] and e["kind"] == "insertion")


def test_an_observer_that_raises_stops_the_run_with_its_exception():
    mesh = evomesh.read(os.path.join(DATA, "core2d", "inclusion.msh"))
    seen = []

    def observer(event):
        seen.append(event)
        if len(seen) == 25:
            raise KeyboardInterrupt("stop here")

    cycle = evomesh.Cycle(mesh, tag=5, translate=(0.1, 0.0), cycles=3, observer=observer)
    with pytest.raises(KeyboardInterrupt, match="stop here"):
        cycle.run()
    assert len(seen) == 25
    assert mesh.check() == []  # the attempt in progress completed: the mesh is valid
    with pytest.raises(evomesh.UsageError, match="--tag T is required"):
        evomesh.Cycle(mesh, translate=(0.1, 0))
    with pytest.raises(evomesh.UsageError, match="which is the command's"):
        evomesh.Cycle(mesh, tag=5, translate=(0.1, 0), move_only=True)


def test_a_tetrahedral_cycle():
    mesh = evomesh.read(os.path.join(DATA, "core3d", "two_volumes.msh"))
    mesh.element_fields["density"] = np.ones(len(mesh))
    total = mesh.info()["fields"][0]["integral"][0]
    cycle = evomesh.Cycle(mesh, tag=5, translate=(0.1, 0, 0), cycles=1)
    assert cycle.run()
    assert mesh.check() == []
    assert mesh.info()["fields"][0]["integral"][0] == pytest.approx(total, rel=1e-12)


def test_built_in_domains_and_the_command_in_process(tmp_path):
    duct = evomesh.mesh_domain("disk-in-duct", size=0.1)
    assert isinstance(duct, evomesh.TriMesh) and duct.check() == [] and len(duct) > 500
    box = evomesh.mesh_domain("box", size=0.4)
    assert isinstance(box, evomesh.TetMesh) and box.check() == []
    assert evomesh.command("convert", os.path.join(DATA, "core2d", "inclusion.msh"), tmp_path / "i.vtu", quiet=True) == 0
    assert len(evomesh.read(tmp_path / "i.vtu")) == 1404
    with pytest.raises(evomesh.UsageError, match="unknown command"):
        evomesh.command("nothing")
    with pytest.raises(evomesh.UsageError):
        evomesh.mesh_domain("no-such-domain")


def test_move_by_a_displacement_array_or_callable():
    source = os.path.join(DATA, "core2d", "inclusion.msh")
    a, b, c = evomesh.read(source), evomesh.read(source), evomesh.read(source)
    shift = lambda p: np.tile([0.1, 0.02], (len(p), 1))
    a.move(tag=5, translate=(0.1, 0.02), cycles=2)
    b.move(tag=5, displacement=shift(b.points), cycles=2)
    c.move(tag=5, displacement=shift, cycles=2)
    assert np.array_equal(b.points, c.points)
    assert "_evomesh_displacement" not in b.vertex_fields
    # the same motion as the translation, up to the rounding of a field against a rigid motion
    assert len(b) == pytest.approx(len(a), rel=0.05) and b.check() == []
    with pytest.raises(evomesh.InputError, match="displacement must have shape"):
        c.move(tag=5, displacement=np.zeros((3, 2)))


def test_mesh_a_users_boundary_from_a_file_or_arrays():
    plate = evomesh.mesh_file(os.path.join(DATA, "apps", "mesh", "plate.msh"), size=0.05, regions=[((1.5, 0.5), 7)])
    assert isinstance(plate, evomesh.TriMesh) and plate.check() == []
    assert set(plate.regions.tolist()) == {7, 8}
    # The square with a square hole as arrays: the hole by the nesting rule, or kept as region 3.
    points = [(0, 0), (1, 0), (1, 1), (0, 1), (0.4, 0.4), (0.6, 0.4), (0.6, 0.6), (0.4, 0.6)]
    segments = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4)]
    ring = evomesh.mesh_boundary(points, segments, tags=[1, 1, 1, 1, 2, 2, 2, 2], size=0.05)
    assert ring.check() == [] and set(ring.facet_tags.tolist()) == {1, 2}
    assert ring.info()["region_measures"]["0"] == pytest.approx(0.96, rel=1e-12)
    both = evomesh.mesh_boundary(points, segments, size=0.05, regions=[((0.5, 0.5), 3)])
    assert set(both.regions.tolist()) == {3, 4}  # the ring above the tags (1) and the seed (3)
    # The unit cube as 12 triangles.
    corners = [(i & 1, (i >> 1) & 1, (i >> 2) & 1) for i in range(8)]
    triangles = [(0, 2, 3), (0, 3, 1), (4, 5, 7), (4, 7, 6), (0, 1, 5), (0, 5, 4), (2, 6, 7), (2, 7, 3), (0, 4, 6), (0, 6, 2), (1, 3, 7), (1, 7, 5)]
    cube = evomesh.mesh_boundary(corners, triangles, size=0.3)
    assert isinstance(cube, evomesh.TetMesh) and cube.check() == []
    assert cube.info()["region_measures"]["0"] == pytest.approx(1.0, rel=1e-12)
    with pytest.raises(evomesh.InputError, match="not closed"):
        evomesh.mesh_boundary(corners, triangles[:-1], size=0.3)
