// A solver's view of evomesh: load a mesh, prescribe the boundary displacement of a moving body per
// vertex, run the dynamic cycle (move, coarsen, swap, boundary, rho, enrich) one step at a time, and
// read back the fields carried through it and which old vertices survived.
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
    const int pressure = mesh.add_field(FieldInfo{"pressure", 1, TransferRule::Interpolate});
    const int tracer = mesh.add_field(FieldInfo{"tracer", 1, TransferRule::MoveWithVertex});
    for (VertexHandle v : mesh.vertices()) {
      mesh.field(v, pressure)[0] = 1.0 - 0.1 * mesh.point(v)[0];
      mesh.field(v, tracer)[0] = static_cast<double>(mesh.id(v));
    }
    std::unordered_map<std::int64_t, Vec3> before;  // the solver's own record, by stable id
    for (VertexHandle v : mesh.vertices()) before[mesh.id(v)] = mesh.point(v);

    // 3. Boundary displacement per vertex: the body (tag 4) moves on a small arc, per cycle.
    BoundaryMotion motion;
    motion.set(4, TagMotion::from_callback([](const Point3& p, std::int64_t) { return Point3{0.2, 0.02 * std::sin(p[0]), 0.0}; }));

    // 4. Step the cycle: each step is one elementary operation; the solver could interleave its own work.
    DynamicCycle cycle(mesh, motion, 2);
    std::size_t steps = 0;
    while (cycle.step() != StepStatus::Done) ++steps;
    if (cycle.failed()) {
      std::fprintf(stderr, "the movement stage failed: the mesh is the last valid state\n");
      return 3;
    }

    // 5. Read back: survivors by stable id (the old-to-new vertex map), fields on every vertex.
    std::size_t survivors = 0, fresh = 0;
    for (VertexHandle v : mesh.vertices()) (before.count(mesh.id(v)) ? survivors : fresh) += 1;
    const CheckReport report = check_mesh(mesh);
    std::printf("%zu steps; %zu old vertices survive, %zu are new; valid: %s\n", steps, survivors, fresh, report.ok() ? "yes" : "no");
    write_mesh(argv[2], mesh.to_data());
    return report.ok() ? 0 : 1;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
