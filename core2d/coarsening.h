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
// longest edge). The dynamic cycle passes its own marker (common/coarsening_marker.h).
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

/// The default marker: size_factor * rho / (longest edge) when that exceeds 1.
CoarseningMarker<TriMesh> size_marker(double size_factor);

}  // namespace evomesh::core2d

#include "core2d/mesh_traits.h"

namespace evomesh {
extern template class Coarsener<core2d::TriMesh>;  // core2d/coarsening.cpp
}  // namespace evomesh
