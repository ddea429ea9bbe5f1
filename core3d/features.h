// Boundary classification of a tetrahedral mesh: feature edges, corners, feature, surface and
// interior vertices (the 3D counterpart of core2d's corners and curves, for the boundary rules of the
// edge collapse, paper section 2).
//
// Definitions (every boundary edge is shared by exactly two boundary faces on a valid mesh):
//   feature edge     a boundary edge whose two faces have different tags, or whose outward normals
//                    differ by more than feature_angle_deg (the surface bends sharply there) on a
//                    tag without an exact shape (TetMesh::surface: planes, spheres and cylinders
//                    are smooth, so their facets' angles never make a feature), or by more than
//                    faceted_angle_deg, rounding, on a Faceted tag (the input's polyhedron: each
//                    of its folds is kept, so no collapse moves the surface off its facets);
//   corner vertex    a boundary vertex with exactly 1 or at least 3 feature edges, or where at least
//                    3 tags meet: it never moves and never goes;
//   feature vertex   a boundary vertex with exactly 2 feature edges: it may move only along them;
//   surface vertex   any other boundary vertex (its faces all have one tag, and it has no feature
//                    edge): it may move only on its surface;
//   interior vertex  a vertex of no boundary face.
//
//          corner  feature   feature  corner            the box: its 12 edges are feature edges (90
//            +-------*--------*--------+                degrees between its sides), its 8 corners
//            |                         |                corners (3 feature edges), the vertices on
//            |   o surface   o         |                its edges feature vertices, those inside a
//            |                         |                side surface vertices
//
// The classification is geometric and computed once (classify); operators that keep it current
// (the edge collapse) update it incrementally, so it is "kept": a feature vertex collapsed along its
// feature edge hands that edge on to the survivor, and nothing else changes. After other operators
// (insertion, boundary split, movement) it is built again.
#pragma once

#include "core3d/tet_mesh.h"

#include <cstdint>
#include <unordered_set>
#include <utility>
#include <vector>

namespace evomesh::core3d {

struct FeatureOptions {
  double feature_angle_deg = 30.0;  // a boundary edge whose face normals differ by more is a feature
  double faceted_angle_deg = 1e-8;  // ... by more than this on a Faceted tag (faces of one input
                                    // facet differ by rounding only)
};

enum class VertexKind { Interior, Surface, Feature, Corner };

const char* to_string(VertexKind kind);

class BoundaryFeatures {
public:
  BoundaryFeatures() = default;
  /// Classifies every vertex and boundary edge of `mesh` (deleted vertices are Interior).
  explicit BoundaryFeatures(const TetMesh& mesh, const FeatureOptions& options = {});

  /// The kind of vertex v; a vertex appended after the classification is not known (asserted).
  VertexKind kind(int v) const;
  bool is_boundary(int v) const { return kind(v) != VertexKind::Interior; }
  bool is_feature_edge(int u, int v) const { return feature_edges_.count(key(u, v)) != 0; }
  /// The number of feature edges at v.
  int n_feature_edges(int v) const;
  std::size_t n_vertices() const { return kind_.size(); }
  std::size_t n_feature_edges() const { return feature_edges_.size(); }
  /// Vertices of each kind.
  std::size_t count(VertexKind kind) const;

  /// Records the collapse of `removed` into `survivor` (core3d/edge_collapse.h): a feature vertex
  /// hands its other feature edge (removed, other) on as (survivor, other); `removed` becomes
  /// Interior (it no longer exists). Preconditions as the collapse checks them: a corner is never
  /// removed, a feature vertex only along one of its feature edges.
  void on_collapse(int removed, int survivor, int other_feature_neighbour);

private:
  static std::uint64_t key(int u, int v) {
    if (u > v) std::swap(u, v);
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(u)) << 32) | static_cast<std::uint32_t>(v);
  }
  std::vector<VertexKind> kind_;
  std::vector<int> n_feature_;
  std::unordered_set<std::uint64_t> feature_edges_;
};

}  // namespace evomesh::core3d
