"""Small helpers shared by the evomesh teaching notebooks.

They find and run the `evomesh` command, read its `.vtu` meshes (meshio) and JSON reports, and draw
triangle meshes and angle histograms with matplotlib. Nothing here knows the algorithms: every mesh
operation is done by the command, so what the notebooks show is what the command does.
"""
import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import matplotlib.tri as mtri
import meshio
import numpy as np

HERE = Path(__file__).resolve().parent


def find_evomesh():
    """$EVOMESH if set, else `evomesh` on PATH, else the build folders next to the notebooks."""
    env = os.environ.get("EVOMESH")
    if env:
        if not Path(env).is_file():
            raise FileNotFoundError(f"EVOMESH={env} is not a file")
        return str(Path(env).resolve())
    on_path = shutil.which("evomesh")
    if on_path:
        return on_path
    candidates = [HERE.parent / "build" / "apps" / "evomesh"]
    candidates += sorted(HERE.parent.glob("build*/apps/evomesh"))
    for c in candidates:
        if c.is_file() and os.access(c, os.X_OK):
            return str(c)
    raise FileNotFoundError(
        "evomesh not found: set EVOMESH, put it on PATH, or build it (./run build) into build/")


EVOMESH = None


def run(*args, check=True, quiet=True):
    """Runs `evomesh ARGS...`; with check, raises RuntimeError carrying stderr on a non-zero exit.
    Returns the CompletedProcess (stdout, stderr as text)."""
    global EVOMESH
    if EVOMESH is None:
        EVOMESH = find_evomesh()
    cmd = [EVOMESH] + [str(a) for a in args]
    if quiet and "--json" not in cmd and "--quiet" not in cmd:
        cmd.append("--quiet")
    p = subprocess.run(cmd, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {p.returncode}:\n{p.stderr}{p.stdout}")
    return p


def run_json(*args):
    """Runs a command with --json and returns the parsed stdout."""
    return json.loads(run(*args, "--json").stdout)


def info(path):
    """`evomesh info PATH --json` as a dict (vertices, elements, angles, angle_histogram, valid, ...)."""
    return run_json("info", path)


def read_report(path):
    with open(path) as f:
        return json.load(f)


def workdir(name):
    """A fresh folder for one notebook's files: under $EVOMESH_NB_WORK if set, else the temp dir."""
    root = Path(os.environ.get("EVOMESH_NB_WORK", tempfile.gettempdir())) / "evomesh_notebooks"
    d = root / name
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    return d


class TriMesh:
    """The triangles of a meshio mesh: points (N,2), tris (M,3), their cell data, the point data."""

    def __init__(self, m):
        self.points = np.asarray(m.points)[:, :2]
        blocks = [i for i, c in enumerate(m.cells) if c.type == "triangle"]
        self.tris = np.vstack([m.cells[i].data for i in blocks]).astype(np.int64)
        self.cell_data = {k: np.concatenate([np.asarray(v[i]) for i in blocks]) for k, v in m.cell_data.items()}
        self.point_data = {k: np.asarray(v) for k, v in m.point_data.items()}
        self.lines = [c.data for c in m.cells if c.type == "line"]

    @property
    def triangulation(self):
        return mtri.Triangulation(self.points[:, 0], self.points[:, 1], self.tris)

    def angles(self):
        return triangle_angles(self.points, self.tris)

    def min_angles(self):
        if "min_angle_deg" in self.cell_data:
            return self.cell_data["min_angle_deg"]
        return self.angles().min(axis=1)

    def __len__(self):
        return len(self.tris)


def read_mesh(path):
    """Reads a .vtu / .msh with meshio and keeps its triangles."""
    return TriMesh(meshio.read(str(path)))


def write_vtu(path, points, tris, point_data=None, lines=None, line_tags=None):
    """Writes an ASCII .vtu that evomesh reads (evomesh reads VTU ASCII only)."""
    pts = np.zeros((len(points), 3))
    pts[:, :2] = np.asarray(points)[:, :2]
    cells = [("triangle", np.asarray(tris))]
    cell_data = None
    if lines is not None:
        cells.append(("line", np.asarray(lines)))
        cell_data = {"tag": [np.zeros(len(tris), dtype=np.int32), np.asarray(line_tags, dtype=np.int32)]}
    meshio.write(str(path), meshio.Mesh(pts, cells, point_data=point_data or {}, cell_data=cell_data),
                 binary=False)


def triangle_angles(points, tris):
    """The three angles (degrees) of every triangle, shape (M,3)."""
    p = np.asarray(points)[:, :2][np.asarray(tris)]
    out = np.empty((len(p), 3))
    for k in range(3):
        a = p[:, (k + 1) % 3] - p[:, k]
        b = p[:, (k + 2) % 3] - p[:, k]
        c = np.einsum("ij,ij->i", a, b) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
        out[:, k] = np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))
    return out


def histogram_counts(mesh_or_angles, bin_deg=10):
    """Counts of all angles in bins of bin_deg degrees from 0 to 180 (as `info --json` gives)."""
    a = mesh_or_angles.angles() if isinstance(mesh_or_angles, TriMesh) else np.asarray(mesh_or_angles)
    counts, _ = np.histogram(a.ravel(), bins=np.arange(0, 180 + bin_deg, bin_deg))
    return counts


def plot_mesh(mesh, ax=None, color="min_angle", edges=True, title=None, cmap=None, vmin=None, vmax=None,
              xlim=None, ylim=None, colorbar=True, lw=0.3, shading="flat"):
    """Draws a triangle mesh. color: 'min_angle' (cell colour, degrees), a cell- or point-data name,
    an array (per cell or per point), or None (edges only)."""
    if not isinstance(mesh, TriMesh):
        mesh = read_mesh(mesh)
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 3))
    tri = mesh.triangulation
    im = None
    label = None
    if color is not None:
        if isinstance(color, str):
            label = color
            if color == "min_angle":
                values, label = mesh.min_angles(), "min angle (deg)"
                cmap = cmap or "RdYlGn"
                vmin = 0 if vmin is None else vmin
                vmax = 60 if vmax is None else vmax
            elif color in mesh.cell_data:
                values = mesh.cell_data[color]
            elif color in mesh.point_data:
                values = mesh.point_data[color]
            else:
                raise KeyError(f"no cell or point data named {color!r}")
        else:
            values = np.asarray(color)
        cmap = cmap or "viridis"
        if len(values) == len(mesh.tris):
            im = ax.tripcolor(tri, facecolors=values, cmap=cmap, vmin=vmin, vmax=vmax, edgecolors="none")
        else:
            im = ax.tripcolor(tri, values, cmap=cmap, vmin=vmin, vmax=vmax, shading=shading)
    if edges:
        ax.triplot(tri, color="k", lw=lw)
    ax.set_aspect("equal")
    if xlim:
        ax.set_xlim(*xlim)
    if ylim:
        ax.set_ylim(*ylim)
    if title:
        ax.set_title(title)
    if im is not None and colorbar:
        plt.colorbar(im, ax=ax, shrink=0.8, label=label)
    return ax


def plot_histograms(series, ax=None, bin_deg=10, title="angle histogram"):
    """series: {label: counts (list, as info --json's angle_histogram.counts) or TriMesh}. Bars side by
    side, as fractions of all angles."""
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3))
    n = len(series)
    width = bin_deg / (n + 1)
    for i, (label, s) in enumerate(series.items()):
        counts = histogram_counts(s, bin_deg) if isinstance(s, TriMesh) else np.asarray(s, dtype=float)
        frac = counts / max(counts.sum(), 1)
        left = np.arange(len(counts)) * bin_deg
        ax.bar(left + (i + 0.5) * width, frac, width=width, align="edge", label=label)
    ax.set_xlim(0, 180)
    ax.set_xticks(range(0, 181, 30))
    ax.set_xlabel("angle (deg)")
    ax.set_ylabel("fraction of angles")
    ax.set_title(title)
    ax.legend()
    return ax


def summary(name, d):
    """One line from an info dict."""
    return (f"{name:>24}: {d['elements']:6d} triangles, {d['vertices']:6d} vertices, "
            f"angles {d['min_angle_deg']:6.2f} .. {d['max_angle_deg']:6.2f} deg, valid {d['valid']}")


# --- tetrahedral meshes (notebook 06) --------------------------------------------------------------

def data_file(rel):
    """A file of the repository's tests/data (e.g. 'core3d/box_slivers.msh'): under $EVOMESH_DATA if
    set (the notebook tests set it), else tests/data next to the notebooks' folder."""
    roots = [Path(os.environ["EVOMESH_DATA"])] if os.environ.get("EVOMESH_DATA") else []
    roots += [HERE.parent / "tests" / "data"]
    for r in roots:
        if (r / rel).is_file():
            return r / rel
    raise FileNotFoundError(f"{rel} not found under " + ", ".join(str(r) for r in roots))


# The six edges of a tetrahedron (i, j) and, for each, the two other vertices (k, l): the dihedral
# angle at edge ij is the angle between the faces ijk and ijl.
TET_EDGES = [(0, 1, 2, 3), (0, 2, 1, 3), (0, 3, 1, 2), (1, 2, 0, 3), (1, 3, 0, 2), (2, 3, 0, 1)]


class TetMesh:
    """The tetrahedra of a meshio mesh: points (N,3), tets (M,4), their cell data, the point data, and
    the boundary triangles with their tags (`tris`, `tri_tags`; tag -1 where the file has none)."""

    def __init__(self, m):
        self.points = np.asarray(m.points, dtype=float)
        tet_blocks = [i for i, c in enumerate(m.cells) if c.type == "tetra"]
        tri_blocks = [i for i, c in enumerate(m.cells) if c.type == "triangle"]
        self.tets = np.vstack([m.cells[i].data for i in tet_blocks]).astype(np.int64)
        self.cell_data = {k: np.concatenate([np.asarray(v[i]) for i in tet_blocks]) for k, v in m.cell_data.items()}
        self.point_data = {k: np.asarray(v) for k, v in m.point_data.items()}
        if tri_blocks:
            self.tris = np.vstack([m.cells[i].data for i in tri_blocks]).astype(np.int64)
            tag_key = "tag" if "tag" in m.cell_data else ("gmsh:physical" if "gmsh:physical" in m.cell_data else None)
            self.tri_tags = (np.concatenate([np.asarray(m.cell_data[tag_key][i]) for i in tri_blocks])
                             if tag_key else -np.ones(len(self.tris), dtype=int))
        else:
            self.tris = np.zeros((0, 3), dtype=np.int64)
            self.tri_tags = np.zeros(0, dtype=int)

    def dihedral_angles(self):
        return tet_dihedral_angles(self.points, self.tets)

    def min_dihedrals(self):
        if "min_dihedral_deg" in self.cell_data:
            return self.cell_data["min_dihedral_deg"]
        return self.dihedral_angles().min(axis=1)

    def volumes(self):
        p = self.points[self.tets]
        return np.einsum("ij,ij->i", p[:, 1] - p[:, 0], np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0])) / 6.0

    def __len__(self):
        return len(self.tets)


def read_tets(path):
    """Reads a .vtu / .msh with meshio and keeps its tetrahedra (and boundary triangles)."""
    return TetMesh(meshio.read(str(path)))


def tet_dihedral_angles(points, tets):
    """The six dihedral angles (degrees) of every tetrahedron, shape (M,6), in the order of TET_EDGES."""
    p = np.asarray(points)[np.asarray(tets)]
    out = np.empty((len(p), 6))
    for e, (i, j, k, l) in enumerate(TET_EDGES):
        axis = p[:, j] - p[:, i]
        u = np.cross(axis, p[:, k] - p[:, i])      # normal of face ijk, perpendicular to the edge
        v = np.cross(axis, p[:, l] - p[:, i])      # normal of face ijl
        c = np.einsum("ij,ij->i", u, v) / (np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1))
        out[:, e] = np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))
    return out


def dihedral_counts(mesh_or_angles, bin_deg=10):
    """Counts of all dihedral angles in bins of bin_deg degrees from 0 to 180 (as `info --json`'s
    dihedral_histogram gives)."""
    a = mesh_or_angles.dihedral_angles() if isinstance(mesh_or_angles, TetMesh) else np.asarray(mesh_or_angles)
    counts, _ = np.histogram(a.ravel(), bins=np.arange(0, 180 + bin_deg, bin_deg))
    return counts


def plot_dihedral_histograms(series, ax=None, bin_deg=10, title="dihedral angle histogram", log=False):
    """series: {label: counts (info --json's dihedral_histogram.counts) or TetMesh}: bars side by side,
    as fractions of all dihedral angles."""
    counts = {k: (dihedral_counts(s, bin_deg) if isinstance(s, TetMesh) else s) for k, s in series.items()}
    ax = plot_histograms(counts, ax=ax, bin_deg=bin_deg, title=title)
    ax.set_xlabel("dihedral angle (deg)")
    ax.set_ylabel("fraction of dihedral angles")
    if log:
        ax.set_yscale("log")
    return ax


def slice_polygons(mesh, axis=2, value=0.5):
    """The intersections of the plane x[axis] = value with the tetrahedra it cuts: (polygons, tet
    indices), each polygon an (n,2) array (n = 3 or 4) in the two other coordinates, ordered around
    its centroid. A vertex exactly on the plane counts as above it."""
    p = mesh.points[mesh.tets]                         # (M,4,3)
    s = p[:, :, axis] - value
    above = s >= 0
    cut = np.where(above.any(axis=1) & ~above.all(axis=1))[0]
    keep = [a for a in range(3) if a != axis]
    polys = []
    for t in cut:
        pts = []
        for i in range(4):
            for j in range(i + 1, 4):
                if above[t, i] != above[t, j]:
                    w = s[t, i] / (s[t, i] - s[t, j])
                    pts.append((p[t, i] + w * (p[t, j] - p[t, i]))[keep])
        pts = np.array(pts)
        c = pts.mean(axis=0)
        order = np.argsort(np.arctan2(pts[:, 1] - c[1], pts[:, 0] - c[0]))
        polys.append(pts[order])
    return polys, cut


def plot_slice(mesh, ax=None, axis=2, value=0.5, color="min_dihedral", title=None, cmap=None, vmin=None,
               vmax=None, colorbar=True, lw=0.2, xlim=None, ylim=None):
    """Draws the tetrahedra cut by the plane x[axis] = value as their intersection polygons, coloured by
    the tetrahedron's minimum dihedral angle (or a cell-data name, or None for edges only)."""
    from matplotlib.collections import PolyCollection
    if not isinstance(mesh, TetMesh):
        mesh = read_tets(mesh)
    if ax is None:
        _, ax = plt.subplots(figsize=(10, 3))
    polys, cut = slice_polygons(mesh, axis, value)
    label = None
    if color is None:
        pc = PolyCollection(polys, facecolors="none", edgecolors="k", linewidths=lw)
    else:
        if color == "min_dihedral":
            values, label = mesh.min_dihedrals()[cut], "min dihedral (deg)"
            cmap = cmap or "RdYlGn"
            vmin = 0 if vmin is None else vmin
            vmax = 70.53 if vmax is None else vmax       # the regular tetrahedron's dihedral angle
        else:
            values, label = np.asarray(mesh.cell_data[color])[cut], color
        pc = PolyCollection(polys, array=values, cmap=cmap or "viridis", edgecolors="k", linewidths=lw)
        pc.set_clim(vmin, vmax)
    ax.add_collection(pc)
    names = "xyz"
    keep = [a for a in range(3) if a != axis]
    ax.set_xlabel(names[keep[0]])
    ax.set_ylabel(names[keep[1]])
    lo, hi = mesh.points.min(axis=0), mesh.points.max(axis=0)
    ax.set_xlim(*(xlim or (lo[keep[0]], hi[keep[0]])))
    ax.set_ylim(*(ylim or (lo[keep[1]], hi[keep[1]])))
    ax.set_aspect("equal")
    if title:
        ax.set_title(title)
    if color is not None and colorbar:
        plt.colorbar(pc, ax=ax, shrink=0.8, label=label)
    return ax


def pvd_frames(pvd):
    """The (timestep, path) pairs of a ParaView collection file, in its order."""
    import re
    pvd = Path(pvd)
    text = pvd.read_text()
    return [(float(t), pvd.parent / f) for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text)]


def summary3(name, d):
    """One line from a 3D info dict."""
    return (f"{name:>24}: {d['elements']:6d} tetrahedra, {d['vertices']:6d} vertices, dihedrals "
            f"{d['min_dihedral_deg']:6.2f} .. {d['max_dihedral_deg']:6.2f} deg, valid {d['valid']}")
