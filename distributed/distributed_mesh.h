// The distributed mesh: each rank holds a Part, a mesh of its own elements as the neutral element
// list (io/mesh_data.h) with the global id of every vertex, and migration, which moves elements to
// other ranks with their vertices, regions, boundary and interface facets (with their tags), vertex
// fields (rho among them) and element fields.
//
// Global ids: a vertex keeps its id through every migration and every adaptation of the part that
// holds it; a rank gives the vertices it creates ids above every id in use (distributed_adaptation.h
// numbers them by the ranks' order, so a run is the same for a given number of ranks). Two ranks
// holding one vertex hold it bit for bit: unpacking checks it.
//
// Migration (the ParMmg way, without a home-made transport): each element goes to its destination in
// one MPI_Alltoallv; a vertex travels with every element that needs it and is merged by its id; a
// facet travels with every element that has it; a rank's elements arrive in the order of the source
// ranks, then of the source's elements.
#pragma once

#include "io/mesh_data.h"

#include <cstdint>
#include <vector>

namespace evomesh::distributed {

class Communicator;

struct Part {
  MeshData data;                          // the local mesh (0-based local indices)
  std::vector<std::int64_t> global_ids;   // one per point of data
  std::vector<std::uint8_t> masks;        // one per element: partition.h's interface_masks, for the
                                          // partition it was sent by (0 when not partitioned)
  std::vector<std::uint8_t> band;         // one per element: bit k when its corner k was frozen in the
                                          // last round of adaptation (the element is to be adapted
                                          // again, and that vertex may go)
  std::size_t n_elements() const { return data.n_elements(); }
  /// The elements by global vertex ids, (dim+1) per element.
  std::vector<std::int64_t> global_elements() const;
};

/// The bytes of the elements of `part` listed in `elements` (with their masks replaced by
/// `masks[i]` for elements[i] when masks is not empty): the vertices they use, the facets they have,
/// the fields. Serial; migrate() sends them.
std::vector<char> pack_elements(const Part& part, const std::vector<std::int64_t>& elements, const std::vector<std::uint8_t>& masks = {});
/// The part made of the packed buffers, in order: vertices merged by global id (InternalError when
/// one id arrives with two positions), facets merged, elements appended. `dim` and `tag_names` for
/// a part that receives nothing.
Part unpack_parts(int dim, const std::vector<std::vector<char>>& buffers, const std::map<int, std::string>& tag_names);

/// Sends each element of `part` to rank destination[e], with new_masks[e] (or no mask when empty);
/// returns this rank's new part. Collective.
Part migrate(const Part& part, const std::vector<int>& destination, const std::vector<std::uint8_t>& new_masks, const Communicator& comm);

/// Every rank's elements at the root (the others get an empty part). Collective.
Part gather(const Part& part, const Communicator& comm, int root = 0);

}  // namespace evomesh::distributed
