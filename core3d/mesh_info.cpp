#include "core3d/mesh_info.h"

#include "common/element_quality.h"
#include "core3d/check.h"

#include <algorithm>
#include <limits>

namespace evomesh::core3d {

MeshInfo mesh_info(const TetMesh& mesh) {
  MeshInfo info = mesh_counts(mesh);
  info.min_dihedral_deg = std::numeric_limits<double>::infinity();
  info.max_dihedral_deg = 0.0;
  info.min_shape = std::numeric_limits<double>::infinity();
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto p = mesh.tet_points(t);
    const TetrahedronQuality q = tetrahedron_quality(p[0], p[1], p[2], p[3]);
    info.min_dihedral_deg = std::min(info.min_dihedral_deg, q.min_dihedral_deg);
    info.max_dihedral_deg = std::max(info.max_dihedral_deg, q.max_dihedral_deg);
    info.min_shape = std::min(info.min_shape, q.shape);
    info.max_radius_ratio = std::max(info.max_radius_ratio, q.radius_ratio);
    for (double a : q.dihedral_deg) info.histogram.add(a);
    if (q.min_dihedral_deg < 10.0) ++info.tets_below_10_deg;
    if (q.max_dihedral_deg > 170.0) ++info.tets_above_170_deg;
  }
  finish_mesh_info(info, check_mesh(mesh));
  return info;
}

}  // namespace evomesh::core3d
