#include "core2d/coarsening.h"

#include "common/coarsening_impl.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/dynamic_cycle.h"

#include <algorithm>

namespace evomesh {
template class Coarsener<core2d::TriMesh>;
}  // namespace evomesh

namespace evomesh::core2d {

// A constrained edge shorter than this times rho (the mean of its ends) marks its triangle too: a
// split for a passing body or an encroaching insertion leaves boundary edges of 0.5-0.75 rho whose
// triangles are not small by their longest edge, and nothing removed them (the rotating ellipse's
// 67 edges grew to 74 in 30 cycles, disk-in-duct's walls 81 to 90 in 7; at 0.8: 71 and 87).
constexpr double kShortConstrainedEdge = 0.8;

CoarseningMarker<TriMesh> size_marker(double size_factor, double short_edge_factor) {
  return [size_factor, short_edge_factor](const TriMesh& m, int face) {
    const FaceHandle f(face);
    double longest = 0.0, rho = 0.0;
    for (HalfedgeHandle h : m.fh_range(f)) longest = std::max(longest, m.calc_edge_length(h));
    for (VertexHandle v : m.fv_range(f)) rho += m.rho(v) / 3.0;
    double ratio = size_factor * rho / longest;
    for (HalfedgeHandle h : m.fh_range(f)) {
      const double edge_rho = 0.5 * (m.rho(m.from_vertex_handle(h)) + m.rho(m.to_vertex_handle(h)));
      const bool inner = !m.is_constrained(m.from_vertex_handle(h)) && !m.is_constrained(m.to_vertex_handle(h));
      const double factor = m.is_constrained(m.edge_handle(h)) ? kShortConstrainedEdge : inner ? short_edge_factor : 0.0;
      ratio = std::max(ratio, factor * edge_rho / m.calc_edge_length(h));
    }
    return ratio > 1.0 ? ratio : 0.0;
  };
}

}  // namespace evomesh::core2d
