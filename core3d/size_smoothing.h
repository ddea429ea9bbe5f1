// Smoothing to rho: vertices moved so that their edges come nearer rho, after enrichment (an
// extension of the paper's section 3: Delaunay refinement places each point by the circumcenter
// rule, which bounds how short a new edge is but not how the lengths spread). A mesh enriched and
// cleared of slivers keeps a tail of short edges (the sphere in its box: 14% of the interior's
// edges and 22% of the walls' below 0.7 rho, median 0.94), which the coarsening cannot take out
// (a collapse there would make an edge longer than its bound of 1.3 rho, core3d/coarsening.h) and
// which the cycle carries from one time step to the next. Moving the vertices between their
// neighbours lengthens them without a new vertex, as MMG's vertex relocation does in the metric.
//
// The pass: `sweeps` times, every vertex with an edge outside [low, high] rho (rho the mean of the
// edge's ends) is searched for a position by the VertexSmoother with the Size objective
// (core3d/vertex_smoothing.h; by default its size_spring_steps spring positions only, no compass
// search after them: default_vertex()): the sum of log(length / rho)^2 over its edges lowered by more than
// size_min_gain, no edge made longer than size_max_ratio rho (the enrichment's split lengths are
// 1.35 rho on the boundary, 1.44 rho inside: no edge is lengthened into a split), the star's worst
// dihedral score kept at min(its score, size_quality_floor) (so the mesh's worst score does not
// fall below min(its worst, the floor)), every tetrahedron positive by the
// exact orient3d. Interior vertices move anywhere; a boundary vertex only within one flat face
// plane (the smoother's rule); kept vertices never; and no vertex of a tetrahedron that touches a
// curved surface (a Sphere or Cylinder tag): moved towards the surface, such a vertex leaves the
// tetrahedra between it and the surface thin, and the later boundary splits there could not place
// their points on the exact shape without inverting one (the sphere meshed at h 0.3: 3 of its 127
// vertices fell back towards the chord, 0.015 off the sphere; none when they are left alone).
//
// Measured on the sphere in its box moved 0.1 per cycle for 20 cycles (`evomesh demo sphere-in-box
// --cycles 20 --shift 0.1 --back-and-forth 5 --frames cycle --report-every 1`, the report's drift),
// with the enrichment's Delaunay guard (core3d/enrichment.h): 94.6% of the edges within [0.7, 1.4]
// rho on average (93.8% in the lowest cycle), the count within 2.6% of the first cycle's, the lowest
// dihedral 14.5 degrees; before the pass and the guard 85.5% (84.5%), 3.1%, 12.0. After the 20th
// cycle the interior's edges below 0.7 rho 3% (12-13% before), the walls' 11% (22%).
// The box refined at H 0.035 (bench W6's workload, 2.4e5 tetrahedra, `bench_evomesh refine-cube
// --size 0.035 --smooth-to-rho 0|1`): 98.8% of its edges within [0.7, 1.4] H (95.8% unsmoothed),
// the lowest dihedral 15.4 degrees (14.95), 0.40 s of smoothing after 0.90 s of refinement and
// sliver removal.
//
// The driver is resumable: step() makes one vertex attempt (a move, or a refusal) and reports it
// (OperationKind::Smooth, detail "to rho"). Attributes move as the smoother moves them (rho and the
// Interpolate fields re-sampled at the new place). The mark and the smoother's scratch are kept:
// nothing is allocated per vertex once warm.
#pragma once

#include "common/operation_log.h"
#include "core3d/tet_mesh.h"
#include "core3d/vertex_smoothing.h"

#include <cstddef>
#include <vector>

namespace evomesh::core3d {

struct SizeSmoothingOptions {
  int sweeps = 2;            // passes over the marked vertices (0: none)
  double low = 0.7;          // a vertex is marked when an edge is shorter than low rho ...
  double high = 1.4;         // ... or longer than high rho
  SmoothingOptions vertex = default_vertex();  // the search (objective Size)
  static SmoothingOptions default_vertex();
};

class SizeSmoother {
public:
  /// rho must be set on every vertex.
  SizeSmoother(TetMesh& mesh, const SizeSmoothingOptions& options = {}, OperationObserver* observer = nullptr, const char* stage = "size");
  StepStatus step();
  void run();
  std::size_t n_moves() const { return n_moves_; }
  std::size_t n_refused() const { return n_refused_; }

private:
  void mark();

  TetMesh& mesh_;
  SizeSmoothingOptions options_;
  OperationObserver* observer_;
  const char* stage_;
  VertexSmoother smoother_;
  std::vector<unsigned char> marked_;
  std::vector<std::int64_t> ring_ids_;
  int sweep_ = 0;
  int next_ = 0;  // the next vertex of this sweep
  std::size_t n_moves_ = 0;
  std::size_t n_refused_ = 0;
};

}  // namespace evomesh::core3d
