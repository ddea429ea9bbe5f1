// Distributed static adaptation in the manner of ParMmg: every rank runs the serial pipeline
// (common/pipeline.h: refine, coarsen, swap) on its part with the interface to the other parts
// frozen (never split, collapsed, swapped or moved: TriMesh::is_frozen), then the mesh is
// repartitioned by METIS with the frozen band made expensive to cut, so that the old interface lands
// inside a part, and migrated; `iterations` rounds (2 or 3), so that every element has been adaptable.
// The first round adapts every element; a later one only the region around what the round before
// froze (region_layers vertex rings), its border frozen in turn: the pipeline is not idempotent
// (coarsening and enrichment of a mesh at rho still trade a few percent of its vertices), and a
// region's border is where the quality bound cannot be enforced (a split there is refused), so the
// rest of the mesh, already adapted, is left alone.
// The result is one conforming mesh: a vertex on an interface is the same on both sides bit for bit
// (it never moved; migration checks it).
//
// rho must be on the mesh when it is distributed (the point field "rho", computed on the whole
// mesh), so that a part's rho does not depend on where its interface runs; the pipeline runs with
// keep_rho. The Hausdorff bound of the coarsening (resolve_coarsening_options) must be resolved on
// the whole mesh too. Collective: every rank calls it with the same options.
#pragma once

#include "common/pipeline.h"
#include "common/static_adaptation.h"
#include "distributed/distributed_mesh.h"

#include <climits>
#include <cstdint>
#include <functional>
#include <vector>

namespace evomesh::distributed {

class Communicator;

struct DistributedOptions {
  int iterations = 2;          // rounds of adapt, repartition, migrate (ParMmg: 2 or 3) at least...
  int max_iterations = 6;      // ... and more, up to this, while elements the enrichment would still
                               // refine remain (DistributedRound::unfinished)
  std::int32_t band_weight = 50;  // partition.h's band weight
  int region_layers = 3;       // rounds after the first adapt the elements within this many vertex
                               // rings of the last round's frozen vertices, the rest kept as it is
};

/// What a round did, summed over the ranks.
struct DistributedRound {
  std::vector<std::int64_t> elements_before;  // per rank, at the start of the round
  std::vector<std::int64_t> elements_after;   // per rank, after its adaptation
  std::int64_t interface_vertex_copies = 0;   // the ranks' vertices on an interface (a vertex held
                                              // by k ranks counted k times), at the round's start
  std::int64_t vertex_copies = 0;             // all the ranks' vertices, counted the same way
  bool exhausted = false;                     // a part's enrichment reached its work bound
  std::int64_t unfinished = 0;                // elements the enrichment would still refine at the
                                              // round's end (too large or below the shape bound)
  std::int64_t migrated_elements = 0;         // elements that changed rank at the round's start
  double seconds = 0.0, adapt_seconds_max = 0.0;  // the round; the slowest rank's adaptation
  double partition_seconds = 0.0;             // the root's METIS and repair (0 in the first round:
                                              // distribute() partitions)
  std::int64_t bytes_sent = 0;                // the round's communication, all ranks' sends summed
  std::size_t collapses = 0, swaps = 0, insertions = 0, boundary_splits = 0;
};

struct DistributedReport {
  int partitions = 1;
  std::vector<std::int64_t> partition_elements;  // each rank's elements at the end
  std::vector<DistributedRound> rounds;
};

/// Distributes the root's mesh (`whole`, read at the root only) by METIS, each element weighted by
/// the elements rho asks for there; the other ranks pass an empty MeshData. Collective.
Part distribute(const MeshData& whole, const DistributedOptions& options, const Communicator& comm);

/// The tag a part's mesh gives the facets where it meets another part while it adapts (never a
/// user's: they are dropped after).
constexpr int kPartInterfaceTag = INT_MAX - 17;

/// A first round's own work on a part's mesh instead of the pipeline (the distributed cycle's move
/// and adaptation, distributed_cycle.h): the mesh is the part's, its interface facets tagged
/// kPartInterfaceTag and their vertices frozen; the vertex of stable id i has global id
/// global_ids[i] and is on the interface when on_interface[i]. It may add to the round's counts.
template <class Mesh>
using FirstRound = std::function<void(Mesh& mesh, const std::vector<std::int64_t>& global_ids, const std::vector<char>& on_interface,
                                      DistributedRound* round)>;

/// The rounds of adaptation (see above) on the distributed mesh; returns this rank's final part.
/// `options.stages` is the pipeline of each part (for example refine_pipeline's). part.masks must
/// describe the current interface (distribute, repartition and refresh_interface give them); the
/// result's are cleared, so a part adapted again goes through refresh_interface first. With
/// `first`, the first round runs it instead of the pipeline (every part must hold an element: it is
/// collective). Collective.
template <class Mesh>
Part adapt_distributed(Part part, const PipelineOptions<Mesh>& options, const DistributedOptions& distributed, const Communicator& comm,
                       DistributedReport* report, const FirstRound<Mesh>& first = {});

/// Static adaptation (paper section 4) across the ranks, the serial driver's passes: per pass, E
/// from the parts' point field `error`, its dual-measure mean and sigma reduced over the ranks (each
/// element gives a (dim+1)th of its measure to each of its corners, so the sums do not depend on the
/// partition), rho from eqs (1)-(4) on the base rho (the parts' rho when called, carried through
/// the passes as the point field "evomesh_base_rho" and removed at the end), then the rounds of
/// adapt_distributed with coarsening, swaps and enrichment (`options.coarsening` resolved on the
/// whole mesh, as for adapt_distributed). Collective; the rounds of every pass in `report`.
template <class Mesh>
Part adapt_to_error_distributed(Part part, const std::string& error, const StaticAdaptationOptions<Mesh>& options,
                                const DistributedOptions& distributed, const Communicator& comm, DistributedReport* report);

/// Sets part.masks from the ranks' current parts (partition.h's interface_masks, each rank's
/// elements one part): which corners and facets lie on the interface. Collective.
void refresh_interface(Part& part, const Communicator& comm);

/// The part's mesh as a mesh of its own: its elements and facets, and its border to the other parts
/// as facets tagged kPartInterfaceTag (the cut a movement's exchange names; 3D: written outward).
MeshData part_with_border(const Part& part);

/// Repartitions the distributed mesh by METIS (the band of elements at the interface of `part.masks`
/// weighted), and migrates it; the new masks are the new partition's. Collective.
Part repartition(const Part& part, const DistributedOptions& options, const Communicator& comm, std::int64_t* migrated = nullptr,
                 double* root_seconds = nullptr);

}  // namespace evomesh::distributed
