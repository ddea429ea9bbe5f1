// The static pipelines (refine, coarsen, swap) of a tetrahedral mesh: common/pipeline.h, written once for
// both dimensions (its essay says what each stage and recipe does) and instantiated for TetMesh.
#pragma once

#include "common/pipeline.h"
#include "core3d/coarsening.h"
#include "core3d/sliver_removal.h"
#include "core3d/enrichment.h"
#include "core3d/length_density.h"
#include "core3d/mesh_traits.h"

namespace evomesh {
extern template class Pipeline<core3d::TetMesh>;  // core3d/pipeline.cpp
}  // namespace evomesh
