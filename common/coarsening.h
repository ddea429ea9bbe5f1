// Coarsening (paper section 2), written once for triangles and tetrahedra: the elements a marker
// chooses are removed by collapsing their shortest edge, worst first. "Given a triangle that is a
// candidate for removal, take its shortest edge and allow the two endpoints of this edge to collapse
// to a single point"; in 3D "the ring of tetrahedra incident to the candidate edge" goes with it.
// The swaps that follow (Delaunay swaps in 2D, the sliver swaps in 3D) are the caller's (refine,
// static adaptation, the dynamic cycle: common/mesh_pipelines.h, common/dynamic_cycle.h).
//
// The driver
//  - A priority queue of marked elements: the marker returns the priority of removing an element
//    (> 0: marked; larger first). The default marker is the size marker of each dimension ("coarsening
//    to rho": an element too small for rho, core2d/coarsening.h and core3d/coarsening.h say how
//    small); the dynamic cycle passes the combined deformation, quality and size marker of section 8
//    (common/coarsening_marker.h).
//  - step() pops the worst element still alive, unchanged since it was queued (the same vertices,
//    MeshTraits<Mesh>::same_element) and still marked, and tries its edges shortest first (the paper
//    takes the shortest; when its collapse is invalid the next is tried). Each edge is planned by the
//    dimension's collapse operator (MeshTraits<Mesh>::EdgeCollapser: both directions and, for two
//    interior vertices, the midpoint; the legality rules are core2d/edge_collapse.h and
//    core3d/edge_collapse.h). The first valid plan is applied and the elements it changed are queued
//    again; when no edge can go, the attempt is refused with the shortest edge's reason.
//  - Resumable (STYLE rule 8): step() makes exactly one attempt and reports it to the observer
//    (OperationKind::Collapse: the removed and surviving vertices by stable id, the survivor's place,
//    in 3D the ring of tetrahedra that went; a refusal names the shortest edge and its midpoint);
//    run() loops over step(). Removed vertices and elements stay as deleted slots until the mesh is
//    compacted.
#pragma once

#include "common/operation_log.h"
#include "common/point.h"
#include "common/simplex_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <vector>

namespace evomesh {

/// A marker returns the priority of removing an element (> 0: marked; larger first).
template <class Mesh>
using CoarseningMarker = std::function<double(const Mesh&, int element)>;

template <class Mesh>
struct CoarseningOptions {
  using Traits = MeshTraits<Mesh>;
  double size_factor = Traits::kCoarseningSizeFactor;  // the size marker: too small when the longest
                               // edge < size_factor * rho (2D 0.9, 3D 1.1; the 2D cycle's 0.8:
                               // core2d/coarsening.h and core3d/coarsening.h say why)
  double short_edge_factor = 0.0;  // > 0: an edge shorter than this times rho (the mean of its
                               // ends) marks its elements too (3D marks below 0.7 rho always); the
                               // dynamic cycle's default is 0.7 (cycle_coarsening_options)
  double quality_angle_deg = 0.0;  // > 0: an element whose smallest angle (3D: dihedral) is below
                               // this is marked too, as the dynamic cycle's marker marks it
                               // (common/coarsening_marker.h); the later rounds of a distributed
                               // cycle, which run the stages without that marker, set it
  typename Traits::CollapseOptions collapse = Traits::default_collapse();  // validity and quality of
                               // each collapse (core2d/edge_collapse.h, core3d/edge_collapse.h)
  typename Traits::FeatureOptions features;  // 3D: the boundary classification the collapses keep
                               // (feature angle 30 degrees); 2D: the mesh's corners and curves
  std::size_t max_collapses = static_cast<std::size_t>(-1);  // the driver stops after this many
  double hausdorff_fraction = 1e-3;  // when collapse.hausdorff (the absolute bound on how far a
                               // collapse moves the boundary or an interface) is infinite, the
                               // driver sets it to this fraction of the diagonal of the mesh's
                               // bounding box, as MMG's default hausd of 0.01 on a unit domain
                               // (the relative bound, collapse.hausdorff_ratio, alone lets a circle
                               // of 21 edges lose half of them and 5% of its area); 0: no bound
};

/// The dynamic cycle's coarsening: the size marker at the cycle's own factor (2D 0.8, 3D as static
/// coarsening's 1.1) and short edges (below 0.7 rho, the band's lower end) marking their elements, in
/// 2D as in 3D (core2d/coarsening.h says why).
template <class Mesh>
CoarseningOptions<Mesh> cycle_coarsening_options() {
  CoarseningOptions<Mesh> options;
  options.size_factor = MeshTraits<Mesh>::kCycleCoarseningSizeFactor;
  options.short_edge_factor = 0.7;
  return options;
}

/// The marker of the options' rules, a Coarsener's when it is given none: the size marker (with the
/// short-edge rule) and, with quality_angle_deg, an element whose smallest angle is below it, by
/// quality_angle_deg / angle.
template <class Mesh>
CoarseningMarker<Mesh> element_marker(const CoarseningOptions<Mesh>& options) {
  using Traits = MeshTraits<Mesh>;
  CoarseningMarker<Mesh> size = Traits::size_marker(options.size_factor, options.short_edge_factor);
  const double bound = options.quality_angle_deg;
  if (!(bound > 0.0)) return size;
  return [size = std::move(size), bound](const Mesh& mesh, int e) {
    const double angle = Traits::min_angle_deg(mesh, e);
    return std::max(angle < bound ? bound / std::max(angle, 1e-9) : 0.0, size(mesh, e));
  };
}

/// The options a Coarsener runs with: collapse.hausdorff resolved from hausdorff_fraction (above).
template <class Mesh>
CoarseningOptions<Mesh> resolve_coarsening_options(const Mesh& mesh, CoarseningOptions<Mesh> options) {
  if (std::isinf(options.collapse.hausdorff) && options.hausdorff_fraction > 0.0) {
    const double inf = std::numeric_limits<double>::infinity();
    Point3 low{inf, inf, inf}, high{-inf, -inf, -inf};
    for (int v = 0; v < static_cast<int>(mesh.n_vertex_slots()); ++v) {
      if (!mesh.is_vertex_live(v)) continue;
      const Point3 p = mesh.position(v);
      for (int i = 0; i < 3; ++i) {
        low[at(i)] = std::min(low[at(i)], p[at(i)]);
        high[at(i)] = std::max(high[at(i)], p[at(i)]);
      }
    }
    if (low[0] <= high[0]) options.collapse.hausdorff = options.hausdorff_fraction * norm(sub(high, low));
  }
  return options;
}

template <class Mesh>
class Coarsener {
public:
  using Traits = MeshTraits<Mesh>;
  using Options = CoarseningOptions<Mesh>;

  /// Queues every live element the marker marks (the default marker: the dimension's size marker
  /// with options.size_factor; rho must then be set on every vertex of a live element).
  Coarsener(Mesh& mesh, const Options& options = {}, OperationObserver* observer = nullptr, const char* stage = "coarsen",
            CoarseningMarker<Mesh> marker = {});
  StepStatus step();
  void run();
  std::size_t n_collapses() const { return n_collapses_; }
  std::size_t n_refused() const { return n_refused_; }

private:
  static constexpr int kNodes = Mesh::dim + 1;
  struct Entry {
    double priority;
    int element;
    std::array<int, kNodes> vertices;  // when queued (staleness check)
    bool operator<(const Entry& o) const { return priority < o.priority; }
  };
  void push(int element);

  // An edge refused while the stars of both its ends are as they were is refused again: the plan
  // depends on nothing else (the ends' stars, positions, rho and boundary kinds). Each vertex has a
  // version, bumped for every vertex of the elements a collapse changes; a refusal is remembered
  // with the versions of its two ends, in an open-addressing table (no allocation per check). An
  // edge is shared by several marked elements (about five tetrahedra in 3D), which each tried it.
  struct RefusedEdge {
    std::uint64_t key = 0;  // (min << 32 | max) + 1; 0: empty
    std::uint32_t version_a = 0, version_b = 0;
    Refusal why = Refusal::None;
  };
  static std::uint64_t edge_key(int a, int b) {
    const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
    return ((lo << 32) | hi) + 1;
  }
  std::size_t first_slot(std::uint64_t key) const { return (key * 0x9E3779B97F4A7C15ull) >> 20 & (refused_.size() - 1); }
  RefusedEdge* find_refused(std::uint64_t key) {
    if (refused_.empty()) return nullptr;
    const std::size_t mask = refused_.size() - 1;
    for (std::size_t i = first_slot(key);; i = (i + 1) & mask) {
      if (refused_[i].key == key) return &refused_[i];
      if (refused_[i].key == 0) return nullptr;
    }
  }
  void remember_refused(std::uint64_t key, std::uint32_t va, std::uint32_t vb, Refusal why) {
    if (RefusedEdge* r = find_refused(key)) {
      *r = RefusedEdge{key, va, vb, why};
      return;
    }
    if (2 * (n_refused_edges_ + 1) > refused_.size()) {  // keep the load at most 1/2
      std::vector<RefusedEdge> old(std::max<std::size_t>(1024, 2 * refused_.size()));
      old.swap(refused_);
      n_refused_edges_ = 0;
      for (const RefusedEdge& r : old)
        if (r.key != 0) remember_refused(r.key, r.version_a, r.version_b, r.why);
    }
    const std::size_t mask = refused_.size() - 1;
    std::size_t i = first_slot(key);
    while (refused_[i].key != 0) i = (i + 1) & mask;
    refused_[i] = RefusedEdge{key, va, vb, why};
    ++n_refused_edges_;
  }

  Mesh& mesh_;
  Options options_;
  OperationObserver* observer_;
  const char* stage_;
  CoarseningMarker<Mesh> marker_;
  typename Traits::EdgeCollapser collapser_;
  std::priority_queue<Entry> queue_;
  std::vector<int> changed_;
  std::vector<std::int64_t> ring_ids_;
  std::vector<std::uint32_t> version_;  // per vertex slot (see RefusedEdge)
  std::vector<RefusedEdge> refused_;
  std::size_t n_refused_edges_ = 0;
  std::size_t n_collapses_ = 0;
  std::size_t n_refused_ = 0;
};

/// Coarsens to the mesh's rho (the default size marker), then swaps (2D: Delaunay swaps; 3D: the
/// sliver swaps, no insertion, so that no vertex comes back); returns the collapses. The mesh is not
/// compacted.
template <class Mesh>
std::size_t coarsen(Mesh& mesh, const CoarseningOptions<Mesh>& options = {}, OperationObserver* observer = nullptr) {
  Coarsener<Mesh> coarsener(mesh, options, observer);
  coarsener.run();
  const auto swapper = MeshTraits<Mesh>::make_swapper(mesh, typename MeshTraits<Mesh>::SwapOptions{}, observer, "swap");
  while (swapper->step() != StepStatus::Done) {
  }
  return coarsener.n_collapses();
}

}  // namespace evomesh
