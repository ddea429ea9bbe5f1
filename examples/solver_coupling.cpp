// A solver's view of evomesh: load a mesh, prescribe the boundary displacement of a moving body per
// vertex, run the dynamic cycle (move, coarsen, swap, boundary, rho, enrich) one step at a time, and
// read back the fields carried through it, the mesh velocity, and which old vertices and elements
// survived. A finite-volume solver's density lives per element (rule conserve: its total, the mass,
// is kept through every operation and the movement); a velocity lives per vertex (interpolate: a
// field of space). The example checks the mass and exits 1 if it changed by more than 1e-12.
//
//   solver_coupling MESH.msh OUT.vtu
//
// Build against an installed evomesh with
//   find_package(evomesh REQUIRED)
//   target_link_libraries(my_solver PRIVATE evomesh::evomesh_core2d)
#include "core2d/check.h"
#include "common/error.h"
#include "io/mesh_io.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/length_density.h"
#include "core2d/tri_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

using namespace evomesh;
using namespace evomesh::core2d;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: solver_coupling MESH OUT.vtu\n");
    return 2;
  }
  try {
    // 1. Load: any .msh / .vtu / .mesh file; bad input throws InputError("FILE:LINE: problem").
    std::vector<std::string> warnings;
    MeshData data = read_mesh(argv[1], warnings);
    data.source = argv[1];
    TriMesh mesh = TriMesh::from_data(data, warnings);

    // 2. The solver's state: a vertex field that moves with the material (MoveWithVertex) and one that
    //    is interpolated onto new vertices.
    //    is interpolated onto new vertices; a velocity per vertex; a density per element (finite
    //    volumes), whose total is the mass.
    const int pressure = mesh.add_field(FieldInfo{"pressure", 1, TransferRule::Interpolate});
    const int tracer = mesh.add_field(FieldInfo{"tracer", 1, TransferRule::MoveWithVertex});
    const int velocity = mesh.add_field(FieldInfo{"velocity", 2, TransferRule::Interpolate});
    const int density = mesh.add_element_field(ElementFieldInfo{"density", 1, ElementRule::Conserve});
    for (VertexHandle v : mesh.vertices()) {
      const Vec3& p = mesh.point(v);
      mesh.field(v, pressure)[0] = 1.0 - 0.1 * p[0];
      mesh.field(v, tracer)[0] = static_cast<double>(mesh.id(v));
      mesh.field(v, velocity) = Vec3(p[1] * (1 - p[1]), 0.0, 0.0);  // a channel's parabola
    }
    auto mass = [&] {
      double m = 0;
      for (FaceHandle f : mesh.faces()) m += mesh.element_field(f.idx(), density, 0) * mesh.element_measure(f.idx());
      return m;
    };
    for (FaceHandle f : mesh.faces()) {
      const Vec3 c = mesh.calc_face_centroid(f);
      mesh.element_field(f.idx(), density, 0) = 1.2 + 0.1 * std::sin(3 * c[0]) * c[1];
    }
    const double mass_before = mass();
    std::unordered_map<std::int64_t, Vec3> before;  // the solver's own record, by stable id
    for (VertexHandle v : mesh.vertices()) before[mesh.id(v)] = mesh.point(v);
    std::unordered_map<std::int64_t, double> cells_before;  // and its cells', by stable element id
    for (FaceHandle f : mesh.faces()) cells_before[mesh.element_id(f.idx())] = mesh.element_field(f.idx(), density, 0);

    // 3. Boundary displacement per vertex: the body (tag 4) moves on a small arc, per cycle.
    BoundaryMotion motion;
    motion.set(4, TagMotion::from_callback([](const Point3& p, std::int64_t) { return Point3{0.2, 0.02 * std::sin(p[0]), 0.0}; }));

    // 4. Step the cycle: each step is one elementary operation; the solver could interleave its own work.
    //    The mesh velocity of each cycle (displacement over the solver's time step) comes back as a
    //    vertex field, as an ALE scheme needs it.
    DynamicCycleOptions<TriMesh> options;
    options.velocity_field = "mesh_velocity";
    options.time_step = 0.05;
    DynamicCycle cycle(mesh, motion, 2, options);
    std::size_t steps = 0;
    while (cycle.step() != StepStatus::Done) ++steps;
    if (cycle.failed()) {
      std::fprintf(stderr, "the movement stage failed: the mesh is the last valid state\n");
      return 3;
    }

    // 5. Read back: survivors by stable id (the old-to-new maps of vertices and elements: an element
    //    keeps its id while no operator reshapes it, moved or not), fields on every vertex and
    //    element, the mesh velocity, the mass.
    std::size_t survivors = 0, fresh = 0, cells_kept = 0, cells_new = 0;
    for (VertexHandle v : mesh.vertices()) (before.count(mesh.id(v)) ? survivors : fresh) += 1;
    for (FaceHandle f : mesh.faces()) (cells_before.count(mesh.element_id(f.idx())) ? cells_kept : cells_new) += 1;
    const int mesh_velocity = mesh.find_field("mesh_velocity");
    double fastest = 0;
    for (VertexHandle v : mesh.vertices()) fastest = std::max(fastest, mesh.field(v, mesh_velocity).norm());
    const double mass_after = mass(), mass_change = std::fabs(mass_after - mass_before) / mass_before;
    const CheckReport report = check_mesh(mesh);
    std::printf("%zu steps; %zu old vertices survive, %zu are new; %zu old elements survive, %zu are new; valid: %s\n", steps, survivors,
                fresh, cells_kept, cells_new, report.ok() ? "yes" : "no");
    std::printf("mass %.15g before, %.15g after (relative change %.1e); fastest mesh velocity %.4g\n", mass_before, mass_after, mass_change, fastest);
    write_mesh(argv[2], mesh.to_data());
    return report.ok() && mass_change < 1e-12 ? 0 : 1;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
