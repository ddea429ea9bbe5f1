#include "core2d/dynamic_cycle.h"

#include "common/dynamic_cycle_impl.h"

#include <algorithm>
#include <cmath>

namespace evomesh {
template class DynamicCycle<core2d::TriMesh>;
}  // namespace evomesh

namespace evomesh::core2d {

double smallest_angle_deg(const TriMesh& m, int face) {
  const HalfedgeHandle h = m.halfedge_handle(FaceHandle(face));
  const Vec3 p[3] = {m.point(m.from_vertex_handle(h)), m.point(m.to_vertex_handle(h)), m.point(m.to_vertex_handle(m.next_halfedge_handle(h)))};
  double smallest = M_PI;
  for (int k = 0; k < 3; ++k) {
    const Vec3 u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
    smallest = std::min(smallest, std::atan2(std::fabs(u[0] * w[1] - u[1] * w[0]), u | w));
  }
  return smallest * 180.0 / M_PI;
}

}  // namespace evomesh::core2d
