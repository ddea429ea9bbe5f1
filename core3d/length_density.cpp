#include "core3d/length_density.h"

#include "common/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace evomesh::core3d {

namespace {

constexpr int kNotUnknown = -1;

using evomesh::LaplaceSystem;

// Vertex index -> 1 for a vertex of a live tetrahedron.
std::vector<std::uint8_t> live_vertices(const TetMesh& mesh) {
  std::vector<std::uint8_t> live(mesh.n_vertices(), 0);
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    for (int v : mesh.tet(t)) live[static_cast<std::size_t>(v)] = 1;
  }
  return live;
}

Point3 minus(const Point3& a, const Point3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

// The gradients of the four barycentric functions of tetrahedron t and its (unsigned) volume. With
// e_k = p_k - p_0 the columns of the Jacobian J, the rows of J^-1 are grad lambda_1..3:
// (e2 x e3, e3 x e1, e1 x e2) / det J; grad lambda_0 is minus their sum.
double barycentric_gradients(const TetMesh& mesh, int t, Point3 gradient[4]) {
  const auto& v = mesh.tet(t);
  const Point3& p0 = mesh.point(v[0]);
  const Point3 e1 = minus(mesh.point(v[1]), p0);
  const Point3 e2 = minus(mesh.point(v[2]), p0);
  const Point3 e3 = minus(mesh.point(v[3]), p0);
  gradient[1] = cross(e2, e3);
  gradient[2] = cross(e3, e1);
  gradient[3] = cross(e1, e2);
  const double det = dot(e1, gradient[1]);
  EVOMESH_ASSERT_MSG(det != 0.0, "degenerate tetrahedron " + std::to_string(t));
  for (int a = 1; a < 4; ++a)
    for (int c = 0; c < 3; ++c) gradient[a][c] /= det;
  for (int c = 0; c < 3; ++c) gradient[0][c] = -(gradient[1][c] + gradient[2][c] + gradient[3][c]);
  return std::abs(det) / 6.0;
}

}  // namespace

LaplaceReport solve_density_interior(TetMesh& mesh, const std::vector<std::uint8_t>& on_boundary, const LaplaceOptions& options) {
  const std::vector<std::uint8_t> live = live_vertices(mesh);
  const std::size_t n_vertices = mesh.n_vertices();
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  double sum = 0.0;
  std::size_t n_boundary = 0;
  std::vector<int> vertex2unknown(n_vertices, kNotUnknown);
  std::vector<int> unknown2vertex;
  for (std::size_t v = 0; v < n_vertices; ++v) {
    if (on_boundary[v]) {
      const double r = mesh.rho(static_cast<int>(v));
      EVOMESH_ASSERT_MSG(r > 0.0 && std::isfinite(r), "boundary rho must be positive and finite");
      low = std::min(low, r);
      high = std::max(high, r);
      sum += r;
      ++n_boundary;
    } else if (live[v]) {
      vertex2unknown[v] = static_cast<int>(unknown2vertex.size());
      unknown2vertex.push_back(static_cast<int>(v));
    }
  }
  mesh.set_has_rho(true);
  LaplaceSystem system;
  system.n = unknown2vertex.size();
  if (system.n == 0) return LaplaceReport{};
  EVOMESH_ASSERT_MSG(n_boundary > 0, "interior vertices without a boundary");

  // vertex2tet in compressed form, for the unknowns only; tetrahedra in ascending order, so both
  // ends of an edge sum its entries in the same order and the matrix is exactly symmetric.
  std::vector<int> tet_start(system.n + 1, 0);
  const int n_slots = static_cast<int>(mesh.n_tet_slots());
  for (int t = 0; t < n_slots; ++t) {
    if (mesh.is_deleted(t)) continue;
    for (int v : mesh.tet(t)) {
      const int u = vertex2unknown[static_cast<std::size_t>(v)];
      if (u != kNotUnknown) ++tet_start[static_cast<std::size_t>(u) + 1];
    }
  }
  for (std::size_t u = 0; u < system.n; ++u) tet_start[u + 1] += tet_start[u];
  std::vector<int> vertex2tet(static_cast<std::size_t>(tet_start[system.n]));
  {
    std::vector<int> fill(tet_start.begin(), tet_start.end() - 1);
    for (int t = 0; t < n_slots; ++t) {
      if (mesh.is_deleted(t)) continue;
      for (int v : mesh.tet(t)) {
        const int u = vertex2unknown[static_cast<std::size_t>(v)];
        if (u != kNotUnknown) vertex2tet[static_cast<std::size_t>(fill[static_cast<std::size_t>(u)]++)] = t;
      }
    }
  }

  // Exact column sizes: the distinct unknown neighbours, marked with the column's own number.
  std::vector<int> slot(system.n, -1);
  system.column_start.assign(system.n + 1, 0);
  for (std::size_t c = 0; c < system.n; ++c) {
    int size = 1;
    slot[c] = static_cast<int>(c);
    for (int k = tet_start[c]; k < tet_start[c + 1]; ++k)
      for (int v : mesh.tet(vertex2tet[static_cast<std::size_t>(k)])) {
        const int row = vertex2unknown[static_cast<std::size_t>(v)];
        if (row == kNotUnknown || slot[static_cast<std::size_t>(row)] == static_cast<int>(c)) continue;
        slot[static_cast<std::size_t>(row)] = static_cast<int>(c);
        ++size;
      }
    system.column_start[c + 1] = system.column_start[c] + size;
  }
  const std::size_t nnz = static_cast<std::size_t>(system.column_start[system.n]);
  system.row_index.resize(nnz);
  system.value.resize(nnz);
  system.rhs.assign(system.n, 0.0);

  // Assembly, column by column: slot[row] is the row's place in the column buffer (-1: not yet).
  std::fill(slot.begin(), slot.end(), -1);
  std::vector<std::pair<int, double>> column;
  Point3 gradient[4];
  for (std::size_t c = 0; c < system.n; ++c) {
    column.clear();
    column.emplace_back(static_cast<int>(c), 0.0);
    slot[c] = 0;
    double diagonal = 0.0;
    double rhs = 0.0;
    const int vertex = unknown2vertex[c];
    for (int k = tet_start[c]; k < tet_start[c + 1]; ++k) {
      const int t = vertex2tet[static_cast<std::size_t>(k)];
      const double volume = barycentric_gradients(mesh, t, gradient);
      const auto& tv = mesh.tet(t);
      const int a = static_cast<int>(std::find(tv.begin(), tv.end(), vertex) - tv.begin());
      for (int b = 0; b < 4; ++b) {
        if (b == a) continue;
        const double entry = volume * dot(gradient[a], gradient[b]);
        diagonal -= entry;
        const int row = vertex2unknown[static_cast<std::size_t>(tv[static_cast<std::size_t>(b)])];
        if (row == kNotUnknown) {
          rhs -= entry * mesh.rho(tv[static_cast<std::size_t>(b)]);
          continue;
        }
        int& place = slot[static_cast<std::size_t>(row)];
        if (place < 0) {
          place = static_cast<int>(column.size());
          column.emplace_back(row, 0.0);
        }
        column[static_cast<std::size_t>(place)].second += entry;
      }
    }
    column[0].second = diagonal;
    for (const auto& entry : column) slot[static_cast<std::size_t>(entry.first)] = -1;
    EVOMESH_ASSERT(static_cast<int>(column.size()) == system.column_start[c + 1] - system.column_start[c]);
    detail::store_laplace_column(system, c, column, rhs);
  }

  return detail::solve_density_unknowns(mesh, system, unknown2vertex, low, high, sum / static_cast<double>(n_boundary), options);
}


}  // namespace evomesh::core3d
