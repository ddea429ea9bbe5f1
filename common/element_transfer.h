// Element (cell) fields through one operation, written once for triangles and tetrahedra.
//
// Every operator of the paper replaces a patch of elements by new ones covering the same region: an
// insertion cavity by the ball of the new point (sections 3 and 7), a collapse star by the star of the
// survivor (section 5), a swap ring by its new triangulation (sections 4 and 5), a split shell by its
// halves, a smoothed star by itself with one vertex moved. An ElementPatch is told the old elements
// before the change (add_old, which copies their corners and values, so the slots may be reused) and
// the new ones after it (finish), and applies each element field's rule (ElementRule,
// common/field_set.h):
//   Conserve        the new value is the mean of the old values over the exact overlap of the new
//                   element with the old ones (common/simplex_overlap.h: polygon clipping in 2D,
//                   tetrahedron clipping in 3D).
//   ConserveLinear  the same with a linear reconstruction u_o + g_o . (x - c_o) in each old element:
//                   g_o by least squares over the elements around o's corners (same region), limited
//                   (Barth and Jespersen) so that u at o's corners stays in their [min, max]; the
//                   integral over an overlap is exact (its measure and first moment).
//   Inject          the value of the old element that holds the new centroid (the most inside one).
//   Recompute       0: the owner recomputes it.
// For the two conservative rules the patch's integral (value times measure) per region is then made
// exact: when every old value has one sign the new values are scaled by old / new total, otherwise
// shifted by the difference over the new measure. On straight boundaries this corrects round-off
// only; where a boundary point landed on a curved boundary (the patch's measure changed) it is the
// documented choice "the integral is kept and the density adjusts".
//
// Every element an operator creates or reshapes gets a fresh stable id in finish (Mesh::
// assign_element_id), with or without fields, so a solver maps old elements to new by id.
//
// Cost: nothing but the ids when the mesh has no element field. Otherwise, per operation, the old
// elements' data are copied into scratch buffers that live as long as the thread (no allocation once
// they have grown), and the overlaps of each new element with the old ones of its region are computed
// once and shared by all fields (bounding boxes reject most pairs first).
#pragma once

#include "common/field_set.h"
#include "common/point.h"
#include "common/simplex.h"
#include "common/simplex_overlap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

namespace evomesh {

template <class Mesh>
class LimitedGradient;

namespace detail {

template <class Mesh, int Dim = Mesh::dim>
struct PatchScratch {
  static constexpr int kNodes = Dim + 1;
  struct Old {
    std::array<Point3, kNodes> x;
    PreparedSimplex<Dim> prepared;  // for its overlaps with every new element
    int region = 0;
    double measure = 0.0;
    Point3 centroid{0, 0, 0};
  };
  std::vector<Old> old;
  std::vector<double> values;     // per old element, per field, 3 components
  std::vector<double> gradients;  // per old element, per field, 3 components, 3 coordinates
  std::unique_ptr<LimitedGradient<Mesh>> gradient;
  std::vector<int> created;
  std::vector<Overlap> overlaps;  // per (new, old)
  std::vector<double> new_values; // per new element, per field, 3 components
};

// A stack of scratch buffers per thread: a patch opened inside another (an operator built of others)
// takes the next one.
template <class Mesh>
struct PatchScratchPool {
  std::vector<std::unique_ptr<PatchScratch<Mesh>>> levels;
  int depth = 0;
};

template <class Mesh>
PatchScratchPool<Mesh>& patch_scratch_pool() {
  thread_local PatchScratchPool<Mesh> pool;
  return pool;
}

// The centroid of the simplex x.
template <int Dim>
Point3 centroid_of(const std::array<Point3, Dim + 1>& x) {
  Point3 c{0, 0, 0};
  for (const Point3& p : x) c = add(c, p);
  return times(1.0 / (Dim + 1), c);
}

}  // namespace detail

/// The limited linear reconstruction of element fields (ElementRule::ConserveLinear): in element e
/// the gradient g of u by least squares over the elements of its region near it (Mesh::elements_near:
/// those sharing a vertex in 2D, the face neighbours and theirs in 3D, and where those are flat all
/// those sharing a vertex; centroid values), kept as it is where the data are exactly linear (the fit's residual is
/// rounding: a linear field is reproduced everywhere, up to the boundary, where its value lies
/// beyond the centroids' range), and otherwise limited by Barth and Jespersen so that
/// u + g . (x - c) at every corner of e stays within the [min, max] of the stencil: no value built
/// from it leaves the old ones' range. One object per thread of work: it keeps its scratch.
template <class Mesh>
class LimitedGradient {
public:
  static constexpr int kDim = Mesh::dim;
  /// Gathers the stencil of element e; false when it is degenerate (fewer than Dim elements or all
  /// their centroids in a hyperplane): the reconstruction is then first order (g = 0).
  bool gather(const Mesh& mesh, int e) { return gather(mesh, e, false) || gather(mesh, e, true); }

private:
  bool gather(const Mesh& mesh, int e, bool wide) {
    const auto& ev = mesh.element_vertices(e);
    corners_n_ = 0;
    centroid_ = {0, 0, 0};
    for (int v : ev) {
      corners_[corners_n_++] = mesh.position(v);
      centroid_ = add(centroid_, mesh.position(v));
    }
    centroid_ = times(1.0 / (kDim + 1), centroid_);
    const int region = mesh.element_region(e);
    stencil_.clear();
    offsets_.clear();
    mesh.elements_near(e, around_, wide);
    for (int g : around_) {
      if (g == e || mesh.element_region(g) != region) continue;
      Point3 c{0, 0, 0};
      for (int v : mesh.element_vertices(g)) c = add(c, mesh.position(v));
      stencil_.push_back(g);
      offsets_.push_back(sub(times(1.0 / (kDim + 1), c), centroid_));
    }
    if (static_cast<int>(stencil_.size()) < kDim) return false;
    double a[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (const Point3& d : offsets_)
      for (int i = 0; i < kDim; ++i)
        for (int j = 0; j < kDim; ++j) a[i][j] += d[at(i)] * d[at(j)];
    double scale = 0;
    for (int i = 0; i < kDim; ++i) scale += a[i][i];
    auto& inv = inverse_;
    if (kDim == 2) {
      const double det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
      if (!(std::fabs(det) > 1e-10 * scale * scale)) return false;
      inv[0][0] = a[1][1] / det;
      inv[0][1] = -a[0][1] / det;
      inv[1][0] = -a[1][0] / det;
      inv[1][1] = a[0][0] / det;
    } else {
      const double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1], c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2], c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
      const double det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
      if (!(std::fabs(det) > 1e-10 * scale * scale * scale)) return false;
      inv[0][0] = c00 / det;
      inv[1][0] = c01 / det;
      inv[2][0] = c02 / det;
      inv[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det;
      inv[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det;
      inv[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det;
      inv[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det;
      inv[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det;
      inv[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det;
    }
    return true;
  }

public:
  /// The limited gradient of component c of element field f in the element last gathered (e), in g.
  void gradient(const Mesh& mesh, int e, int f, int c, double g[3]) const {
    g[0] = g[1] = g[2] = 0.0;
    const double u = mesh.element_field(e, f, c);
    double lo = u, hi = u, b[3] = {0, 0, 0};
    for (std::size_t j = 0; j < stencil_.size(); ++j) {
      const double uj = mesh.element_field(stencil_[j], f, c);
      lo = std::min(lo, uj);
      hi = std::max(hi, uj);
      for (int i = 0; i < kDim; ++i) b[i] += offsets_[j][at(i)] * (uj - u);
    }
    if (lo == hi) return;  // locally constant
    for (int i = 0; i < kDim; ++i)
      for (int m = 0; m < kDim; ++m) g[i] += inverse_[i][m] * b[m];
    double residual = 0;
    for (std::size_t j = 0; j < stencil_.size(); ++j) {
      double fit = u;
      for (int i = 0; i < kDim; ++i) fit += g[i] * offsets_[j][at(i)];
      residual = std::max(residual, std::fabs(mesh.element_field(stencil_[j], f, c) - fit));
    }
    if (residual <= 1e-12 * std::max(std::fabs(lo), std::fabs(hi))) return;  // exactly linear
    double phi = 1.0;
    for (int k = 0; k < corners_n_; ++k) {
      const Point3 d = sub(corners_[k], centroid_);
      double delta = 0;
      for (int i = 0; i < kDim; ++i) delta += g[i] * d[at(i)];
      if (delta > 0) phi = std::min(phi, (hi - u) / delta);
      else if (delta < 0) phi = std::min(phi, (lo - u) / delta);
    }
    phi = std::max(phi, 0.0);
    for (int i = 0; i < kDim; ++i) g[i] *= phi;
  }

private:
  std::vector<int> around_, stencil_;
  std::vector<Point3> offsets_;  // of the stencil's centroids from the element's
  double inverse_[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // of the stencil's normal matrix
  Point3 corners_[4];
  int corners_n_ = 0;
  Point3 centroid_{0, 0, 0};
};

template <class Mesh>
class ElementPatch {
public:
  static constexpr int kDim = Mesh::dim;
  static constexpr int kNodes = kDim + 1;

  explicit ElementPatch(Mesh& mesh) : mesh_(mesh), active_(mesh.n_element_fields() > 0) {
    if (!active_) return;
    auto& pool = detail::patch_scratch_pool<Mesh>();
    if (static_cast<int>(pool.levels.size()) <= pool.depth) {
      pool.levels.push_back(std::make_unique<detail::PatchScratch<Mesh>>());
      pool.levels.back()->gradient = std::make_unique<LimitedGradient<Mesh>>();
    }
    s_ = pool.levels[static_cast<std::size_t>(pool.depth++)].get();
    s_->old.clear();
    s_->values.clear();
    s_->gradients.clear();
  }
  ~ElementPatch() {
    if (active_) --detail::patch_scratch_pool<Mesh>().depth;
  }
  ElementPatch(const ElementPatch&) = delete;
  ElementPatch& operator=(const ElementPatch&) = delete;

  /// Whether the mesh has element fields (otherwise add_old does nothing and finish only gives ids).
  bool active() const { return active_; }

  /// Records live element e as it is now (before the operator changes it).
  void add_old(int e) {
    if (!active_) return;
    typename detail::PatchScratch<Mesh>::Old o;
    o.x = corners(e);
    o.prepared = prepare_simplex<kDim>(o.x);
    o.region = mesh_.element_region(e);
    o.measure = mesh_.element_measure(e);
    o.centroid = detail::centroid_of<kDim>(o.x);
    s_->old.push_back(o);
    const int n_fields = mesh_.n_element_fields();
    for (int f = 0; f < n_fields; ++f)
      for (int c = 0; c < 3; ++c) s_->values.push_back(mesh_.element_field(e, f, c));
    s_->gradients.resize(s_->values.size() * 3, 0.0);
    bool gathered = false, usable = false;
    const std::size_t k = s_->old.size() - 1;
    for (int f = 0; f < n_fields; ++f) {
      if (mesh_.element_field_info(f).rule != ElementRule::ConserveLinear) continue;
      if (!gathered) {
        usable = s_->gradient->gather(mesh_, e);
        gathered = true;
      }
      if (!usable) continue;
      for (int c = 0; c < 3; ++c) s_->gradient->gradient(mesh_, e, f, c, &s_->gradients[value_index(k, f, c) * 3]);
    }
  }
  template <class Range>
  void add_old_range(const Range& elements) {
    for (int e : elements) add_old(e);
  }

  /// The operator has made the live elements `created` (new or reshaped): each gets a fresh id and
  /// its values by the rules.
  void finish(const int* created, int n) {
    for (int k = 0; k < n; ++k) mesh_.assign_element_id(created[k]);
    if (!active_ || n == 0) return;
    s_->created.assign(created, created + n);
    transfer();
  }
  template <class Range>
  void finish_range(const Range& elements) {
    s_->created.clear();
    for (int e : elements) mesh_.assign_element_id(e);
    if (!active_) return;
    for (int e : elements) s_->created.push_back(e);
    if (!s_->created.empty()) transfer();
  }

private:
  std::array<Point3, kNodes> corners(int e) const {
    const auto& ev = mesh_.element_vertices(e);
    std::array<Point3, kNodes> x;
    for (int i = 0; i < kNodes; ++i) x[at(i)] = mesh_.position(ev[at(i)]);
    return x;
  }
  std::size_t value_index(std::size_t old, int f, int c) const {
    return (old * at(mesh_.n_element_fields()) + at(f)) * 3 + at(c);
  }

  void transfer() {
    const auto& old = s_->old;
    const auto& created = s_->created;
    const std::size_t n_old = old.size(), n_new = created.size();
    const int n_fields = mesh_.n_element_fields();
    s_->new_values.assign(n_new * at(n_fields) * 3, 0.0);
    // A conserved component whose old values are all equal and flat (a plateau: the free stream, a
    // material of constant density) keeps that value without overlaps; the overlaps are computed only when
    // some conserved component varies over the patch.
    auto uniform = [&](int f, int c) {
      for (std::size_t i = 0; i < n_old; ++i) {
        if (s_->values[value_index(i, f, c)] != s_->values[value_index(0, f, c)]) return false;
        const double* g = &s_->gradients[value_index(i, f, c) * 3];  // a reconstruction's slope
        if (g[0] != 0.0 || g[1] != 0.0 || g[2] != 0.0) return false;
      }
      return true;
    };
    bool need_overlaps = false;
    for (int f = 0; f < n_fields && !need_overlaps; ++f)
      if (is_conserved(mesh_.element_field_info(f).rule))
        for (int c = 0; c < 3 && !need_overlaps; ++c) need_overlaps = !uniform(f, c);
    s_->overlaps.assign(need_overlaps ? n_old * n_new : 0, Overlap{});
    for (std::size_t j = 0; j < n_new && need_overlaps; ++j) {
      const PreparedSimplex<kDim> x = prepare_simplex<kDim>(corners(created[j]));
      const int region = mesh_.element_region(created[j]);
      for (std::size_t i = 0; i < n_old; ++i)
        if (old[i].region == region) s_->overlaps[j * n_old + i] = prepared_overlap<kDim>(old[i].prepared, x);
    }
    for (int f = 0; f < n_fields; ++f) {
      const ElementRule rule = mesh_.element_field_info(f).rule;
      for (std::size_t j = 0; j < n_new; ++j) {
        const int e = created[j];
        const int region = mesh_.element_region(e);
        if (rule == ElementRule::Recompute) continue;  // 0
        if (rule == ElementRule::Inject) {
          const std::size_t o = holder(e, region);
          for (int c = 0; c < 3; ++c) s_->new_values[(j * at(n_fields) + at(f)) * 3 + at(c)] = o < n_old ? s_->values[value_index(o, f, c)] : 0.0;
          continue;
        }
        for (int c = 0; c < 3; ++c) {
          if (uniform(f, c)) {
            s_->new_values[(j * at(n_fields) + at(f)) * 3 + at(c)] = s_->values[value_index(0, f, c)];
            continue;
          }
          // The mean over the overlaps, relative to the first old value of the region, so that a
          // constant field stays exactly constant.
          double ref = 0, sum = 0, weight = 0;
          bool have_ref = false;
          for (std::size_t i = 0; i < n_old; ++i) {
            if (old[i].region != region) continue;
            const double u = s_->values[value_index(i, f, c)];
            if (!have_ref) { ref = u; have_ref = true; }
            const Overlap& ov = s_->overlaps[j * n_old + i];
            if (!(ov.measure > 0)) continue;
            sum += ov.measure * (u - ref);
            if (rule == ElementRule::ConserveLinear) {
              const double* g = &s_->gradients[value_index(i, f, c) * 3];
              for (int d = 0; d < kDim; ++d) sum += g[d] * (ov.moment[at(d)] - ov.measure * old[i].centroid[at(d)]);
            }
            weight += ov.measure;
          }
          s_->new_values[(j * at(n_fields) + at(f)) * 3 + at(c)] = weight > 0 ? ref + sum / weight : patch_mean(f, c, region);
        }
      }
      if (is_conserved(rule)) correct_totals(f);
    }
    for (std::size_t j = 0; j < n_new; ++j)
      for (int f = 0; f < n_fields; ++f)
        for (int c = 0; c < 3; ++c) mesh_.element_field(created[j], f, c) = s_->new_values[(j * at(n_fields) + at(f)) * 3 + at(c)];
  }

  // The old element (index into old) of `region` that holds the centroid of new element e: the one
  // whose smallest barycentric coordinate of it is largest; n_old when the region has none.
  std::size_t holder(int e, int region) const {
    const Point3 c = detail::centroid_of<kDim>(corners(e));
    std::size_t best = s_->old.size();
    double best_min = -1e300;
    for (std::size_t i = 0; i < s_->old.size(); ++i) {
      if (s_->old[i].region != region) continue;
      const Point3* p[kNodes];
      for (int k = 0; k < kNodes; ++k) p[k] = &s_->old[i].x[at(k)];
      const double whole = Simplex<kDim>::signed_measure(p);
      double worst = 1e300;
      for (int k = 0; k < kNodes; ++k) {
        p[k] = &c;
        worst = std::min(worst, Simplex<kDim>::signed_measure(p) / whole);
        p[k] = &s_->old[i].x[at(k)];
      }
      if (worst > best_min) {
        best_min = worst;
        best = i;
      }
    }
    return best;
  }

  double patch_mean(int f, int c, int region) const {
    double content = 0, measure = 0;
    for (std::size_t i = 0; i < s_->old.size(); ++i)
      if (s_->old[i].region == region) {
        content += s_->values[value_index(i, f, c)] * s_->old[i].measure;
        measure += s_->old[i].measure;
      }
    return measure > 0 ? content / measure : 0.0;
  }

  // Makes the integral of field f over the new elements of each region equal to the old one's.
  void correct_totals(int f) {
    const auto& old = s_->old;
    const auto& created = s_->created;
    const int n_fields = mesh_.n_element_fields();
    for (std::size_t first = 0; first < created.size(); ++first) {
      const int region = mesh_.element_region(created[first]);
      bool seen = false;  // each region once, at its first new element
      for (std::size_t j = 0; j < first && !seen; ++j) seen = mesh_.element_region(created[j]) == region;
      if (seen) continue;
      for (int c = 0; c < 3; ++c) {
        double old_total = 0, new_total = 0, new_measure = 0;
        bool positive = true, negative = true;
        for (std::size_t i = 0; i < old.size(); ++i) {
          if (old[i].region != region) continue;
          const double u = s_->values[value_index(i, f, c)];
          old_total += u * old[i].measure;
          positive = positive && u >= 0;
          negative = negative && u <= 0;
        }
        for (std::size_t j = first; j < created.size(); ++j) {
          if (mesh_.element_region(created[j]) != region) continue;
          const double m = mesh_.element_measure(created[j]);
          new_total += s_->new_values[(j * at(n_fields) + at(f)) * 3 + at(c)] * m;
          new_measure += m;
        }
        if (new_total == old_total || !(new_measure > 0)) continue;
        const bool scale = (positive || negative) && new_total != 0;
        const double factor = scale ? old_total / new_total : 0.0, shift = scale ? 0.0 : (old_total - new_total) / new_measure;
        for (std::size_t j = first; j < created.size(); ++j) {
          if (mesh_.element_region(created[j]) != region) continue;
          double& u = s_->new_values[(j * at(n_fields) + at(f)) * 3 + at(c)];
          u = scale ? u * factor : u + shift;
        }
      }
    }
  }

  Mesh& mesh_;
  bool active_;
  detail::PatchScratch<Mesh>* s_ = nullptr;
};

/// The conserved element fields (Conserve, ConserveLinear) of `mesh` after a movement stage: each
/// element keeps its integral, its content moving with it, so its value is scaled by its measure at
/// `start` (the positions before the move, by vertex slot) over its measure now. Inject and
/// Recompute fields keep their values.
template <class Mesh>
void keep_moved_element_integrals(Mesh& mesh, const std::vector<Point3>& start) {
  constexpr int kNodes = Mesh::dim + 1;
  std::vector<int> fields;
  for (int f = 0; f < mesh.n_element_fields(); ++f)
    if (is_conserved(mesh.element_field_info(f).rule)) fields.push_back(f);
  if (fields.empty()) return;
  for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e) {
    if (!mesh.is_element_live(e)) continue;
    const auto& ev = mesh.element_vertices(e);
    // Both measures from the same corner order, so that an element that did not move keeps its
    // value to the bit.
    const Point3* p[kNodes];
    std::array<Point3, kNodes> x;
    for (int i = 0; i < kNodes; ++i) p[i] = &start[at(ev[at(i)])];
    const double before = Simplex<Mesh::dim>::signed_measure(p);
    for (int i = 0; i < kNodes; ++i) {
      x[at(i)] = mesh.position(ev[at(i)]);
      p[i] = &x[at(i)];
    }
    const double now = Simplex<Mesh::dim>::signed_measure(p);
    if (before == now || !(now > 0)) continue;
    const double factor = before / now;
    for (int f : fields)
      for (int c = 0; c < 3; ++c) mesh.element_field(e, f, c) *= factor;
  }
}

}  // namespace evomesh
