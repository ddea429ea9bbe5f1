// The static pipelines (refine, coarsen, swap) of a triangle mesh: common/pipeline.h, written once for
// both dimensions (its essay says what each stage and recipe does) and instantiated for TriMesh.
#pragma once

#include "common/pipeline.h"
#include "core2d/coarsening.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/enrichment.h"
#include "core2d/length_density.h"
#include "core2d/mesh_traits.h"

namespace evomesh {
extern template class Pipeline<core2d::TriMesh>;  // core2d/pipeline.cpp
}  // namespace evomesh
