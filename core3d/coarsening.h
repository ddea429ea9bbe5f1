// Coarsening of a tetrahedral mesh (paper section 2): the driver and its options are
// common/coarsening.h (written once for both dimensions); here are the 3D collapse bound and the
// size marker. The coarsened mesh is then
// optimized by swaps before enrichment ("slivers, which may have been created in the coarsened
// tetrahedral mesh, are not necessarily removed during mesh enrichment": coarsen() runs the
// SliverRemover's edge removals and face swaps, without insertions).
//
// Marking (the default, "coarsening to rho"): a tetrahedron is too small when even its longest edge
// is shorter than size_factor * rho, rho the mean of its four vertices', or when its shortest edge is
// shorter than kShortEdgeFactor = 0.7 rho (the lower end of the band [0.7, 1.4] rho that a mesh at
// rho keeps its edges in: a tetrahedron with one long edge otherwise keeps a short one for ever; the
// sphere moved 0.1 a cycle for 30 cycles held 8,377-9,063 tetrahedra with it, 8,544-9,582
// without). The dynamic cycle passes its
// own marker (a combined deformation and quality rule, paper section 8): any function of the mesh and
// a tetrahedron returning a priority, > 0 when marked, larger first.
//
// What stops coarsening in 3D is the length bound of the collapse rather than the marker: no collapse
// creates an edge longer than max_edge_factor = 1.3 rho (CollapseOptions), so the Enricher (which
// splits boundary edges above 1.35 rho and refines tetrahedra larger than the regular one of edge
// 1.2 rho with an edge above 1.44 rho) does not undo it. Without the bound (2D's rule alone, size_factor 0.9), coarsening the box
// enriched at rho 0.25 to the same rho and enriching again took it from 1570 to 2366 tetrahedra; with
// it, three such passes stay within 1384-1747. The marker is correspondingly wide (1.1): the box
// refined at rho 0.1 coarsened to 0.25 ends with a mean edge of 0.215 (0.218 when the enrichment
// refined by the circumradius alone; 0.195 at size_factor 0.9).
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

/// The default marker: the larger of size_factor * rho / (longest edge) and kShortEdgeFactor * rho /
/// (shortest edge), when that exceeds 1.
constexpr double kShortEdgeFactor = 0.7;
CoarseningMarker<TetMesh> size_marker(double size_factor, double short_edge_factor = kShortEdgeFactor);

}  // namespace evomesh::core3d

#include "core3d/mesh_traits.h"

namespace evomesh {
extern template class Coarsener<core3d::TetMesh>;  // core3d/coarsening.cpp
}  // namespace evomesh
