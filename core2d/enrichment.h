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
// min_angle_deg = 30 by default and the protections below, which in practice reach 28-30 degrees on
// the built-in domains.
//
// Small features: termination, and where the angle bound holds. Features far below rho (a notch, a
// thin slit, nearly touching boundaries, a small input angle) are what makes Delaunay refinement
// run away; the enricher has four protections, each a refusal value, never a loop:
//   1. The floor. Nothing is refined below
//          floor(x) = guard_fraction * max(min(rho(x), lfs(x)), feature_fraction * rho(x)),
//      lfs Ruppert's local feature size of the constrained edges the enricher starts from
//      (core2d/length_density.h, FeatureSize: the distance to the nearest feature not incident to
//      the point, which stays large at the apex of an input angle): a triangle whose shortest edge
//      is below the floor is not refined for shape (its small angle is forced by the input), a
//      constrained edge shorter than twice the floor is not split, and no point goes within the
//      floor of a vertex of its cavity (Refusal::TooSmall). Where the features are coarser than rho
//      (the common case) the floor is guard_fraction * rho, as it always was; at a feature finer than
//      rho, down to feature_fraction * rho, refinement may go to its scale and resolves it as
//      Ruppert's algorithm does, graded out to rho (a notch costs O(log(rho / s)) triangles); a
//      feature below feature_fraction * rho is not resolved (a slit's cost grows like its length
//      over its width). lfs is computed at the constrained vertices and for every split point on its
//      input edge; an interior point takes min(lfs(u) + |p - u|) over its cavity's vertices u (lfs
//      is 1-Lipschitz), and interior input vertices start with no bound (infinity). lfs counts only
//      where it is below half of rho (a feature finer than the mesh asked for; elsewhere it is
//      infinity and the floor guard_fraction * rho): on inputs without such features nothing is
//      carried, and the meshes are those the enricher made before the floor knew lfs.
//   2. Concentric shells (Ruppert 1995, section 4; Shewchuk 2002, section 5): a constrained edge with
//      one end at an apex (two constrained edges meeting at less than small_angle_deg inside the
//      domain) is split at a power of two from the apex, not at its middle (core2d/boundary_split.h),
//      so that the two sides are cut on the same circles and their splits stop encroaching each other.
//   3. The cluster rules (Shewchuk, "Mesh generation for domains with small angles", SoCG 2000, and
//      the 2002 paper, section 5): a triangle whose shortest edge joins the two sides of an apex at
//      about the same distance from it (within a factor 1.5) is not refined for shape, since its small
//      angle is the input's; and a constrained edge on a side of an apex is not split for a triangle
//      refined for shape alone when half the edge is shorter than that triangle's shortest edge: the
//      split would make an edge shorter than the one it was meant to fix (Refusal::TooSmall).
//   4. The work bound: the pass ends after
//          work_factor * (F + E + sum over the input constrained edges of  int_e dt / h_e(t))
//      insertions and splits, F the triangles at the start, E the estimate of what rho asks
//      (estimated_elements, common/length_density.h), h_e(t) = min(rho, max(lfs_e, the tent
//      lfs(a) + t, lfs(b) + |e| - t)) clamped below by feature_fraction * rho: the boundary resolved to
//      its feature size, which Ruppert's size optimality makes proportional to the triangles a graded
//      mesh needs (a notch of side s: about log(rho / s) per edge; a slit of width w: its length over
//      w). Reaching it, or max_insertions, ends the pass with one refused event (Refusal::Exhausted),
//      exhausted() true, the mesh valid.
// Refused attempts never come back at once. A refusal that stays true while the element stands
// (TooSmall: the floor and the cluster rules depend on the element alone; an encroached edge too
// short to split only gets shorter) is final: the element is queued again only when an insertion
// replaces it. A refusal that a change elsewhere can lift (NoCavity, OutsideDomain) is tried again
// when the queue is empty, and only if something was inserted since the last retry, so retries
// end. Before this rule, a triangle whose circumcenter lay beyond (or encroached) a boundary edge
// too short to split was queued again right after the refusal, and the pass looped forever on it
// (issue 27: gmsh's 1e-3 notch in the unit square with the default density, and a triangle flat to
// 1e-12 with --method voronoi, whose strict order retakes the same triangle at once).
//
// Where the angle bound holds: every triangle meets min_angle_deg unless (a) its shortest edge is
// below the floor, (b) it is exempt by the cluster rules, or (c) a refused attempt left it. (a)
// happens only within a few rho of a feature finer than feature_fraction * rho or at an apex; (b)
// and the floor at an apex only in the apex's neighbourhood: the disk around the apex whose radius
// is the longest input constrained edge at it. The neighbourhood of a small feature is therefore
// the union of the disks of radius 2 * rho (rho at the feature) around the constrained vertices whose
// lfs is below feature_fraction * rho, and of the apex disks; outside it the bound holds whenever
// the pass was not exhausted (tests/core2d/small_features_test.cpp measures it).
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
#include "core2d/length_density.h"
#include "core2d/point_placement.h"
#include "core2d/spatial_sort.h"
#include "core2d/tri_mesh.h"
#include "core2d/vertex_insert.h"

#include <algorithm>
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
  double guard_fraction = 0.05;  // the floor, relative to min(rho, lfs) (see above)
  double feature_fraction = 1e-3;  // features finer than this fraction of rho are not resolved
  double small_angle_deg = 60.0; // an input angle below this makes its vertex an apex (shells, clusters)
  double work_factor = 8.0;      // the work bound (see above) is this times F + E + the boundary's sum
  std::size_t max_insertions = 100000000;  // hard cap on insertions plus splits, whatever the bound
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
  /// The work bound of the header (insertions plus splits), at most max_insertions.
  std::size_t work_bound() const { return work_bound_; }
  /// Whether the pass ended at the work bound with elements still to refine (Refusal::Exhausted).
  bool exhausted() const { return exhausted_; }
  /// The floor of the header at the vertex v: guard_fraction * max(min(rho, lfs), feature_fraction * rho).
  double floor_at(VertexHandle v) const { return floor_length(mesh_.rho(v), lfs(v)); }
  /// lfs at the vertex v as the enricher carries it (infinity where nothing bounds it).
  double lfs(VertexHandle v) const { return lfs_[static_cast<std::size_t>(v.idx())]; }
  /// Whether v is the apex of an input angle below small_angle_deg.
  bool is_apex(VertexHandle v) const { return apex_angle_[static_cast<std::size_t>(v.idx())] > 0.0; }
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
  StepStatus split_for_face(FaceHandle f, HalfedgeHandle h, const Vec3& p, double radius, double shortest, bool for_shape_only);
  void clear_queue();
  StepStatus exhaust();
  StepStatus refuse(OperationKind kind, Refusal why, const Vec3& p, double radius, std::int64_t a, std::int64_t b, std::int64_t c);
  void restore_delaunay_after_shrink(VertexHandle v);
  double floor_length(double rho, double lfs) const {
    return options_.guard_fraction * std::max(std::min(rho, lfs), options_.feature_fraction * rho);
  }
  void find_apexes();
  void compute_work_bound();
  void grow_vertex_arrays(VertexHandle v);
  void after_split(VertexHandle v, VertexHandle a, VertexHandle b, int input_edge);
  int apex_of(int v) const { return apex_angle_[static_cast<std::size_t>(v)] > 0.0 ? v : apex_of_[static_cast<std::size_t>(v)]; }
  bool across_apex(VertexHandle u, VertexHandle w) const;
  bool on_apex_side(VertexHandle a, VertexHandle b) const;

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
  FeatureSize features_;            // lfs of the constrained edges at the start (the floor)
  std::vector<double> lfs_;         // by vertex index: lfs carried (infinity: no bound)
  std::vector<int> edge2input_;     // by edge index: the input edge a constrained edge lies on
  std::vector<double> apex_angle_;  // by vertex index: the small input angle (rad) at an apex, else 0
  std::vector<int> apex_of_;        // by vertex index: the apex whose side the vertex lies on, or -1
  std::vector<int> side_of_;        // by vertex index: which side of that apex (an id), or -1
  int n_sides_ = 0;
  bool track_lfs_ = false;          // some lfs counts (below half of rho): carry it to new vertices
  std::size_t work_bound_ = 0;
  bool exhausted_ = false;
  Refusal last_refusal_ = Refusal::None;
  std::vector<Entry> deferred_;     // refused for a reason a change elsewhere can lift (see step)
  std::size_t retry_mark_ = 0;      // insertions plus splits when the deferred entries were last retried
};

/// Convenience: enrich to the mesh's rho with default options; returns {insertions, boundary splits}.
std::pair<std::size_t, std::size_t> enrich(TriMesh& mesh, const EnrichmentOptions& options = {}, OperationObserver* observer = nullptr);

}  // namespace evomesh::core2d
