// Delaunay swaps (paper section 2): queue-driven diagonal swapping until every interior edge is
// locally Delaunay, which makes the mesh the constrained Delaunay triangulation of its vertices with
// its constrained edges as constraints (the boundary and the interfaces are never swapped).
//
// The driver is resumable (STYLE rule 8): `step()` makes exactly one attempt at a swap (popping
// edges off the queue until one violates the Delaunay criterion, then trying it), `run()` loops over
// `step()`. A swap pushes the four outer edges of its quadrilateral. Each attempt is reported to the
// observer, applied or refused (a non-convex quadrilateral; only possible on meshes that are not
// Delaunay to begin with, such as after a movement or collapse stage).
#pragma once

#include "common/operation_log.h"
#include "core2d/tri_mesh.h"

#include <vector>

namespace evomesh::core2d {

class DelaunaySwapper {
public:
  /// Queues every interior edge of the mesh (queue_all), or none (the caller pushes what changed).
  explicit DelaunaySwapper(TriMesh& mesh, OperationObserver* observer = nullptr, const char* stage = "swap", bool queue_all = true);
  /// Queues one edge (ignored when already queued, deleted, or constrained).
  void push(EdgeHandle e);
  StepStatus step();
  /// Runs to the end; returns the number of swaps applied by this call.
  std::size_t run();
  std::size_t n_swaps() const { return n_swaps_; }
  std::size_t n_refused() const { return n_refused_; }
  /// The edges flipped since the last call (each now a new diagonal), for drivers that re-examine
  /// the faces around them (recorded only by a swapper made with queue_all = false).
  std::vector<EdgeHandle> take_flipped() { std::vector<EdgeHandle> f; f.swap(flipped_); return f; }

private:
  TriMesh& mesh_;
  OperationObserver* observer_;
  const char* stage_;
  std::vector<EdgeHandle> queue_;
  std::vector<char> queued_;
  std::vector<EdgeHandle> flipped_;
  bool record_flips_ = false;
  std::size_t n_swaps_ = 0;
  std::size_t n_refused_ = 0;
};

/// Swaps until the mesh is constrained Delaunay; returns the number of swaps.
std::size_t make_delaunay(TriMesh& mesh, OperationObserver* observer = nullptr);

/// True when every unconstrained edge is locally Delaunay (exact incircle), i.e. the mesh is the
/// constrained Delaunay triangulation of its vertices and constrained edges.
bool is_constrained_delaunay(const TriMesh& mesh);

}  // namespace evomesh::core2d
