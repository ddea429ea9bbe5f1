#include "core2d/coarsening.h"

#include "common/coarsening_impl.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/dynamic_cycle.h"

#include <algorithm>

namespace evomesh {
template class Coarsener<core2d::TriMesh>;
}  // namespace evomesh

namespace evomesh::core2d {

CoarseningMarker<TriMesh> size_marker(double size_factor) {
  return [size_factor](const TriMesh& m, int face) {
    const FaceHandle f(face);
    double longest = 0.0, rho = 0.0;
    for (HalfedgeHandle h : m.fh_range(f)) longest = std::max(longest, m.calc_edge_length(h));
    for (VertexHandle v : m.fv_range(f)) rho += m.rho(v) / 3.0;
    const double ratio = size_factor * rho / longest;
    return ratio > 1.0 ? ratio : 0.0;
  };
}

}  // namespace evomesh::core2d
