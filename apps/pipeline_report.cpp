#include "apps/pipeline_report.h"

#include "common/element_quality.h"

#include <algorithm>
#include <limits>

namespace evomesh::app {

Json dihedral_summary(const core3d::TetMesh& mesh) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  std::size_t below = 0, above = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto p = mesh.tet_points(t);
    const TetrahedronQuality q = tetrahedron_quality(p[0], p[1], p[2], p[3]);
    lo = std::min(lo, q.min_dihedral_deg);
    hi = std::max(hi, q.max_dihedral_deg);
    below += q.min_dihedral_deg < 10.0;
    above += q.max_dihedral_deg > 170.0;
  }
  Json j = Json::object();
  j["elements"] = mesh.n_tets();
  j["min_dihedral_deg"] = mesh.n_tets() ? lo : 0.0;
  j["max_dihedral_deg"] = hi;
  j["tets_below_10_deg"] = below;
  j["tets_above_170_deg"] = above;
  return j;
}

}  // namespace evomesh::app
