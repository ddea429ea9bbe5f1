// Coarsening of a triangle mesh (paper section 2): the driver and its options are common/coarsening.h
// (written once for both dimensions); here is the planar size marker.
//
// Marking (the default, "coarsening to rho"): a triangle is too small when even its longest edge is
// shorter than size_factor * rho, rho the mean of its vertices'. With size_factor = 0.9, a mesh four
// times finer than rho loses about 15 of every 16 triangles and ends with a mean edge length within a
// few percent of rho, while a mesh already at rho (edges spread about rho, as enrichment leaves them)
// is left nearly alone; enrichment refines only above 1.25 rho / sqrt(3) in circumradius, so the two
// never undo each other. A triangle with a constrained edge shorter than 0.8 rho (the mean of that
// edge's ends) is too small as well: the boundary and the interfaces coarsen back to rho after a
// passing body or an encroaching insertion split them (their triangles are not small by their
// longest edge). The dynamic cycle passes its own marker (common/coarsening_marker.h), whose size
// rule is this one with two changes (common/coarsening.h, cycle_coarsening_options):
//   - any edge shorter than 0.7 rho (the lower end of the band [0.7, 1.4] rho, as in 3D,
//     core3d/coarsening.h) marks its triangles. A triangle with long edges otherwise keeps a short
//     one for ever, and over thousands of cycles short edges gather beside a moving body: the NACA
//     0012 pitched 10,000 times with the input's grading and Laplace's scheme had 10.6% more
//     triangles at the same rho, 5-8% of the edges near it below 0.7 rho;
//   - size_factor 0.8: a triangle is small when its longest edge is below 0.8 rho. At 0.9 one
//     coarsen-enrich pass is not a fixed point: enrichment leaves triangles whose longest edge is
//     just below 0.9 rho, the next pass collapses them and refills coarser (static refinement of
//     the same NACA mesh repeated 6 times at the paper's rho: 1982, 1972, 1926, 1928, 1878, 1856
//     triangles), so a cycle, which runs three passes (two settling rounds), kept losing triangles
//     for dozens of cycles after the first (1930 then 1840 on average; with the short-edge rule
//     alone 1855 then 1740).
//   3,000 cycles of that NACA 0012 (input grading, Laplace): 9.4% above the first cycle's count
//   with neither change, 5.7% with the short-edge rule, 4.8% with both; the paper's rho, 400
//   cycles: 7.5%, 9.0%, 5.9% below. The size share within [0.7, 1.4] rho: 94.6%, 98.7%, 99.2%.
// Static coarsening and adaptation keep the rule without them (their figures, the validations'
// among them, were measured so).
//
// The collapse of each edge (both directions and, for two interior vertices, the midpoint) and its
// legality are core2d/edge_collapse.h; the Delaunay swaps that follow are core2d/delaunay_swaps.h.
#pragma once

#include "common/coarsening.h"
#include "common/operation_log.h"
#include "core2d/edge_collapse.h"
#include "core2d/tri_mesh.h"

#include <cstddef>

namespace evomesh::core2d {

/// The default marker: the largest of size_factor * rho / (longest edge), 0.8 rho / (a constrained
/// edge) and short_edge_factor * rho / (an edge), when that exceeds 1.
CoarseningMarker<TriMesh> size_marker(double size_factor, double short_edge_factor = 0.0);

}  // namespace evomesh::core2d

#include "core2d/mesh_traits.h"

namespace evomesh {
extern template class Coarsener<core2d::TriMesh>;  // core2d/coarsening.cpp
}  // namespace evomesh
