// Helpers of the 2D tests on users' meshes (tests/data/core2d, made by gmsh: their .geo beside them):
// reading one, and checking the mesh after every operation of a run.
#pragma once

#include "common/operation_log.h"
#include "core2d/check.h"
#include "core2d/tri_mesh.h"
#include "io/mesh_io.h"

#include <set>
#include <string>
#include <vector>

namespace evomesh_test {

inline evomesh::core2d::TriMesh read_test_mesh(const std::string& name) {
  std::vector<std::string> warnings;
  const evomesh::MeshData data = evomesh::read_mesh(std::string(EVOMESH_TEST_DATA) + "/core2d/" + name, warnings);
  return evomesh::core2d::TriMesh::from_data(data, warnings);
}

// Checks the mesh after every applied operation: valid, and no triangle outside the regions it
// started with (a new triangle takes the region of the ones it replaces).
struct EveryOperation : evomesh::OperationObserver {
  const evomesh::core2d::TriMesh* mesh = nullptr;
  std::set<int> regions;
  std::size_t applied = 0;
  std::vector<std::string> problems;
  void on_operation(const evomesh::OperationEvent& event) override {
    if (!event.applied() || event.kind == evomesh::OperationKind::MoveSubstep || problems.size() > 3) return;
    ++applied;
    const evomesh::CheckReport r = evomesh::core2d::check_mesh(*mesh);
    if (!r.ok()) problems.push_back(std::string(event.stage) + ": " + r.to_string());
    for (evomesh::core2d::FaceHandle f : mesh->faces())
      if (!regions.count(mesh->region(f))) {
        problems.push_back(std::string(event.stage) + ": a triangle of region " + std::to_string(mesh->region(f)));
        break;
      }
  }
};

}  // namespace evomesh_test
