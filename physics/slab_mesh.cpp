#include "physics/slab_mesh.h"

#include "common/error.h"
#include "io/mesh_data.h"

#include <cmath>
#include <string>

namespace evomesh::physics {

using core2d::TriMesh;

TriMesh make_slab_mesh(const SlabOptions& o) {
  std::vector<Point3> top(at(o.nx + 1));
  for (int i = 0; i <= o.nx; ++i) {
    const double x = i == o.nx ? o.length : o.length * i / o.nx;
    top[at(i)] = {x, o.height + (o.surface ? o.surface(x) : 0.0), 0.0};
  }
  return make_slab_mesh(o, top);
}

TriMesh make_slab_mesh(const SlabOptions& o, const std::vector<Point3>& top) {
  EVOMESH_ASSERT(o.nx >= 1 && o.ny >= 1 && o.length > 0 && o.height > 0 && o.grading >= 0);
  EVOMESH_ASSERT(top.size() == at(o.nx + 1));
  const int nx = o.nx, ny = o.ny;
  MeshData data;
  data.dim = 2;
  data.points.resize(at((nx + 1) * (ny + 1)));
  for (int j = 0; j <= ny; ++j) {
    const double t = static_cast<double>(j) / ny;
    const double s = j == ny ? 1.0 : o.grading == 0.0 ? t : (1.0 - std::exp(-o.grading * t)) / (1.0 - std::exp(-o.grading));
    for (int i = 0; i <= nx; ++i) {
      const double x_bottom = i == nx ? o.length : o.length * i / nx;
      const Point3& p = top[at(i)];
      // The side columns keep their x exactly, so the sides are exact segments.
      const double x = i == 0 ? 0.0 : i == nx ? o.length : x_bottom + s * (p[0] - x_bottom);
      data.points[at(slab_vertex(o, i, j))] = {x, s * p[1], 0.0};
    }
  }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = slab_vertex(o, i, j), b = slab_vertex(o, i + 1, j), c = slab_vertex(o, i + 1, j + 1), d = slab_vertex(o, i, j + 1);
      const bool flip = o.alternate && ((i + j) % 2 == 1);
      const std::int32_t tris[2][3] = {{a, b, flip ? d : c}, {flip ? b : a, c, d}};
      for (const auto& tri : tris) {
        data.elements.insert(data.elements.end(), tri, tri + 3);
        data.element_tags.push_back(0);
      }
    }
  auto facet = [&](int a, int b, int tag) {
    data.facets.push_back(a);
    data.facets.push_back(b);
    data.facet_tags.push_back(tag);
  };
  for (int i = 0; i < nx; ++i) {
    facet(slab_vertex(o, i, 0), slab_vertex(o, i + 1, 0), SlabBottom);
    facet(slab_vertex(o, i + 1, ny), slab_vertex(o, i, ny), SlabTop);
  }
  for (int j = 0; j < ny; ++j) {
    facet(slab_vertex(o, nx, j), slab_vertex(o, nx, j + 1), SlabRight);
    facet(slab_vertex(o, 0, j + 1), slab_vertex(o, 0, j), SlabLeft);
  }
  data.tag_names = {{SlabLeft, "left"}, {SlabRight, "right"}, {SlabBottom, "bottom"}, {SlabTop, "top"}};
  std::vector<std::string> warnings;
  TriMesh mesh = TriMesh::from_data(data, warnings);
  EVOMESH_ASSERT_MSG(warnings.empty(), warnings.front());
  // The straight sides are exact segments (a split on them stays on them).
  bool flat = true;
  for (const Point3& p : top) flat = flat && p[1] == top[0][1];
  for (core2d::EdgeHandle e : mesh.edges()) {
    if (!mesh.is_boundary(e) || mesh.curve(e) < 0 || (mesh.tag(e) == SlabTop && !flat)) continue;
    core2d::BoundaryCurve& curve = mesh.curves()[at(mesh.curve(e))];
    if (curve.kind == core2d::CurveKind::Segment) continue;
    const core2d::HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    curve = core2d::BoundaryCurve::segment(curve.tag, mesh.point(mesh.from_vertex_handle(h)), mesh.point(mesh.to_vertex_handle(h)));
  }
  return mesh;
}

}  // namespace evomesh::physics
