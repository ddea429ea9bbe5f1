"""evomesh: adaptive modification of time-evolving triangle and tetrahedral meshes.

T. J. Baker, *Adaptive modification for time evolving meshes* (2003): coarsening by edge collapse,
Delaunay swaps, enrichment by point insertion, static adaptation to an error estimator, and dynamic
move / coarsen / enrich cycles, in 2D (TriMesh) and 3D (TetMesh).

    import evomesh
    mesh = evomesh.read("plate.msh")                    # or evomesh.TriMesh(points, elements, ...)
    mesh.element_fields["density"] = rho                # one value per element, rule "conserve"
    report = mesh.refine(size=0.05)                     # the options of `evomesh refine`
    mesh.move(tag="hole", translate=(0.2, 0), cycles=5)
    mesh.write("plate_out.vtu")

The operators change the mesh in place and return the command's report as a dict; their keyword
arguments are the command's options with '_' for '-' (size_field=, tag_size={5: 0.01}, hmin=,
field={"density": "conserve-linear"}, ...), so `help(evomesh.TriMesh.refine)` and `evomesh help
refine` say the same. Errors are evomesh.InputError (bad input, arrays included), evomesh.UsageError
(an impossible option) and evomesh.AlgorithmError (a run that could not complete), with the C++
message.
"""
import json
import os
import tempfile
from collections.abc import MutableMapping

import numpy as np

from ._evomesh import AlgorithmError, InputError, TetMesh, TriMesh, UsageError, __version__  # noqa: F401
from . import _evomesh

__all__ = ["TriMesh", "TetMesh", "Cycle", "read", "command", "mesh_domain", "from_meshio", "InputError", "UsageError", "AlgorithmError", "__version__"]


def read(path, reorient=False):
    """Reads a mesh file (.msh 2.2/4.1 ASCII or binary, .vtu in every encoding, .pvtu, .mesh): a TriMesh or a
    TetMesh with its tags, regions and fields (a file's vertex fields start as "interpolate", its
    element fields as "conserve")."""
    return _evomesh._read(os.fspath(path), reorient)


def _option_words(kwargs):
    """The command-line words of keyword options: size=0.05 -> --size 0.05, no_swap=True -> --no-swap,
    tag_size={5: 0.01} -> --tag-size 5=0.01, translate=(0.2, 0) -> --translate 0.2,0."""
    words = []
    for key, value in kwargs.items():
        name = "--" + key.replace("_", "-")
        if value is None or value is False:
            continue
        if value is True:
            words.append(name)
        elif isinstance(value, dict):
            words += [name, ",".join("%s=%s" % (k, v) for k, v in value.items())]
        elif isinstance(value, (list, tuple)):
            words += [name, ",".join(repr(float(v)) if isinstance(v, float) else str(v) for v in value)]
        elif isinstance(value, float):
            words += [name, repr(value)]
        else:
            words += [name, str(value)]
    return words


_DISPLACEMENT = "_evomesh_displacement"


def _displacement_field(mesh, options):
    """move(displacement=...) takes a vertex field's name, as the command does, or an array (n, dim) of
    displacements at the vertices, or a callable of the points (n, dim) returning one: an array or a
    callable becomes a temporary vertex field (removed afterwards; True when one was made)."""
    value = options.get("displacement")
    if value is None or isinstance(value, str):
        return False
    import numpy as np

    values = value(mesh.points) if callable(value) else value
    values = np.asarray(values, dtype=float)
    if values.shape != (len(mesh.points), mesh.dim):
        raise InputError("displacement must have shape (%d, %d) (one row per vertex), not %s" % (len(mesh.points), mesh.dim, values.shape))
    mesh.vertex_fields[_DISPLACEMENT] = (values, "move-with-vertex")
    options["displacement"] = _DISPLACEMENT
    return True


def _run(mesh, command, kwargs):
    for key in ("report", "out", "quiet", "verbose", "progress"):
        if key in kwargs:
            raise UsageError("%s: '%s' is the command's; in Python the report is returned" % (command, key))
    kwargs = dict(kwargs)
    made = command == "move" and _displacement_field(mesh, kwargs)
    try:
        return _run_words(mesh, command, kwargs)
    finally:
        if made and _DISPLACEMENT in mesh.vertex_fields:
            del mesh.vertex_fields[_DISPLACEMENT]


def _run_words(mesh, command, kwargs):
    fd, path = tempfile.mkstemp(prefix="evomesh-report-", suffix=".json")
    os.close(fd)
    try:
        mesh._apply(command, _option_words(kwargs) + ["--quiet", "--report", path])
        with open(path) as f:
            text = f.read()
        return json.loads(text) if text.strip() else {}
    finally:
        os.unlink(path)


def _operator(command, doc):
    def run(self, **options):
        return _run(self, command, options)

    run.__name__ = command
    # What `evomesh help COMMAND` says: the options are the keywords ('_' for '-').
    run.__doc__ = doc + "\n\nThe command's own help (its options are this method's keywords, '_' for '-'):\n\n" + _evomesh._command_help(command)
    return run


_DOCS = {
    "refine": "Adapts the mesh to a length density rho (sections 2-3): swaps, coarsening where finer than rho, "
              "enrichment by circumcenter (or, 2D, Voronoi-segment: method='voronoi') insertion. Options as "
              "`evomesh refine`: size, size_field, size_from, tag_size, hmin, hmax, hgrad, hausdorff, method, field, "
              "max_elements. Returns the report (initial and final summaries, counts, seconds).",
    "coarsen": "Coarsening by edge collapse (section 2) where the mesh is finer than size (required), then swaps "
               "(no_swap=True skips them). Options as `evomesh coarsen`.",
    "swap": "Delaunay swaps (2D) or sliver removal by swaps (3D). Options: field.",
    "adapt": "Static adaptation (section 4, eqs 1-4) to the scalar vertex field error=NAME: lambda_, mu, alpha, "
             "passes, and the size options of refine. (Write lambda_=... : 'lambda' is Python's.)",
    "move": "The dynamic cycle (section 6): the boundary tagged tag moves by translate=(dx, dy[, dz]) or "
            "rotate=DEG about=(x, y[, z]) (axis=(ax, ay, az) in 3D) or displacement= a vector vertex field's name, an "
            "array (n, dim) or a callable of the points (n, dim) giving one, over cycles=K, each "
            "cycle move / coarsen / swap / boundary / rho / enrich; scheme='jacobi'|'laplace'|'elastic', sliding, "
            "settle, mesh_velocity='NAME' with time_step, move_only, and the size options. Returns the report with "
            "a row per cycle; AlgorithmError when a movement stage fails.",
}


def command(name, *arguments, **options):
    """Runs `evomesh NAME ARGUMENTS... OPTIONS...` in this process (no subprocess): keyword options as
    the operators take them (evomesh.command("mesh", "disk-in-duct", "duct.msh", size=0.1)). Returns
    the exit status (0); the errors are raised as for the operators. What the command prints goes to
    the process's standard output."""
    return _evomesh._run_command([name] + [os.fspath(a) if hasattr(a, "__fspath__") else str(a) for a in arguments] + _option_words(options))


def mesh_domain(name, size=None, **options):
    """A mesh of a built-in domain (`evomesh mesh NAME`: square, disk-in-duct, cylinder-channel, ...,
    box, sphere-in-box) at target edge length `size` (the domain's default when None)."""
    with tempfile.TemporaryDirectory(prefix="evomesh-") as work:
        path = os.path.join(work, "mesh.msh")
        command("mesh", name, path, size=size, binary=True, quiet=True, **options)
        return read(path)


def _seed_words(holes, regions):
    """--hole and --region words: holes a list of points, regions a list of (point, tag)."""
    words = []
    for p in holes:
        words += ["--hole", ",".join(repr(float(x)) for x in p)]
    for p, tag in regions:
        words += ["--region", ",".join(repr(float(x)) for x in p) + ":%d" % int(tag)]
    return words


def mesh_file(path, size=None, holes=(), regions=(), **options):
    """`evomesh mesh FILE`: a user's boundary meshed and refined (segments in 2D: .msh or Medit lines,
    Triangle's .poly; a closed surface in 3D: .msh or Medit triangles, STL, TetGen's .poly/.smesh).
    `holes`: points of components to remove; `regions`: (point, tag) pairs of components to keep with
    that region tag; the other components by nesting. `size` H, or the size options as keywords
    (hmax=..., tag_size={...}); curved=True for Hermite boundary points. Returns the mesh."""
    with tempfile.TemporaryDirectory(prefix="evomesh-") as work:
        out = os.path.join(work, "mesh.msh")
        words = ["mesh", os.fspath(path), out] + _option_words(dict(options, size=size, binary=True, quiet=True)) + _seed_words(holes, regions)
        _evomesh._run_command(words)
        return read(out)


def mesh_boundary(points, facets, tags=None, holes=(), regions=(), size=None, **options):
    """mesh_file on a boundary given as arrays: `points` (n x 2, or n x 3 for a surface), `facets` (m x 2
    segments, or m x 3 triangles) of point indices from 0, `tags` (m ints, default 1). The arrays are
    written to a Triangle .poly (2D) or a TetGen .smesh (3D) with every coordinate's 17 digits."""
    points = np.asarray(points, dtype=float)
    facets = np.asarray(facets, dtype=np.int64)
    tags = np.ones(len(facets), dtype=np.int64) if tags is None else np.asarray(tags, dtype=np.int64)
    if points.ndim != 2 or points.shape[1] not in (2, 3) or facets.ndim != 2 or facets.shape[1] not in (2, 3) or len(tags) != len(facets):
        raise ValueError("mesh_boundary: points must be n x 2 or n x 3, facets m x 2 or m x 3, tags m values")
    dim = facets.shape[1]
    lines = ["%d %d 0 0" % (len(points), dim)]
    lines += ["%d %s" % (i, " ".join(repr(float(x)) for x in p[:dim])) for i, p in enumerate(points)]
    if dim == 2:
        lines.append("%d 1" % len(facets))
        lines += ["%d %d %d %d" % (i, f[0], f[1], t) for i, (f, t) in enumerate(zip(facets, tags))]
    else:
        lines.append("%d 1" % len(facets))
        lines += ["3 %d %d %d %d" % (f[0], f[1], f[2], t) for f, t in zip(facets, tags)]
    lines += ["0", "0"]
    with tempfile.TemporaryDirectory(prefix="evomesh-") as work:
        path = os.path.join(work, "boundary.poly" if dim == 2 else "boundary.smesh")
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        return mesh_file(path, size=size, holes=holes, regions=regions, **options)


class FieldMap(MutableMapping):
    """The vertex or element fields of a mesh, by name: mesh.vertex_fields["u"] is a NumPy array (a copy,
    one row per live vertex or element in the order of .points / .elements); assigning an array (or
    (array, rule)) sets it. Rules: vertex fields interpolate (default), move-with-vertex, keep-survivor,
    recompute; element fields conserve (default), conserve-linear, inject, recompute."""

    def __init__(self, mesh, kind):
        self._mesh, self._kind = mesh, kind

    def _names(self):
        return getattr(self._mesh, "_%s_field_names" % self._kind)()

    def __getitem__(self, name):
        return getattr(self._mesh, "_%s_field" % self._kind)(name)[0]

    def rule(self, name):
        """The transfer rule of field `name` (the spelling of the command and the reports)."""
        return getattr(self._mesh, "_%s_field" % self._kind)(name)[1]

    def __setitem__(self, name, value):
        default = "interpolate" if self._kind == "vertex" else "conserve"
        if isinstance(value, tuple) and len(value) == 2 and isinstance(value[1], str):
            values, rule = value
        else:
            values, rule = value, (self.rule(name) if name in self._names() else default)
        getattr(self._mesh, "_set_%s_field" % self._kind)(name, values, rule)

    def set_rule(self, name, rule):
        self[name] = (self[name], rule)

    def __delitem__(self, name):
        getattr(self._mesh, "_remove_%s_field" % self._kind)(name)

    def __iter__(self):
        return iter(self._names())

    def __len__(self):
        return len(self._names())

    def __repr__(self):
        return "{%s}" % ", ".join("%r: <%s>" % (n, self.rule(n)) for n in self._names())


def _info(self):
    """The same summary as `evomesh info --json`, as a dict (counts, tags, regions, angles, quality,
    validity, fields with their rules, ranges and totals)."""
    return json.loads(self._info_json())


def _check(self):
    """The validity checker: a list of problems (empty when the mesh is valid)."""
    return list(self._check())


def _write(self, path, binary=False, ascii=False, msh22=False):
    """Writes by extension (.msh, .vtu, .pvtu, .mesh): binary / ascii choose the encoding (default: binary
    above 100000 cells), msh22 writes Gmsh 2.2. Fields and tags are written with the mesh."""
    self._write(os.fspath(path), binary, ascii, msh22)


def _to_meshio(self):
    """A meshio.Mesh: the elements and facets as cell blocks with "gmsh:physical" tags (regions,
    facet tags), vertex fields as point data, element fields as cell data (0 on the facets)."""
    import meshio
    import numpy as np

    element_type, facet_type = ("triangle", "line") if self.dim == 2 else ("tetra", "triangle")
    cells = [(element_type, self.elements)]
    physical = [self.regions]
    facets = self.facets
    if len(facets):
        cells.append((facet_type, facets))
        physical.append(self.facet_tags)
    cell_data = {"gmsh:physical": physical}
    for name in self.element_fields:
        values = self.element_fields[name]
        blocks = [values]
        if len(facets):
            blocks.append(np.zeros((len(facets),) + values.shape[1:]))
        cell_data[name] = blocks
    point_data = {name: self.vertex_fields[name] for name in self.vertex_fields}
    return meshio.Mesh(self.points, cells, point_data=point_data, cell_data=cell_data)


def _vertex_ids(self):
    """The stable id of each live vertex (in .points order): it survives every operator and compaction."""
    return self._vertex_ids()


def _element_ids(self):
    """The stable id of each live element: kept while no operator reshapes the element."""
    return self._element_ids()


for _cls in (TriMesh, TetMesh):
    for _command, _doc in _DOCS.items():
        setattr(_cls, _command, _operator(_command, _doc))
    _cls.info = _info
    _cls.check = _check
    _cls.write = _write
    _cls.to_meshio = _to_meshio
    _cls.vertex_fields = property(lambda self: FieldMap(self, "vertex"), doc=FieldMap.__doc__)
    _cls.element_fields = property(lambda self: FieldMap(self, "element"), doc=FieldMap.__doc__)
    _cls.vertex_ids = property(_vertex_ids)
    _cls.element_ids = property(_element_ids)


class Cycle:
    """The dynamic cycle of `evomesh move` (section 6: move, coarsen, swap, boundary, rho, enrich) on a
    mesh, one elementary operation at a time. The keyword options are move's (tag, translate, rotate,
    about, axis, displacement, cycles, scheme, sliding, settle, mesh_velocity, time_step, field, size
    options). observer, when given, is called with each attempt as a dict (kind, applied, refusal,
    stage, vertices (stable ids), point, radius, detail); if it raises, the run stops after that
    attempt (the mesh valid) and the exception propagates.

        cycle = evomesh.Cycle(mesh, tag=5, translate=(0.2, 0), cycles=4)
        while cycle.step() != "done":
            if cycle.stage == "enrich": ...
    """

    def __init__(self, mesh, observer=None, **options):
        fields = options.pop("field", None) or {}
        for name, rule in fields.items():
            (mesh.vertex_fields if name in mesh.vertex_fields else mesh.element_fields).set_rule(name, rule)
        cls = _evomesh._TriCycle if isinstance(mesh, TriMesh) else _evomesh._TetCycle
        _displacement_field(mesh, options)  # (kept while the cycle runs: it reads it every cycle)
        self._cycle = cls(mesh, _option_words(options), observer)
        self.mesh = mesh

    def step(self):
        """One elementary attempt: "applied", "refused", or "done" when every cycle is over."""
        return self._cycle.step()

    def run(self):
        """Every remaining attempt; False when a movement stage failed (the mesh is its last valid state)."""
        return self._cycle.run()

    stage = property(lambda self: self._cycle.stage, doc="the current stage: move, coarsen, swap, boundary, rho, enrich")
    cycle = property(lambda self: self._cycle.cycle, doc="the current cycle, from 0")
    cycles = property(lambda self: self._cycle.cycles, doc="how many cycles the motion is split over")
    failed = property(lambda self: self._cycle.failed, doc="whether a movement stage failed")
    records = property(lambda self: self._cycle.records, doc="a dict per finished cycle (counts, sigma_min, adaptation share)")


def from_meshio(m, reorient=False):
    """A TriMesh (triangles) or TetMesh (tetrahedra) from a meshio.Mesh: regions and facet tags from
    "gmsh:physical" or "medit:ref" cell data, facets from the line (2D) or triangle (3D) blocks, point
    data as vertex fields, the element blocks' cell data as element fields (1 to 3 components)."""
    import numpy as np

    types = {c.type for c in m.cells}
    dim = 3 if "tetra" in types else 2
    element_type, facet_type = ("triangle", "line") if dim == 2 else ("tetra", "triangle")
    tag_key = next((k for k in ("gmsh:physical", "medit:ref") if k in m.cell_data), None)
    elements, regions, facets, facet_tags, fields = [], [], [], [], {}
    for k, block in enumerate(m.cells):
        tags = m.cell_data[tag_key][k] if tag_key else np.zeros(len(block.data), dtype=int)
        if block.type == element_type:
            elements.append(block.data)
            regions.append(tags)
            for name, data in m.cell_data.items():
                if name.startswith(("gmsh:", "medit:")):
                    continue
                fields.setdefault(name, []).append(np.asarray(data[k], dtype=float))
        elif block.type == facet_type:
            facets.append(block.data)
            facet_tags.append(tags)
    if not elements:
        raise InputError("the meshio mesh has no %s cells" % element_type)
    points = np.asarray(m.points, dtype=float)[:, :dim] if dim == 2 else np.asarray(m.points, dtype=float)
    cls = TriMesh if dim == 2 else TetMesh
    mesh = cls(points, np.concatenate(elements), np.concatenate(facets) if facets else None,
               np.concatenate(facet_tags).astype(np.int64) if facets else None, np.concatenate(regions).astype(np.int64), reorient)
    for name, data in m.point_data.items():
        if name == "rho" or np.asarray(data).ndim > 2:
            continue
        values = np.asarray(data, dtype=float)
        if values.ndim == 2 and values.shape[1] == 3 and dim == 2:
            values = values[:, :2]
        mesh.vertex_fields[name] = values
    for name, blocks in fields.items():
        values = np.concatenate(blocks)
        if values.ndim == 1 or values.shape[1] <= 3:
            mesh.element_fields[name] = values
    return mesh
