// Boundary enrichment of a triangle mesh (paper section 7, planar): before the volume is enriched,
// the boundary that a move has stretched is split, so that rho from the boundary (section 3) and
// the Delaunay refinement that follows see a boundary as fine as before. "Coarsening of the boundary
// triangulation occurs automatically as part of the volume coarsening procedure. It is, however,
// necessary to enrich the surface prior to enrichment of the volume mesh."
//
// Marking (the planar counterpart of the paper's "maximum edge length is more than twice the
// minimum edge length" of a boundary face): a constrained edge (the boundary and the interfaces are
// enriched alike) is split when it is longer than twice the shorter of its neighbours on the same
// curve, or when the move stretched it to
// more than `stretch` times the length it had before (Reference, taken when the move began: by the
// stable ids of its two vertices, so only edges that existed then are judged by it).
//
// Each split is the bisection of the edge at its midpoint on the true boundary: on the exact curve
// when the tag has one (segment, circle), else the Hermite midpoint of the reconstructed curve
// (planar eq 13, core2d/boundary_split.h, which also checks that the cavity of the new point is a
// valid constrained Delaunay cavity). The two halves and their neighbours are judged again (the
// neighbour rule only: the halves are new edges), so the splitting recurses where it must.
//
// The driver is resumable (STYLE rule 8): step() makes one split attempt and reports it
// (OperationKind::BoundarySplit: the edge's two vertices, the new vertex and the cavity; a refusal
// names the edge and its reason); run() loops over step(). Edges are taken from the end of the
// list of boundary edges (the last edge first), split halves before what was queued earlier.
#pragma once

#include "common/operation_log.h"
#include "core2d/tri_mesh.h"
#include "core2d/vertex_insert.h"

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace evomesh::core2d {

struct BoundaryEnrichmentOptions {
  double stretch = 1.5;  // split a boundary edge the move stretched to more than this times its length
};

class BoundaryEnricher {
public:
  /// The lengths of the constrained edges, by the stable ids of their vertices (what the move started from).
  using Reference = std::unordered_map<std::uint64_t, double>;
  static Reference reference(const TriMesh& mesh);

  /// Queues every constrained edge. `before` (may be null: only the neighbour rule applies) is the
  /// Reference taken when the move began.
  BoundaryEnricher(TriMesh& mesh, const BoundaryEnrichmentOptions& options = {}, const Reference* before = nullptr,
                   OperationObserver* observer = nullptr, const char* stage = "boundary");
  /// One split attempt (applied, or refused with the reason of find_boundary_split), or Done.
  StepStatus step();
  void run();
  std::size_t n_splits() const { return n_splits_; }
  std::size_t n_refused() const { return n_refused_; }

private:
  TriMesh& mesh_;
  BoundaryEnrichmentOptions options_;
  const Reference* before_;
  OperationObserver* observer_;
  const char* stage_;
  CavityInserter inserter_;
  std::vector<EdgeHandle> queue_;
  std::size_t n_splits_ = 0;
  std::size_t n_refused_ = 0;
};

}  // namespace evomesh::core2d
