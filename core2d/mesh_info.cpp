#include "core2d/mesh_info.h"

#include "core2d/check.h"
#include "common/element_quality.h"

#include <algorithm>
#include <limits>

namespace evomesh::core2d {

MeshInfo mesh_info(const TriMesh& mesh) {
  MeshInfo info = mesh_counts(mesh);
  info.min_angle_deg = std::numeric_limits<double>::infinity();
  info.max_angle_deg = 0.0;
  info.min_shape = std::numeric_limits<double>::infinity();
  info.max_radius_ratio = 0.0;
  for (FaceHandle f : mesh.faces()) {
    Point3 p[3];
    int k = 0;
    for (VertexHandle v : mesh.fv_range(f)) {
      const Vec3& x = mesh.point(v);
      p[k++] = {x[0], x[1], 0.0};
    }
    const TriangleQuality q = triangle_quality(p[0], p[1], p[2]);
    info.min_angle_deg = std::min(info.min_angle_deg, q.min_angle_deg);
    info.max_angle_deg = std::max(info.max_angle_deg, q.max_angle_deg);
    info.min_shape = std::min(info.min_shape, q.shape);
    info.max_radius_ratio = std::max(info.max_radius_ratio, q.radius_ratio);
    for (double a : q.angle_deg) info.histogram.add(a);
  }
  finish_mesh_info(info, check_mesh(mesh));
  return info;
}

}  // namespace evomesh::core2d
