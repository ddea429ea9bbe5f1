// The fields of space after a movement stage (paper section 6 moves the vertices; field_set.h says
// what each rule means), written once for triangles and tetrahedra.
//
// A field with rule Interpolate is a field of space: after the vertices have moved, vertex v takes
// the value the field had at v's NEW position, interpolated linearly in the mesh as it was before the
// move (the same connectivity, the stage-start positions). The old element holding the new position
// is found by a walk from an element of v: in the current element, the barycentric coordinate of the
// position that is most negative names the facet to cross, and the element across it is the one
// sharing that facet's vertices (from a vertex -> elements incidence built once). Where the new
// position lies outside the old mesh (a boundary moved outwards) the walk ends at a boundary facet and
// the value is the linear extension of that last element. Both are exact for a linear field.
// MoveWithVertex (a material quantity), KeepSurvivor and Recompute keep the vertex's value; rho is
// not touched (it is carried with the vertices, common/length_density.h).
//
// Cost: one incidence build (linear) and, per moved vertex, a walk whose length is the number of
// elements the vertex crossed; no allocation per vertex. The same walker (IncidenceWalker) carries
// vertex fields from one mesh to another of the same domain (transfer_vertex_fields).
#pragma once

#include "common/element_transfer.h"
#include "common/field_set.h"
#include "common/motion_exchange.h"
#include "common/point.h"
#include "common/simplex.h"
#include "common/simplex_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace evomesh {

namespace detail {

// The barycentric coordinates of p in the simplex `x` (dim + 1 corners): each the measure of the
// simplex with that corner replaced by p, over the simplex's measure (Simplex<Dim>::signed_measure).
template <int Dim>
std::array<double, Dim + 1> barycentric(const std::array<Point3, Dim + 1>& x, const Point3& p) {
  const Point3* corners[Dim + 1];
  for (int i = 0; i <= Dim; ++i) corners[i] = &x[static_cast<std::size_t>(i)];
  const double whole = Simplex<Dim>::signed_measure(corners);
  std::array<double, Dim + 1> lambda{};
  for (int i = 0; i <= Dim; ++i) {
    corners[i] = &p;
    lambda[static_cast<std::size_t>(i)] = Simplex<Dim>::signed_measure(corners) / whole;
    corners[i] = &x[static_cast<std::size_t>(i)];
  }
  return lambda;
}

}  // namespace detail

/// Point location by a walk over a mesh's vertex -> element incidence, on positions given by vertex
/// slot (the mesh's own, or the stage-start ones of a move): built once, then each locate() walks
/// from a start element across the facet of the most negative barycentric coordinate. Where the
/// point lies outside, the walk ends at a boundary facet and the weights are the linear extension of
/// the last element (outside() says so). Allocates only at construction.
template <class Mesh>
class IncidenceWalker {
public:
  static constexpr int kNodes = Mesh::dim + 1;
  IncidenceWalker(const Mesh& mesh, const std::vector<Point3>& positions) : mesh_(mesh), positions_(positions) {
    const std::size_t n = mesh.n_vertex_slots();
    start_of_.assign(n + 1, 0);
    for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e)
      if (mesh.is_element_live(e))
        for (int v : mesh.element_vertices(e)) ++start_of_[static_cast<std::size_t>(v) + 1];
    for (std::size_t v = 0; v < n; ++v) start_of_[v + 1] += start_of_[v];
    incident_.resize(static_cast<std::size_t>(start_of_[n]));
    std::vector<int> fill(start_of_.begin(), start_of_.end() - 1);
    for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e)
      if (mesh.is_element_live(e)) {
        if (any_element_ < 0) any_element_ = e;
        for (int v : mesh.element_vertices(e)) incident_[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = e;
      }
    max_steps_ = 4 * static_cast<int>(mesh.n_elements()) + 16;
  }
  /// A live element holding vertex v, or -1 when none does.
  int element_of(int v) const {
    const std::size_t i = static_cast<std::size_t>(v);
    return start_of_[i] == start_of_[i + 1] ? -1 : incident_[static_cast<std::size_t>(start_of_[i])];
  }
  /// Some live element (-1 for an empty mesh).
  int any_element() const { return any_element_; }
  /// The element the walk from `start` ends in for p, with p's barycentric weights in it.
  int locate(const Point3& p, int start, std::array<double, kNodes>& lambda) {
    int e = start;
    outside_ = false;
    for (int step = 0; step < max_steps_; ++step) {
      const auto& ev = mesh_.element_vertices(e);
      std::array<Point3, kNodes> x;
      for (int i = 0; i < kNodes; ++i) x[static_cast<std::size_t>(i)] = positions_[static_cast<std::size_t>(ev[static_cast<std::size_t>(i)])];
      lambda = detail::barycentric<Mesh::dim>(x, p);
      int worst = 0;
      for (int i = 1; i < kNodes; ++i)
        if (lambda[static_cast<std::size_t>(i)] < lambda[static_cast<std::size_t>(worst)]) worst = i;
      if (!(lambda[static_cast<std::size_t>(worst)] < -1e-12)) return e;
      const int next = across(e, worst);
      if (next < 0) {
        outside_ = true;
        return e;
      }
      e = next;
    }
    return e;
  }
  /// Whether the last locate() ended outside the mesh.
  bool outside() const { return outside_; }
  /// The element across the facet of e opposite its corner i, or -1 on the boundary.
  int neighbour(int e, int i) const { return across(e, i); }

private:
  // The element across the facet of e opposite its corner i (-1 on the boundary).
  int across(int e, int i) const {
    const auto& ev = mesh_.element_vertices(e);
    const int a = ev[static_cast<std::size_t>((i + 1) % kNodes)];
    for (int k = start_of_[static_cast<std::size_t>(a)]; k < start_of_[static_cast<std::size_t>(a) + 1]; ++k) {
      const int g = incident_[static_cast<std::size_t>(k)];
      if (g == e) continue;
      const auto& gv = mesh_.element_vertices(g);
      bool shares = true;
      for (int j = 0; j < kNodes && shares; ++j) {
        if (j == i) continue;
        const int x = ev[static_cast<std::size_t>(j)];
        shares = false;
        for (int y : gv) shares = shares || y == x;
      }
      if (shares) return g;
    }
    return -1;
  }
  const Mesh& mesh_;
  const std::vector<Point3>& positions_;
  std::vector<int> start_of_, incident_;
  int any_element_ = -1;
  int max_steps_ = 16;
  bool outside_ = false;
};

/// The Interpolate fields of `mesh` resampled at the vertices' current positions in the mesh at
/// `start` (the positions before the move, by vertex slot; the connectivity unchanged). Returns the
/// number of vertices whose new position lay outside the old mesh (linear extension used).
/// With an exchange (a part of a distributed mesh, bound to it): a vertex whose walk left its part's
/// old elements through the cut is placed by the part across (MotionExchange::ask_other_parts, from
/// the shared vertex of the facet it left by); then every copy of a shared vertex takes the mean of
/// the values of the copies that placed it inside (of all copies where none did), summed in the
/// exchange's fixed order, so the copies agree bit for bit. Collective.
template <class Mesh>
std::size_t resample_moved_fields(Mesh& mesh, const std::vector<Point3>& start, MotionExchange* exchange = nullptr) {
  constexpr int kNodes = Mesh::dim + 1;
  std::vector<int> fields;
  for (int f = 0; f < mesh.n_fields(); ++f)
    if (mesh.field_info(f).rule == TransferRule::Interpolate) fields.push_back(f);
  if (fields.empty()) return 0;
  const std::size_t n = mesh.n_vertex_slots();
  const std::size_t stride = fields.size() * 3;
  IncidenceWalker<Mesh> walker(mesh, start);
  std::vector<double> values(n * stride, 0.0);  // the new values, per (vertex, field, component)
  // The old fields at a point of element e (weights lambda), into out[stride].
  const auto interpolate = [&](int e, const std::array<double, kNodes>& lambda, double* out) {
    const auto& ev = mesh.element_vertices(e);
    for (std::size_t k = 0; k < fields.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (int i = 0; i < kNodes; ++i) sum += lambda[static_cast<std::size_t>(i)] * mesh.field(ev[static_cast<std::size_t>(i)], fields[k], c);
        out[k * 3 + static_cast<std::size_t>(c)] = sum;
      }
  };
  std::vector<char> moved(n, 0);
  std::vector<double> inside_weight;  // with an exchange: 1 for a copy that found its vertex inside
  std::vector<double> questions;      // ... and (key of a shared vertex, point) for those that left
  std::vector<std::size_t> asking;    //     through the cut, by vertex
  if (exchange) inside_weight.assign(n, 0.0);
  std::size_t outside = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const int seed = walker.element_of(static_cast<int>(v));
    if (!mesh.is_vertex_live(static_cast<int>(v)) || seed < 0) continue;
    const Point3& p = mesh.position(static_cast<int>(v));
    if (p == start[v]) continue;
    moved[v] = 1;
    std::array<double, kNodes> lambda{};
    const int e = walker.locate(p, seed, lambda);
    outside += walker.outside() ? 1 : 0;
    interpolate(e, lambda, &values[v * stride]);
    if (exchange && !walker.outside()) inside_weight[v] = 1.0;
    if (exchange && walker.outside()) {
      const auto& ev = mesh.element_vertices(e);
      // Left through the facet of the most negative coordinate: when that facet has a shared vertex
      // (the cut), the part across may hold the point; it is asked below.
      int worst = 0;
      for (int i = 1; i < kNodes; ++i)
        if (lambda[static_cast<std::size_t>(i)] < lambda[static_cast<std::size_t>(worst)]) worst = i;
      for (int i = 0; i < kNodes; ++i) {
        if (i == worst) continue;
        const double key = exchange->key_of(static_cast<std::size_t>(ev[static_cast<std::size_t>(i)]));
        if (key < 0) continue;
        questions.insert(questions.end(), {key, p[0], p[1], p[2]});
        asking.push_back(v);
        break;
      }
    }
  }
  if (exchange) {
    std::vector<double> answers;
    exchange->ask_other_parts(
        questions, 4, static_cast<int>(stride),
        [&](const double* q, double* out) {
          const int seed = walker.element_of(static_cast<int>(exchange->slot_of(q[0])));
          if (seed < 0) return false;
          std::array<double, kNodes> lambda{};
          const int e = walker.locate(Point3{q[1], q[2], q[3]}, seed, lambda);
          if (walker.outside()) return false;
          interpolate(e, lambda, out);
          return true;
        },
        answers);
    for (std::size_t a = 0; a < asking.size(); ++a) {
      if (answers[a * (stride + 1)] != 1.0) continue;
      const std::size_t v = asking[a];
      inside_weight[v] = 1.0;
      --outside;
      for (std::size_t j = 0; j < stride; ++j) values[v * stride + j] = answers[a * (stride + 1) + 1 + j];
    }
    // Per vertex: (copies inside, copies, their values' sums inside, all their values' sums).
    const std::size_t row = 2 + 2 * stride;
    std::vector<double> sums(n * row);
    for (std::size_t v = 0; v < n; ++v) {
      double* s = &sums[v * row];
      s[0] = inside_weight[v];
      s[1] = moved[v] ? 1.0 : 0.0;
      for (std::size_t j = 0; j < stride; ++j) {
        s[2 + j] = inside_weight[v] * values[v * stride + j];
        s[2 + stride + j] = values[v * stride + j];
      }
    }
    exchange->sum_shared(sums.data(), n, static_cast<int>(row));
    for (std::size_t v = 0; v < n; ++v) {
      if (!moved[v]) continue;
      const double* s = &sums[v * row];
      for (std::size_t j = 0; j < stride; ++j) values[v * stride + j] = s[0] > 0.0 ? s[2 + j] / s[0] : s[2 + stride + j] / s[1];
    }
  }
  for (std::size_t v = 0; v < n; ++v)
    if (moved[v])
      for (std::size_t k = 0; k < fields.size(); ++k)
        for (int c = 0; c < 3; ++c) mesh.field(static_cast<int>(v), fields[k], c) = values[v * stride + k * 3 + static_cast<std::size_t>(c)];
  return outside;
}

/// Mesh-to-mesh transfer of vertex fields, either dimension: every live vertex of `to` gets the
/// fields `names` of `from` (all of them when empty; added to `to` with from's rules when absent),
/// interpolated linearly in the element of `from` that holds it (the linear extension of the nearest
/// element where it lies outside `from`: exact for a linear field either way). The vertices of `to`
/// are located by walks that start where the previous vertex was found, so a mesh in a coherent
/// vertex order costs about one walk step per vertex. Returns the number found outside `from`.
/// Throws std::invalid_argument for a name `from` does not have.
template <class Mesh>
std::size_t transfer_vertex_fields(const Mesh& from, Mesh& to, const std::vector<std::string>& names = {}) {
  constexpr int kNodes = Mesh::dim + 1;
  std::vector<int> source, target;
  for (int f = 0; f < from.n_fields(); ++f)
    if (names.empty() || std::find(names.begin(), names.end(), from.field_info(f).name) != names.end()) source.push_back(f);
  for (const std::string& name : names)
    if (from.find_field(name) < 0) throw std::invalid_argument("transfer_vertex_fields: no vertex field '" + name + "'" + field_list(from));
  for (int f : source) {
    int g = to.find_field(from.field_info(f).name);
    if (g < 0) g = to.add_field(from.field_info(f));
    target.push_back(g);
  }
  std::vector<Point3> positions(from.n_vertex_slots());
  for (int v = 0; v < static_cast<int>(from.n_vertex_slots()); ++v)
    if (from.is_vertex_live(v)) positions[static_cast<std::size_t>(v)] = from.position(v);
  IncidenceWalker<Mesh> walker(from, positions);
  if (walker.any_element() < 0 || source.empty()) return 0;
  int e = walker.any_element();
  std::size_t outside = 0;
  std::array<double, kNodes> lambda{};
  for (int v = 0; v < static_cast<int>(to.n_vertex_slots()); ++v) {
    if (!to.is_vertex_live(v)) continue;
    e = walker.locate(to.position(v), e, lambda);
    if (walker.outside()) {
      // A walk can end on a hole's boundary short of the point: look for an element that holds it
      // (only for such vertices; none holds one truly outside, and the walk's extension stays).
      bool found = false;
      for (int g = 0; g < static_cast<int>(from.n_element_slots()) && !found; ++g) {
        if (!from.is_element_live(g)) continue;
        const auto& gv = from.element_vertices(g);
        std::array<Point3, kNodes> x;
        for (int i = 0; i < kNodes; ++i) x[static_cast<std::size_t>(i)] = positions[static_cast<std::size_t>(gv[static_cast<std::size_t>(i)])];
        const auto other = detail::barycentric<Mesh::dim>(x, to.position(v));
        if (*std::min_element(other.begin(), other.end()) >= -1e-12) {
          e = g;
          lambda = other;
          found = true;
        }
      }
      outside += found ? 0 : 1;
    }
    const auto& ev = from.element_vertices(e);
    for (std::size_t k = 0; k < source.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (int i = 0; i < kNodes; ++i) sum += lambda[static_cast<std::size_t>(i)] * from.field(ev[static_cast<std::size_t>(i)], source[k], c);
        to.field(v, target[k], c) = sum;
      }
  }
  return outside;
}

/// What transfer_element_fields found.
struct ElementTransferReport {
  std::size_t elements = 0;       // of `to` given values
  std::size_t partly_outside = 0; // of them, covered by `from` over less than all of their measure
};

/// Mesh-to-mesh transfer of element fields, either dimension: every live element of `to` gets the
/// fields `names` of `from` (all of them when empty; added to `to` with from's rules when absent) by
/// the rule of from's field: Conserve and ConserveLinear, the mean over the exact overlaps with the
/// elements of `from` (of the constant, or of the limited linear reconstruction: common/
/// element_transfer.h), so that where both meshes cover the same domain the totals agree to rounding;
/// Inject, the value of the element of `from` holding the centroid; Recompute, 0. The overlapping
/// elements are found by a walk to the centroid (from where the previous one was found) and a flood
/// over facets while the overlap is not empty: work proportional to the overlaps, not to all pairs.
/// Where an element of `to` is partly outside `from` (curved boundaries discretised differently) its
/// value is the mean over the part inside. Throws std::invalid_argument for a name `from` does not
/// have.
template <class Mesh>
ElementTransferReport transfer_element_fields(const Mesh& from, Mesh& to, const std::vector<std::string>& names = {}) {
  constexpr int kNodes = Mesh::dim + 1;
  constexpr int kDim = Mesh::dim;
  std::vector<int> source, target;
  for (int f = 0; f < from.n_element_fields(); ++f)
    if (names.empty() || std::find(names.begin(), names.end(), from.element_field_info(f).name) != names.end()) source.push_back(f);
  for (const std::string& name : names)
    if (from.find_element_field(name) < 0) throw std::invalid_argument("transfer_element_fields: no element field '" + name + "'" + element_field_list(from));
  for (int f : source) {
    int g = to.find_element_field(from.element_field_info(f).name);
    if (g < 0) g = to.add_element_field(from.element_field_info(f));
    target.push_back(g);
  }
  ElementTransferReport report;
  std::vector<Point3> positions(from.n_vertex_slots());
  for (int v = 0; v < static_cast<int>(from.n_vertex_slots()); ++v)
    if (from.is_vertex_live(v)) positions[at(v)] = from.position(v);
  IncidenceWalker<Mesh> walker(from, positions);
  if (walker.any_element() < 0 || source.empty()) return report;

  auto corners = [](const Mesh& mesh, int e) {
    std::array<Point3, kNodes> x;
    const auto& ev = mesh.element_vertices(e);
    for (int i = 0; i < kNodes; ++i) x[at(i)] = mesh.position(ev[at(i)]);
    return x;
  };
  // The limited gradients of from's ConserveLinear fields, per element, computed when first needed.
  const std::size_t n_slots = from.n_element_slots();
  std::vector<double> gradients;
  std::vector<char> have_gradient;
  bool any_linear = false;
  for (int f : source) any_linear = any_linear || from.element_field_info(f).rule == ElementRule::ConserveLinear;
  if (any_linear) {
    gradients.assign(n_slots * source.size() * 9, 0.0);
    have_gradient.assign(n_slots, 0);
  }
  LimitedGradient<Mesh> reconstruction;
  auto gradient_of = [&](int g, std::size_t k, int c) -> const double* {
    if (!have_gradient[at(g)]) {
      have_gradient[at(g)] = 1;
      if (reconstruction.gather(from, g))
        for (std::size_t j = 0; j < source.size(); ++j)
          if (from.element_field_info(source[j]).rule == ElementRule::ConserveLinear)
            for (int cc = 0; cc < 3; ++cc) reconstruction.gradient(from, g, source[j], cc, &gradients[((at(g) * source.size() + j) * 3 + at(cc)) * 3]);
    }
    return &gradients[((at(g) * source.size() + k) * 3 + at(c)) * 3];
  };

  std::vector<unsigned> stamp(n_slots, 0);
  unsigned current = 0;
  struct Piece {
    int element;
    Overlap overlap;
  };
  std::vector<Piece> pieces;
  std::vector<int> queue;
  int e = walker.any_element();
  std::array<double, kNodes> lambda{};
  for (int t = 0; t < static_cast<int>(to.n_element_slots()); ++t) {
    if (!to.is_element_live(t)) continue;
    ++report.elements;
    const std::array<Point3, kNodes> x = corners(to, t);
    const PreparedSimplex<kDim> prepared = prepare_simplex<kDim>(x);
    const Point3 c = detail::centroid_of<kDim>(x);
    e = walker.locate(c, e, lambda);
    if (walker.outside()) {  // a walk may stop at a hole short of the point: look for a holder
      for (int g = 0; g < static_cast<int>(n_slots); ++g) {
        if (!from.is_element_live(g)) continue;
        const auto other = detail::barycentric<kDim>(corners(from, g), c);
        if (*std::min_element(other.begin(), other.end()) >= -1e-12) {
          e = g;
          break;
        }
      }
    }
    const int holder = e;
    // The flood: every element of `from` whose overlap with t is not empty.
    pieces.clear();
    queue.assign(1, holder);
    ++current;
    stamp[at(holder)] = current;
    double covered = 0;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int g = queue[q];
      const Overlap ov = prepared_overlap<kDim>(prepare_simplex<kDim>(corners(from, g)), prepared);
      if (!(ov.measure > 0) && g != holder) continue;
      if (ov.measure > 0) {
        pieces.push_back({g, ov});
        covered += ov.measure;
      }
      for (int i = 0; i < kNodes; ++i) {
        const int n = walker.neighbour(g, i);
        if (n < 0 || stamp[at(n)] == current) continue;
        stamp[at(n)] = current;
        queue.push_back(n);
      }
    }
    const double measure = to.element_measure(t);
    if (covered < measure * (1 - 1e-9)) ++report.partly_outside;
    for (std::size_t k = 0; k < source.size(); ++k) {
      const int f = source[k];
      const ElementRule rule = from.element_field_info(f).rule;
      for (int cc = 0; cc < 3; ++cc) {
        double value = 0;
        if (rule == ElementRule::Inject) {
          value = from.element_field(holder, f, cc);
        } else if (is_conserved(rule) && !pieces.empty()) {
          const double ref = from.element_field(pieces.front().element, f, cc);
          double sum = 0, weight = 0;
          for (const Piece& p : pieces) {
            sum += p.overlap.measure * (from.element_field(p.element, f, cc) - ref);
            if (rule == ElementRule::ConserveLinear) {
              const double* g = gradient_of(p.element, k, cc);
              const Point3 cg = detail::centroid_of<kDim>(corners(from, p.element));
              for (int d = 0; d < kDim; ++d) sum += g[d] * (p.overlap.moment[at(d)] - p.overlap.measure * cg[at(d)]);
            }
            weight += p.overlap.measure;
          }
          value = ref + sum / weight;
        }
        to.element_field(t, target[k], cc) = value;
      }
    }
  }
  return report;
}

/// Every field after a movement stage: the Interpolate vertex fields resampled at the new positions
/// (resample_moved_fields), the conserved element fields keeping each element's integral
/// (keep_moved_element_integrals, common/element_transfer.h).
template <class Mesh>
void carry_fields_through_move(Mesh& mesh, const std::vector<Point3>& start, MotionExchange* exchange = nullptr) {
  resample_moved_fields(mesh, start, exchange);
  keep_moved_element_integrals(mesh, start);
}

}  // namespace evomesh
