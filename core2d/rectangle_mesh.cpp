#include "core2d/rectangle_mesh.h"

#include "common/error.h"
#include "core2d/tri_mesh_editor.h"

#include <vector>

namespace evomesh::core2d {

TriMesh make_rectangle_mesh(const RectangleOptions& o) {
  EVOMESH_ASSERT(o.nx >= 1 && o.ny >= 1 && o.x1 > o.x0 && o.y1 > o.y0);
  TriMesh mesh;
  const int nx = o.nx, ny = o.ny;
  mesh.reserve(static_cast<std::size_t>((nx + 1) * (ny + 1)), static_cast<std::size_t>(3 * nx * ny + nx + ny),
               static_cast<std::size_t>(2 * nx * ny));
  std::vector<VertexHandle> vh(static_cast<std::size_t>((nx + 1) * (ny + 1)));
  auto at = [&](int i, int j) -> VertexHandle& { return vh[static_cast<std::size_t>(j * (nx + 1) + i)]; };
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      // Exact end values on the sides so the boundary is exactly straight.
      const double x = i == nx ? o.x1 : o.x0 + (o.x1 - o.x0) * i / nx;
      const double y = j == ny ? o.y1 : o.y0 + (o.y1 - o.y0) * j / ny;
      at(i, j) = mesh.new_vertex(Vec3(x, y, 0.0));
    }
  TriMeshEditor edit(mesh);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const VertexHandle a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      const bool flip = o.alternate && ((i + j) % 2 == 1);
      if (!flip) {
        edit.add_face(a, b, c);
        edit.add_face(a, c, d);
      } else {
        edit.add_face(a, b, d);
        edit.add_face(b, c, d);
      }
    }
  for (FaceHandle f : mesh.faces()) mesh.set_region(f, 0);
  for (EdgeHandle e : mesh.edges()) {
    mesh.set_tag(e, 0);
    mesh.set_curve(e, -1);
    if (!mesh.is_boundary(e)) continue;
    const Vec3 m = 0.5 * (mesh.point(mesh.to_vertex_handle(mesh.halfedge_handle(e, 0))) +
                          mesh.point(mesh.from_vertex_handle(mesh.halfedge_handle(e, 0))));
    int tag = 3;
    if (m[0] == o.x0) tag = 1;
    else if (m[0] == o.x1) tag = 2;
    mesh.set_tag(e, tag);
  }
  mesh.tag_names() = {{1, "left"}, {2, "right"}, {3, "walls"}};
  mesh.detect_corners_and_curves();
  // The four sides are exact segments.
  for (EdgeHandle e : mesh.edges()) {
    if (!mesh.is_boundary(e)) continue;
    BoundaryCurve& curve = mesh.curves()[static_cast<std::size_t>(mesh.curve(e))];
    if (curve.kind == CurveKind::Segment) continue;
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    curve = BoundaryCurve::segment(curve.tag, mesh.point(mesh.from_vertex_handle(h)), mesh.point(mesh.to_vertex_handle(h)));
  }
  return mesh;
}

}  // namespace evomesh::core2d
