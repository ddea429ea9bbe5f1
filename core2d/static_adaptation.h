// Static adaptation of a triangle mesh (paper section 4): common/static_adaptation.h, written once for
// both dimensions (its essay says what a pass does) and instantiated for TriMesh.
#pragma once

#include "common/static_adaptation.h"
#include "core2d/coarsening.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/enrichment.h"
#include "core2d/mesh_traits.h"

namespace evomesh {
extern template class StaticAdaptation<core2d::TriMesh>;  // core2d/static_adaptation.cpp
}  // namespace evomesh
