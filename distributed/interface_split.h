// The interface faces of a tetrahedral part refined to rho before the part adapts, the same way on
// both sides of every face, with no message between them.
//
// Why: a part adapts with its interface frozen (distributed_adaptation.h), so a face on it keeps
// the size it had when the mesh was distributed. In 2D an interface edge too long for rho only
// leaves its two triangles large; in 3D the tetrahedra on a large frozen face cannot be refined (a
// circumcentre near it encroaches on a face that may not be split) and the refined tetrahedra next
// to them must connect to them: the sliver removal then spends its whole work bound, pass after
// pass, on tetrahedra that touch no frozen vertex (2 ranks of a sphere in its box: 242,560 attempts
// on 36,064 tetrahedra against about 10,000 on 46,000 serially).
//
// The rule, decided by geometry alone so that the parts on both sides of a face take the same
// decisions: in passes, every edge of an interface face longer than twice the mean rho of its ends
// is bisected at its chord midpoint (0.5 (a + b), the same bits from either end), in the
// order of decreasing length (ties by the midpoint's coordinates), the new vertex's rho the mean of
// its ends'. A face's subdivision depends only on its own edges' lengths, so it is the same in every
// part that holds the face, whatever else that part splits (an edge where three parts meet is split
// by all three). The new vertices lie on the interface: the caller numbers them by their positions
// (the same on every side) and freezes them.
//
// Why twice rho: no serial refinement leaves an edge that long (its circumradius bound), and frozen
// edges that long are what starve the sliver removal (at 2.5 rho the sphere in its box refined at
// 0.08 on 2 ranks takes minutes again); at sqrt(2) rho the interface is refined beyond what the
// serial run has there (1.18 and 1.27 of the serial count on 2 and 4 ranks, against 1.15 and 1.18).
#pragma once

#include "core3d/tet_mesh.h"

#include <array>
#include <vector>

namespace evomesh::distributed {

/// Bisects the edges of `faces` (vertex triples of the part's interface faces) as above; returns the
/// new vertices in the order made. Edges whose ends have no positive rho are left (nothing to
/// refine them to).
std::vector<int> split_interface_edges(core3d::TetMesh& mesh, std::vector<std::array<int, 3>> faces);

}  // namespace evomesh::distributed
