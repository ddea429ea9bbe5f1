"""A solver's view of evomesh from Python, the twin of solver_coupling.cpp: a toy explicit
finite-volume solver in NumPy on a mesh whose body moves. Each time step the solver diffuses a density
stored per element (flux form: what leaves one element enters its neighbour), then evomesh moves the
body and adapts the mesh (one dynamic cycle); the density travels as a conserved element field, a
velocity as a vertex field, and the mesh velocity of the cycle comes back for an ALE scheme. The
example checks that the mass is kept through solver steps and remeshing alike (exit 1 otherwise).

    PYTHONPATH=build/python /usr/bin/python3 examples/solver_coupling.py [MESH] [OUT.vtu]

Without MESH it meshes the built-in disk-in-duct (the disk is tag 4).
"""
import sys

import numpy as np

import evomesh


def element_adjacency(elements):
    """The interior edges as (element a, element b, vertex p, vertex q): each shared edge once."""
    k = elements.shape[1]
    edges = {}
    pairs = []
    for e, tri in enumerate(elements):
        for i in range(k):
            p, q = tri[i], tri[(i + 1) % k]
            key = (min(p, q), max(p, q))
            if key in edges:
                pairs.append((edges.pop(key), e, key[0], key[1]))
            else:
                edges[key] = e
    return np.array(pairs, dtype=np.int64).reshape(-1, 4)


def areas(points, elements):
    x = points[elements]
    return 0.5 * np.abs((x[:, 1, 0] - x[:, 0, 0]) * (x[:, 2, 1] - x[:, 0, 1]) - (x[:, 1, 1] - x[:, 0, 1]) * (x[:, 2, 0] - x[:, 0, 0]))


def diffuse(mesh, density, diffusivity, dt, substeps):
    """Explicit finite-volume diffusion of the element density: per interior edge the flux
    D (u_b - u_a) |edge| / |c_b - c_a| moves mass from one element to the other, so the total is kept
    to rounding."""
    points, elements = mesh.points, mesh.elements
    area = areas(points, elements)
    centroid = points[elements].mean(axis=1)
    adj = element_adjacency(elements)
    a, b = adj[:, 0], adj[:, 1]
    length = np.linalg.norm(points[adj[:, 2]] - points[adj[:, 3]], axis=1)
    weight = diffusivity * length / np.linalg.norm(centroid[b] - centroid[a], axis=1)
    mass = density * area
    for _ in range(substeps):
        u = mass / area
        flux = weight * (u[b] - u[a]) * dt / substeps
        np.add.at(mass, a, flux)
        np.subtract.at(mass, b, flux)
    return mass / area


def main():
    mesh = evomesh.read(sys.argv[1]) if len(sys.argv) > 1 else evomesh.mesh_domain("disk-in-duct", size=0.1)
    out = sys.argv[2] if len(sys.argv) > 2 else None
    c = mesh.points[mesh.elements].mean(axis=1)
    mesh.element_fields["density"] = 1.0 + np.exp(-20 * ((c[:, 0] - 1.0) ** 2 + (c[:, 1] - 0.5) ** 2))
    p = mesh.points
    mesh.vertex_fields["velocity"] = np.column_stack([p[:, 1] * (1 - p[:, 1]), np.zeros(len(p))])
    mass = lambda: float((mesh.element_fields["density"] * areas(mesh.points, mesh.elements)).sum())
    mass0 = mass()
    dt, steps = 0.05, 4
    for step in range(steps):
        # the solver's step on the current mesh, then evomesh's cycle: the body moves 0.1 per step
        mesh.element_fields["density"] = diffuse(mesh, mesh.element_fields["density"], diffusivity=0.01, dt=dt, substeps=10)
        report = mesh.move(tag=4, translate=(0.1, 0.0), cycles=1, mesh_velocity="mesh_velocity", time_step=dt)
        fastest = np.linalg.norm(mesh.vertex_fields["mesh_velocity"], axis=1).max()
        print("step %d: %d triangles, mass %.15g (relative change %.1e), fastest mesh velocity %.3g, adaptation share %.0f%%"
              % (step + 1, len(mesh), mass(), abs(mass() - mass0) / mass0, fastest, 100 * report["cycles"][0]["adaptation_share"]))
    change = abs(mass() - mass0) / mass0
    problems = mesh.check()
    if out:
        mesh.write(out)
    print("mass %.15g before, %.15g after: relative change %.1e; valid: %s" % (mass0, mass(), change, "yes" if not problems else problems))
    return 0 if change < 1e-12 and not problems else 1


if __name__ == "__main__":
    sys.exit(main())
