// Static adaptation of a tetrahedral mesh (paper section 4): common/static_adaptation.h, written once for
// both dimensions (its essay says what a pass does) and instantiated for TetMesh.
#pragma once

#include "common/static_adaptation.h"
#include "core3d/coarsening.h"
#include "core3d/sliver_removal.h"
#include "core3d/enrichment.h"
#include "core3d/mesh_traits.h"

namespace evomesh {
extern template class StaticAdaptation<core3d::TetMesh>;  // core3d/static_adaptation.cpp
}  // namespace evomesh
