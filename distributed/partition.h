// Partitioning a simplicial mesh among ranks: the dual graph (elements adjacent through a facet), a
// k-way partition of it by METIS with element and adjacency weights, a repair that makes every part
// a manifold (the serial cores refuse two fans of one part touching at a vertex), and the interface
// each part then has. Serial code: rank 0 runs it on the gathered element list
// (distributed/distributed_adaptation.h); the tests run it without MPI.
//
// Elements are given by global vertex ids, (dim+1) per element; facet k of an element is the facet
// opposite its corner k.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace evomesh::distributed {

/// For each element and each of its facets, the element across it, or -1 (the domain boundary, or a
/// facet shared by more than two elements, which no valid mesh has).
std::vector<std::int64_t> facet_neighbours(int dim, const std::vector<std::int64_t>& elements);

struct PartitionOptions {
  int parts = 1;
  std::vector<std::int32_t> element_weights;  // one per element (>= 1), or empty: all 1
  std::vector<std::uint8_t> band;             // one per element, or empty: an element of the frozen
                                              // band (it touches the last round's interface)
  std::int32_t band_weight = 50;              // the adjacency weight between two band elements (1
                                              // elsewhere): METIS cuts elsewhere, so the old
                                              // interface moves into a part's interior
  std::int32_t seed = 1;                      // METIS's seed: a given input gives a given partition
  std::vector<int> regions;                   // one per element (its region), or empty: in 3D the
                                              // mesh is cut between regions (core3d/tet_mesh.h), so
                                              // each region's side of a part must be manifold
};

/// The neighbours with the facets between elements of two regions cut (-1), as a tetrahedral mesh
/// is (its interfaces are twin boundary faces). `regions` empty: the neighbours as they are.
std::vector<std::int64_t> cut_at_regions(int dim, std::vector<std::int64_t> neighbours, const std::vector<int>& regions);

/// The part of each element: METIS's k-way partition of the dual graph (minimal edge cut, element
/// weights balanced within 3%), then repair_manifold_parts. One part: all 0.
std::vector<int> partition_elements(int dim, const std::vector<std::int64_t>& elements, const std::vector<std::int64_t>& neighbours,
                                    const PartitionOptions& options);

/// Makes every part manifold at every vertex (and, in 3D, at every edge): where the elements of one
/// part around a vertex fall into several groups that do not share a facet through it, the groups
/// other than the largest go to the part across their facets. Repeated until nothing changes (at
/// most `max_passes` passes). Returns the number of elements moved. In 3D with `regions`, as a
/// tetrahedral mesh wants it (core3d/check.h, TetMesh::from_data): a vertex's star connected
/// across regions, an edge's within each region (its side of an interface is a surface of its own).
std::size_t repair_manifold_parts(int dim, const std::vector<std::int64_t>& elements, const std::vector<std::int64_t>& neighbours,
                                  std::vector<int>& part, int max_passes = 50, const std::vector<int>& regions = {});

/// Makes a selection of elements (in[e] != 0) manifold by growing it: where the selected elements
/// around a vertex (in 3D, an edge; with `regions` as above) fall into several groups, the whole
/// star joins. Monotone, so it ends. Returns the number of elements added.
std::size_t grow_to_manifold(int dim, const std::vector<std::int64_t>& elements, const std::vector<std::int64_t>& neighbours,
                             std::vector<char>& in, const std::vector<int>& regions = {});

/// Per element, what the partition makes of it: bit k (k <= dim) when its corner k belongs to an
/// element of another part too (a shared vertex: frozen while the parts adapt), bit 4 + k when its
/// facet k is shared with an element of another part (an interface facet).
std::vector<std::uint8_t> interface_masks(int dim, const std::vector<std::int64_t>& elements, const std::vector<std::int64_t>& neighbours,
                                          const std::vector<int>& part);
constexpr std::uint8_t kSharedCorner = 1, kInterfaceFacet = 16;


/// Sorts n <= 4 values in place (a facet's ids: insertion sort).
template <class T>
void sort_small(T* v, int n) {
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0 && v[j - 1] > v[j]; --j) {
      const T t = v[j];
      v[j] = v[j - 1];
      v[j - 1] = t;
    }
}

/// A facet's vertices sorted (the third -1 in 2D), and its hash: the key of facet tables.
template <class T>
using FacetKey = std::array<T, 3>;
template <class T>
FacetKey<T> facet_key(const T* ids, int n) {
  FacetKey<T> k{-1, -1, -1};
  for (int i = 0; i < n; ++i) k[static_cast<std::size_t>(i)] = ids[i];
  sort_small(k.data(), n);
  return k;
}
struct FacetKeyHash {
  template <class T>
  std::size_t operator()(const FacetKey<T>& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (T x : k) h = (h ^ static_cast<std::uint64_t>(static_cast<std::int64_t>(x))) * 1099511628211ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

}  // namespace evomesh::distributed

