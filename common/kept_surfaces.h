// Kept surfaces: the constrained facets (boundary, interfaces) of some tags keep their mesh for a
// while, as a solver's rigid-body patch does: the vertices of those facets are frozen, so no
// collapse, split or swap touches the facets, and thawed afterwards. The dynamic cycle keeps a
// rigidly moved tag's surface through its adaptation stages (DynamicCycleOptions::
// keep_rigid_surfaces), a pipeline the tags of PipelineOptions::kept_tags through its stages (the
// later rounds of a distributed cycle, distributed/distributed_cycle.cpp).
//
// The vertices are remembered by stable id (Mesh::id), so they are found again after the mesh is
// compacted. A vertex locked as strongly before (the interface of a distributed part, a user's pin)
// is left as it was; one only kept before (the vertices a later round of distributed adaptation
// keeps outside its band, which a split of their constrained edge may still separate) is frozen and
// kept again at the thaw.
#pragma once

#include "common/simplex_mesh.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace evomesh {

template <class Mesh>
class KeptSurfaces {
public:
  using Traits = MeshTraits<Mesh>;

  /// Freezes the vertices of every constrained facet whose tag is in `tags` (sorted or not).
  void freeze(Mesh& mesh, std::vector<int> tags) {
    std::sort(tags.begin(), tags.end());
    mesh.for_each_constrained_facet([&](const auto& vertices, int tag) {
      if (!std::binary_search(tags.begin(), tags.end(), tag)) return;
      for (int v : vertices)
        if (!Traits::is_surface_kept(mesh, v)) {
          (Traits::is_kept(mesh, v) ? kept_ids_ : ids_).push_back(mesh.id(v));
          Traits::set_surface_kept(mesh, v, true);
        }
    });
  }

  /// Thaws what freeze() froze.
  void thaw(Mesh& mesh) {
    if (empty()) return;
    std::sort(ids_.begin(), ids_.end());
    std::sort(kept_ids_.begin(), kept_ids_.end());
    for (int v = 0; v < static_cast<int>(mesh.n_vertex_slots()); ++v) {
      if (!mesh.is_vertex_live(v)) continue;
      const std::int64_t id = mesh.id(v);
      const bool kept = std::binary_search(kept_ids_.begin(), kept_ids_.end(), id);
      if (kept || std::binary_search(ids_.begin(), ids_.end(), id)) Traits::set_surface_kept(mesh, v, false);
      if (kept) Traits::set_kept(mesh, v);
    }
    ids_.clear();
    kept_ids_.clear();
  }

  /// True when nothing is frozen by this object.
  bool empty() const { return ids_.empty() && kept_ids_.empty(); }

private:
  std::vector<std::int64_t> ids_;       // unlocked before
  std::vector<std::int64_t> kept_ids_;  // kept before
};

}  // namespace evomesh
