#include "core3d/jacobi_motion.h"

#include "common/error.h"
#include "common/jacobi_sweeps.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace evomesh::core3d {

struct JacobiMotion::Impl {
  MotionTopology topology;
  JacobiMotionOptions options;
  // Row r (unknown r): its neighbours, interior and boundary, in compressed rows (no diagonal).
  std::vector<int> row_start;         // n_unknowns + 1
  std::vector<int> neighbour;         // vertex index of each entry
  std::vector<int> tet_entry;         // 16 per tet k: the row entry of (i, j), -1 for none
  std::vector<double> weight;         // eps sigma_0k / S_0, per entry (eq 11)
  std::vector<double> tau;            // eq (5), per tet k
  std::vector<double> values;         // the iterate: x, y, z of every vertex, interleaved
  JacobiWorkspace workspace;          // the rings (common/jacobi_sweeps.h)
  std::vector<char> moving;           // per vertex: a Dirichlet vertex whose displacement is not zero
};

JacobiMotion::JacobiMotion(const TetMesh& mesh, const JacobiMotionOptions& options) : impl_(std::make_unique<Impl>()) {
  EVOMESH_ASSERT_MSG(options.relaxation > 0.0 && options.relaxation <= 1.0, "eq (11) needs 0 < eps <= 1");
  EVOMESH_ASSERT(options.tolerance >= 0.0 && options.max_sweeps >= 1);
  EVOMESH_ASSERT_MSG(options.active_drop >= 0.0 && options.active_drop <= 1.0 / 3.0,
                     "active_drop is at most a third of the stopping threshold (common/jacobi_sweeps.h)");
  Impl& s = *impl_;
  s.options = options;
  s.topology = build_motion_topology(mesh);
  const MotionTopology& t = s.topology;
  const std::size_t n_unknowns = t.n_unknowns();

  // The rows without the diagonal: coupled entries minus the unknown itself, then the Dirichlet ones.
  std::vector<int> coupled2entry(t.coupled_unknown.size(), -1), dirichlet2entry(t.dirichlet_vertex.size(), -1);
  s.row_start.assign(n_unknowns + 1, 0);
  s.neighbour.reserve(t.coupled_unknown.size() + t.dirichlet_vertex.size() - n_unknowns);
  for (std::size_t r = 0; r < n_unknowns; ++r) {
    for (int e = t.coupled_start[r]; e < t.coupled_start[r + 1]; ++e) {
      const int u = t.coupled_unknown[static_cast<std::size_t>(e)];
      if (u == static_cast<int>(r)) continue;
      coupled2entry[static_cast<std::size_t>(e)] = static_cast<int>(s.neighbour.size());
      s.neighbour.push_back(t.unknown2vertex[static_cast<std::size_t>(u)]);
    }
    for (int e = t.dirichlet_start[r]; e < t.dirichlet_start[r + 1]; ++e) {
      dirichlet2entry[static_cast<std::size_t>(e)] = static_cast<int>(s.neighbour.size());
      s.neighbour.push_back(t.dirichlet_vertex[static_cast<std::size_t>(e)]);
    }
    s.row_start[r + 1] = static_cast<int>(s.neighbour.size());
  }
  s.tet_entry.assign(16 * t.n_tets(), -1);
  for (std::size_t k = 0; k < 16 * t.n_tets(); ++k) {
    if ((k % 16) % 5 == 0) continue;  // the diagonal (local i == j: 0, 5, 10, 15)
    const int e = t.tet2entry[k];
    if (e == -1) continue;
    s.tet_entry[k] = e >= 0 ? coupled2entry[static_cast<std::size_t>(e)] : dirichlet2entry[static_cast<std::size_t>(-2 - e)];
    EVOMESH_ASSERT(s.tet_entry[k] >= 0);
  }
  s.weight.assign(s.neighbour.size(), 0.0);
  s.values.assign(3 * t.n_vertices, 0.0);
  s.workspace.resize(n_unknowns, s.neighbour.size(), t.n_vertices, 3);
  s.moving.assign(t.n_vertices, 0);
  update_geometry(mesh);
}

JacobiMotion::~JacobiMotion() = default;
JacobiMotion::JacobiMotion(JacobiMotion&&) noexcept = default;
JacobiMotion& JacobiMotion::operator=(JacobiMotion&&) noexcept = default;

const MotionTopology& JacobiMotion::topology() const { return impl_->topology; }

void JacobiMotion::update_geometry(const TetMesh& mesh) {
  Impl& s = *impl_;
  const MotionTopology& t = s.topology;
  EVOMESH_ASSERT(mesh.n_vertices() == t.n_vertices);
  if (s.options.variable_diffusivity)
    element_diffusivity(t, mesh.points(), s.tau);
  else
    s.tau.assign(t.n_tets(), 1.0);
  // sigma_0k: the tau of the tetrahedra incident to the edge (eq 10), summed in tet order.
  std::fill(s.weight.begin(), s.weight.end(), 0.0);
  for (std::size_t k = 0; k < t.n_tets(); ++k)
    for (std::size_t q = 16 * k; q < 16 * k + 16; ++q)
      if (s.tet_entry[q] >= 0) s.weight[static_cast<std::size_t>(s.tet_entry[q])] += s.tau[k];
  const double eps = s.options.relaxation;
  for (std::size_t r = 0; r < t.n_unknowns(); ++r) {
    double sum = 0.0;  // S_0
    for (int e = s.row_start[r]; e < s.row_start[r + 1]; ++e) sum += s.weight[static_cast<std::size_t>(e)];
    const double factor = eps / sum;
    for (int e = s.row_start[r]; e < s.row_start[r + 1]; ++e) s.weight[static_cast<std::size_t>(e)] *= factor;
  }
}

JacobiMotionReport JacobiMotion::solve(std::vector<Point3>& displacement) {
  Impl& s = *impl_;
  const MotionTopology& t = s.topology;
  EVOMESH_ASSERT(displacement.size() == t.n_vertices);
  JacobiMotionReport report;
  double scale = 0.0;
  for (int v : t.boundary_vertices)
    for (double d : displacement[static_cast<std::size_t>(v)]) scale = std::max(scale, std::abs(d));
  report.scale = scale;
  if (scale == 0.0) {  // the exact solution is zero
    for (int v : t.unknown2vertex) displacement[static_cast<std::size_t>(v)] = {0, 0, 0};
    return report;
  }
  double* values = s.values.data();
  for (const std::vector<int>* list : {&t.boundary_vertices, &t.unknown2vertex})
    for (int v : *list)
      for (int c = 0; c < 3; ++c) values[3 * v + c] = displacement[static_cast<std::size_t>(v)][static_cast<std::size_t>(c)];
  const JacobiRows rows = jacobi_rows(s.row_start, s.neighbour, s.weight, t.unknown2vertex, t.vertex2unknown);
  solve_jacobi_rows<3>(rows, t.boundary_vertices, s.options, scale, values, s.moving, s.workspace, report);
  for (int v : t.unknown2vertex)
    displacement[static_cast<std::size_t>(v)] = {values[3 * v], values[3 * v + 1], values[3 * v + 2]};
  return report;
}

JacobiMotionReport solve_jacobi_motion(const TetMesh& mesh, std::vector<Point3>& displacement,
                                       const JacobiMotionOptions& options) {
  JacobiMotion scheme(mesh, options);
  return scheme.solve(displacement);
}

}  // namespace evomesh::core3d
