#include "core3d/coarsening.h"

#include "common/coarsening_impl.h"

#include "common/element_quality.h"
#include "common/error.h"
#include "core3d/edge_split.h"
#include "core3d/sliver_removal.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh {
template class Coarsener<core3d::TetMesh>;
}  // namespace evomesh

namespace evomesh::core3d {

CollapseOptions default_collapse() {
  CollapseOptions options;
  options.max_edge_factor = 1.3;
  return options;
}

CoarseningMarker<TetMesh> size_marker(double size_factor, double short_edge_factor) {
  const double short_factor = std::max(kShortEdgeFactor, short_edge_factor);
  return [size_factor, short_factor](const TetMesh& m, int t) {
    const auto& tv = m.tet(t);
    double longest2 = 0.0, shortest2 = std::numeric_limits<double>::infinity(), rho = 0.0;
    for (int k = 0; k < 6; ++k) {
      const double l2 = squared_distance(m.point(tv[at(tet_edge_vertices[k][0])]), m.point(tv[at(tet_edge_vertices[k][1])]));
      longest2 = std::max(longest2, l2);
      shortest2 = std::min(shortest2, l2);
    }
    for (int v : tv) rho += 0.25 * m.rho(v);
    if (!(longest2 > 0.0)) return 0.0;
    const double ratio = std::max(size_factor * rho / std::sqrt(longest2), short_factor * rho / std::sqrt(shortest2));
    return ratio > 1.0 ? ratio : 0.0;
  };
}

}  // namespace evomesh::core3d
