#!/usr/bin/env python3
"""Writes the teaching notebooks (outputs stripped) from the cells below: edit here, then run
`python3 notebooks/make_notebooks.py`. Each notebook is a list of ("md", text) / ("code", text)."""
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

HERE = Path(__file__).resolve().parent

SETUP = """\
%matplotlib inline
import json
import numpy as np
import matplotlib.pyplot as plt
import evomesh_helper as em      # plotting; it also finds the module in build/python when needed
import evomesh
print("evomesh", evomesh.__version__, "from", evomesh.__file__)"""

NOTEBOOKS = {}

# ---------------------------------------------------------------------------------------------------
NOTEBOOKS["01-coarsening-and-swaps.ipynb"] = [
    ("md", """\
# 1. Coarsening by edge collapse, and Delaunay swaps

Baker's paper (section 2) adapts a mesh in two directions: **coarsening** removes points where the
mesh is finer than wanted, **enrichment** adds points where it is coarser. Coarsening is done by
*edge collapse*: the shortest edge of a too-small triangle is shrunk to one point, and the two
triangles sharing it disappear. Collapses alone leave poor triangles behind; a pass of **Delaunay
edge swaps** repairs much of that damage before any point is added.

This notebook uses the Python module `evomesh`, which runs the command's own code on meshes in
memory: mesh the duct with its disk finely (`evomesh.mesh_domain`), collapse edges only
(`mesh.coarsen(..., no_swap=True)`, the command's `evomesh coarsen --no-swap`), look at what the
collapses did to the angles, then swap back to a Delaunay mesh (`mesh.swap()`, `evomesh swap`). The
operators change the mesh in place and return the command's report as a dict; `mesh.info()` is the
dict of `evomesh info --json`."""),
    ("code", SETUP),
    ("md", """\
## A fine mesh of the duct

`evomesh.mesh_domain("disk-in-duct", size=H)` (the command's `evomesh mesh disk-in-duct --size H`)
builds a constrained Delaunay mesh of the duct [0,8] x [0,2] with a disk of diameter 0.5 at (1,1),
enriched by circumcenter insertion to edge length H. Every triangle is coloured by its smallest
angle: green is good (towards 60 degrees), red is poor."""),
    ("code", """\
fine_mesh = evomesh.mesh_domain("disk-in-duct", size=0.06)
fine = fine_mesh.info()
print(em.summary("fine", fine))
fig, ax = plt.subplots(figsize=(11, 3.2))
em.plot_mesh(fine_mesh, ax, lw=0.15, title="fine mesh, H = 0.06, coloured by minimum angle")"""),
    ("md", """\
## Collapse only

`mesh.coarsen(size=0.25, no_swap=True)` (`evomesh coarsen --size 0.25 --no-swap`) collapses the shortest edge of every triangle whose longest
edge is below 0.9 H, worst first. A collapse is refused when it would invert a triangle, break the link
condition, move a corner or a boundary too far, or create an angle under 20 degrees. Without the swaps
the surviving connectivity is whatever the collapses left: long thin triangles appear."""),
    ("code", """\
collapsed_mesh = fine_mesh.copy()        # the operators work in place: keep the fine mesh
collapse = collapsed_mesh.coarsen(size=0.25, no_swap=True)
collapsed = collapsed_mesh.info()
print("counts:", collapse["counts"])
print(em.summary("fine", fine))
print(em.summary("collapsed (no swaps)", collapsed))
fig, ax = plt.subplots(figsize=(11, 3.2))
em.plot_mesh(collapsed_mesh, ax, title="after the collapses, before any swap")"""),
    ("md", """\
Near the disk (zoom below) the collapses have left fans of needle-like triangles: the minimum angle
has fallen from about 30 degrees to the 20-degree floor the collapse rule allows, and the maximum
angle has risen well above 120."""),
    ("code", """\
fig, axs = plt.subplots(1, 2, figsize=(11, 4))
em.plot_mesh(fine_mesh, axs[0], xlim=(0, 2.5), ylim=(0, 2), title="fine", lw=0.2)
em.plot_mesh(collapsed_mesh, axs[1], xlim=(0, 2.5), ylim=(0, 2), title="collapsed")"""),
    ("md", """\
## Swap back to Delaunay

`mesh.swap()` (`evomesh swap`) applies Delaunay edge swaps (exact in-circle test, queue driven) until every interior
edge is locally Delaunay. In 2D the Delaunay triangulation maximises the minimum angle over all
triangulations of the same points, so swapping can only raise the smallest angle; in practice it also
lowers the largest one."""),
    ("code", """\
swapped_mesh = collapsed_mesh.copy()
swap = swapped_mesh.swap()
swapped = swapped_mesh.info()
print("swaps:", swap["counts"]["swaps"])
for name, d in [("fine", fine), ("collapsed", collapsed), ("collapsed + swaps", swapped)]:
    print(em.summary(name, d))
fig, axs = plt.subplots(1, 2, figsize=(11, 4))
em.plot_mesh(collapsed_mesh, axs[0], xlim=(0, 2.5), ylim=(0, 2), title="collapsed")
em.plot_mesh(swapped_mesh, axs[1], xlim=(0, 2.5), ylim=(0, 2), title="collapsed, then swapped")"""),
    ("md", """\
## Angle histograms

The histograms come straight from `mesh.info()` (`angle_histogram["counts"]`, 10-degree bins, as
`evomesh info --json` gives them), shown as fractions of all angles. The collapses spread the angles
towards both ends; the swaps pull them back towards 60 degrees. The last line recomputes the swapped
mesh's histogram with numpy from its arrays (`mesh.points`, `mesh.elements`) as a check."""),
    ("code", """\
em.plot_histograms({"fine": fine["angle_histogram"]["counts"],
                    "collapsed": collapsed["angle_histogram"]["counts"],
                    "swapped": swapped["angle_histogram"]["counts"]}, title="all angles of each mesh")
plt.show()
assert list(em.histogram_counts(swapped_mesh)) == swapped["angle_histogram"]["counts"]
print("numpy histogram of the swapped mesh matches info()")"""),
    ("md", """\
## What must hold

The swaps never lower the minimum angle, and the swapped mesh is valid (every triangle positively
oriented, the boundary and tags intact, as `info()` and the checker `mesh.check()` say)."""),
    ("code", """\
assert swapped["min_angle_deg"] >= collapsed["min_angle_deg"], (swapped["min_angle_deg"], collapsed["min_angle_deg"])
assert swapped["max_angle_deg"] <= collapsed["max_angle_deg"]
assert swapped["valid"] and not swapped["problems"] and swapped_mesh.check() == []
assert swapped["elements"] == collapsed["elements"]      # a swap changes connectivity, not counts
print("ok: min angle", round(collapsed["min_angle_deg"], 2), "->", round(swapped["min_angle_deg"], 2),
      "; max angle", round(collapsed["max_angle_deg"], 2), "->", round(swapped["max_angle_deg"], 2))"""),
]

# ---------------------------------------------------------------------------------------------------
NOTEBOOKS["02-length-density-and-enrichment.ipynb"] = [
    ("md", """\
# 2. The length density function and mesh enrichment

Section 3 of the paper: the wanted edge length is a **length density function** rho defined over the
domain. Without a solution to adapt to, rho comes from the boundary: at each boundary vertex rho is
the mean length of its boundary edges, and inside the domain rho solves **Laplace's equation** with
those boundary values (P1 finite elements on the current mesh), so the size varies smoothly from a
finely resolved body to a coarse outer boundary.

The mesh is then **enriched** until every triangle is small enough for rho and well shaped, by
inserting points through a constrained Delaunay cavity. Two placements: **CPI**, the circumcenter of
the bad triangle (with off-centers and encroachment splits, as in Ruppert's method), and Rebay's
**Voronoi-segment** insertion, a point on the Voronoi edge that gives a new triangle of the wanted size.

Everything runs through the Python module `evomesh` (the command's code, in memory): `mesh.coarsen`,
`mesh.refine(method=...)`, `evomesh.mesh_domain`; the keywords are the command's options."""),
    ("code", SETUP),
    ("md", """\
## A mesh with a graded boundary

To get a graded boundary: mesh the duct finely, then coarsen to H = 0.3. The collapses keep the
curved disk boundary fine (a collapse may move the boundary by at most 0.1 of the new edge length)
while the straight walls coarsen freely. The interior is then refined by `mesh.refine` with
**`size_from="boundary"`** and no size: rho is the paper's, from the boundary by Laplace. (With no
size option at all, `refine` keeps the grading the mesh carries, here the coarsening's uniform 0.3.)"""),
    ("code", """\
graded = evomesh.mesh_domain("disk-in-duct", size=0.06)
graded.coarsen(size=0.3)                  # in place: the fine mesh becomes the graded one
print(em.summary("graded boundary", graded.info()))
fig, ax = plt.subplots(figsize=(11, 3.2))
em.plot_mesh(graded, ax, title="coarsened: fine on the disk, coarse on the walls")"""),
    ("code", """\
cpi = graded.copy()
cpi_report = cpi.refine(method="cpi", size_from="boundary")
print("rho from:", cpi_report["rho"], "; counts:", cpi_report["counts"])
rho = em.rho(cpi)                         # carried with the mesh; written as the point data "rho"
print(f"rho ranges {rho.min():.3f} .. {rho.max():.3f}")
fig, axs = plt.subplots(2, 1, figsize=(11, 6.5))
em.plot_mesh(cpi, axs[0], color=rho, edges=False, shading="gouraud", cmap="viridis",
             title="rho (carried with the refined mesh): Laplace from the boundary edge lengths")
axs[0].tricontour(em.triangulation(cpi), rho, levels=10, colors="w", linewidths=0.5)
em.plot_mesh(cpi, axs[1], title="CPI-refined mesh, coloured by minimum angle")"""),
    ("md", """\
The contours of rho are those of a harmonic function: rho is smallest on the disk (its edges are
short), largest on the walls, and has no interior extremum. The triangles follow it: small around the
disk, growing smoothly towards the walls and the outflow.

## CPI against Voronoi-segment insertion, same input, same rho"""),
    ("code", """\
vor = graded.copy()
vor.refine(method="voronoi", size_from="boundary")
results = {"cpi": cpi.info(), "voronoi": vor.info()}
for k, d in results.items():
    print(em.summary(k, d))
fig, axs = plt.subplots(1, 2, figsize=(12, 4))
em.plot_mesh(cpi, axs[0], xlim=(0, 3), ylim=(0, 2), title="CPI")
em.plot_mesh(vor, axs[1], xlim=(0, 3), ylim=(0, 2), title="Voronoi segment")"""),
    ("code", """\
em.plot_histograms({k: d["angle_histogram"]["counts"] for k, d in results.items()},
                   title="angles, graded rho")
plt.show()
def share_50_70(mesh):
    a = em.angles(mesh).ravel()
    return np.mean((a >= 50) & (a <= 70))
print(f"angles within 50-70 deg: CPI {share_50_70(cpi):.0%}, Voronoi {share_50_70(vor):.0%}")
ratio = results["voronoi"]["elements"] / results["cpi"]["elements"]
print(f"triangles: Voronoi / CPI = {ratio:.2f}")"""),
    ("md", """\
Voronoi-segment insertion places each point on a Voronoi edge so that the new triangle has the wanted
size and a near-equilateral shape; CPI puts it at the circumcenter of the bad triangle. Both stop at the
same 30-degree shape bound. On this small, strongly graded mesh the two histograms are close, and the
Voronoi-segment mesh has noticeably more triangles than CPI's (the numbers above): each of its points
makes one triangle of the local size, and where rho changes quickly (from about 0.1 on the disk to
about 0.6 at the walls) the frontal placement packs the transition more densely. The count comparison below is therefore made where the two should agree, on a uniform rho,
where the Voronoi-segment mesh is also the more regular one (compare the 50-70 degree shares).

## The same comparison on a uniform rho

`evomesh.mesh_domain("disk-in-duct", size=0.15, method="cpi"|"voronoi")` (`evomesh mesh disk-in-duct
--size 0.15 --method cpi|voronoi`): the same domain, the same target edge length everywhere."""),
    ("code", """\
uniform, uniform_mesh = {}, {}
for m in ["cpi", "voronoi"]:
    uniform_mesh[m] = evomesh.mesh_domain("disk-in-duct", size=0.15, method=m)
    uniform[m] = uniform_mesh[m].info()
    print(em.summary(f"uniform, {m}", uniform[m]),
          f"; angles in 50-70 deg: {share_50_70(uniform_mesh[m]):.0%}")
fig, axs = plt.subplots(2, 1, figsize=(11, 6.5))
for ax, m in zip(axs, uniform):
    em.plot_mesh(uniform_mesh[m], ax, title=f"H = 0.15, {m}")
plt.show()
em.plot_histograms({m: d["angle_histogram"]["counts"] for m, d in uniform.items()}, title="angles, uniform rho");"""),
    ("md", """\
## What must hold

Both methods reach a minimum angle of at least 28 degrees (the refinement's shape bound is 30; the
paper's requirement for a usable mesh is well under it, 25), on the graded and on the uniform rho, and
on the same domain with the same uniform rho the two triangle counts agree within 15%."""),
    ("code", """\
for label, group in [("graded", results), ("uniform", uniform)]:
    for m, d in group.items():
        assert d["valid"], (label, m)
        assert d["min_angle_deg"] >= 28 and d["min_angle_deg"] >= 25, (label, m, d["min_angle_deg"])
n_cpi, n_vor = uniform["cpi"]["elements"], uniform["voronoi"]["elements"]
assert abs(n_vor - n_cpi) <= 0.15 * n_cpi, (n_cpi, n_vor)
print(f"ok: uniform counts CPI {n_cpi}, Voronoi {n_vor} ({(n_vor - n_cpi) / n_cpi:+.1%})")"""),
]

# ---------------------------------------------------------------------------------------------------
NOTEBOOKS["03-static-adaptation.ipynb"] = [
    ("md", """\
# 3. Static adaptation to an error estimator

Section 4 of the paper. Given an error estimator E at the vertices (here the vorticity of two vortices
shed behind a cylinder), with mean E-bar and standard deviation sigma over the mesh:

- where E exceeds E-bar + lambda sigma, with e = (E - E-bar - lambda sigma) / sigma (**eq 1**), the
  length density is reduced: rho_new = rho / (1 + alpha min(e, 1)) (**eq 2**);
- where E is below E-bar - mu sigma, with e = (E-bar - mu sigma - E) / sigma (**eq 3**), it is
  increased: rho_new = rho (1 + alpha min(e, 1)) (**eq 4**).

Then the mesh is coarsened where it is finer than rho_new, swapped, and enriched where it is coarser.
lambda and mu set the thresholds, alpha the strength (at most a factor 1 + alpha per adaptation).

`evomesh demo cylinder-channel` moves two vortices through the Schäfer-Turek channel and adapts the mesh
at every time step (the paper's figures 2-6). A demo has no operator of its own in the Python module:
`evomesh.command("demo", "cylinder-channel", out=DIR, ...)` runs the command in this process (no
subprocess), writing its frames and `report.json`; the frames are read back with `evomesh.read`. The
operator itself, `mesh.adapt(error=...)`, is used on a mesh of our own further down."""),
    ("code", SETUP + "\nW = em.workdir('03')\nSTEPS = 6"),
    ("code", """\
evomesh.command("demo", "cylinder-channel", out=W / "base", steps=STEPS, quiet=True)
rep = json.loads((W / "base" / "report.json").read_text())
print("base edge length", rep["base_size"], "; base density", round(rep["base_density"], 1),
      "(vertices per unit area of the base mesh)")
print(em.summary("initial", rep["initial"]))
for s in rep["steps"]:
    dens = ", ".join(f"({v['x']:.2f},{v['y']:.2f}): {v['density'] / rep['base_density']:.1f}x" for v in s["vortices"])
    print(f"step {s['step']}: {s['elements']} triangles, min angle {s['min_angle_deg']:.1f}; near vortices {dens}")"""),
    ("md", """\
## The frames

Each frame is the adapted mesh at one time step, coloured by the vorticity it was adapted to; the
crosses are the vortex centres from `report.json`. The fine patches travel with the vortices, and the
region a vortex has left coarsens back to the base size: refinement is never compounded, rho is
recomputed from the base each step."""),
    ("code", """\
frames = sorted((W / "base").glob("frame_*.vtu"))
show = [0, len(frames) // 2, len(frames) - 1]
fig, axs = plt.subplots(len(show), 1, figsize=(11, 2.6 * len(show)))
for ax, i in zip(axs, show):
    mesh = evomesh.read(frames[i])             # a TriMesh with the vertex field "vorticity"
    em.plot_mesh(mesh, ax, color="vorticity", cmap="coolwarm", lw=0.1, title=f"step {i}: {len(mesh)} triangles")
    for v in rep["steps"][i]["vortices"]:
        ax.plot(v["x"], v["y"], "k+", ms=12, mew=2)
plt.tight_layout()"""),
    ("code", """\
steps = [s["step"] for s in rep["steps"]]
fig, ax = plt.subplots(figsize=(7, 3))
for k in range(len(rep["steps"][0]["vortices"])):
    ax.plot(steps, [s["vortices"][k]["density"] / rep["base_density"] for s in rep["steps"]], "o-", label=f"vortex {k}")
ax.axhline(3, color="r", ls="--", label="3x base")
ax.set_xlabel("time step"); ax.set_ylabel("density near centre / base"); ax.legend(); ax.set_ylim(0, None);"""),
    ("md", """\
## The same adaptation on a mesh of our own: `mesh.adapt`

The operator behind each step is `mesh.adapt(error="E", lambda_=..., mu=..., alpha=..., passes=...)`
(`evomesh adapt --error E`; `lambda_` because `lambda` is Python's): eqs 1-4 applied to a base rho,
then coarsening, swaps and enrichment, `passes` times. Here: the channel meshed at the demo's base
edge length (`evomesh.mesh_domain("cylinder-channel", size=...)`), the estimator E the sum of two
Gaussian vortices of core radius 0.03 (the demo's analytic vorticity) at the centres of step 0, set
as a vertex field with numpy, and `size=` for a uniform base rho. E travels with the rule
"interpolate": new vertices take it from their neighbours (the demo recomputes its analytic field
instead)."""),
    ("code", """\
channel = evomesh.mesh_domain("cylinder-channel", size=rep["base_size"])
base_channel = channel.copy()
centres = np.array([(v["x"], v["y"]) for v in rep["steps"][0]["vortices"]])

def vorticity(points, core=0.03):
    return sum(np.exp(-((points - c) ** 2).sum(axis=1) / core**2) for c in centres)

channel.vertex_fields["E"] = vorticity(channel.points)
adapt_report = channel.adapt(error="E", size=rep["base_size"])     # lambda = mu = alpha = 1, 3 passes
print("counts:", adapt_report["counts"], "; E's rule:", channel.vertex_fields.rule("E"))
print(em.summary("base", base_channel.info()))
print(em.summary("adapted to E", channel.info()))
fig, axs = plt.subplots(1, 2, figsize=(13, 3.6))
zoom = dict(xlim=(centres[:, 0].min() - 0.15, centres[:, 0].max() + 0.15), ylim=(0, 0.41))
em.plot_mesh(base_channel, axs[0], lw=0.15, title=f"base: {len(base_channel)} triangles", **zoom)
em.plot_mesh(channel, axs[1], color="E", cmap="coolwarm", lw=0.15,
             title=f"mesh.adapt(error='E'): {len(channel)} triangles", **zoom)
for ax in axs:
    ax.plot(centres[:, 0], centres[:, 1], "k+", ms=12, mew=2)
plt.tight_layout()"""),
    ("md", """\
## lambda, mu and alpha side by side

Three short runs of the demo per parameter (`steps=2`), everything else at its default (1); each panel is the
last frame coloured by its rho (dark: small target length), the crosses the vortex centres (with
2 steps the vortices cross the channel in two jumps, so they sit near the outflow). Larger **lambda**
raises the threshold of eq 1: fewer vertices qualify, the refined patch shrinks. Larger **mu** lowers
the threshold of eq 3: less of the quiet flow is coarsened. Larger **alpha** makes each change of rho
stronger (eqs 2 and 4): a finer core and a coarser far field.

The mu values are small on purpose: the vorticity is nearly zero over most of the channel, so its
standard deviation is large against its mean and E-bar - mu sigma is already below zero (nothing can be
coarsened, eq 4 never applies) once mu exceeds about 0.2. Only near mu = 0 does the quiet flow coarsen
below the base mesh."""),
    ("code", """\
variants = {"lambda": [0.25, 1, 3], "mu": [0, 0.1, 1], "alpha": [0.25, 1, 3]}
fig, axs = plt.subplots(3, 3, figsize=(16, 4.5))
table = []
for row, (name, values) in enumerate(variants.items()):
    for col, value in enumerate(values):
        out = W / f"{name}_{value}"
        evomesh.command("demo", "cylinder-channel", out=out, steps=2, quiet=True, **{name: value})
        r = json.loads((out / "report.json").read_text())
        last = r["steps"][-1]
        mesh = evomesh.read(sorted(out.glob("frame_*.vtu"))[-1])
        em.plot_mesh(mesh, axs[row, col], color="rho", cmap="magma", vmin=0.005, vmax=0.035, lw=0.05,
                     shading="gouraud", colorbar=False,
                     title=f"{name} = {value}: {last['elements']} triangles")
        for v in last["vortices"]:
            axs[row, col].plot(v["x"], v["y"], "c+", ms=8)
        peak = max(v["density"] for v in last["vortices"]) / r["base_density"]
        table.append((name, value, last["elements"], peak))
em.shared_colorbar(fig, axs, cmap="magma", vmin=0.005, vmax=0.035, label="rho (target edge length)"); plt.show()
print(f"{'parameter':>10} {'value':>6} {'triangles':>10} {'peak density / base':>20}")
for name, value, n, peak in table:
    print(f"{name:>10} {value:>6} {n:>10} {peak:>20.1f}")"""),
    ("md", """\
## What must hold (the paper's figure)

At every time step the vertex density near each vortex centre is at least three times the base
density."""),
    ("code", """\
for s in rep["steps"]:
    for k, v in enumerate(s["vortices"]):
        assert v["density"] >= 3 * rep["base_density"], (s["step"], k, v["density"], rep["base_density"])
    assert s["valid"]
print("ok: every vortex at every step refined to >= 3x the base density")"""),
]

# ---------------------------------------------------------------------------------------------------
NOTEBOOKS["04-dynamic-adaptation.ipynb"] = [
    ("md", """\
# 4. Dynamic adaptation: a disk moved along a duct

Sections 5, 6 and 8 of the paper, figures 7-11. The boundary moves, so the mesh must follow. Each
**cycle**: move the mesh (the body moves, the interior points follow by one of three movement schemes),
then adapt it: coarsen where elements are too small, too distorted (small singular value of the
deformation, section 8) or too poor; swap; split the boundary; recompute rho; enrich.

The movement schemes (section 6): **jacobi**, Jacobi iterations on an edge-spring system (eqs 10-11);
**laplace**, Laplace's equation for the displacement with a variable diffusivity (eq 5); **elastic**,
linear elasticity (eqs 6-9). A monitor checks sigma_min of every element's deformation against 0.1
and cuts the step when it falls under (halving it, or following the secant of sigma_min; after a
success the next step doubles).

`evomesh demo disk-in-duct` moves the disk (diameter 0.5) one diameter per cycle, 7 cycles. The
Python module runs it in this process with `evomesh.command("demo", "disk-in-duct", out=DIR, ...)`
(the demo's own settings, its frames and `report.json` in DIR); further down, `evomesh.Cycle` steps
the same kind of cycle one elementary operation at a time on a module mesh."""),
    ("code", SETUP + "\nW = em.workdir('04')"),
    ("code", """\
evomesh.command("demo", "disk-in-duct", out=W / "jacobi", scheme="jacobi", quiet=True)
rep = json.loads((W / "jacobi" / "report.json").read_text())
frames = sorted((W / "jacobi").glob("frame_*.vtu"))
print(len(frames), "frames;", len(rep["cycles"]), "cycles")
print(em.summary("initial", rep["initial"]))
print(em.summary("final", rep["final"]))"""),
    ("md", """\
## Figures 7-11

Frame 0 is the initial mesh (fig 7); frame 1 is after the first move (fig 8): the elements ahead of
the disk are compressed, those behind stretched; frame 2 after the first coarsening (fig 9): the
squashed and stretched elements have been removed; frame 6 at the end of the first cycle, after
swapping, boundary enrichment, rho and interior enrichment (fig 10); the last frame after 7 cycles
(fig 11). The right column zooms on the disk."""),
    ("code", """\
figs = [(0, "fig 7: initial"), (1, "fig 8: after the first move"), (2, "fig 9: after the first coarsening"),
        (6, "fig 10: after the first cycle"), (len(frames) - 1, "fig 11: after 7 cycles")]
fig, axs = plt.subplots(len(figs), 2, figsize=(14, 2.9 * len(figs)), gridspec_kw={"width_ratios": [3, 1]})
for (i, title), (a, b) in zip(figs, axs):
    mesh = evomesh.read(frames[i])
    em.plot_mesh(mesh, a, lw=0.15, colorbar=False, title=f"frame {i}, {title}: {len(mesh)} triangles")
    cx = 1.0 + 0.5 * min(i // 6 + (1 if i % 6 else 0), 7) if i else 1.0
    em.plot_mesh(mesh, b, lw=0.3, xlim=(cx - 0.8, cx + 0.8), ylim=(0.2, 1.8), colorbar=False)
em.shared_colorbar(fig, axs)     # every panel coloured by its triangles' minimum angle"""),
    ("md", """\
## Quality per cycle

The minimum and maximum angles of the mesh at the end of every cycle (`cycles[k].min_angle_deg`,
`max_angle_deg`), against the initial mesh (dashed): the adaptation keeps the quality where it started
through all seven moves."""),
    ("code", """\
cyc = [c["cycle"] for c in rep["cycles"]]
fig, axs = plt.subplots(1, 2, figsize=(11, 3))
axs[0].plot(cyc, [c["min_angle_deg"] for c in rep["cycles"]], "o-")
axs[0].axhline(rep["initial"]["min_angle_deg"], ls="--", color="gray")
axs[0].set_title("minimum angle (deg)")
axs[1].plot(cyc, [c["max_angle_deg"] for c in rep["cycles"]], "o-", color="C3")
axs[1].axhline(rep["initial"]["max_angle_deg"], ls="--", color="gray")
axs[1].set_title("maximum angle (deg)")
for ax in axs:
    ax.set_xlabel("cycle")"""),
    ("md", """\
## One operation at a time: `evomesh.Cycle`

`evomesh.Cycle(mesh, observer=f, tag=..., translate=..., cycles=...)` is the cycle of `mesh.move` (and
of `evomesh move`) on a module mesh, held open: every `step()` makes one elementary attempt (a
movement sub-step, a collapse, a swap, a boundary split, an insertion) and returns "applied",
"refused" or "done"; `cycle.stage` is the stage it is in, and the observer is called with every
attempt as a dict (its kind, stage, whether it was applied and, if not, why). A refused attempt
teaches as much as an applied one: a movement sub-step refused because it would invert an element is
the monitor of section 8 at work, and the next sub-step is shorter.

Here a fresh mesh of the duct at the default size, the disk (boundary tag "body") moved one diameter in
one cycle with `move`'s defaults (not the demo's settings, so the counts differ from the demo's first
cycle), and a copy of the mesh kept at the end of every stage. A move that stops short (the monitor's
sigma_min close to its limit) is finished in a further round of the same cycle, and the cycle ends
with settling rounds that coarsen and enrich again with nothing moved (`settle`, default 2)."""),
    ("code", """\
from collections import Counter
mesh = evomesh.mesh_domain("disk-in-duct")
start = mesh.copy()
events = []
cycle = evomesh.Cycle(mesh, observer=events.append, tag="body", translate=(0.5, 0), cycles=1)
snapshots = []                                 # (stage, copy of the mesh when the stage ended)
while True:
    stage = cycle.stage
    status = cycle.step()
    if status == "done" or cycle.stage != stage:
        snapshots.append((stage, mesh.copy()))
    if status == "done":
        break
print("stages in the order they ran:", " ".join(s for s, _ in snapshots))
print(len(events), "attempts; the cycle's record:", {k: round(v, 3) if isinstance(v, float) else v
                                                     for k, v in cycle.records[0].items()})
tally = Counter((e["stage"], e["kind"], "applied" if e["applied"] else "refused: " + e["refusal"]) for e in events)
for (stage, kind, what), n in sorted(tally.items()):
    print(f"{stage:>8} {kind:>15} {n:5d}  {what}")"""),
    ("md", """\
The mesh after the first move, after the first coarsening and at the end of the cycle, around the disk
(it started at x = 1 and ends at 1.5). Stepping changes nothing in what is done: `mesh.move` with the
same options on a copy of the starting mesh gives the same points and triangles, bit for bit."""),
    ("code", """\
first = {s: m for s, m in reversed(snapshots)}          # the first snapshot of each stage
shown = [(start, "start"), (first["move"], "after the first move"), (first["coarsen"], "after the first coarsening"),
         (mesh, "end of the cycle")]
fig, axs = plt.subplots(1, len(shown), figsize=(16, 3.4))
for ax, (m, title) in zip(axs, shown):
    em.plot_mesh(m, ax, lw=0.3, colorbar=False, xlim=(0.4, 2.1), ylim=(0.3, 1.7), title=f"{title}: {len(m)} triangles")
em.shared_colorbar(fig, axs); plt.show()
moved = start.copy()
moved.move(tag="body", translate=(0.5, 0), cycles=1)
assert np.array_equal(moved.points, mesh.points) and np.array_equal(moved.elements, mesh.elements)
assert mesh.check() == []
print("mesh.move gives the stepped cycle's mesh; the mesh is valid")"""),
    ("md", """\
## The three movement schemes

The same demo with `scheme="laplace"` and `scheme="elastic"` (`--scheme laplace|elastic`). Compared per cycle: **sigma_min**, the
smallest singular value of any element's deformation matrix during the move (section 8; 1 is a rigid
motion, 0 a collapsed element), and the **adaptation share**, the fraction of the cycle's time spent
adapting rather than moving. The smoother schemes deform the elements less than Jacobi's edge
springs (a larger sigma_min: Laplace and elasticity solve a global problem per round, Jacobi sweeps a
band around the body), which the assert below checks."""),
    ("code", """\
reports = {"jacobi": rep}
for s in ["laplace", "elastic"]:
    evomesh.command("demo", "disk-in-duct", out=W / s, scheme=s, quiet=True)
    reports[s] = json.loads((W / s / "report.json").read_text())
fig, axs = plt.subplots(1, 2, figsize=(11, 3))
for s, r in reports.items():
    axs[0].plot([c["cycle"] for c in r["cycles"]], [c["sigma_min"] for c in r["cycles"]], "o-", label=s)
    axs[1].plot([c["cycle"] for c in r["cycles"]], [c["adaptation_share"] for c in r["cycles"]], "o-", label=s)
axs[0].axhline(0.1, color="r", ls="--", label="monitor limit")
axs[0].set_title("sigma_min of the move"); axs[1].set_title("adaptation share of the cycle")
for ax in axs:
    ax.set_xlabel("cycle"); ax.legend()
plt.show()
print(f"{'scheme':>8} {'initial angles':>16} {'final angles':>16} {'min sigma_min':>14} {'adaptation share':>17}")
for s, r in reports.items():
    print(f"{s:>8} {r['initial']['min_angle_deg']:7.1f}-{r['initial']['max_angle_deg']:6.1f}  "
          f"{r['final']['min_angle_deg']:7.1f}-{r['final']['max_angle_deg']:6.1f}  "
          f"{min(c['sigma_min'] for c in r['cycles']):14.2f} {r['adaptation_share']:17.0%}")"""),
    ("md", """\
The adaptation shares are timings, so they vary from run to run and machine to machine, and on this
small mesh (about 1500 triangles) they do not order the schemes: moving is so cheap with every scheme
that adaptation takes most of each cycle (a timing: not asserted). On a large mesh the movement's cost separates
them (the README's speed section: the share at 1.1e6 triangles).

## What must hold

With every scheme, 7 cycles complete, the final mesh is valid, and its minimum angle is within 3 degrees
of the initial mesh's; Laplace and elasticity keep a larger sigma_min than Jacobi."""),
    ("code", """\
smallest = {s: min(c["sigma_min"] for c in r["cycles"]) for s, r in reports.items()}
assert smallest["laplace"] > smallest["jacobi"] and smallest["elastic"] > smallest["jacobi"], smallest
for s, r in reports.items():
    assert r["ok"] and len(r["cycles"]) == 7, s
    assert r["final"]["valid"], s
    drop = r["initial"]["min_angle_deg"] - r["final"]["min_angle_deg"]
    assert abs(drop) <= 3, (s, r["initial"]["min_angle_deg"], r["final"]["min_angle_deg"])
    print(f"ok: {s}: min angle {r['initial']['min_angle_deg']:.2f} -> {r['final']['min_angle_deg']:.2f}")"""),
]

# ---------------------------------------------------------------------------------------------------
NOTEBOOKS["05-deformation-measures.ipynb"] = [
    ("md", """\
# 5. Measuring element deformation: singular values

Section 8 of the paper, eqs 14-18. For a triangle with vertices x_0, x_1, x_2 the **edge matrix** is
T = (x_1 - x_0, x_2 - x_0) (eq 14, the 2D form). After the mesh moves the edge matrix is T~, and the
**deformation matrix** A maps one to the other: T~ = A T, so A = T~ T^-1 (eq 17). Choosing another
corner as origin changes T by a unimodular matrix F that cancels (eq 18): A belongs to the element.

By the polar decomposition A = P U, U a rotation and P the symmetric positive definite *dilatation*;
the eigenvalues of P are the **singular values** of A, the square roots of the eigenvalues of A A^T.
A rotation has sigma_min = sigma_max = 1; a uniform scaling by s has both equal to s; sigma_min
approaching 0 means the element is collapsing, and the paper repeats a move with a smaller step when
any sigma falls below 0.1.

`evomesh deformation REF MOVED --out F.vtu` computes A for every element; the .vtu carries
`sigma_min`, `sigma_max` and `det_A` per element. The Python module has no operator for it (it compares
two meshes, it changes none): `evomesh.command("deformation", REF, MOVED, out=F)` runs the command in
this process, on files, and `evomesh.read(F).element_fields` gives the three arrays, from which the
summary (the extreme singular values, the inverted elements) is taken."""),
    ("code", SETUP + "\nW = em.workdir('05')"),
    ("md", """\
## A small reference mesh and its transformed copies

`evomesh.mesh_domain("square", size=0.25)` gives a small mesh of the unit square. Each copy keeps the
connectivity and maps every point by a 2x2 matrix M; since the map is linear, A = M for every element.
A copy is a module mesh built from arrays, `evomesh.TriMesh(points, elements, facets, facet_tags,
regions)`, written for the command with `mesh.write` (17 significant digits)."""),
    ("code", """\
ref = evomesh.mesh_domain("square", size=0.25)
ref.write(W / "ref.vtu")
print(len(ref), "triangles")

def copy_with_points(mesh, points):
    \"\"\"The mesh's connectivity, boundary tags and regions on other points.\"\"\"
    return evomesh.TriMesh(points, mesh.elements, mesh.facets, mesh.facet_tags, mesh.regions)

def deformation(ref_path, moved_path, out, threshold=0.1):
    \"\"\"`evomesh deformation REF MOVED --out OUT`, in this process, and its summary from OUT's cell data.\"\"\"
    evomesh.command("deformation", ref_path, moved_path, out=out, quiet=True)
    sig = evomesh.read(out)
    smin, smax, det = (sig.element_fields[k] for k in ("sigma_min", "sigma_max", "det_A"))
    return {"elements": len(sig), "sigma_min": smin.min(), "sigma_max": smax.max(),
            "inverted": int((det <= 0).sum()), "below_threshold": int((smin < threshold).sum()), "mesh": sig}

def transformed(name, M):
    moved = copy_with_points(ref, ref.points @ np.asarray(M, dtype=float).T)
    moved.write(W / f"{name}.vtu")
    return moved, W / f"{name}.vtu"

t = np.radians(30)
s = 0.75
cases = {
    "rotation 30 deg": [[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]],
    "uniform scaling 2": [[2, 0], [0, 2]],
    f"shear s = {s}": [[1, s], [0, 1]],
    "stretch 2 x 0.5": [[2, 0], [0, 0.5]],
}
results = {}
for name, M in cases.items():
    moved, path = transformed(name.replace(" ", "_").replace("=", ""), M)
    results[name] = deformation(W / "ref.vtu", path, W / ("sigma_" + path.name))
    results[name]["moved"] = moved
    print(f"{name:>18}: sigma_min {results[name]['sigma_min']:.12f}, sigma_max {results[name]['sigma_max']:.12f}")"""),
    ("code", """\
fig, axs = plt.subplots(1, len(cases) + 1, figsize=(16, 3.6))
em.plot_mesh(ref, axs[0], color=None, title="reference")
for ax, (name, r) in zip(axs[1:], results.items()):
    em.plot_mesh(r["mesh"], ax, color="sigma_min", vmin=0, vmax=2, cmap="plasma", colorbar=False,
                 title=f"{name}\\nsigma {r['sigma_min']:.3f}, {r['sigma_max']:.3f}")
em.shared_colorbar(fig, axs[1:], cmap="plasma", vmin=0, vmax=2, label="sigma_min of the element")"""),
    ("md", """\
## The same numbers by hand (eq 17)

For one triangle: T from the reference points, T~ from the moved ones, A = T~ T^-1, singular values by
numpy's SVD and, as the paper puts it, the square roots of the eigenvalues of A A^T. For the shear
[[1, s], [0, 1]], A A^T = [[1 + s^2, s], [s, 1]] has eigenvalues whose square roots are
(sqrt(s^2 + 4) +- s) / 2."""),
    ("code", """\
def edge_matrix(p, tri):
    x0, x1, x2 = p[tri]
    return np.column_stack([x1 - x0, x2 - x0])      # eq 14 in 2D

moved = results[f"shear s = {s}"]["moved"]
tri = ref.elements[0]
T, Tt = edge_matrix(ref.points, tri), edge_matrix(moved.points, tri)
A = Tt @ np.linalg.inv(T)                            # eq 17
print("A =\\n", A.round(12))
print("svd:", np.linalg.svd(A, compute_uv=False))
print("sqrt(eig(A A^T)):", np.sqrt(np.linalg.eigvalsh(A @ A.T))[::-1])
print("formula:", ((np.sqrt(s**2 + 4) + s) / 2, (np.sqrt(s**2 + 4) - s) / 2))
# eq 18: another corner as origin gives the same A
tri2 = np.roll(tri, 1)
A2 = edge_matrix(moved.points, tri2) @ np.linalg.inv(edge_matrix(ref.points, tri2))
print("same A from another corner:", np.allclose(A, A2))"""),
    ("md", """\
## A non-uniform deformation

A map that is not linear, x -> (x + 0.25 sin(pi y), y + 0.2 x^2), on a finer square: now A differs
from element to element. sigma_min (left) shows where elements are compressed, sigma_max (right)
where they are stretched."""),
    ("code", """\
fine = evomesh.mesh_domain("square", size=0.06)
fine.write(W / "ref_fine.vtu")
x, y = fine.points[:, 0], fine.points[:, 1]
p = np.column_stack([x + 0.25 * np.sin(np.pi * y), y + 0.2 * x**2])
copy_with_points(fine, p).write(W / "wavy.vtu")
wavy = deformation(W / "ref_fine.vtu", W / "wavy.vtu", W / "sigma_wavy.vtu")
print({k: wavy[k] for k in ["elements", "sigma_min", "sigma_max", "inverted", "below_threshold"]})
sig = wavy["mesh"]
fig, axs = plt.subplots(1, 2, figsize=(12, 4.5))
em.plot_mesh(sig, axs[0], color="sigma_min", cmap="plasma", lw=0.1, title="sigma_min")
em.plot_mesh(sig, axs[1], color="sigma_max", cmap="plasma", lw=0.1, title="sigma_max")"""),
    ("md", """\
## What must hold

Rotation: sigma_min = sigma_max = 1; uniform scaling by 2: both 2; shear [[1, s], [0, 1]]:
(sqrt(s^2 + 4) +- s) / 2; all to 1e-9, in the summary and in every element of the .vtu. (The values
above agree with the exact ones to about 1e-15: `mesh.write` keeps 17 significant digits of the moved
coordinates, so only the arithmetic of T~ T^-1 and of the singular values rounds. Written with
meshio's ASCII writer, which keeps about 11, they were some 1e-11 off.)"""),
    ("code", """\
def check(name, lo, hi, tol=1e-9):
    r = results[name]
    assert abs(r["sigma_min"] - lo) <= tol and abs(r["sigma_max"] - hi) <= tol, (name, r["sigma_min"], r["sigma_max"])
    assert np.allclose(r["mesh"].element_fields["sigma_min"], lo, atol=tol, rtol=0), name
    assert np.allclose(r["mesh"].element_fields["sigma_max"], hi, atol=tol, rtol=0), name
    assert r["inverted"] == 0
check("rotation 30 deg", 1, 1)
check("uniform scaling 2", 2, 2)
check(f"shear s = {s}", (np.sqrt(s**2 + 4) - s) / 2, (np.sqrt(s**2 + 4) + s) / 2)
check("stretch 2 x 0.5", 0.5, 2)
print("ok")"""),
]


# ---------------------------------------------------------------------------------------------------
NOTEBOOKS["06-three-dimensions.ipynb"] = [
    ("md", """\
# 6. Three dimensions: slivers, and a sphere moved through a box

Section 2 of the paper, in its three-dimensional form. A **sliver** is a tetrahedron whose four
vertices lie close to one plane while no edge is short: its volume is zero or nearly so, yet the ratio
of its circumradius R to its average edge length L is O(1) [2]. Typically two opposite edges carry
dihedral angles near 180 degrees and the other four near 0.

Why Delaunay refinement leaves slivers: four points spread around the equator of a sphere that holds no
other point form a perfectly good Delaunay tetrahedron, however flat. In 2D the Delaunay triangulation
maximises the minimum angle, in 3D it has no such property; and circumcenter insertion (CPI) removes
the elements whose R is large against their *shortest* edge, which a sliver's is not. Slivers
"are not necessarily removed during mesh enrichment", so the paper removes them by **edge/face swaps**
[3]: the tetrahedra are sorted by the ratio of circumradius to inradius, every one with a maximum
dihedral angle above 120 degrees is a candidate, and the two edges with the largest dihedral angles are
tried in turn for removal (edge removal, n tetrahedra to 2n - 4; face swap, 2 to 3). Where the
non-convexity of the ensemble blocks every swap, a new point is placed inside it and the swaps are
tried again [3].

Then the dynamic cycle of sections 5-8 in 3D: `evomesh demo sphere-in-box` moves a sphere of radius
0.25 one diameter per cycle along the box [0,4] x [0,1] x [0,1], adapting the tetrahedral mesh after
every move.

Everything goes through the Python module `evomesh`: `evomesh.read` gives a TetMesh (`.points`,
`.elements` the tetrahedra, `.facets` / `.facet_tags` the boundary triangles), `mesh.refine` and
`evomesh.mesh_domain` run the command's code in memory, and the demo, which has no operator of its
own, runs in this process through `evomesh.command("demo", ...)`."""),
    ("code", SETUP + "\nW = em.workdir('06')"),
    ("md", """\
## One sliver, by hand

Four points on the equator of the unit sphere, alternately lifted and lowered by 0.02: a Delaunay
tetrahedron (its circumsphere is empty, as nothing else is there), with R / L about 0.6, and a
small fraction of the volume of a regular tetrahedron with the same circumradius. The six dihedral angles (computed with numpy, `em.tet_dihedral_angles`) show the signature:
two near 180 degrees at the opposite edges that cross, four near 0."""),
    ("code", """\
h = 0.02
sliver = np.array([[1, 0, h], [0, 1, -h], [-1, 0, h], [0, -1, -h]], dtype=float)
dihedrals = em.tet_dihedral_angles(sliver, [[0, 1, 2, 3]])[0]
edges = [np.linalg.norm(sliver[i] - sliver[j]) for i, j, _, _ in em.TET_EDGES]
center = np.array([0, 0, 0.0])                      # equidistant from all four: the circumcenter
R = np.linalg.norm(sliver[0] - center)
vol = abs(np.dot(sliver[1] - sliver[0], np.cross(sliver[2] - sliver[0], sliver[3] - sliver[0]))) / 6
print("dihedral angles (deg):", dihedrals.round(1))
print(f"R / L = {R / np.mean(edges):.2f}, volume {vol:.4f} (a regular tetrahedron with this R: "
      f"{8 / (9 * np.sqrt(3)) * R**3:.3f})")
ax = plt.figure(figsize=(4, 4)).add_subplot(projection="3d")
for i, j, _, _ in em.TET_EDGES:
    ax.plot(*sliver[[i, j]].T, "k-")
ax.set_zlim(-1, 1); ax.set_title("a sliver: four nearly coplanar, well spaced points");"""),
    ("md", """\
## A Gmsh Delaunay mesh with slivers, before and after removal

`tests/data/core3d/box_slivers.msh` is the unit cube meshed by Gmsh's Delaunay algorithm at h = 0.2
with its optimizer off, so Delaunay's slivers stay in: dihedral angles from 1.35 to 177.8 degrees.
`mesh.refine(size=0.3)` (`evomesh refine --size 0.3`) asks for edges longer than the mesh already has,
so no point is added for size: what the operator does is the sliver removal alone (swaps first, point insertion where swaps are
blocked). The report gives the dihedral extremes before the removal, the counts of each operation, and
the final INFO with its `dihedral_histogram` (10-degree bins)."""),
    ("code", """\
gmsh_in = em.data_file("core3d/box_slivers.msh")
gmsh_before_mesh = evomesh.read(gmsh_in)
before = gmsh_before_mesh.info()
gmsh_after_mesh = gmsh_before_mesh.copy()          # refine works in place: keep the Gmsh mesh
gmsh = gmsh_after_mesh.refine(size=0.3)
after = gmsh["final"]
print(em.summary3("Gmsh Delaunay", before))
print(em.summary3("after sliver removal", after))
c = gmsh["counts"]
print(f"point insertions for size: {c['insertions']}; edge removals {c['edge_removals']}, face swaps "
      f"{c['face_swaps']}, boundary swaps {c['boundary_swaps']}, sliver insertions {c['sliver_insertions']}")
print("tetrahedra with a dihedral < 10 deg:", before["tets_below_10_deg"], "->", after["tets_below_10_deg"],
      "; > 170 deg:", before["tets_above_170_deg"], "->", after["tets_above_170_deg"])"""),
    ("md", """\
The histograms, as fractions of all dihedral angles, on a logarithmic scale so that the tails show: the
bins below 20 degrees and above 140 degrees, where the slivers' angles are, empty; the body of the
distribution (around 70 degrees, the regular tetrahedron's 70.53) hardly moves. The numpy recount from
the tetrahedra of each mesh (its `.points` and `.elements`) must equal the command's histogram."""),
    ("code", """\
assert list(em.dihedral_counts(gmsh_before_mesh)) == before["dihedral_histogram"]["counts"]
assert list(em.dihedral_counts(gmsh_after_mesh)) == after["dihedral_histogram"]["counts"]
print("numpy dihedral histograms match the command's")
em.plot_dihedral_histograms({"Gmsh Delaunay": before["dihedral_histogram"]["counts"],
                             "after sliver removal": after["dihedral_histogram"]["counts"]},
                            title="dihedral angles of the Gmsh mesh", log=True);"""),
    ("md", """\
A slice: every tetrahedron cut by the plane z = 0.5, drawn as its intersection polygon (a triangle or a
quadrilateral) and coloured by its smallest dihedral angle. The red cells on the left are slivers cut
through; on the right they are gone."""),
    ("code", """\
fig, axs = plt.subplots(1, 2, figsize=(11, 4.6))
em.plot_slice(gmsh_before_mesh, axs[0], value=0.5, colorbar=False, title="Gmsh Delaunay, cut by z = 0.5")
em.plot_slice(gmsh_after_mesh, axs[1], value=0.5, colorbar=False, title="after sliver removal, z = 0.5")
em.shared_colorbar(fig, axs, vmax=70.53, label="min dihedral (deg)")"""),
    ("md", """\
## Slivers left by CPI refinement, and removed

`evomesh.mesh_domain("box", size=0.2)` (`evomesh mesh box --size 0.2`): 48 tetrahedra of the unit cube
refined by circumcenter insertion to edge length 0.2. The command's report (asked for with
`report=FILE`, as the command's `--report`) has `before_sliver_removal`, the mesh just after
enrichment: CPI has left its slivers, as section 2 says it will. The final mesh is after the removal."""),
    ("code", """\
box_mesh = evomesh.mesh_domain("box", size=0.2, report=W / "box.json")
box = json.loads((W / "box.json").read_text())
b, f = box["before_sliver_removal"], box["final"]
print(f"{'':>22} {'tetrahedra':>10} {'min dihedral':>13} {'max dihedral':>13} {'< 10 deg':>9} {'> 170 deg':>10}")
for name, d in [("CPI, before removal", b), ("after sliver removal", f)]:
    print(f"{name:>22} {d['elements']:10d} {d['min_dihedral_deg']:13.2f} {d['max_dihedral_deg']:13.2f} "
          f"{d['tets_below_10_deg']:9d} {d['tets_above_170_deg']:10d}")
c = box["counts"]
print(f"CPI insertions {c['insertions']}, boundary splits {c['boundary_splits']}; edge removals "
      f"{c['edge_removals']}, face swaps {c['face_swaps']}, boundary swaps {c['boundary_swaps']}, "
      f"sliver insertions {c['sliver_insertions']}")
fig, axs = plt.subplots(1, 2, figsize=(12, 4.2), gridspec_kw={"width_ratios": [1.4, 1]})
em.plot_dihedral_histograms({"CPI + sliver removal": f["dihedral_histogram"]["counts"],
                             "Gmsh, cleaned": after["dihedral_histogram"]["counts"]}, ax=axs[0],
                            title="dihedral angles after sliver removal", log=True)
em.plot_slice(box_mesh, axs[1], value=0.5, title="CPI box after removal, z = 0.5")
plt.tight_layout()"""),
    ("md", """\
## The sphere moved through the box

`evomesh demo sphere-in-box --size 0.3`: the sphere starts at x = 0.75 and moves 0.5 along x per cycle,
5 cycles, to x = 3.25. Each cycle moves the mesh (Jacobi iterations on the edge springs, eqs 10-11,
with the monitor cutting the step when an element's sigma_min falls under 0.1, section 8; a round
stops once the smallest sigma_min is below 0.15 and the rest of the move is finished in further
*rounds* of the same cycle), then coarsens (eqs 1-4 on
dual volumes), swaps away slivers, splits the boundary (Hermite midpoints, eqs 12-13), recomputes rho
and enriches by CPI. A frame is written after every stage: `sphere-in-box.pvd` lists them with their
time, cycle - 1 + (stage + 1) / 6. The demo runs in this process through `evomesh.command`; its frames
are read back with `evomesh.read`."""),
    ("code", """\
evomesh.command("demo", "sphere-in-box", size=0.3, out=W / "jacobi", scheme="jacobi", quiet=True)
rep = json.loads((W / "jacobi" / "report.json").read_text())
frames = em.pvd_frames(W / "jacobi" / "sphere-in-box.pvd")
print(len(frames), "frames;", len(rep["cycles"]), "cycles; the sphere ends at x =", rep["sphere_center_x"])
print(em.summary3("initial", rep["initial"]))
print(em.summary3("final", rep["final"]))
print(f"{'cycle':>5} {'tetrahedra':>10} {'min dih':>8} {'max dih':>8} {'rounds':>7} {'collapses':>10} "
      f"{'swaps':>6} {'insertions':>11} {'sigma_min':>10}")
for cy in rep["cycles"]:
    k = cy["counts"]
    print(f"{cy['cycle']:5d} {cy['elements']:10d} {cy['min_dihedral_deg']:8.2f} {cy['max_dihedral_deg']:8.2f} "
          f"{k['rounds']:7d} {k['collapses']:10d} {k['swaps']:6d} {k['insertions']:11d} {cy['sigma_min']:10.3f}")"""),
    ("md", """\
The initial multiblock grid is finer than the size asked for (about 28,000 tetrahedra); the first
cycle's coarsening brings it to the wanted density, after which the count stays nearly level while the
sphere travels. The minimum dihedral angle stays at or above the initial mesh's (dashed), the maximum
below it."""),
    ("code", """\
cyc = [c["cycle"] for c in rep["cycles"]]
fig, axs = plt.subplots(1, 3, figsize=(14, 3))
axs[0].plot([0] + cyc, [rep["initial"]["min_dihedral_deg"]] + [c["min_dihedral_deg"] for c in rep["cycles"]], "o-")
axs[0].axhline(rep["initial"]["min_dihedral_deg"], ls="--", color="gray"); axs[0].set_title("minimum dihedral (deg)")
axs[1].plot([0] + cyc, [rep["initial"]["max_dihedral_deg"]] + [c["max_dihedral_deg"] for c in rep["cycles"]], "o-", color="C3")
axs[1].axhline(rep["initial"]["max_dihedral_deg"], ls="--", color="gray"); axs[1].set_title("maximum dihedral (deg)")
axs[2].plot([0] + cyc, [rep["initial"]["elements"]] + [c["elements"] for c in rep["cycles"]], "o-", color="C2")
axs[2].set_title("tetrahedra"); axs[2].set_yscale("log")
for ax in axs:
    ax.set_xlabel("cycle")
plt.tight_layout()"""),
    ("md", """\
## Slices through the moving mesh

The tetrahedra cut by the mid-plane z = 0.5 (which passes through the sphere's centre), coloured by
their minimum dihedral angle, in the initial grid, after the first move (only part of the
cycle's 0.5: the monitor cut the step until every sigma_min stayed above 0.1, and the rest of the
move is done in the cycle's later rounds; the connectivity is unchanged, only the points moved), at the
end of the first cycle (coarsened to the wanted size, the sphere at 1.25) and at the end of the last. The circle is the sphere's section, centred where its surface vertices are."""),
    ("code", """\
def last_at(t):
    return [p for s, p in frames if abs(s - t) < 1e-9][-1]

def sphere_center(mesh):
    ids = np.unique(mesh.facets[mesh.facet_tags == 4])     # the sphere's surface: boundary tag 4
    return mesh.points[ids].mean(axis=0)

shown = [(frames[0][1], "initial"), (frames[1][1], "after the first move"),
         (last_at(1.0), "end of cycle 1"), (last_at(5.0), "end of cycle 5")]
fig, axs = plt.subplots(len(shown), 1, figsize=(13, 3.1 * len(shown)))
for ax, (path, title) in zip(axs, shown):
    m = evomesh.read(path)
    cx = sphere_center(m)[0]
    em.plot_slice(m, ax, value=0.5, lw=0.15, title=f"{path.name}, {title}: {len(m)} tetrahedra, sphere at x = {cx:.2f}")
    ax.add_patch(plt.Circle((cx, 0.5), 0.25, fill=False, color="b", lw=1.5))
plt.tight_layout()"""),
    ("md", """\
The sphere's surface triangles (tag 4 among the frames' boundary triangles, `mesh.facets`) at the start and at the
end: the surface mesh is carried along with the body, re-split where its edges grew (boundary
enrichment), and its vertices stay on the exact sphere."""),
    ("code", """\
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
fig = plt.figure(figsize=(10, 4))
for k, (path, title) in enumerate([(frames[0][1], "initial"), (last_at(5.0), "after 5 cycles")]):
    m = evomesh.read(path)
    tri = m.facets[m.facet_tags == 4]
    ax = fig.add_subplot(1, 2, k + 1, projection="3d")
    ax.add_collection3d(Poly3DCollection(m.points[tri], facecolor="lightsteelblue", edgecolor="k", lw=0.3))
    c = sphere_center(m)
    for i, lim in enumerate([ax.set_xlim, ax.set_ylim, ax.set_zlim]):
        lim(c[i] - 0.3, c[i] + 0.3)
    ax.set_title(f"{title}:\\n{len(tri)} surface triangles, centre x = {c[0]:.3f}")"""),
    ("md", """\
## The three movement schemes

The same demo with `scheme="laplace"` (eq 5) and `scheme="elastic"` (eqs 6-9). sigma_min is the
smallest singular value of any element's deformation during the move (section 8, eqs 14-18); the
adaptation share is the fraction of each cycle's time spent adapting (coarsening, swaps, boundary,
rho, enrichment) rather than moving. The shares are timings: they vary from run to run."""),
    ("code", """\
reports = {"jacobi": rep}
for s in ["laplace", "elastic"]:
    evomesh.command("demo", "sphere-in-box", size=0.3, out=W / s, scheme=s, quiet=True)
    reports[s] = json.loads((W / s / "report.json").read_text())
fig, axs = plt.subplots(1, 3, figsize=(15, 3.2))
for s, r in reports.items():
    cy = [c["cycle"] for c in r["cycles"]]
    axs[0].plot(cy, [c["adaptation_share"] for c in r["cycles"]], "o-", label=s)
    axs[1].plot(cy, [c["sigma_min"] for c in r["cycles"]], "o-", label=s)
    axs[2].plot(cy, [c["min_dihedral_deg"] for c in r["cycles"]], "o-", label=s)
axs[1].axhline(0.1, color="r", ls="--", label="monitor limit")
axs[0].set_title("adaptation share of the cycle"); axs[1].set_title("sigma_min of the move")
axs[2].set_title("minimum dihedral (deg)")
for ax in axs:
    ax.set_xlabel("cycle"); ax.set_xticks(cy); ax.legend()
plt.tight_layout(); plt.show()
print(f"{'scheme':>8} {'initial dihedrals':>18} {'final dihedrals':>16} {'tetrahedra':>10} {'move s':>7} "
      f"{'adapt s':>8} {'adaptation share':>17}")
for s, r in reports.items():
    move = sum(c["stage_seconds"]["move"] for c in r["cycles"])
    adapt = sum(sum(v for k, v in c["stage_seconds"].items() if k != "move") for c in r["cycles"])
    print(f"{s:>8} {r['initial']['min_dihedral_deg']:8.1f}-{r['initial']['max_dihedral_deg']:6.1f}    "
          f"{r['final']['min_dihedral_deg']:7.1f}-{r['final']['max_dihedral_deg']:6.1f} "
          f"{r['final']['elements']:10d} {move:7.2f} {adapt:8.2f} {r['adaptation_share']:17.0%}")"""),
    ("md", """\
In 3D the adaptation dominates each cycle (three quarters of the time or more at this size), most of
it in the coarsening; the movement solve is cheap. The moves run down towards the monitor's limit
(sigma_min 0.1; a round stops below 0.15). The table shows how the three schemes compare at this
coarse size; only the Jacobi run is held to the 3-degree bound below.

## What must hold

After sliver removal every dihedral angle is within 5-170 degrees, in the cleaned Gmsh mesh and in the
CPI box (from the reports and recomputed from the meshes' arrays); the sphere ends at x = 3.25 with its surface
vertices on the exact sphere; with Jacobi movement the final minimum dihedral angle is at least the
initial one minus 3 degrees; every mesh is valid."""),
    ("code", """\
for name, d, mesh in [("Gmsh", after, gmsh_after_mesh), ("CPI box", box["final"], box_mesh)]:
    assert d["valid"] and not d["problems"] and mesh.check() == [], name
    assert 5 <= d["min_dihedral_deg"] and d["max_dihedral_deg"] <= 170, (name, d["min_dihedral_deg"], d["max_dihedral_deg"])
    a = em.dihedral_angles(mesh)
    assert a.min() >= 5 and a.max() <= 170, (name, a.min(), a.max())
    assert (em.tet_volumes(mesh) > 0).all(), name
    print(f"ok: {name}: dihedrals {a.min():.2f} .. {a.max():.2f} deg")
assert before["min_dihedral_deg"] < 5 and before["max_dihedral_deg"] > 170     # there were slivers to remove
assert box["before_sliver_removal"]["min_dihedral_deg"] < 5
for s, r in reports.items():
    assert r["ok"] and len(r["cycles"]) == 5 and r["final"]["valid"], s
    assert abs(r["sphere_center_x"] - 3.25) < 1e-12, (s, r["sphere_center_x"])
final = evomesh.read(last_at(5.0))
ids = np.unique(final.facets[final.facet_tags == 4])
dist = np.linalg.norm(final.points[ids] - [3.25, 0.5, 0.5], axis=1)
# Nearly all on the exact sphere; a split point whose exact position would have inverted a
# tetrahedron falls back towards the chord (section 7's fallback), so at most the chord's sagitta off.
sagitta = (0.4 * 0.3) ** 2 / (8 * 0.25)
off = np.abs(dist - 0.25) > 1e-9
assert np.abs(dist - 0.25).max() < sagitta, np.abs(dist - 0.25).max()
assert off.sum() * 10 <= len(ids), (off.sum(), len(ids))
drop = rep["initial"]["min_dihedral_deg"] - rep["final"]["min_dihedral_deg"]
assert drop <= 3, (rep["initial"]["min_dihedral_deg"], rep["final"]["min_dihedral_deg"])
print(f"ok: the sphere ends at x = {rep['sphere_center_x']}, its {len(ids)} surface vertices within "
      f"{np.abs(dist - 0.25).max():.1e} of the sphere ({off.sum()} off it by more than 1e-9); Jacobi min dihedral "
      f"{rep['initial']['min_dihedral_deg']:.2f} -> {rep['final']['min_dihedral_deg']:.2f} deg")"""),
]

# ---------------------------------------------------------------------------------------------------
NOTEBOOKS["07-crack-nucleation.ipynb"] = [
    ("md", """\
# 7. Crack nucleation: a surface that diffuses under stress (section 9, figures 14-15)

The paper's dynamic example is a solid under lateral tension with a small depression in its upper
surface. The stress concentrates at the bottom of the depression; material migrates along the surface
away from the high strain energy there, the depression deepens, the concentration grows, and the defect
evolves into a crack. Two kinds of adaptation serve it: **static** adaptation refines where the strain
energy is high (eqs 1-4 with the estimator E = w), **dynamic** adaptation follows the moving surface
(the move / coarsen / enrich cycle of sections 5-8).

evomesh computes this example; the physics lives in `physics/` (a library beside the adaptation core,
which knows nothing of it):

- **Elasticity**: plane strain, isotropic, Young's modulus E and Poisson's ratio nu, quadratic (P2)
  triangles; the sides are rollers pulled apart (far-field stress sigma along x), the bottom a roller,
  the top free. From the solution, the strain energy density w at the surface vertices.
- **Surface diffusion** (Mullins): the chemical potential mu = w + gamma kappa (gamma the surface
  energy, kappa the curvature, positive where the solid is convex) drives a flux along the surface; the
  surface moves along its outward normal at v_n = B d^2 mu / ds^2 (B the mobility, s the arc length).
  The curvature term is implicit (a fourth-order operator: explicit steps would need dt ~ h^4), the
  strain energy explicit.

The notebook first checks the physics against the linear theory, then runs the example."""),
    ("code", SETUP),
    ("md", """\
## The linear theory (Asaro-Tiller, Grinfeld)

A surface h = A cos(k x) on a thick solid under the stress sigma grows or decays at the rate

  omega(k) = B k^3 (2 (1 - nu^2) sigma^2 / E - gamma k):

the strain energy destabilises long waves, the surface energy stabilises short ones. The rate is zero
at the critical wavenumber k_c = 2 (1 - nu^2) sigma^2 / (E gamma), largest at k = 3 k_c / 4. Without
stress it is Mullins' decay, omega = -B gamma k^4.

`evomesh validate surface-diffusion` measures these rates: a chain of surface vertices alone for the
decay, and a slab (rollers on its sides make a mirror-periodic cosine exact, its depth several
wavelengths) with the P2 elasticity solved at every step for the instability. It fits the amplitude's
growth over a short time (A k = 0.01 at the start) and the critical wavenumber from the measured
rates. `--quick` runs a coarser size in under a second; `./run validate` runs the fine one (about 10 s)."""),
    ("code", """\
W = em.workdir("07")
evomesh.command("validate", "surface-diffusion", quick=True, report=W / "validate.json")
v = json.loads((W / "validate.json").read_text())
print("parameters:", v["params"])
print("k_c: measured %.5f, analytic %.5f" % (v["k_c"]["measured"], v["k_c"]["analytic"]))

p = v["params"]
kc = v["k_c"]["analytic"]
k = np.linspace(0.05, 2.1, 300) * kc
omega = p["B"] * k**3 * (2 * (1 - p["nu"]**2) * p["sigma"]**2 / p["E"] - p["gamma"] * k)
fig, axs = plt.subplots(1, 2, figsize=(11, 3.6))
axs[0].plot(k / kc, omega, "k-", lw=1, label="omega(k), Asaro-Tiller-Grinfeld")
axs[0].plot([r["k"] / kc for r in v["atg"]], [r["measured"] for r in v["atg"]], "o", color="C3", label="measured (P2 elasticity + surface)")
axs[0].axhline(0, color="0.7", lw=0.7)
axs[0].axvline(v["k_c"]["measured"] / kc, color="C3", ls=":", lw=1, label="measured k_c")
axs[0].set_xlabel("k / k_c"); axs[0].set_ylabel("growth rate of the amplitude"); axs[0].legend(fontsize=8)
axs[0].set_title("under stress")
km = np.array([r["k"] for r in v["mullins"]])
kk = np.linspace(0.8 * km.min(), 1.1 * km.max(), 200)
axs[1].plot(kk, -p["B"] * p["gamma"] * kk**4, "k-", lw=1, label="-B gamma k^4 (Mullins)")
axs[1].plot(km, [r["measured"] for r in v["mullins"]], "o", color="C0", label="measured (sigma = 0)")
axs[1].set_xlabel("k"); axs[1].set_ylabel("growth rate"); axs[1].legend(fontsize=8); axs[1].set_title("without stress")
plt.tight_layout()"""),
    ("md", """\
The measured points sit on the curves: the decay within 2% of B gamma k^4 and the growth within 5% of
omega(k) even at this coarse size (the fine run: a few tenths of a percent)."""),
    ("code", """\
for r in v["mullins"]:
    assert abs(r["measured"] / r["analytic"] - 1) < 0.02, r
for r in v["atg"]:
    assert abs(r["measured"] / r["analytic"] - 1) < 0.05, r
assert sum(r["k"] < kc for r in v["atg"]) >= 2 and sum(r["k"] > kc for r in v["atg"]) >= 2
assert abs(v["k_c"]["measured"] / kc - 1) < 0.05
print("ok: %d Mullins rates within 2%%, %d ATG rates within 5%%, k_c within %.2f%%" %
      (len(v["mullins"]), len(v["atg"]), 100 * abs(v["k_c"]["measured"] / kc - 1)))"""),
    ("md", """\
## The bar and its depression

`evomesh demo crack-nucleation` runs the example. In units where k_c = 1 and B = gamma = 1 (lengths in
1/k_c, times in 1/(B gamma k_c^4)), the bar is 32 x 8 with a Gaussian dip y = H - d exp(-((x - L/2)/W)^2)
of depth d = 0.1 and width W = 2 (W k_c = 2: most of its spectrum lies in the unstable band). E = 1,
nu = 0.3 and sigma = 0.741 give k_c = 1.

Each time step: solve the elasticity; move the surface by surface diffusion (two half steps and a full
one combined by Richardson extrapolation, second order in time; the step shortened until no surface
vertex moves more than a tenth of its edge); size the mesh (on the surface by its curvature, in the
bulk by eqs 1-4 on w: refined around the tip, coarsened in the shielded region beside the groove,
graded from the surface); one dynamic cycle moves the interior with the surface and adapts the mesh to
those sizes. The run stops when the tip's radius of curvature falls below 4 edges of the mesh there:
the crack has nucleated, and a smooth-surface model stops describing it.

Here it runs at half the default resolution (`resolution=0.5`, about 20 s; the default run takes about
two minutes and ends with the same figures to a few percent)."""),
    ("code", """\
out = W / "crack"
evomesh.command("demo", "crack-nucleation", out=out, resolution=0.5, quiet=True)
rep = json.loads((out / "report.json").read_text())
steps = rep["steps"]
print("parameters:", {k: rep["parameters"][k] for k in ("E", "nu", "sigma", "gamma", "B", "k_c", "depth", "width", "width_k_c")})
print("stopped: %s after %d steps at t = %.3f; depth %.4f -> %.4f (x%.2f)" %
      (rep["stop"], len(steps) - 1, steps[-1]["time"], steps[0]["depth"], steps[-1]["depth"], rep["depth_growth"]))
t = np.array([s["time"] for s in steps])
fig, axs = plt.subplots(1, 4, figsize=(13, 3))
for ax, key, label in zip(axs, ("depth", "tip_curvature", "elements", "tip_density_ratio"),
                          ("depth", "tip curvature", "triangles", "tip density / far field")):
    ax.plot(t, [s[key] for s in steps], "-", lw=1.2)
    ax.set_xlabel("time"); ax.set_title(label)
axs[1].set_yscale("symlog", linthresh=0.1)
plt.tight_layout()"""),
    ("md", """\
The depth first falls by about 1% (the dip's short waves, above k_c, decay), then grows: slowly while
the dip is shallow (the linear rates, about 0.1), then faster and faster as the stress concentration
at its bottom grows with its depth, a finite-time sharpening. The tip's curvature follows it, and the
triangle count rises as the mesh enriches around the tip.

## The paper's two instants

Figure 14 is the initial domain and mesh; figure 15 the deformed domain after the crack has formed,
with the mesh enriched at the tip. The frames are the demo's `.vtu` files (its `.pvd` for ParaView),
coloured here by the strain energy density w, the estimator of the static adaptation."""),
    ("code", """\
frames = em.pvd_frames(out / "crack-nucleation.pvd")
first, last = evomesh.read(frames[0][1]), evomesh.read(frames[-1][1])
wmax = float(np.max(first.vertex_fields["energy_density"])) * 1.5
fig, axs = plt.subplots(2, 1, figsize=(12, 6.5))
em.plot_mesh(first, axs[0], color="energy_density", vmin=0, vmax=wmax, lw=0.2, cmap="magma",
             title="figure 14: t = 0, %d triangles, coloured by the strain energy density w" % len(first.elements))
em.plot_mesh(last, axs[1], color="energy_density", vmin=0, vmax=wmax, lw=0.2, cmap="magma",
             title="figure 15: t = %.2f, %d triangles (w above %.2f saturates)" % (frames[-1][0], len(last.elements), wmax))
plt.tight_layout()"""),
    ("code", """\
tip = steps[-1]["tip_x"], steps[-1]["tip_y"]
fig, axs = plt.subplots(1, 3, figsize=(13, 4.2))
em.plot_mesh(first, axs[0], xlim=(12, 20), ylim=(4.5, 8.3), lw=0.3, title="t = 0, around the dip (min angle)")
em.plot_mesh(last, axs[1], xlim=(12, 20), ylim=(4.5, 8.3), lw=0.3, title="t = %.2f, the groove" % frames[-1][0])
h = 0.25
w_last = np.asarray(last.vertex_fields["energy_density"])
em.plot_mesh(last, axs[2], color=np.log10(np.maximum(w_last, 1e-3)), cmap="magma", shading="gouraud",
             xlim=(tip[0] - h, tip[0] + h), ylim=(tip[1] - 0.6 * h, tip[1] + 1.4 * h), lw=0.15,
             title="the tip, 0.5 x 0.5 window: log10 w")
plt.tight_layout()"""),
    ("md", """\
Around the tip the triangles are tens of times smaller than in the far field, while the bulk beside
the groove, which the groove shields from the tension, has been coarsened. The checks below are the
issue's: the depth grows at least fivefold, monotonically once the first fill is over, every state
valid with angles in the CPI bounds, and the element density within one dip width of the tip at least
ten times the far field's at the end."""),
    ("code", """\
depth = np.array([s["depth"] for s in steps])
late = t >= 0.5
assert rep["depth_growth"] >= 5, rep["depth_growth"]
assert np.all(np.diff(depth[late]) >= -1e-9), "the depth fell after the first fill"
assert all(s["valid"] for s in steps)
assert min(s["min_angle_deg"] for s in steps) >= 29.9 and max(s["max_angle_deg"] for s in steps) <= 121
assert steps[-1]["tip_density_ratio"] >= 10, steps[-1]["tip_density_ratio"]
assert rep["stop"] in ("tip radius below the mesh's resolution", "end time")
print("ok: depth x%.2f, tip density %.1fx the far field, angles %.2f-%.2f over %d states" %
      (rep["depth_growth"], steps[-1]["tip_density_ratio"], min(s["min_angle_deg"] for s in steps),
       max(s["max_angle_deg"] for s in steps), len(steps)))"""),
]

# ---------------------------------------------------------------------------------------------------
NOTEBOOKS["08-vortex-shedding.ipynb"] = [
    ("md", """\
# 8. Vortex shedding: static adaptation to a computed flow (section 4, figures 1-6)

The paper's example of static adaptation is Lin's computation of laminar flow past a cylinder: as the
vortices are shed and carried downstream, the mesh is adapted to the vorticity "with no time lag
between the adapted mesh and the computed solution". evomesh computes that flow (`physics/`, a library
beside the adaptation core): incompressible Navier-Stokes with Taylor-Hood P2-P1 triangles (curved at
the cylinder), BDF2 in time, Eigen's sparse LU. It is checked against the standard benchmark of this
flow, Schäfer and Turek (1996): the channel [0, 2.2] x [0, 0.41], a cylinder of diameter 0.1 at
(0.2, 0.2), nu = 1e-3, a parabolic inflow of maximum U_m.

The coupling (`physics/vortex_shedding.h`): every N time steps the estimator E = |vorticity| drives
eqs 1-4 (rho divided by up to 1 + alpha where E is above its mean, multiplied where below, always from
the initial mesh's rho), the mesh is coarsened, swapped and enriched to the new rho, and the flow (the
current and the previous state, for BDF2) is interpolated onto it."""),
    ("code", SETUP),
    ("md", """\
## 2D-1: the steady flow at Re = 20

`evomesh validate schaefer-turek --case 2D-1` solves the steady equations by Newton's method, adapts
the mesh to the solution's vorticity, and solves again from the interpolated solution, three times. The
benchmark's reference intervals: c_D in [5.57, 5.59], c_L in [0.0104, 0.0110], delta p in
[0.1172, 0.1176]. Below, the adapted runs from two base sizes against the unadapted meshes of the same
family (sides at H, cylinder at H/10, near wake at H/2, graded between them)."""),
    ("code", """\
W = em.workdir("08")
runs = {}
for label, opts in [("unadapted H = 0.08", {"uniform": 0.08}), ("unadapted H = 0.05", {"uniform": 0.05}),
                    ("unadapted H = 0.04", {"uniform": 0.04}), ("unadapted H = 0.03", {"uniform": 0.03}),
                    ("adapted from 0.08", {"size": 0.08}), ("adapted from 0.05", {"size": 0.05}),
                    ("adapted from 0.04", {"size": 0.04})]:
    report = W / (label.replace(" ", "_").replace("=", "") + ".json")
    evomesh.command("validate", "schaefer-turek", case="2D-1", report=report, quiet=True, **opts)
    runs[label] = json.loads(report.read_text())
print("%-20s %9s %10s %10s %10s  %s" % ("", "vertices", "c_D", "c_L", "delta p", "all inside"))
for label, r in runs.items():
    print("%-20s %9d %10.5f %10.6f %10.5f  %s" % (label, r["vertices"], r["c_D"], r["c_L"], r["delta_p"], r["inside"]))
# the reference values (John 2004, on meshes of millions of unknowns)
ref = {"c_D": 5.57953523384, "c_L": 0.010618948146, "delta_p": 0.11752016697}
fig, axs = plt.subplots(1, 3, figsize=(13, 3.2))
for ax, key in zip(axs, ("c_D", "c_L", "delta_p")):
    for kind, marker in (("unadapted", "o-"), ("adapted", "s-")):
        pts = sorted((r["vertices"], abs(r[key] - ref[key]) / ref[key]) for l, r in runs.items() if l.startswith(kind))
        ax.loglog(*zip(*pts), marker, label=kind)
    ax.set_xlabel("vertices"); ax.set_title("relative error of " + key); ax.legend(fontsize=8)
plt.tight_layout()"""),
    ("md", """\
On the steady flow the mesh family is already graded to where the flow changes (the cylinder's
boundary layer, the near wake), and the benchmark's intervals are wide against the errors at these
sizes: the values wander within them from one size to the next (delta p falls just outside at
H = 0.04, inside at 0.05 and 0.03). Adaptation from a coarse base reaches the intervals too (from 0.05
and 0.04), and from 0.08 it brings c_L from 26% off to within 0.1%, but it saves no vertices on this
flow. Its point is the time-dependent flow, where what needs resolution moves: 2D-2 below and the
README's table."""),
    ("code", """\
assert runs["adapted from 0.05"]["inside"] and runs["adapted from 0.04"]["inside"]
assert abs(runs["adapted from 0.08"]["c_D"] - 5.58) < 0.01 * 5.58
assert abs(runs["adapted from 0.08"]["c_L"] - ref["c_L"]) < 0.01 * ref["c_L"] < abs(runs["unadapted H = 0.08"]["c_L"] - ref["c_L"])
for label, r in runs.items():
    if label != "adapted from 0.08" and label != "unadapted H = 0.08":
        assert abs(r["c_D"] - ref["c_D"]) < 2e-3 * ref["c_D"], (label, r["c_D"])
print("ok: adapted from 0.05 inside every interval with %d vertices" % runs["adapted from 0.05"]["vertices"])"""),
    ("md", """\
## 2D-2: vortex shedding at Re = 100

`evomesh demo vortex-shedding` starts the flow from rest (U_m = 1.5), at dt = 0.01 until the shedding
has set in, then at a smaller step, adapting every 10 steps; then it steps on to a maximum of the lift
and half a period further, the paper's two instants. Here a coarse base (0.08) and dt = 0.005 keep it to
about a minute; `./run validate` runs the benchmark at the full size (the README has its table)."""),
    ("code", """\
out = W / "shedding"
evomesh.command("demo", "vortex-shedding", out=out, size=0.08, dt=0.005, spinup=3, time=4.5, quiet=True)
rep = json.loads((out / "report.json").read_text())
m = rep["measures"]
print({k: round(v, 4) if isinstance(v, float) else v for k, v in m.items()})
print("adaptation: %d times, %.3f s each against %.3f s per time step (%.1f%% of the time)" %
      (rep["adaptations"], rep["adapt_seconds"], rep["step_seconds"], 100 * rep["adaptation_share"]))
steps = rep["steps"]
t = np.array([s["t"] for s in steps])
fig, axs = plt.subplots(3, 1, figsize=(11, 6), sharex=True)
axs[0].plot(t, [s["c_D"] for s in steps], lw=0.8); axs[0].set_ylabel("c_D"); axs[0].set_ylim(2.8, 3.4)
axs[1].plot(t, [s["c_L"] for s in steps], lw=0.8, color="C1"); axs[1].set_ylabel("c_L")
axs[2].plot(t, [s["vertices"] for s in steps], lw=0.8, color="C3"); axs[2].set_ylabel("vertices"); axs[2].set_xlabel("t")
for sn in rep["snapshots"]:
    for ax in axs: ax.axvline(sn["t"], color="0.5", ls=":", lw=1)
plt.tight_layout()"""),
    ("md", """\
The drag oscillates at twice the lift's frequency; the dotted lines are the two instants drawn below.
Even on this coarse base the Strouhal number is within a few percent of the benchmark's 0.295-0.305.

## The paper's figures

Figure 1 is the unadapted mesh; figures 2-4 the mesh adapted to the vorticity at an instant t and the
vorticity there; figures 5-6 the same half a period later. The frames are the demo's `.vtu` files
(vorticity, velocity and pressure as point data; `vortex-shedding.pvd` for ParaView)."""),
    ("code", """\
frames = em.pvd_frames(out / "vortex-shedding.pvd")
first = evomesh.read(frames[0][1])
def nearest(time):
    return evomesh.read(min(frames, key=lambda f: abs(f[0] - time))[1])
at_t, at_half = (nearest(sn["t"]) for sn in rep["snapshots"])
fig, axs = plt.subplots(3, 2, figsize=(14, 8.5))
em.plot_mesh(first, axs[0, 0], color=None, lw=0.25, xlim=(0.05, 0.6), ylim=(0.0, 0.41), title="figure 1: the unadapted mesh")
em.plot_mesh(at_t, axs[0, 1], color=None, lw=0.25, xlim=(0.05, 0.6), ylim=(0.0, 0.41),
             title="figure 2: adapted to the vorticity, t = %.3f" % rep["snapshots"][0]["t"])
for row, (mesh, label) in enumerate(((at_t, "t"), (at_half, "t + T/2")), start=1):
    em.plot_mesh(mesh, axs[row, 0], color=None, lw=0.25, xlim=(0.1, 1.3), ylim=(0.0, 0.41), title="the near wake's mesh at " + label)
    em.plot_mesh(mesh, axs[row, 1], color="vorticity", cmap="RdBu_r", vmin=-40, vmax=40, edges=False, shading="gouraud",
                 xlim=(0.1, 1.3), ylim=(0.0, 0.41), title="vorticity at " + label)
plt.tight_layout()"""),
    ("md", """\
The refinement sits on the cylinder's boundary layer and on the shear layers of the near wake, which
flap from one side to the other with the shedding. The vortices further downstream are refined much
less: eqs 1-4 compare E with its mean and standard deviation over the domain, and the boundary layer's
vorticity (hundreds) sets sigma, so a shed vortex (tens) exceeds the mean by a fraction of sigma only.
(A larger alpha or an estimator that compresses the range, log |omega|, would refine them more; the
paper's figures show the near wake.) The checks: the flow is periodic, St within 5% of 0.3, every mesh
valid, and the adaptation costs less than the flow."""),
    ("code", """\
assert m["periodic"] and abs(m["St"] - 0.3) < 0.05 * 0.3, m
assert rep["final"]["valid"]
assert rep["adaptation_share"] < 0.5, rep["adaptation_share"]
assert len(rep["snapshots"]) == 2 and abs(rep["snapshots"][1]["t"] - rep["snapshots"][0]["t"] - m["period"] / 2) < 0.01
print("ok: St %.4f, c_D,max %.4f, c_L,max %.4f, %d vertices on average" % (m["St"], m["c_D_max"], m["c_L_max"], m["vertices"]))"""),
    ("md", """\
## Try it with your parameters

The adaptation's options are the command's: `estimator` (`vorticity` or `total-pressure`, Lin's),
`lambda`, `mu`, `alpha` (eqs 1-4), `passes`, and for 2D-2 `adapt_every`, `dt`. The cell adapts 2D-1 to the
total pressure loss instead of the vorticity."""),
    ("code", """\
evomesh.command("validate", "schaefer-turek", case="2D-1", size=0.04, estimator="total-pressure", report=W / "mine.json", quiet=True)
mine = json.loads((W / "mine.json").read_text())
print({k: mine[k] for k in ("c_D", "c_L", "delta_p", "vertices", "inside")})"""),
]

# ---------------------------------------------------------------------------------------------------
NOTEBOOKS["09-meshing-your-geometry.ipynb"] = [
    ("md", """\
# 9. Meshing your own geometry: `evomesh mesh FILE`

Every operation of the paper starts from a mesh. When what you have is a boundary (a polygon from a
drawing, the lines of a Gmsh geometry, MMG's Medit files of edges, Triangle's `.poly`, a closed surface
as STL or TetGen's `.poly`), `evomesh mesh FILE OUT` makes the mesh, with the guarantees of the built-in
domains (`apps/cmd_mesh_file.cpp`):

1. **read** the segments (2D) or triangles (3D) with their tags (`io/boundary_input.h`);
2. **triangulate** them with every input facet kept: the constrained Delaunay triangulation of the
   segments (`core2d/boundary_triangulation.h`), or a conforming Delaunay tetrahedralization of the
   surface, with Steiner points where a facet is missing (`core3d/surface_tetrahedralization.h`);
3. decide **holes and regions**: seeds (`--hole`, `--region`, or the file's own lists) decide the
   component they lie in; the others follow nesting (inside an odd number of boundaries: kept);
4. **refine** with the paper's enrichment (section 3) but no coarsening, so no input vertex goes: by
   default to rho from the boundary's own spacing (section 3's rule: the mean boundary edge at each
   boundary vertex, Laplace's equation inside), or to a size."""),
    ("code", SETUP),
    ("md", """\
## A plate with a notch, a hole and an inclusion (a Gmsh file of lines)

`tests/data/apps/mesh/plate.geo` gives four physical curves: the outer boundary, a V notch, a circular
hole and a circular inclusion; `gmsh -1` made `plate.msh` from it, finer at the hole and the notch.
By nesting the inclusion is a second hole; a region seed keeps it as region 7, and its circle becomes
an interface."""),
    ("code", """\
plate = em.data_file("apps/mesh/plate.msh")
graded = evomesh.mesh_file(plate)                                  # rho from the boundary's spacing
uniform = evomesh.mesh_file(plate, size=0.03, regions=[((1.5, 0.5), 7)])
fig, axs = plt.subplots(1, 2, figsize=(13, 3.6))
em.plot_mesh(graded, ax=axs[0], title="default: graded like the boundary (%d triangles)" % len(graded), colorbar=False)
em.plot_mesh(uniform, ax=axs[1], color=uniform.regions.astype(float), cmap="coolwarm", colorbar=False,
             title="--size 0.03, the inclusion kept as region 7 (%d triangles)" % len(uniform))
plt.show()
for name, m in [("graded", graded), ("uniform", uniform)]:
    a = em.angles(m)
    print("%-8s %6d triangles, angles %.2f to %.2f degrees, regions %s" % (name, len(m), a.min(), a.max(), sorted(set(m.regions.tolist()))))
    assert m.check() == [] and a.min() >= 30.0 - 1e-9     # 30 degrees wherever the input's own angles allow it
assert sorted(set(uniform.regions.tolist())) == [7, 8]"""),
    ("md", """\
## On the polygon, or on the curve through it (`--curved`, eq 13)

The file knows the circles only as polygons. By default every new boundary point lies on the input's
segments, so the inclusion stays the polygon it was given as; with `--curved` new points go onto the
Hermite curve through the input's vertices and their normals (the planar eq 13), and the area comes
close to the circle's."""),
    ("code", """\
curved = evomesh.mesh_file(plate, size=0.03, regions=[((1.5, 0.5), 7)], curved=True)
circle = np.pi * 0.25 ** 2
flat_area, curved_area = uniform.info()["region_measures"]["7"], curved.info()["region_measures"]["7"]
print("inclusion: polygon %.5f, --curved %.5f, circle %.5f" % (flat_area, curved_area, circle))
assert abs(curved_area - circle) < 0.1 * abs(flat_area - circle)"""),
    ("md", """\
## A boundary from arrays: the nesting rule and seeds

`evomesh.mesh_boundary(points, segments, tags)` writes the arrays as a Triangle `.poly` and runs the same
command. A square inside a square inside a square: by nesting the middle ring is a hole; a region seed in
it keeps it, and the two boundaries between regions become interfaces."""),
    ("code", """\
def square(x0, side):
    return [(x0, x0), (x0 + side, x0), (x0 + side, x0 + side), (x0, x0 + side)]
points = square(0, 1) + square(0.2, 0.6) + square(0.4, 0.2)
segments = [(4 * k + i, 4 * k + (i + 1) % 4) for k in range(3) for i in range(4)]
tags = [1] * 4 + [2] * 4 + [3] * 4
nested = evomesh.mesh_boundary(points, segments, tags, size=0.04)
seeded = evomesh.mesh_boundary(points, segments, tags, size=0.04, regions=[((0.3, 0.3), 5)])
fig, axs = plt.subplots(1, 2, figsize=(9, 4.2))
em.plot_mesh(nested, ax=axs[0], color=nested.regions.astype(float), cmap="Set2", colorbar=False, title="nesting: the middle ring a hole")
em.plot_mesh(seeded, ax=axs[1], color=seeded.regions.astype(float), cmap="Set2", colorbar=False, title="a region seed in the middle ring")
plt.show()
print("nesting:", nested.info()["region_measures"], " seeded:", seeded.info()["region_measures"])
assert abs(sum(seeded.info()["region_measures"].values()) - 1.0) < 1e-12"""),
    ("md", """\
## A closed surface in 3D

`tests/data/apps/mesh/sphere_hole.msh` is the surface `gmsh -2` made of the box [0,2]^3 less a ball of
radius 0.5: 1130 triangles. The tetrahedralization keeps every one of them (split, never lost); then
the 3D enrichment and sliver removal refine it. Without `--curved` the split points stay on the input's
facets, so the volume is the polyhedron's at any size; with it the sphere's points go onto the Hermite
surface (eqs 12-13)."""),
    ("code", """\
surface = em.data_file("apps/mesh/sphere_hole.msh")
solid = {}
for label, opts in [("H = 0.3", dict(size=0.3)), ("H = 0.2", dict(size=0.2)), ("H = 0.2, curved", dict(size=0.2, curved=True))]:
    m = evomesh.mesh_file(surface, **opts)
    d = em.dihedral_angles(m)
    solid[label] = m
    print("%-16s %6d tetrahedra, dihedral angles %.1f to %.1f, volume %.6f" % (label, len(m), d.min(), d.max(), m.info()["region_measures"]["0"]))
    assert m.check() == [] and d.min() >= 10.0
v = {k: m.info()["region_measures"]["0"] for k, m in solid.items()}
assert abs(v["H = 0.3"] - v["H = 0.2"]) < 1e-12 * v["H = 0.2"]   # on the facets: the polyhedron's volume
assert v["H = 0.2, curved"] < v["H = 0.2"]                        # closer to the ball: a bigger hole
em.plot_dihedral_histograms(solid)
plt.show()"""),
    ("md", """\
## Try it on your boundary

Set `MY_BOUNDARY` to your own file: Gmsh lines (`gmsh -1 your.geo`) or surface triangles (`gmsh -2`),
Medit `Edges` or `Triangles`, Triangle's or TetGen's `.poly`, TetGen's `.smesh`, STL; or the environment
variable `EVOMESH_MY_BOUNDARY` before starting Jupyter. Add `holes=[(x, y)]` or `regions=[((x, y), tag)]`
for what nesting does not decide. Without one, the cell uses `tests/data/apps/mesh/plate.msh`."""),
    ("code", """\
import os
MY_BOUNDARY = os.environ.get("EVOMESH_MY_BOUNDARY") or em.data_file("apps/mesh/plate.msh")
mine = evomesh.mesh_file(MY_BOUNDARY)
print(MY_BOUNDARY, "->", mine.info()["elements"], "elements, valid:", mine.check() == [])
if mine.dim == 2:
    em.plot_mesh(mine)
else:
    em.plot_dihedral_histograms({"your mesh": mine})
plt.show()"""),
]

# "Try it on your mesh": the last cells of each notebook, the same operation on a file of the user's.
# They run on a mesh of tests/data when EVOMESH_MY_MESH is not set (so the tests execute them too).

def try_it(intro, code, default="core2d/graded.msh"):
    return [("md", "## Try it on your mesh\n\n" + intro + """

Set `MY_MESH` to your own file (Gmsh `.msh` 2.2 or 4.1, VTK `.vtu`, Medit `.mesh`; with several regions
and named boundary tags if you like), or the environment variable `EVOMESH_MY_MESH` before starting
Jupyter. Without one, the cell uses `tests/data/""" + default + "`."),
            ("code", "import os\nMY_MESH = os.environ.get(\"EVOMESH_MY_MESH\") or em.data_file(\"" + default + "\")\n"
                     "mine = evomesh.read(MY_MESH)\nprint(MY_MESH)\n" + code)]

NOTEBOOKS["01-coarsening-and-swaps.ipynb"] += try_it(
    "Collapse edges of your mesh to twice its median edge length without swaps, then swap: the swaps "
    "give back the angles the collapses took.", """\
edges = np.concatenate([np.linalg.norm(mine.points[mine.elements[:, i]] - mine.points[mine.elements[:, (i + 1) % 3]], axis=1) for i in range(3)])
H = 2 * float(np.median(edges))
collapsed = mine.copy(); collapsed.coarsen(size=H, no_swap=True)
swapped = collapsed.copy(); swapped.swap()
fig, axs = plt.subplots(1, 3, figsize=(15, 3.4))
for ax, (m, t) in zip(axs, [(mine, "yours"), (collapsed, f"collapsed to H = {H:.3g}"), (swapped, "then swapped")]):
    em.plot_mesh(m, ax, lw=0.15, colorbar=False, title=f"{t}: {len(m)} triangles, min angle {m.info()['min_angle_deg']:.1f}")
em.shared_colorbar(fig, axs)
assert swapped.info()["min_angle_deg"] >= collapsed.info()["min_angle_deg"] - 1e-9 and swapped.check() == []""")

NOTEBOOKS["02-length-density-and-enrichment.ipynb"] += try_it(
    "Refine your mesh to the paper's length density from its boundary (`size_from=\"boundary\"`), by "
    "circumcenters and by Voronoi segments.", """\
runs = {m: mine.copy() for m in ("cpi", "voronoi")}
for m, mesh in runs.items():
    mesh.refine(size_from="boundary", method=m)
fig, axs = plt.subplots(1, 3, figsize=(15, 3.4))
em.plot_mesh(mine, axs[0], lw=0.15, colorbar=False, title=f"yours: {len(mine)} triangles")
for ax, (m, mesh) in zip(axs[1:], runs.items()):
    em.plot_mesh(mesh, ax, lw=0.15, colorbar=False, title=f"{m}: {len(mesh)} triangles, min angle {mesh.info()['min_angle_deg']:.1f}")
em.shared_colorbar(fig, axs)
assert all(mesh.check() == [] for mesh in runs.values())""")

NOTEBOOKS["03-static-adaptation.ipynb"] += try_it(
    "Adapt your mesh to an estimator of your choice set as a vertex field (here a ring around the "
    "domain's centre: replace `E` by your solver's quantity), eqs 1-4 with lambda = mu = alpha = 1.", """\
centre = mine.points[:, :2].mean(axis=0)
radius = 0.25 * np.ptp(mine.points[:, :2], axis=0).min()
r = np.linalg.norm(mine.points[:, :2] - centre, axis=1)
mine.vertex_fields["E"] = np.exp(-((r - radius) / (0.2 * radius)) ** 2)
before = mine.copy()
mine.adapt(error="E")
fig, axs = plt.subplots(1, 2, figsize=(13, 3.6))
em.plot_mesh(before, axs[0], color="E", cmap="coolwarm", lw=0.15, title=f"yours and E: {len(before)} triangles")
em.plot_mesh(mine, axs[1], color="E", cmap="coolwarm", lw=0.15, title=f"adapted to E: {len(mine)} triangles")
assert mine.check() == []""")

NOTEBOOKS["04-dynamic-adaptation.ipynb"] += try_it(
    "Move one boundary tag of your mesh (a body, an inclusion's interface) through the dynamic cycle: "
    "set `TAG` to its name or number and the motion to what your body does.", """\
TAG = "body"            # the default mesh's disk; for yours: a tag that bounds a body or an interface
before = mine.copy()
report = mine.move(tag=TAG, translate=(0.5, 0.0), cycles=2)
print("per cycle:", [(c["elements"], round(c["min_angle_deg"], 1)) for c in report["cycles"]])
fig, axs = plt.subplots(1, 2, figsize=(14, 3.2))
em.plot_mesh(before, axs[0], lw=0.15, colorbar=False, title=f"yours: {len(before)} triangles")
em.plot_mesh(mine, axs[1], lw=0.15, colorbar=False, title=f"{TAG} moved 0.5 in x in 2 cycles: {len(mine)} triangles")
em.shared_colorbar(fig, axs)
assert mine.check() == []""")

NOTEBOOKS["05-deformation-measures.ipynb"] += try_it(
    "The deformation of your mesh under a map of your choice (here a shear and a rotation of its "
    "points): sigma_min and sigma_max per element, eq 17.", """\
theta, shear = np.radians(20), 0.3
M = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]]) @ np.array([[1, shear], [0, 1]])
W5 = em.workdir("05-yours")
moved_points = np.array(mine.points, dtype=float)
moved_points[:, :2] = mine.points[:, :2] @ M.T
moved = copy_with_points(mine, moved_points)
mine.write(W5 / "ref.vtu"); moved.write(W5 / "moved.vtu")
res = deformation(W5 / "ref.vtu", W5 / "moved.vtu", W5 / "sigma.vtu")
s = np.linalg.svd(M, compute_uv=False)
print(f"sigma_min {res['sigma_min']:.6f} (the map's {s.min():.6f}), sigma_max {res['sigma_max']:.6f} ({s.max():.6f})")
assert abs(res["sigma_min"] - s.min()) < 1e-9 and abs(res["sigma_max"] - s.max()) < 1e-9""")

NOTEBOOKS["06-three-dimensions.ipynb"] += try_it(
    "Refine your tetrahedral mesh to its own grading, with sliver removal: the dihedral angles before "
    "and after.", """\
before = mine.copy()
mine.refine()
fig, ax = plt.subplots(figsize=(7, 3))
em.plot_dihedral_histograms({f"yours ({len(before)} tets)": before, f"refined ({len(mine)} tets)": mine}, ax)
print(em.summary3("yours", before.info())); print(em.summary3("refined", mine.info()))
assert mine.check() == []
assert mine.info()["min_dihedral_deg"] >= 5""", default="core3d/two_volumes.msh")

NOTEBOOKS["07-crack-nucleation.ipynb"] += [("md", """\
## Try it with your parameters

The example's options are the command's: `resolution` (the mesh sizes divided by it), `time` (the end
time), `steps`, `dt`, `scheme` (the interior's movement: jacobi, laplace, elastic). The cell runs the
first 40 steps at a coarse resolution with the elasticity scheme; raise them to see the groove form."""),
    ("code", """\
out2 = W / "yours"
evomesh.command("demo", "crack-nucleation", out=out2, resolution=0.5, steps=40, scheme="elastic", quiet=True)
r2 = json.loads((out2 / "report.json").read_text())
print(r2["stop"], "at t = %.2f: depth %.4f -> %.4f" % (r2["steps"][-1]["time"], r2["steps"][0]["depth"], r2["steps"][-1]["depth"]))
assert all(s["valid"] for s in r2["steps"])""")]


def build(cells):
    nb = new_notebook()
    nb.metadata["kernelspec"] = {"display_name": "Python 3", "language": "python", "name": "python3"}
    nb.metadata["language_info"] = {"name": "python"}
    for kind, src in cells:
        nb.cells.append(new_markdown_cell(src) if kind == "md" else new_code_cell(src))
    for i, c in enumerate(nb.cells):
        c["id"] = f"cell-{i:02d}"
    return nb


if __name__ == "__main__":
    for name, cells in NOTEBOOKS.items():
        nbformat.write(build(cells), HERE / name)
        print("wrote", HERE / name)
