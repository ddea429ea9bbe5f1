// Coarsening of a tetrahedral mesh (paper section 2): the driver is common/coarsening.h (written once
// for both dimensions); here are the 3D options and the size marker. The coarsened mesh is then
// optimized by swaps before enrichment ("slivers, which may have been created in the coarsened
// tetrahedral mesh, are not necessarily removed during mesh enrichment": coarsen() runs the
// SliverRemover's edge removals and face swaps, without insertions).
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
// The collapse of each edge (both directions and, for two interior vertices, the midpoint), its
// legality and the boundary classification it keeps (core3d/features.h) are core3d/edge_collapse.h.
#pragma once

#include "common/coarsening.h"
#include "common/operation_log.h"
#include "core3d/edge_collapse.h"
#include "core3d/features.h"
#include "core3d/sliver_removal.h"
#include "core3d/tet_mesh.h"

#include <cstddef>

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

/// The default marker: size_factor * rho / (longest edge) when that exceeds 1.
CoarseningMarker<TetMesh> size_marker(double size_factor);

/// Coarsens to the mesh's rho with `options`, then removes the slivers the collapses left by edge
/// removals and face swaps (a SliverRemover with default options but insert_points off, so that no
/// vertex comes back); returns the collapses. The mesh is not compacted.
std::size_t coarsen(TetMesh& mesh, const CoarseningOptions& options = {}, OperationObserver* observer = nullptr);

}  // namespace evomesh::core3d

#include "core3d/mesh_traits.h"

namespace evomesh {
extern template class Coarsener<core3d::TetMesh>;  // core3d/coarsening.cpp
}  // namespace evomesh
