// Coarsening (paper section 2): triangles marked for removal are removed by collapsing their shortest
// edge, worst first; Delaunay swaps afterwards restore the Delaunay property (the caller runs them:
// see refine and the dynamic cycle).
//
// Marking (the default, "coarsening to rho"): a triangle is too small when even its longest edge is
// shorter than size_factor * rho, rho the mean of its vertices'. With size_factor = 0.9, a mesh four
// times finer than rho loses about 15 of every 16 triangles and ends with a mean edge length within a
// few percent of rho, while a mesh already at rho (edges spread about rho, as enrichment leaves them)
// is left nearly alone; enrichment refines only above 1.25 rho / sqrt(3) in circumradius, so the two
// never undo each other. The dynamic cycle passes its own marker (a combined deformation and quality
// rule, paper section 8).
//
// For each marked triangle the edges are tried shortest first (the paper takes the shortest; when
// its collapse is invalid the next is tried), each edge in both directions and, for two interior
// vertices, at its midpoint (edge_collapse.h chooses). The driver is resumable: step() makes exactly
// one attempt (one marked triangle: a collapse applied, or refused with the shortest edge's reason).
#pragma once

#include "common/operation_log.h"
#include "core2d/edge_collapse.h"
#include "core2d/tri_mesh.h"

#include <functional>
#include <queue>
#include <vector>

namespace evomesh::core2d {

struct CoarseningOptions {
  double size_factor = 0.9;  // too small when the longest edge < size_factor * rho
  CollapseOptions collapse;  // validity and quality of each collapse
  std::size_t max_collapses = static_cast<std::size_t>(-1);
};

/// A marker returns the priority of removing a face (> 0: marked; larger first).
using CoarseningMarker = std::function<double(const TriMesh&, FaceHandle)>;

/// The default marker: size_factor * rho / (longest edge) when that exceeds 1.
CoarseningMarker size_marker(double size_factor);

class Coarsener {
public:
  Coarsener(TriMesh& mesh, const CoarseningOptions& options = {}, OperationObserver* observer = nullptr, const char* stage = "coarsen",
            CoarseningMarker marker = {});
  StepStatus step();
  void run();
  std::size_t n_collapses() const { return n_collapses_; }
  std::size_t n_refused() const { return n_refused_; }

private:
  struct Entry {
    double priority;
    int face, v0, v1, v2;
    bool operator<(const Entry& o) const { return priority < o.priority; }
  };
  void push(FaceHandle f);

  TriMesh& mesh_;
  CoarseningOptions options_;
  OperationObserver* observer_;
  const char* stage_;
  CoarseningMarker marker_;
  std::priority_queue<Entry> queue_;
  std::size_t n_collapses_ = 0;
  std::size_t n_refused_ = 0;
};

/// Coarsens to the mesh's rho with default options, then swaps to Delaunay; returns the collapses.
std::size_t coarsen(TriMesh& mesh, const CoarseningOptions& options = {}, OperationObserver* observer = nullptr);

}  // namespace evomesh::core2d
