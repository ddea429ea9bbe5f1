#include "core2d/length_density.h"

#include "common/error.h"
#include "core2d/tri_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace evomesh::core2d {

namespace {

constexpr int kNotUnknown = -1;

bool live_face(const TriMesh& mesh, FaceHandle f) { return f.is_valid() && !mesh.status(f).deleted(); }

// Half the cotangent of the angle opposite halfedge h in its face (0 without a live face): the
// face's share of -K_ij for the edge of h.
double half_cotangent(const TriMesh& mesh, HalfedgeHandle h) {
  const FaceHandle f = mesh.face_handle(h);
  if (!live_face(mesh, f)) return 0.0;
  const Vec3& k = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
  const Vec3 u = mesh.point(mesh.from_vertex_handle(h)) - k;
  const Vec3 w = mesh.point(mesh.to_vertex_handle(h)) - k;
  const double twice_area = std::abs(u[0] * w[1] - u[1] * w[0]);
  EVOMESH_ASSERT_MSG(twice_area > 0.0, "degenerate triangle " + std::to_string(f.idx()));
  return 0.5 * (u[0] * w[0] + u[1] * w[1]) / twice_area;
}

// Solves for every live vertex not on the boundary, with the rho of the boundary vertices as
// Dirichlet data, and writes the clamped result.
}  // namespace

LaplaceReport solve_density_interior(TriMesh& mesh, const std::vector<std::uint8_t>& on_boundary, const LaplaceOptions& options) {
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  double sum = 0.0;
  std::size_t n_boundary = 0;
  std::vector<int> vertex2unknown(mesh.n_vertices(), kNotUnknown);
  std::vector<int> unknown2vertex;
  for (VertexHandle v : mesh.vertices()) {
    if (on_boundary[static_cast<std::size_t>(v.idx())]) {
      const double r = mesh.rho(v);
      EVOMESH_ASSERT_MSG(r > 0.0 && std::isfinite(r), "boundary rho must be positive and finite");
      low = std::min(low, r);
      high = std::max(high, r);
      sum += r;
      ++n_boundary;
    } else if (!mesh.is_isolated(v)) {
      vertex2unknown[static_cast<std::size_t>(v.idx())] = static_cast<int>(unknown2vertex.size());
      unknown2vertex.push_back(v.idx());
    }
  }
  mesh.set_has_rho(true);
  LaplaceSystem system;
  system.n = unknown2vertex.size();
  if (system.n == 0) return LaplaceReport{};
  EVOMESH_ASSERT_MSG(n_boundary > 0, "interior vertices without a boundary");

  // Exact column sizes first, so the arrays are allocated once.
  system.column_start.assign(system.n + 1, 0);
  for (std::size_t c = 0; c < system.n; ++c) {
    int size = 1;
    for (VertexHandle w : mesh.vv_range(VertexHandle(unknown2vertex[c])))
      if (vertex2unknown[static_cast<std::size_t>(w.idx())] != kNotUnknown) ++size;
    system.column_start[c + 1] = system.column_start[c] + size;
  }
  const std::size_t nnz = static_cast<std::size_t>(system.column_start[system.n]);
  system.row_index.resize(nnz);
  system.value.resize(nnz);
  system.rhs.assign(system.n, 0.0);

  std::vector<std::pair<int, double>> column;
  for (std::size_t c = 0; c < system.n; ++c) {
    column.clear();
    double diagonal = 0.0;
    double rhs = 0.0;
    for (HalfedgeHandle h : mesh.voh_range(VertexHandle(unknown2vertex[c]))) {
      const double weight = half_cotangent(mesh, h) + half_cotangent(mesh, mesh.opposite_halfedge_handle(h));
      const VertexHandle w = mesh.to_vertex_handle(h);
      diagonal += weight;
      const int row = vertex2unknown[static_cast<std::size_t>(w.idx())];
      if (row != kNotUnknown) column.emplace_back(row, -weight);
      else rhs += weight * mesh.rho(w);
    }
    column.emplace_back(static_cast<int>(c), diagonal);
    detail::store_laplace_column(system, c, column, rhs);
  }

  return detail::solve_density_unknowns(mesh, system, unknown2vertex, low, high, sum / static_cast<double>(n_boundary), options);
}


}  // namespace evomesh::core2d
