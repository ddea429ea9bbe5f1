// The vertex locks the distributed layer relies on (core2d/tri_mesh.h): a frozen vertex is never
// removed or moved and no constrained edge between two frozen vertices is split; a kept vertex is
// never removed or moved. The validity checker runs after every applied operation.
#include "common/pipeline.h"
#include "core2d/check.h"
#include "core2d/pipeline.h"
#include "core2d/rectangle_mesh.h"
#include "core2d/tri_mesh.h"
#include <catch2/catch.hpp>
#include "tests/support/floating_point_trap.h"

#include <map>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {

// Checks the mesh after every applied operation.
class CheckEveryOperation : public OperationObserver {
public:
  explicit CheckEveryOperation(const TriMesh& mesh) : mesh_(mesh) {}
  void on_operation(const OperationEvent& event) override {
    if (event.refusal != Refusal::None) return;
    ++applied;
    if (!check_mesh(mesh_).ok()) ++invalid;
  }
  int applied = 0, invalid = 0;

private:
  const TriMesh& mesh_;
};

std::map<std::int64_t, Vec3> positions_of_boundary(const TriMesh& mesh) {
  std::map<std::int64_t, Vec3> p;
  for (VertexHandle v : mesh.vertices())
    if (mesh.is_boundary(v)) p[mesh.id(v)] = mesh.point(v);
  return p;
}

std::size_t boundary_edges(const TriMesh& mesh) {
  std::size_t n = 0;
  for (EdgeHandle e : mesh.edges()) n += mesh.is_boundary(e) ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("frozen boundary vertices: refinement splits no boundary edge between them and moves none, every step valid") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh({0, 0, 1, 1, 8, 8, true});
  for (VertexHandle v : mesh.vertices()) {
    mesh.set_rho(v, 0.04);
    if (mesh.is_boundary(v)) mesh.set_frozen(v, true);
  }
  mesh.set_has_rho(true);
  const auto before = positions_of_boundary(mesh);
  PipelineOptions<TriMesh> options = refine_pipeline<TriMesh>();
  options.keep_rho = true;
  CheckEveryOperation observer(mesh);
  Pipeline<TriMesh>(mesh, options, &observer).run();
  CHECK(mesh.n_faces() > 4 * 128);  // the interior was refined
  CHECK(observer.invalid == 0);
  CHECK(boundary_edges(mesh) == 32);  // 8 per side, none split
  CHECK(positions_of_boundary(mesh) == before);
  for (VertexHandle v : mesh.vertices())
    if (mesh.is_boundary(v)) CHECK(mesh.is_frozen(v));  // the lock survives compaction
}

TEST_CASE("kept vertices: coarsening far above their spacing removes none and moves none, every step valid") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh({0, 0, 1, 1, 8, 8, true});
  std::map<std::int64_t, Vec3> before;
  for (VertexHandle v : mesh.vertices()) {
    mesh.set_rho(v, 0.5);
    mesh.set_kept(v, true);
    before[mesh.id(v)] = mesh.point(v);
  }
  mesh.set_has_rho(true);
  PipelineOptions<TriMesh> options = coarsen_pipeline<TriMesh>();
  options.keep_rho = true;
  CheckEveryOperation observer(mesh);
  Pipeline<TriMesh>(mesh, options, &observer).run();
  CHECK(observer.invalid == 0);
  std::map<std::int64_t, Vec3> after;
  for (VertexHandle v : mesh.vertices()) after[mesh.id(v)] = mesh.point(v);
  CHECK(after == before);
  CHECK(mesh.n_faces() == 128);
  CHECK(check_mesh(mesh).ok());
}

TEST_CASE("a pipeline's kept tags: the left side keeps its edges through refinement, a vertex kept before is kept (not frozen) after, every step valid") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh({0, 0, 1, 1, 8, 8, true});
  std::map<std::int64_t, Vec3> left, right;
  VertexHandle corner;  // the left side's vertex at (0, 0.5), kept before (as a later round of
                        // distributed adaptation keeps the vertices outside its band)
  for (VertexHandle v : mesh.vertices()) {
    mesh.set_rho(v, 0.04);
    const Vec3 p = mesh.point(v);
    if (p[0] == 0.0) left[mesh.id(v)] = p;
    if (p[0] == 1.0) right[mesh.id(v)] = p;
    if (p[0] == 0.0 && p[1] == 0.5) corner = v;
  }
  REQUIRE(corner.is_valid());
  mesh.set_kept(corner, true);
  const std::int64_t corner_id = mesh.id(corner);  // (the handle is stale after compaction)
  mesh.set_has_rho(true);
  PipelineOptions<TriMesh> options = refine_pipeline<TriMesh>();
  options.keep_rho = true;
  options.kept_tags = {1};  // "left"
  CheckEveryOperation observer(mesh);
  Pipeline<TriMesh>(mesh, options, &observer).run();
  CHECK(observer.invalid == 0);
  CHECK(mesh.n_faces() > 4 * 128);
  std::map<std::int64_t, Vec3> left_after, right_after;
  std::size_t left_edges = 0;
  for (VertexHandle v : mesh.vertices()) {
    const Vec3 p = mesh.point(v);
    if (p[0] == 0.0) left_after[mesh.id(v)] = p;
    if (p[0] == 1.0) right_after[mesh.id(v)] = p;
    if (mesh.id(v) == corner_id) {
      CHECK(mesh.is_kept(v));
      CHECK_FALSE(mesh.is_frozen(v));
    } else {
      CHECK_FALSE(mesh.is_kept(v));  // the thaw left no other lock
    }
  }
  for (EdgeHandle e : mesh.edges()) left_edges += mesh.is_boundary(e) && mesh.tag(e) == 1 ? 1 : 0;
  CHECK(left_edges == 8);           // not split
  CHECK(left_after == left);        // not moved
  CHECK(right_after.size() > right.size());  // the right side, not kept, was split (rho 0.04 < 1/8)
}
