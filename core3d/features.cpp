#include "core3d/features.h"

#include "common/error.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace evomesh::core3d {

namespace {


Point3 face_normal(const TetMesh& mesh, const BoundaryFace& f) {
  const Point3 &a = mesh.point(f.v[0]), &b = mesh.point(f.v[1]), &c = mesh.point(f.v[2]);
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
}

// The angle between two vectors, degrees (atan2 of the cross and dot products: no acos).
double angle_deg(const Point3& n, const Point3& m) {
  const double cx = n[1] * m[2] - n[2] * m[1], cy = n[2] * m[0] - n[0] * m[2], cz = n[0] * m[1] - n[1] * m[0];
  const double dot = n[0] * m[0] + n[1] * m[1] + n[2] * m[2];
  return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), dot) * 180.0 / M_PI;
}

}  // namespace

const char* to_string(VertexKind kind) {
  switch (kind) {
    case VertexKind::Interior: return "interior";
    case VertexKind::Surface: return "surface";
    case VertexKind::Feature: return "feature";
    case VertexKind::Corner: return "corner";
  }
  return "?";
}

BoundaryFeatures::BoundaryFeatures(const TetMesh& mesh, const FeatureOptions& options) {
  const std::size_t n = mesh.n_vertices();
  kind_.assign(n, VertexKind::Interior);
  n_feature_.assign(n, 0);
  // Tags met at each vertex: the first three distinct ones are enough to tell "three or more".
  std::vector<std::array<int, 3>> tags(n);
  std::vector<int> n_tags(n, 0);
  // Directed boundary edge (a -> b) -> its face, per region: each region's boundary (its outer faces
  // and its side of the interfaces) is a closed surface of its own (core3d/tet_mesh.h).
  std::map<int, std::unordered_map<std::uint64_t, int>> directed_of;
  auto directed_key = [](int a, int b) { return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b); };
  for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()); ++f) {
    const BoundaryFace& bf = mesh.boundary_face(f);
    auto& directed = directed_of[mesh.region(bf.tet)];
    for (int i = 0; i < 3; ++i) {
      const int v = bf.v[at(i)];
      kind_[at(v)] = VertexKind::Surface;
      auto& list = tags[at(v)];
      if (std::find(list.begin(), list.begin() + std::min(n_tags[at(v)], 3), bf.tag) == list.begin() + std::min(n_tags[at(v)], 3)) {
        if (n_tags[at(v)] < 3) list[at(n_tags[at(v)])] = bf.tag;
        ++n_tags[at(v)];
      }
      directed.emplace(directed_key(v, bf.v[at((i + 1) % 3)]), f);
    }
  }
  for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()); ++f) {
    const BoundaryFace& bf = mesh.boundary_face(f);
    const auto& directed = directed_of[mesh.region(bf.tet)];
    for (int i = 0; i < 3; ++i) {
      const int a = bf.v[at(i)], b = bf.v[at((i + 1) % 3)];
      if (a > b) continue;  // each edge once per region, from the face holding it as a -> b with a < b
      auto it = directed.find(directed_key(b, a));
      EVOMESH_ASSERT_MSG(it != directed.end(), "BoundaryFeatures: the boundary is not closed (run check_mesh)");
      const BoundaryFace& other = mesh.boundary_face(it->second);
      // Within one tag whose exact shape is known (a plane, sphere or cylinder: smooth) the surface
      // does not bend sharply, whatever its facets do: a cluster of badly shaped faces on a sphere
      // must not pin its vertices as corners. On a Faceted tag every fold of the input's facets is a
      // feature; the angle decides only for tags without a shape.
      bool feature = bf.tag != other.tag;
      if (!feature) {
        const double angle = angle_deg(face_normal(mesh, bf), face_normal(mesh, other));
        switch (mesh.surface(bf.tag).kind) {
          case SurfaceKind::Plane:
          case SurfaceKind::Sphere:
          case SurfaceKind::Cylinder: break;
          case SurfaceKind::Faceted: feature = angle > options.faceted_angle_deg; break;
          case SurfaceKind::None: feature = angle > options.feature_angle_deg; break;
        }
      }
      if (!feature || !feature_edges_.insert(key(a, b)).second) continue;  // an interface edge: once for both sides
      ++n_feature_[at(a)];
      ++n_feature_[at(b)];
    }
  }
  for (std::size_t v = 0; v < n; ++v) {
    if (kind_[v] == VertexKind::Interior) continue;
    const int k = n_feature_[v];
    if (k == 1 || k >= 3 || n_tags[v] >= 3 || mesh.is_frozen(static_cast<int>(v))) kind_[v] = VertexKind::Corner;
    else if (k == 2) kind_[v] = VertexKind::Feature;
  }
}

VertexKind BoundaryFeatures::kind(int v) const {
  EVOMESH_ASSERT_MSG(v >= 0 && at(v) < kind_.size(), "BoundaryFeatures: a vertex added after the classification (classify again)");
  return kind_[at(v)];
}

int BoundaryFeatures::n_feature_edges(int v) const {
  EVOMESH_ASSERT(v >= 0 && at(v) < n_feature_.size());
  return n_feature_[at(v)];
}

std::size_t BoundaryFeatures::count(VertexKind k) const { return static_cast<std::size_t>(std::count(kind_.begin(), kind_.end(), k)); }

void BoundaryFeatures::on_collapse(int removed, int survivor, int other) {
  EVOMESH_ASSERT(kind(removed) != VertexKind::Corner);
  if (kind(removed) == VertexKind::Feature) {
    EVOMESH_ASSERT(is_feature_edge(removed, survivor) && other >= 0 && is_feature_edge(removed, other) && !is_feature_edge(survivor, other));
    feature_edges_.erase(key(removed, survivor));
    feature_edges_.erase(key(removed, other));
    feature_edges_.insert(key(survivor, other));
  }
  kind_[at(removed)] = VertexKind::Interior;
  n_feature_[at(removed)] = 0;
}

}  // namespace evomesh::core3d
