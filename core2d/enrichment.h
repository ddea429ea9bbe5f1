// Mesh enrichment to the length density rho (paper section 3): Delaunay refinement by point insertion
// through the constrained cavity (vertex_insert.h).
//
// What is refined, worst first (a priority queue keyed by how far each element is from its target):
//   - a constrained edge (boundary or interface, tri_mesh.h) longer than boundary_factor * rho (rho
//     the mean of its two ends) is split at its midpoint on the true curve (exact where the curve is
//     known, else Hermite, eqs 12-13 in the plane: core2d/boundary_curve.h);
//   - a triangle is too large when its circumradius exceeds size_factor * rho / sqrt(3) (rho / sqrt 3
//     is the circumradius of the equilateral triangle of edge rho; rho here is the mean of the
//     triangle's three vertices): the paper's marking, h proportional to the circumradius;
//   - a triangle is badly shaped when circumradius / shortest edge exceeds 1 / (2 sin(min_angle))
//     (Ruppert's test: the ratio of an isoceles triangle with that apex angle).
// How a triangle is refined (CPI, the circumcenter point insertion of the paper): its new point c is
// placed by core2d/point_placement.h (the circumcenter; with `off_centers`, a badly shaped triangle
// gets Üngör's off-center, on its shortest edge's bisector, when that is closer than the
// circumcenter) and located by a walk from the triangle that stops at constrained edges. If c lies
// beyond a constrained edge (outside the domain, in another region, or hidden behind a curve), or
// inside the diametral circle of a constrained edge of c's cavity, that edge is split instead
// (Ruppert). Otherwise c is inserted, in the triangle's own region.
//
// Guarantees (see README): Ruppert's analysis gives termination with every angle >= 20.7 degrees
// (min_angle_deg <= 20.7) for inputs whose boundary angles are at least 60 degrees; evomesh runs with
// min_angle_deg = 30 by default and the termination guard below, which in practice reaches 28-30
// degrees on the built-in domains. The guard: a triangle is not refined for shape when its shortest
// edge is below guard_fraction * rho (such an edge is forced by the input: a small input angle or a
// fine boundary), and no boundary edge shorter than guard_fraction * rho is split. A cap on the
// number of insertions (max_insertions) ends any run.
//
// The Voronoi-segment method (Rebay; paper section 3, refs [7, 8]): a too-large triangle next to the
// boundary or to an accepted triangle (a front triangle: those go first) gets its new point on the
// Voronoi segment of that front edge (the longest such edge), at the distance that makes the new
// triangle on the front edge the right size for rho (core2d/point_placement.h); the points advance as
// a front from the boundary and form nearly equilateral triangles. Triangles not on the front, and
// badly shaped small ones, are refined as in CPI.
//
// Order and locality: worst first, by batches. Queued elements are kept in buckets by class
// (boundary edges above triangles) and by priority, bucket k of a class holding the priorities in
// [batch_ratio^k, batch_ratio^(k+1)). The worst non-empty bucket becomes the batch, which is refined
// in the order of its elements' positions along a Hilbert curve over the mesh's bounding box:
// consecutive insertions are then close in space and in memory, which is what makes refinement fast
// on large meshes (a strict priority order jumps across the whole mesh at every step), and queueing
// costs O(1). An element queued during a batch into a worse bucket goes first. With batch_ratio = 1
// (and always for the Voronoi-segment method, whose front order matters) a priority queue keeps the
// strict order: a batch is then the set of equally bad elements.
//
// The driver is resumable: step() makes exactly one elementary attempt (an insertion or a boundary
// split, applied or refused) and reports it to the observer; run() loops over step().
#pragma once

#include "common/operation_log.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/point_placement.h"
#include "core2d/spatial_sort.h"
#include "core2d/tri_mesh.h"
#include "core2d/vertex_insert.h"

#include <cstdint>
#include <queue>
#include <vector>

namespace evomesh::core2d {

struct EnrichmentOptions {
  PlacementMethod method = PlacementMethod::Circumcenter;  // CPI (Voronoi-segment: section 3, Rebay)
  double size_factor = 1.25;     // too large when R > size_factor * rho / sqrt(3)
  double boundary_factor = 1.35; // a boundary edge longer than boundary_factor * rho is split
  double min_angle_deg = 30.0;   // shape bound: R / shortest edge > 1 / (2 sin(min_angle))
  bool off_centers = true;       // Üngör's off-centers for badly shaped triangles
  double guard_fraction = 0.05;  // termination guard, relative to rho (see above)
  std::size_t max_insertions = 100000000;  // hard cap on insertions plus splits
  double batch_ratio = 1.5;      // CPI: priorities within this factor share a batch, refined in Hilbert
                                 // order (locality; 1 = strictly worst first). The Voronoi-segment
                                 // method always goes strictly worst first.
};

class Enricher {
public:
  /// rho must be set on every vertex (TriMesh::set_rho) and positive.
  Enricher(TriMesh& mesh, const EnrichmentOptions& options = {}, OperationObserver* observer = nullptr, const char* stage = "enrich");
  StepStatus step();
  void run();
  std::size_t n_insertions() const { return n_insertions_; }
  std::size_t n_boundary_splits() const { return n_boundary_splits_; }
  std::size_t n_refused() const { return n_refused_; }
  /// Swaps made to restore the Delaunay property after a shrunk cavity.
  std::size_t n_swaps() const { return swapper_.n_swaps(); }

private:
  struct Entry {
    double priority;
    int element;           // face index, or edge index for a boundary edge
    int v0, v1, v2;        // the element's vertices when queued (staleness check)
    std::uint32_t key;     // position along the Hilbert curve (batch order)
    bool boundary_edge;
    bool operator<(const Entry& o) const { return priority < o.priority; }
  };
  void push_face(FaceHandle f);
  void push_boundary_edge(EdgeHandle e);
  void push_around(const std::vector<FaceHandle>& faces);
  double face_priority(FaceHandle f, double* circumradius, double* shortest) const;
  void push(const Entry& entry);
  bool next_entry(Entry* entry);
  void sort_batch();
  bool size_marked(FaceHandle f) const;
  HalfedgeHandle front_edge(FaceHandle f) const;
  StepStatus split_boundary_edge(HalfedgeHandle interior_halfedge, const Vec3* tried_point, double tried_radius);
  StepStatus refine_face(FaceHandle f, double radius, double shortest);  // from face_priority(f)
  StepStatus refuse(OperationKind kind, Refusal why, const Vec3& p, double radius, std::int64_t a, std::int64_t b, std::int64_t c);
  void restore_delaunay_after_shrink(VertexHandle v);

  TriMesh& mesh_;
  EnrichmentOptions options_;
  OperationObserver* observer_;
  const char* stage_;
  double shape_bound_;  // 1 / (2 sin(min_angle))
  CavityInserter inserter_;
  DelaunaySwapper swapper_;
  static constexpr int kLevels = 1024;  // buckets per class (boundary edges, triangles)
  double batch_ratio_ = 1.0;        // options_.batch_ratio, or 1 for the Voronoi-segment method
  double inv_log_ratio_ = 0.0;      // 1 / log(batch_ratio_)
  std::priority_queue<Entry> queue_;         // strict order (batch_ratio_ == 1)
  std::vector<std::vector<Entry>> buckets_;  // by class and level (batch_ratio_ > 1)
  std::vector<std::vector<Entry>> spare_;    // emptied batches: their storage is reused by buckets
  int top_level_ = -1;              // no bucket above this one holds an entry
  int batch_level_ = -1;            // the bucket the current batch came from
  std::vector<Entry> batch_;        // the current batch, in Hilbert order
  std::size_t batch_next_ = 0;      // the batch's next entry
  std::vector<Entry> sort_scratch_; // the radix sort's second array
  double batch_worst_ = 0.0;        // strict order: the priority of the batch's entries
  HilbertGrid grid_;                // over the mesh's bounding box at the start: the batch order
  std::uint32_t walk_seed_ = 0;
  std::size_t n_insertions_ = 0;
  std::size_t n_boundary_splits_ = 0;
  std::size_t n_refused_ = 0;
  std::vector<FaceHandle> touched_;
};

/// Convenience: enrich to the mesh's rho with default options; returns {insertions, boundary splits}.
std::pair<std::size_t, std::size_t> enrich(TriMesh& mesh, const EnrichmentOptions& options = {}, OperationObserver* observer = nullptr);

}  // namespace evomesh::core2d
