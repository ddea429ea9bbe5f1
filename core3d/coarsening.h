// Coarsening of a tetrahedral mesh (paper section 2), the 3D counterpart of core2d/coarsening.h:
// tetrahedra marked for removal are removed by collapsing their shortest edge (core3d/edge_collapse.h),
// worst first; then the coarsened mesh is optimized by swaps before enrichment ("slivers, which may
// have been created in the coarsened tetrahedral mesh, are not necessarily removed during mesh
// enrichment": coarsen() runs the SliverRemover's edge removals and face swaps, without insertions).
//
// Marking (the default, "coarsening to rho"): a tetrahedron is too small when even its longest edge
// is shorter than size_factor * rho, rho the mean of its four vertices'. The dynamic cycle passes its
// own marker (a combined deformation and quality rule, paper section 8): any function of the mesh and
// a tetrahedron returning a priority, > 0 when marked, larger first.
//
// What stops coarsening in 3D is the length bound of the collapse rather than the marker: no collapse
// creates an edge longer than max_edge_factor = 1.3 rho (CollapseOptions), so the Enricher (which
// splits boundary edges above 1.35 rho and refines tetrahedra larger than the regular one of edge
// 1.2 rho) does not undo it. Without the bound (2D's rule alone, size_factor 0.9), coarsening the box
// enriched at rho 0.25 to the same rho and enriching again took it from 1570 to 2366 tetrahedra; with
// it, three such passes stay within 1384-1747. The marker is correspondingly wide (1.1): the box
// refined at rho 0.1 coarsened to 0.25 ends with a mean edge of 0.218 (0.195 at size_factor 0.9).
//
// For each marked tetrahedron its six edges are tried shortest first (the paper takes the shortest;
// when its collapse is invalid the next is tried), each edge in both directions and, for two interior
// vertices, at its midpoint (plan_collapse chooses). The boundary classification (core3d/features.h)
// is computed when the driver starts and kept current by every collapse. The driver is resumable:
// step() makes exactly one attempt (one marked tetrahedron: a collapse applied, or refused with the
// shortest edge's reason) and reports it (OperationKind::Collapse: the removed and surviving
// vertices, the survivor's place, the ring of tetrahedra that went); run() loops over step().
// Removed vertices and tetrahedra stay as deleted slots until TetMesh::compact().
#pragma once

#include "common/operation_log.h"
#include "core3d/edge_collapse.h"
#include "core3d/features.h"
#include "core3d/sliver_removal.h"
#include "core3d/tet_mesh.h"

#include <array>
#include <cstdint>
#include <functional>
#include <queue>
#include <vector>

namespace evomesh::core3d {

/// The collapse options of coarsening: CollapseOptions{} with max_edge_factor = 1.3 (see above).
CollapseOptions default_collapse();

struct CoarseningOptions {
  double size_factor = 1.1;  // too small when the longest edge < size_factor * rho (see above)
  CollapseOptions collapse = default_collapse();  // validity and quality of each collapse: the
                             // defaults of edge_collapse.h with max_edge_factor 1.3
  FeatureOptions features;   // the boundary classification (feature angle 30 degrees)
  std::size_t max_collapses = static_cast<std::size_t>(-1);  // the driver stops after this many
};

/// A marker returns the priority of removing a tetrahedron (> 0: marked; larger first).
using CoarseningMarker = std::function<double(const TetMesh&, int)>;

/// The default marker: size_factor * rho / (longest edge) when that exceeds 1.
CoarseningMarker size_marker(double size_factor);

class Coarsener {
public:
  /// rho must be set (positive) on every vertex of a live tetrahedron for the default marker.
  Coarsener(TetMesh& mesh, const CoarseningOptions& options = {}, OperationObserver* observer = nullptr, const char* stage = "coarsen",
            CoarseningMarker marker = {});
  StepStatus step();
  void run();
  std::size_t n_collapses() const { return n_collapses_; }
  std::size_t n_refused() const { return n_refused_; }
  /// The boundary classification, as kept by the collapses so far.
  const BoundaryFeatures& features() const { return features_; }

private:
  struct Entry {
    double priority;
    int tet;
    std::array<int, 4> v;  // the vertices when queued (staleness check)
    bool operator<(const Entry& o) const { return priority < o.priority; }
  };
  void push(int t);

  TetMesh& mesh_;
  CoarseningOptions options_;
  OperationObserver* observer_;
  const char* stage_;
  CoarseningMarker marker_;
  BoundaryFeatures features_;
  CollapseScratch scratch_;
  std::priority_queue<Entry> queue_;
  std::vector<int> changed_;
  std::vector<int> ring_;
  std::vector<std::int64_t> ring_ids_;
  std::size_t n_collapses_ = 0;
  std::size_t n_refused_ = 0;
};

/// Coarsens to the mesh's rho with `options`, then removes the slivers the collapses left by edge
/// removals and face swaps (a SliverRemover with default options but insert_points off, so that no
/// vertex comes back); returns the collapses. The mesh is not compacted.
std::size_t coarsen(TetMesh& mesh, const CoarseningOptions& options = {}, OperationObserver* observer = nullptr);

}  // namespace evomesh::core3d
