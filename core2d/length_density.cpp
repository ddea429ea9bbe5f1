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

namespace evomesh::core2d {

namespace {

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double dd = d | d;
  const double t = dd > 0.0 ? std::clamp(((p - a) | d) / dd, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

// Two segments that do not cross (the constrained edges of a valid mesh meet only at their ends).
double segment_distance(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d), point_segment_distance(c, a, b),
                   point_segment_distance(d, a, b)});
}

}  // namespace

FeatureSize::FeatureSize(const TriMesh& mesh) {
  edge2input_.assign(mesh.n_edges(), -1);
  double length_sum = 0.0;
  Vec3 lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), 0.0);
  Vec3 hi(-lo[0], -lo[1], 0.0);
  for (EdgeHandle e : mesh.edges()) {
    if (mesh.status(e).deleted() || !mesh.is_constrained(e)) continue;
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    const VertexHandle a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
    edge2input_[static_cast<std::size_t>(e.idx())] = static_cast<int>(edges_.size());
    edges_.push_back(Edge{mesh.point(a), mesh.point(b), a.idx(), b.idx()});
    length_sum += (mesh.point(b) - mesh.point(a)).norm();
    for (int c = 0; c < 2; ++c) {
      lo[c] = std::min({lo[c], mesh.point(a)[c], mesh.point(b)[c]});
      hi[c] = std::max({hi[c], mesh.point(a)[c], mesh.point(b)[c]});
    }
  }
  seen_.assign(edges_.size(), 0);
  if (edges_.empty()) return;
  // Cells about one mean edge long, at most 4 per edge in all.
  const double extent = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  cell_ = std::max(length_sum / static_cast<double>(edges_.size()), extent / (2.0 * std::sqrt(static_cast<double>(edges_.size()))));
  if (!(cell_ > 0.0)) cell_ = 1.0;
  x0_ = lo[0];
  y0_ = lo[1];
  nx_ = std::max(1, static_cast<int>((hi[0] - lo[0]) / cell_) + 1);
  ny_ = std::max(1, static_cast<int>((hi[1] - lo[1]) / cell_) + 1);
  const auto cell_range = [&](const Edge& e, int* i0, int* i1, int* j0, int* j1) {
    *i0 = std::clamp(static_cast<int>((std::min(e.a[0], e.b[0]) - x0_) / cell_), 0, nx_ - 1);
    *i1 = std::clamp(static_cast<int>((std::max(e.a[0], e.b[0]) - x0_) / cell_), 0, nx_ - 1);
    *j0 = std::clamp(static_cast<int>((std::min(e.a[1], e.b[1]) - y0_) / cell_), 0, ny_ - 1);
    *j1 = std::clamp(static_cast<int>((std::max(e.a[1], e.b[1]) - y0_) / cell_), 0, ny_ - 1);
  };
  cell_start_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
      cell_edges_.resize(static_cast<std::size_t>(cell_start_.back()));
    }
    std::vector<int> fill(pass == 1 ? cell_start_ : std::vector<int>());
    for (std::size_t k = 0; k < edges_.size(); ++k) {
      int i0, i1, j0, j1;
      cell_range(edges_[k], &i0, &i1, &j0, &j1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i);
          if (pass == 0) ++cell_start_[c + 1];
          else cell_edges_[static_cast<std::size_t>(fill[c]++)] = static_cast<int>(k);
        }
    }
  }
}

int FeatureSize::input_edge(EdgeHandle e) const {
  const std::size_t i = static_cast<std::size_t>(e.idx());
  return i < edge2input_.size() ? edge2input_[i] : -1;
}

// Visits every input edge in the rings of cells around the box [lo, hi], ring by ring, until the
// next ring is farther from the box than *best (which visit lowers): an edge not yet seen lies in
// no cell of the rings visited, so it is at least k cells away.
template <class Visit>
void FeatureSize::visit_near(const Vec3& lo, const Vec3& hi, double* best, Visit visit) const {
  if (edges_.empty()) return;
  if (++stamp_ == 0) {
    std::fill(seen_.begin(), seen_.end(), 0u);
    stamp_ = 1;
  }
  const int i0 = std::clamp(static_cast<int>(std::floor((lo[0] - x0_) / cell_)), 0, nx_ - 1);
  const int i1 = std::clamp(static_cast<int>(std::floor((hi[0] - x0_) / cell_)), 0, nx_ - 1);
  const int j0 = std::clamp(static_cast<int>(std::floor((lo[1] - y0_) / cell_)), 0, ny_ - 1);
  const int j1 = std::clamp(static_cast<int>(std::floor((hi[1] - y0_) / cell_)), 0, ny_ - 1);
  for (int k = 0;; ++k) {
    const int a0 = i0 - k, a1 = i1 + k, b0 = j0 - k, b1 = j1 + k;
    for (int j = std::max(b0, 0); j <= std::min(b1, ny_ - 1); ++j) {
      const bool edge_row = j == b0 || j == b1;
      for (int i = std::max(a0, 0); i <= std::min(a1, nx_ - 1); ++i) {
        if (!edge_row && i != a0 && i != a1) continue;  // inside the ring: seen before
        const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i);
        for (int q = cell_start_[c]; q < cell_start_[c + 1]; ++q) {
          const std::size_t e = static_cast<std::size_t>(cell_edges_[static_cast<std::size_t>(q)]);
          if (seen_[e] == stamp_) continue;
          seen_[e] = stamp_;
          visit(static_cast<int>(e), edges_[e]);
        }
      }
    }
    if (static_cast<double>(k) * cell_ >= *best) return;
    if (a0 <= 0 && b0 <= 0 && a1 >= nx_ - 1 && b1 >= ny_ - 1) return;  // the whole grid
  }
}

double FeatureSize::at_vertex(VertexHandle v, const Vec3& p, double cutoff) const {
  double best = cutoff;
  const int vi = v.idx();
  visit_near(p, p, &best, [&](int, const Edge& e) {
    if (e.va == vi) best = std::min(best, (e.b - p).norm());       // a neighbour along the input edge
    else if (e.vb == vi) best = std::min(best, (e.a - p).norm());
    else best = std::min(best, point_segment_distance(p, e.a, e.b));
  });
  return best;
}

double FeatureSize::on_edge(int i, const Vec3& p, double cutoff) const {
  const Edge& own = edges_[static_cast<std::size_t>(i)];
  double best = std::min(cutoff, std::max((p - own.a).norm(), (p - own.b).norm()));
  visit_near(p, p, &best, [&](int k, const Edge& e) {
    if (k == i) return;
    const bool at_a = e.va == own.va || e.vb == own.va, at_b = e.va == own.vb || e.vb == own.vb;
    if (at_a && at_b) return;  // the same two vertices
    double d;
    if (at_a || at_b) {
      const bool shared_is_from = e.va == own.va || e.va == own.vb;
      d = (p - (shared_is_from ? e.b : e.a)).norm();  // the far end of an edge sharing an end
    } else {
      d = point_segment_distance(p, e.a, e.b);
    }
    best = std::min(best, d);
  });
  return best;
}

double FeatureSize::over_edge(int i, double cutoff) const {
  const Edge& own = edges_[static_cast<std::size_t>(i)];
  double best = std::min(cutoff, 0.5 * (own.b - own.a).norm());
  Vec3 lo(std::min(own.a[0], own.b[0]), std::min(own.a[1], own.b[1]), 0.0);
  Vec3 hi(std::max(own.a[0], own.b[0]), std::max(own.a[1], own.b[1]), 0.0);
  visit_near(lo, hi, &best, [&](int k, const Edge& e) {
    if (k == i) return;
    const bool at_a = e.va == own.va || e.vb == own.va, at_b = e.va == own.vb || e.vb == own.vb;
    if (at_a && at_b) return;
    double d;
    if (at_a || at_b) {
      const bool shared_is_from = e.va == own.va || e.va == own.vb;
      d = point_segment_distance(shared_is_from ? e.b : e.a, own.a, own.b);
    } else {
      d = segment_distance(own.a, own.b, e.a, e.b);
    }
    best = std::min(best, d);
  });
  return best;
}

}  // namespace evomesh::core2d
