#include "core2d/jacobi_motion.h"

#include "common/error.h"
#include "common/jacobi_sweeps.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace evomesh::core2d {

struct JacobiMotion::Impl {
  MotionTopology topology;
  JacobiMotionOptions options;
  // Row r (unknown r): its neighbours, interior and boundary, in compressed rows.
  std::vector<int> row_start;         // n_unknowns + 1
  std::vector<int> neighbour;         // vertex idx of each entry
  std::vector<int> entry_face;        // 2 per entry: the faces k of the edge (-1 when only one)
  std::vector<double> weight;         // eps sigma_0k / S_0, per entry (eq 11)
  std::vector<double> tau;            // eq (5), per face k
  std::vector<double> values;         // the iterate: x, y of every vertex, interleaved
  JacobiWorkspace workspace;          // the rings (common/jacobi_sweeps.h)
  std::vector<char> moving;           // per vertex: a Dirichlet vertex whose displacement is not zero
};

JacobiMotion::JacobiMotion(const TriMesh& mesh, const JacobiMotionOptions& options) : impl_(std::make_unique<Impl>()) {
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
  s.entry_face.assign(2 * s.neighbour.size(), -1);
  for (std::size_t k = 0; k < t.n_faces(); ++k) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (i == j) continue;
        const int e = t.face2entry[9 * k + 3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(j)];
        if (e == -1) continue;
        const int entry =
            e >= 0 ? coupled2entry[static_cast<std::size_t>(e)] : dirichlet2entry[static_cast<std::size_t>(-2 - e)];
        EVOMESH_ASSERT(entry >= 0);
        int* faces = &s.entry_face[2 * static_cast<std::size_t>(entry)];
        if (faces[0] == -1)
          faces[0] = static_cast<int>(k);
        else
          faces[1] = static_cast<int>(k);
      }
    }
  }
  s.weight.assign(s.neighbour.size(), 0.0);
  s.values.assign(2 * t.n_vertices, 0.0);
  s.workspace.resize(n_unknowns, s.neighbour.size(), t.n_vertices, 2);
  s.moving.assign(t.n_vertices, 0);
  update_geometry(mesh);
}

JacobiMotion::~JacobiMotion() = default;
JacobiMotion::JacobiMotion(JacobiMotion&&) noexcept = default;
JacobiMotion& JacobiMotion::operator=(JacobiMotion&&) noexcept = default;

const MotionTopology& JacobiMotion::topology() const { return impl_->topology; }

void JacobiMotion::update_geometry(const TriMesh& mesh) {
  Impl& s = *impl_;
  const MotionTopology& t = s.topology;
  EVOMESH_ASSERT(mesh.n_vertices() == t.n_vertices);
  if (s.options.variable_diffusivity)
    element_diffusivity(t, mesh.points(), s.tau);
  else
    s.tau.assign(t.n_faces(), 1.0);
  const double eps = s.options.relaxation;
  for (std::size_t r = 0; r < t.n_unknowns(); ++r) {
    double sum = 0.0;  // S_0
    for (int e = s.row_start[r]; e < s.row_start[r + 1]; ++e) {
      const int* faces = &s.entry_face[2 * static_cast<std::size_t>(e)];
      // sigma_0k: the tau of the elements incident to the edge (eq 10)
      const double sigma =
          s.tau[static_cast<std::size_t>(faces[0])] + (faces[1] >= 0 ? s.tau[static_cast<std::size_t>(faces[1])] : 0.0);
      s.weight[static_cast<std::size_t>(e)] = sigma;
      sum += sigma;
    }
    const double factor = eps / sum;
    for (int e = s.row_start[r]; e < s.row_start[r + 1]; ++e) s.weight[static_cast<std::size_t>(e)] *= factor;
  }
}

JacobiMotionReport JacobiMotion::solve(std::vector<Vec3>& displacement) {
  Impl& s = *impl_;
  const MotionTopology& t = s.topology;
  EVOMESH_ASSERT(displacement.size() == t.n_vertices);
  JacobiMotionReport report;
  double scale = 0.0;
  for (int v : t.boundary_vertices) {
    const Vec3& d = displacement[static_cast<std::size_t>(v)];
    scale = std::max(scale, std::max(std::abs(d[0]), std::abs(d[1])));
  }
  report.scale = scale;
  if (scale == 0.0) {  // the exact solution is zero
    for (int v : t.unknown2vertex) displacement[static_cast<std::size_t>(v)] = Vec3(0, 0, 0);
    return report;
  }
  double* values = s.values.data();
  for (const std::vector<int>* list : {&t.boundary_vertices, &t.unknown2vertex})
    for (int v : *list) {
      const Vec3& d = displacement[static_cast<std::size_t>(v)];
      values[2 * v] = d[0];
      values[2 * v + 1] = d[1];
    }
  const JacobiRows rows = jacobi_rows(s.row_start, s.neighbour, s.weight, t.unknown2vertex, t.vertex2unknown);
  solve_jacobi_rows<2>(rows, t.boundary_vertices, s.options, scale, values, s.moving, s.workspace, report);
  for (int v : t.unknown2vertex)
    displacement[static_cast<std::size_t>(v)] = Vec3(values[2 * v], values[2 * v + 1], 0.0);
  return report;
}

JacobiMotionReport solve_jacobi_motion(const TriMesh& mesh, std::vector<Vec3>& displacement,
                                       const JacobiMotionOptions& options) {
  JacobiMotion scheme(mesh, options);
  return scheme.solve(displacement);
}

}  // namespace evomesh::core2d
