"""Plotting helpers shared by the evomesh teaching notebooks.

The notebooks change meshes with the Python module `evomesh` (no subprocess); what is here only looks
at them: angles and dihedral angles recomputed with numpy, matplotlib drawings of triangle meshes,
angle histograms, slices through tetrahedral meshes, and the few file chores of a notebook (its work
folder, a file of tests/data, the frames of a demo's .pvd). A `mesh` argument is an evomesh.TriMesh /
TetMesh (anything with .points and .elements), or a (points, elements) pair of arrays. Nothing here
knows the algorithms, so what the notebooks show is what the module (the command's own code) does.
"""
import os
import re
import shutil
import sys
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import matplotlib.tri as mtri
import numpy as np

HERE = Path(__file__).resolve().parent


def _find_module():
    """Makes `import evomesh` work from a plain `jupyter notebook notebooks/`: when the module is not
    importable already (PYTHONPATH=build/python, or installed), the build trees next to the notebooks
    ($EVOMESH_BUILD_DIR, build/, build*/) are tried in turn."""
    try:
        import evomesh  # noqa: F401
        return
    except ImportError:
        pass
    roots = [Path(os.environ["EVOMESH_BUILD_DIR"])] if os.environ.get("EVOMESH_BUILD_DIR") else []
    roots += [HERE.parent / "build"] + sorted(HERE.parent.glob("build*"))
    for root in roots:
        if (root / "python" / "evomesh" / "__init__.py").is_file():
            sys.path.insert(0, str(root / "python"))
            return
    raise ImportError("the Python module evomesh is not importable: build it (./run build) and set "
                      "PYTHONPATH=build/python")


_find_module()
import evomesh  # noqa: E402  (found by _find_module)


# --- files -----------------------------------------------------------------------------------------

def workdir(name):
    """A fresh folder for one notebook's files: under $EVOMESH_NB_WORK if set, else the temp dir."""
    root = Path(os.environ.get("EVOMESH_NB_WORK", tempfile.gettempdir())) / "evomesh_notebooks"
    d = root / name
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    return d


def data_file(rel):
    """A file of the repository's tests/data (e.g. 'core3d/box_slivers.msh'): under $EVOMESH_DATA if
    set (the notebook tests set it), else tests/data next to the notebooks' folder."""
    roots = [Path(os.environ["EVOMESH_DATA"])] if os.environ.get("EVOMESH_DATA") else []
    roots += [HERE.parent / "tests" / "data"]
    for r in roots:
        if (r / rel).is_file():
            return r / rel
    raise FileNotFoundError(f"{rel} not found under " + ", ".join(str(r) for r in roots))


def pvd_frames(pvd):
    """The (timestep, path) pairs of a ParaView collection file (a demo's frames), in its order."""
    pvd = Path(pvd)
    text = pvd.read_text()
    return [(float(t), pvd.parent / f) for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text)]


def rho(mesh):
    """The length density rho at the vertices, from a mesh (its .rho) or a file's path."""
    if isinstance(mesh, (str, os.PathLike)):
        mesh = evomesh.read(mesh)
    return np.asarray(mesh.rho)


# --- triangle meshes -------------------------------------------------------------------------------

def arrays(mesh):
    """(points, elements) of a module mesh, or of a (points, elements) pair."""
    if isinstance(mesh, (tuple, list)):
        points, elements = mesh
        return np.asarray(points, dtype=float), np.asarray(elements, dtype=np.int64)
    return mesh.points, mesh.elements


def triangulation(mesh):
    """A matplotlib Triangulation of a triangle mesh."""
    p, t = arrays(mesh)
    return mtri.Triangulation(p[:, 0], p[:, 1], t)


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


def angles(mesh):
    """The angles of every triangle of a mesh (degrees), shape (M,3)."""
    return triangle_angles(*arrays(mesh))


def histogram_counts(mesh_or_angles, bin_deg=10):
    """Counts of all angles in bins of bin_deg degrees from 0 to 180 (as `info()`'s angle_histogram)."""
    a = angles(mesh_or_angles) if hasattr(mesh_or_angles, "elements") else np.asarray(mesh_or_angles)
    counts, _ = np.histogram(a.ravel(), bins=np.arange(0, 180 + bin_deg, bin_deg))
    return counts


def field(mesh, name):
    """The element field or vertex field `name` of a module mesh (element fields first); "rho" is the
    length density (see rho())."""
    if name == "rho":
        return rho(mesh)
    if name in mesh.element_fields:
        return mesh.element_fields[name]
    if name in mesh.vertex_fields:
        return mesh.vertex_fields[name]
    raise KeyError(f"no element or vertex field named {name!r} (element fields {list(mesh.element_fields)}, "
                   f"vertex fields {list(mesh.vertex_fields)})")


def plot_mesh(mesh, ax=None, color="min_angle", edges=True, title=None, cmap=None, vmin=None, vmax=None,
              xlim=None, ylim=None, colorbar=True, lw=0.3, shading="flat"):
    """Draws a triangle mesh. color: 'min_angle' (cell colour, degrees), the name of an element or a
    vertex field of the mesh (or 'rho'), an array (per element or per vertex), or None (edges only)."""
    points, tris = arrays(mesh)
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 3))
    tri = mtri.Triangulation(points[:, 0], points[:, 1], tris)
    im = None
    label = None
    if color is not None:
        if isinstance(color, str):
            label = color
            if color == "min_angle":
                values, label = triangle_angles(points, tris).min(axis=1), "min angle (deg)"
                cmap = cmap or "RdYlGn"
                vmin = 0 if vmin is None else vmin
                vmax = 60 if vmax is None else vmax
            else:
                values = field(mesh, color)
        else:
            values = np.asarray(color)
        cmap = cmap or "viridis"
        if len(values) == len(tris):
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


def shared_colorbar(fig, axs, cmap="RdYlGn", vmin=0, vmax=60, label="min angle (deg)"):
    """One colour bar for a grid of panels drawn with the same colour scale (plot_mesh(...,
    colorbar=False)): the default is plot_mesh's minimum-angle scale."""
    import matplotlib as mpl
    mappable = mpl.cm.ScalarMappable(norm=mpl.colors.Normalize(vmin=vmin, vmax=vmax), cmap=cmap)
    return fig.colorbar(mappable, ax=np.ravel(axs).tolist(), shrink=0.85, label=label)


def plot_histograms(series, ax=None, bin_deg=10, title="angle histogram"):
    """series: {label: counts (list, as info()'s angle_histogram["counts"]) or a triangle mesh}. Bars
    side by side, as fractions of all angles."""
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3))
    n = len(series)
    width = bin_deg / (n + 1)
    for i, (label, s) in enumerate(series.items()):
        counts = histogram_counts(s, bin_deg) if hasattr(s, "elements") else np.asarray(s, dtype=float)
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
    """One line from an info dict (mesh.info(), or a report's initial / final)."""
    return (f"{name:>24}: {d['elements']:6d} triangles, {d['vertices']:6d} vertices, "
            f"angles {d['min_angle_deg']:6.2f} .. {d['max_angle_deg']:6.2f} deg, valid {d['valid']}")


# --- tetrahedral meshes (notebook 06) --------------------------------------------------------------

# The six edges of a tetrahedron (i, j) and, for each, the two other vertices (k, l): the dihedral
# angle at edge ij is the angle between the faces ijk and ijl.
TET_EDGES = [(0, 1, 2, 3), (0, 2, 1, 3), (0, 3, 1, 2), (1, 2, 0, 3), (1, 3, 0, 2), (2, 3, 0, 1)]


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


def dihedral_angles(mesh):
    """The dihedral angles of every tetrahedron of a mesh (degrees), shape (M,6)."""
    return tet_dihedral_angles(*arrays(mesh))


def tet_volumes(mesh):
    """The signed volume of every tetrahedron (positive: positively oriented)."""
    points, tets = arrays(mesh)
    p = points[tets]
    return np.einsum("ij,ij->i", p[:, 1] - p[:, 0], np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0])) / 6.0


def dihedral_counts(mesh_or_angles, bin_deg=10):
    """Counts of all dihedral angles in bins of bin_deg degrees from 0 to 180 (as info()'s
    dihedral_histogram gives)."""
    a = dihedral_angles(mesh_or_angles) if hasattr(mesh_or_angles, "elements") else np.asarray(mesh_or_angles)
    counts, _ = np.histogram(a.ravel(), bins=np.arange(0, 180 + bin_deg, bin_deg))
    return counts


def plot_dihedral_histograms(series, ax=None, bin_deg=10, title="dihedral angle histogram", log=False):
    """series: {label: counts (info()'s dihedral_histogram["counts"]) or a tetrahedral mesh}: bars
    side by side, as fractions of all dihedral angles."""
    counts = {k: (dihedral_counts(s, bin_deg) if hasattr(s, "elements") else s) for k, s in series.items()}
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
    points, tets = arrays(mesh)
    p = points[tets]                                   # (M,4,3)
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
    the tetrahedron's minimum dihedral angle (or an element field's name, an array per tetrahedron,
    or None for edges only)."""
    from matplotlib.collections import PolyCollection
    points, tets = arrays(mesh)
    if ax is None:
        _, ax = plt.subplots(figsize=(10, 3))
    polys, cut = slice_polygons((points, tets), axis, value)
    label = None
    if color is None:
        pc = PolyCollection(polys, facecolors="none", edgecolors="k", linewidths=lw)
    else:
        if isinstance(color, str) and color == "min_dihedral":
            values, label = tet_dihedral_angles(points, tets[cut]).min(axis=1), "min dihedral (deg)"
            cmap = cmap or "RdYlGn"
            vmin = 0 if vmin is None else vmin
            vmax = 70.53 if vmax is None else vmax       # the regular tetrahedron's dihedral angle
        elif isinstance(color, str):
            values, label = np.asarray(mesh.element_fields[color])[cut], color
        else:
            values = np.asarray(color)[cut]
        pc = PolyCollection(polys, array=values, cmap=cmap or "viridis", edgecolors="k", linewidths=lw)
        pc.set_clim(vmin, vmax)
    ax.add_collection(pc)
    names = "xyz"
    keep = [a for a in range(3) if a != axis]
    ax.set_xlabel(names[keep[0]])
    ax.set_ylabel(names[keep[1]])
    lo, hi = points.min(axis=0), points.max(axis=0)
    ax.set_xlim(*(xlim or (lo[keep[0]], hi[keep[0]])))
    ax.set_ylim(*(ylim or (lo[keep[1]], hi[keep[1]])))
    ax.set_aspect("equal")
    if title:
        ax.set_title(title)
    if color is not None and colorbar:
        plt.colorbar(pc, ax=ax, shrink=0.8, label=label)
    return ax


def summary3(name, d):
    """One line from a 3D info dict."""
    return (f"{name:>24}: {d['elements']:6d} tetrahedra, {d['vertices']:6d} vertices, dihedrals "
            f"{d['min_dihedral_deg']:6.2f} .. {d['max_dihedral_deg']:6.2f} deg, valid {d['valid']}")
