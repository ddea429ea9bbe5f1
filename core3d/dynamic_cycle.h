// The dynamic adaptation cycle of a tetrahedral mesh (paper sections 5-8): common/dynamic_cycle.h,
// written once for both dimensions and instantiated for TetMesh (its essay says what each stage
// does); the tetrahedral operators it drives are named in core3d/mesh_traits.h.
#pragma once

#include "common/dynamic_cycle.h"
#include "core3d/boundary_enrichment.h"
#include "core3d/coarsening.h"
#include "core3d/enrichment.h"
#include "core3d/mesh_motion.h"
#include "core3d/mesh_traits.h"
#include "core3d/sliver_removal.h"
#include "core3d/tet_mesh.h"

namespace evomesh {
extern template class DynamicCycle<core3d::TetMesh>;  // core3d/dynamic_cycle.cpp
}  // namespace evomesh
