// The dynamic adaptation cycle of a triangle mesh (paper sections 5-8): common/dynamic_cycle.h,
// written once for both dimensions and instantiated for TriMesh (its essay says what each stage
// does); the planar operators it drives are named in core2d/mesh_traits.h.
#pragma once

#include "common/dynamic_cycle.h"
#include "core2d/boundary_enrichment.h"
#include "core2d/coarsening.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/enrichment.h"
#include "core2d/mesh_motion.h"
#include "core2d/mesh_traits.h"
#include "core2d/tri_mesh.h"

namespace evomesh::core2d {

/// The smallest angle of face f in degrees: the quality measure of the cycle's coarsening marker
/// (common/coarsening_marker.h), from the origin of halfedge_handle(f).
double smallest_angle_deg(const TriMesh& mesh, int f);

}  // namespace evomesh::core2d

namespace evomesh {
extern template class DynamicCycle<core2d::TriMesh>;  // core2d/dynamic_cycle.cpp
}  // namespace evomesh
