// Sliver removal (paper section 2, ref [3]): the last stage of 3D enrichment. Delaunay refinement
// bounds the radius-edge ratio but not the dihedral angles: a sliver (four nearly coplanar
// vertices around a circle, every edge of good length) survives it. Slivers are removed by local
// topological changes, and where none applies, by a point inserted near them.
//
// The driver, worst first:
//   - a candidate is a tetrahedron with a dihedral angle above max_dihedral_deg (default 120, the
//     paper's rule) or below min_dihedral_deg (default 10); candidates are ordered by circumradius /
//     inradius (tetrahedron_quality().radius_ratio, 3 for the regular tetrahedron), largest first;
//   - for a candidate, in turn (the first that applies is done):
//     1. the two edges with the largest dihedral angles, the largest first: an interior edge by edge
//        removal (core3d/edge_swap.h: 3-2 for a ring of three, 4-4 for four, n to 2n-4 in general;
//        done only when it raises the ring's worst mean ratio), a boundary edge by the 2-2 swap of
//        its two flat boundary faces (core3d/boundary_face_swap.h; done only when it raises the
//        worst mean ratio of the two tetrahedra);
//     2. the 2-3 face swap (core3d/face_swap.h) on each interior face of the candidate, done only
//        when the worst mean ratio of the three new tetrahedra exceeds that of the two old ones;
//     3. a point inside the ensemble with the CavityInserter (core3d/vertex_insert.h): the
//        candidate's circumcenter when it lies inside the union of the tetrahedra around the
//        candidate's worst edge (the one with the largest dihedral angle), else the candidate's
//        centroid; done only when the worst mean ratio of the new tetrahedra exceeds that of the
//        cavity they replace (Quality otherwise);
//     4. (an extension of the paper, where swaps and insertion fail) vertex smoothing
//        (core3d/vertex_smoothing.h) of the corner of the candidate whose move raises the worst
//        dihedral score of its star the most, for a candidate whose own dihedral score is below
//        smooth_below_deg (dihedral angles outside [smooth_below_deg, 180 - 2 smooth_below_deg]);
//        boundary corners move in their flat face or on their tag's Sphere or Cylinder (the cap of
//        four sphere vertices nearly on one circle, two of its faces on the sphere, that no swap or
//        insertion removes: sphere-in-box at H 0.05 kept one of 3.36-176.2 degrees without it);
//   - a candidate that survives its attempt (an insertion elsewhere, a smoothing) is queued again
//     ("try again"), at most max_attempts times;
//   - when the queue is empty and the pass changed the mesh, a new pass (at most max_passes in all)
//     forgets the attempts and queues the tetrahedra of dihedral score below smooth_below_deg
//     again: the swaps and moves around them since their last attempt may let a corner move now.
// Termination: in a pass every tetrahedron is attempted at most max_attempts times (by its vertex
// set), there are at most max_passes passes, no point is inserted closer than
// guard_fraction * rho to a vertex of its cavity, max_insertions caps the insertions and every
// smoothing raises a star's worst score.
// The work bound: those alone bound the attempts by nothing that scales with the mesh, since the
// operators raise different measures (edge removal and the swaps the worst mean ratio of their ring,
// smoothing the worst dihedral score of a star) and where no operator can reach the bound (a domain
// whose own dihedral angles are out of bounds: each tetrahedron at such an edge inherits one) they
// undo each other's work, every swap making new vertex sets with fresh attempt counts (issue 24: a
// needle tetrahedron refined to 521 tetrahedra took 10498 attempts, 5721 smoothings). So a pass also
// ends, its queue dropped, once it has made max_attempts_per_tet * n_tets() + max_attempts attempts
// (n_tets() the live tetrahedra then; the mesh grows only by the insertions bounded above): at most
// max_passes * (max_attempts_per_tet * (most tetrahedra) + max_attempts) attempts in all, each of
// bounded work (four vertex searches of bounded polls, core3d/vertex_smoothing.h). The test meshes
// (tests/core3d) use at most 0.6 attempts per tetrahedron in a pass, so the default 2 leaves them
// as they were. Nothing in the driver depends on the mesh's scale (angles, ratios, rho), so neither
// does its work: a mesh scaled by a power of 2 sees the same operations.
//
// Cost: every tetrahedron is tested once when queued, by the cosines of its dihedral angles (no
// trigonometry); the full quality (for the priority) only for candidates. Edge removal plans once
// (core3d/edge_swap.h EdgeRemover) and the attempts are counted in an open-addressing table: once
// the buffers are warm an attempt allocates nothing but the queue's growth and the table's doubling.
// A further pass scans every tetrahedron once more (by the cosines) and queues only the few bad ones.
// A smoothing attempt searches the candidate's four corners once each and moves the best without
// searching it again (VertexSmoother::adopt_position).
//
// step() makes one attempt on one candidate and reports it as one event: the operation done (an
// edge removal, 2-2 or 2-3 swap: OperationKind::Swap; a point insertion: Insertion; a vertex move:
// Smooth), or, when none applies, the refusal of the last one tried. run() loops.
#pragma once

#include "common/operation_log.h"
#include "core3d/edge_swap.h"
#include "core3d/tet_mesh.h"
#include "core3d/vertex_insert.h"
#include "core3d/vertex_smoothing.h"

#include <cstdint>
#include <queue>
#include <vector>

namespace evomesh::core3d {

struct SliverRemovalOptions {
  double max_dihedral_deg = 120.0;  // a candidate has a dihedral angle above this ...
  double min_dihedral_deg = 10.0;   // ... or below this
  bool boundary_swaps = true;       // 2-2 swaps of flat boundary faces on the candidate's worst edges
  bool insert_points = true;        // insert a point where no swap applies
  bool smooth_vertices = true;      // move a corner where no swap or insertion applies
  double smooth_below_deg = 10.0;   // ... for candidates of dihedral score below this (degrees)
  int max_attempts = 3;             // attempts per tetrahedron (by vertex set)
  int max_passes = 4;               // passes: the first over every candidate, then re-scans for the
                                    // tetrahedra of dihedral score below smooth_below_deg while the
                                    // pass before changed the mesh
  double max_attempts_per_tet = 2.0;  // the work bound of a pass: it ends after
                                    // max_attempts_per_tet * (live tetrahedra) + max_attempts attempts
                                    // (see Termination; the meshes of tests/core3d use at most 0.6)
  double guard_fraction = 0.05;     // no point closer than guard_fraction * rho to a cavity vertex
  std::size_t max_insertions = 1000000;  // cap on point insertions
  EdgeRemovalOptions edge_removal;  // ring size bound and required improvement of edge removal
  SmoothingOptions smoothing;       // the vertex search (boundary vertices move in flat faces)
};

/// Whether tetrahedron t is a sliver candidate under the options (a dihedral angle out of bounds).
bool is_sliver_candidate(const TetMesh& mesh, int t, const SliverRemovalOptions& options = {});

class SliverRemover {
public:
  /// Queues every candidate of the mesh. rho must be set (for the guard) when insert_points.
  SliverRemover(TetMesh& mesh, const SliverRemovalOptions& options = {}, OperationObserver* observer = nullptr, const char* stage = "sliver");
  StepStatus step();
  void run();
  std::size_t n_edge_removals() const { return n_edge_removals_; }
  std::size_t n_boundary_swaps() const { return n_boundary_swaps_; }
  std::size_t n_face_swaps() const { return n_face_swaps_; }
  /// Edge removals and face swaps: what the cycle and the reports count as swaps.
  std::size_t n_swaps() const { return n_edge_removals_ + n_face_swaps_; }
  std::size_t n_insertions() const { return n_insertions_; }
  std::size_t n_smoothings() const { return n_smoothings_; }
  std::size_t n_refused() const { return n_refused_; }
  /// Attempts so far, over every pass (one per step() that did not return Done; each reports one event).
  std::size_t n_attempts() const { return n_attempts_; }
  /// Vertex searches (VertexSmoother::find_position) so far: at most 4 per attempt.
  std::size_t n_smoothing_searches() const { return n_smoothing_searches_; }
  /// Passes that ended at the work bound (max_attempts_per_tet) with candidates still queued.
  int n_passes_cut() const { return n_passes_cut_; }
  /// Passes started so far (1 during the first; see SliverRemovalOptions::max_passes).
  int n_passes() const { return n_passes_; }
  /// The tetrahedra the last applied step created or reshaped (for local checks; empty after a
  /// refusal; valid until the next step).
  const std::vector<int>& touched() const { return touched_; }

private:
  struct Entry {
    double priority;
    int tet;
    std::array<int, 4> v;  // the vertices when queued (staleness check)
    bool operator<(const Entry& o) const { return priority < o.priority; }
  };
  void push(int t);
  void push_all(const std::vector<int>& tets);
  StepStatus attempt(int t);
  StepStatus next_attempt();
  void start_pass();
  StepStatus report(OperationKind kind, Refusal why, const std::array<std::int64_t, 4>& ids, const Point3& p, const std::vector<std::int64_t>* ring);
  bool try_boundary_swap(int t, int edge);
  bool try_face_swap(int t);
  bool try_insertion(int t, int worst_edge, Refusal* why, Point3* tried);
  bool try_smoothing(int t, Refusal* why, Point3* tried);

  TetMesh& mesh_;
  SliverRemovalOptions options_;
  OperationObserver* observer_;
  const char* stage_;
  double cos_min_, cos_max_;  // cosines of min_dihedral_deg and max_dihedral_deg
  CavityInserter inserter_;
  VertexSmoother smoother_;
  EdgeRemover edge_remover_;
  std::priority_queue<Entry> queue_;
  struct AttemptSlot {
    std::array<int, 4> key{-1, -1, -1, -1};  // a sorted vertex set (-1: empty slot)
    int count = 0;                           // attempts so far
  };
  AttemptSlot& attempt_slot(const std::array<int, 4>& key);
  std::vector<AttemptSlot> attempts_;  // hash table (size a power of 2) of the attempts per vertex set
  std::size_t attempts_used_ = 0;
  std::vector<std::int64_t> ring_ids_;
  std::vector<int> star_;
  std::vector<int> touched_;
  std::size_t n_edge_removals_ = 0;
  std::size_t n_boundary_swaps_ = 0;
  std::size_t n_face_swaps_ = 0;
  std::size_t n_insertions_ = 0;
  std::size_t n_smoothings_ = 0;
  std::size_t n_refused_ = 0;
  int n_passes_ = 1;
  std::size_t applied_in_pass_ = 0;
  std::size_t attempts_in_pass_ = 0;
  std::size_t n_attempts_ = 0;
  std::size_t n_smoothing_searches_ = 0;
  int n_passes_cut_ = 0;
};

}  // namespace evomesh::core3d
