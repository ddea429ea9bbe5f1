#include "distributed/partition.h"

#include "common/error.h"

#include <metis.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <string>

namespace evomesh::distributed {

namespace {

using Facet = std::array<std::int64_t, 3>;  // sorted global ids; the third -1 in 2D

Facet facet_of(int dim, const std::int64_t* corners, int k) {
  Facet f{-1, -1, -1};
  int n = 0;
  for (int c = 0; c <= dim; ++c)
    if (c != k) f[static_cast<std::size_t>(n++)] = corners[c];
  sort_small(f.data(), n);
  return f;
}

// The dense index of each global id of the elements (sorted order), and how many there are.
std::vector<std::int32_t> dense_vertices(const std::vector<std::int64_t>& elements, std::size_t* n_vertices) {
  std::vector<std::int32_t> dense(elements.size());
  *n_vertices = 0;
  if (elements.empty()) return dense;
  const auto [low, high] = std::minmax_element(elements.begin(), elements.end());
  const std::uint64_t span = static_cast<std::uint64_t>(*high - *low) + 1;
  if (span <= 4 * static_cast<std::uint64_t>(elements.size()) + 1024) {
    // Ids are dense enough (global ids are handed out in order): a table over their range, numbered
    // in increasing id, as the sort below numbers them, in linear time.
    std::vector<std::int32_t> index(static_cast<std::size_t>(span), -1);
    for (std::int64_t id : elements) index[static_cast<std::size_t>(id - *low)] = 0;
    std::int32_t n = 0;
    for (std::int32_t& i : index)
      if (i == 0) i = n++;
    *n_vertices = static_cast<std::size_t>(n);
    for (std::size_t i = 0; i < elements.size(); ++i) dense[i] = index[static_cast<std::size_t>(elements[i] - *low)];
    return dense;
  }
  std::vector<std::int64_t> ids(elements);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  *n_vertices = ids.size();
  for (std::size_t i = 0; i < elements.size(); ++i)
    dense[i] = static_cast<std::int32_t>(std::lower_bound(ids.begin(), ids.end(), elements[i]) - ids.begin());
  return dense;
}

struct UnionFind {
  std::vector<int> parent;
  void reset(std::size_t n) {
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int a) {
    while (parent[static_cast<std::size_t>(a)] != a) a = parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
    return a;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
};

std::vector<std::pair<int, int>>& best_scratch() {
  static thread_local std::vector<std::pair<int, int>> scratch;
  return scratch;
}

// One star (the elements around a vertex or an edge, given by `star`, sorted): the groups of one
// part that do not share a facet through the centre go to the part across their facets, all but the
// largest. `in_centre(e, k)` says whether facet k of element e contains the centre.
template <class InCentre>
std::size_t repair_star(int dim, const std::vector<std::int64_t>& neighbours, const std::vector<std::int64_t>& star, std::vector<int>& part,
                        UnionFind& uf, const InCentre& in_centre, bool apply = true) {
  const std::size_t n = star.size();
  uf.reset(n);
  const auto local = [&](std::int64_t e) {
    const auto it = std::lower_bound(star.begin(), star.end(), e);
    return it != star.end() && *it == e ? static_cast<int>(it - star.begin()) : -1;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t e = star[i];
    for (int k = 0; k <= dim; ++k) {
      if (!in_centre(e, k)) continue;
      const std::int64_t f = neighbours[static_cast<std::size_t>(e * (dim + 1) + k)];
      if (f < 0 || part[static_cast<std::size_t>(f)] != part[static_cast<std::size_t>(e)]) continue;
      const int j = local(f);
      if (j >= 0) uf.unite(static_cast<int>(i), j);
    }
  }
  // Group sizes by root; for each part, its largest group (ties: the smallest root, the smallest element).
  std::vector<int> size(n, 0);
  for (std::size_t i = 0; i < n; ++i) ++size[static_cast<std::size_t>(uf.find(static_cast<int>(i)))];
  std::vector<std::pair<int, int>>& best = best_scratch();  // (part, its largest group's root)
  best.clear();
  for (std::size_t r = 0; r < n; ++r) {
    if (size[r] == 0) continue;
    const int p = part[static_cast<std::size_t>(star[r])];
    auto it = std::find_if(best.begin(), best.end(), [&](const std::pair<int, int>& b) { return b.first == p; });
    if (it == best.end()) best.push_back({p, static_cast<int>(r)});
    else if (size[r] > size[static_cast<std::size_t>(it->second)]) it->second = static_cast<int>(r);
  }
  const std::size_t groups = static_cast<std::size_t>(std::count_if(size.begin(), size.end(), [](int s) { return s > 0; }));
  if (groups == best.size()) return 0;  // one group per part: nothing to move
  if (!apply) return 1;                 // (the question only: is the star not manifold?)
  std::size_t moved = 0;
  for (std::size_t r = 0; r < n; ++r) {
    if (size[r] == 0) continue;
    const int p = part[static_cast<std::size_t>(star[r])];
    const bool largest = std::find(best.begin(), best.end(), std::pair<int, int>{p, static_cast<int>(r)}) != best.end();
    if (largest) continue;
    // The part across the group's facets through the centre.
    int target = -1;
    for (std::size_t i = 0; i < n && target < 0; ++i) {
      if (uf.find(static_cast<int>(i)) != static_cast<int>(r)) continue;
      const std::int64_t e = star[i];
      for (int k = 0; k <= dim && target < 0; ++k) {
        if (!in_centre(e, k)) continue;
        const std::int64_t f = neighbours[static_cast<std::size_t>(e * (dim + 1) + k)];
        if (f >= 0 && part[static_cast<std::size_t>(f)] != p) target = part[static_cast<std::size_t>(f)];
      }
    }
    if (target < 0) continue;  // (a group bounded by the domain alone: the domain itself is pinched)
    for (std::size_t i = 0; i < n; ++i)
      if (uf.find(static_cast<int>(i)) == static_cast<int>(r)) {
        part[static_cast<std::size_t>(star[i])] = target;
        ++moved;
      }
    size[r] = 0;
  }
  return moved;
}

}  // namespace

std::vector<std::int64_t> facet_neighbours(int dim, const std::vector<std::int64_t>& elements) {
  const std::size_t corners = static_cast<std::size_t>(dim + 1);
  const std::size_t n = elements.size() / corners;
  struct Use {
    Facet facet;
    std::int64_t slot;  // element * corners + k
  };
  std::vector<Use> uses;
  uses.reserve(n * corners);
  for (std::size_t e = 0; e < n; ++e)
    for (int k = 0; k <= dim; ++k) uses.push_back({facet_of(dim, &elements[e * corners], k), static_cast<std::int64_t>(e * corners + static_cast<std::size_t>(k))});
  std::sort(uses.begin(), uses.end(), [](const Use& a, const Use& b) { return a.facet != b.facet ? a.facet < b.facet : a.slot < b.slot; });
  std::vector<std::int64_t> neighbours(n * corners, -1);
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i + 1;
    while (j < uses.size() && uses[j].facet == uses[i].facet) ++j;
    if (j - i == 2) {
      neighbours[static_cast<std::size_t>(uses[i].slot)] = uses[i + 1].slot / static_cast<std::int64_t>(corners);
      neighbours[static_cast<std::size_t>(uses[i + 1].slot)] = uses[i].slot / static_cast<std::int64_t>(corners);
    }
    i = j;
  }
  return neighbours;
}

std::vector<int> partition_elements(int dim, const std::vector<std::int64_t>& elements, const std::vector<std::int64_t>& neighbours,
                                    const PartitionOptions& options) {
  const std::size_t corners = static_cast<std::size_t>(dim + 1);
  const std::size_t n = elements.size() / corners;
  EVOMESH_ASSERT(options.parts >= 1);
  std::vector<int> part(n, 0);
  if (options.parts == 1 || n == 0) return part;
  EVOMESH_ASSERT(options.element_weights.empty() || options.element_weights.size() == n);
  EVOMESH_ASSERT(options.band.empty() || options.band.size() == n);
  std::vector<idx_t> xadj(n + 1, 0), adjncy, adjwgt, vwgt(n, 1);
  adjncy.reserve(n * corners);
  adjwgt.reserve(n * corners);
  for (std::size_t e = 0; e < n; ++e) {
    for (std::size_t k = 0; k < corners; ++k) {
      const std::int64_t f = neighbours[e * corners + k];
      if (f < 0) continue;
      adjncy.push_back(static_cast<idx_t>(f));
      const bool banded = !options.band.empty() && options.band[e] && options.band[static_cast<std::size_t>(f)];
      adjwgt.push_back(banded ? options.band_weight : 1);
    }
    xadj[e + 1] = static_cast<idx_t>(adjncy.size());
    if (!options.element_weights.empty()) vwgt[e] = std::max<idx_t>(1, options.element_weights[e]);
  }
  idx_t nvtxs = static_cast<idx_t>(n), ncon = 1, nparts = options.parts, objval = 0;
  idx_t metis_options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(metis_options);
  metis_options[METIS_OPTION_SEED] = options.seed;
  metis_options[METIS_OPTION_NUMBERING] = 0;
  std::vector<idx_t> result(n, 0);
  if (static_cast<std::size_t>(options.parts) >= n) {
    // Fewer elements than parts: one each, the rest empty (METIS refuses this case).
    for (std::size_t e = 0; e < n; ++e) part[e] = static_cast<int>(e);
    return part;
  }
  const int status = METIS_PartGraphKway(&nvtxs, &ncon, xadj.data(), adjncy.empty() ? nullptr : adjncy.data(), vwgt.data(), nullptr,
                                         adjwgt.empty() ? nullptr : adjwgt.data(), &nparts, nullptr, nullptr, metis_options, &objval, result.data());
  if (status != METIS_OK) throw InternalError("METIS_PartGraphKway failed (status " + std::to_string(status) + ") on " + std::to_string(n) + " elements");
  for (std::size_t e = 0; e < n; ++e) part[e] = static_cast<int>(result[e]);
  repair_manifold_parts(dim, elements, neighbours, part, 50, options.regions);
  return part;
}

namespace {

// The stars of a mesh's vertices (and, in 3D, edges): for_each(f) calls f(star, is_edge, in_centre)
// for each, star the sorted elements around it, in_centre(e, k) whether facet k of element e
// contains its centre.
class Stars {
public:
  Stars(int dim, const std::vector<std::int64_t>& elements) : corners_(static_cast<std::size_t>(dim + 1)) {
    const std::size_t n = elements.size() / corners_;
    dense_ = dense_vertices(elements, &n_vertices_);
    first_.assign(n_vertices_ + 1, 0);
    stars_.resize(elements.size());
    for (std::int32_t v : dense_) ++first_[static_cast<std::size_t>(v) + 1];
    std::partial_sum(first_.begin(), first_.end(), first_.begin());
    std::vector<std::int64_t> fill(first_.begin(), first_.end() - 1);
    for (std::size_t e = 0; e < n; ++e)
      for (std::size_t k = 0; k < corners_; ++k) stars_[static_cast<std::size_t>(fill[static_cast<std::size_t>(dense_[e * corners_ + k])]++)] = static_cast<std::int64_t>(e);
    if (dim == 3) {
      edge_uses_.reserve(n * 6);
      for (std::size_t e = 0; e < n; ++e)
        for (std::size_t a = 0; a < 4; ++a)
          for (std::size_t b = a + 1; b < 4; ++b) {
            const std::uint64_t x = static_cast<std::uint32_t>(dense_[e * 4 + a]), y = static_cast<std::uint32_t>(dense_[e * 4 + b]);
            edge_uses_.push_back({std::min(x, y) << 32 | std::max(x, y), static_cast<std::int64_t>(e)});
          }
      std::sort(edge_uses_.begin(), edge_uses_.end());
    }
  }

  template <class F>
  std::size_t for_each(const F& f) {
    std::size_t sum = 0;
    for (std::size_t v = 0; v < n_vertices_; ++v) {
      star_.assign(stars_.begin() + first_[v], stars_.begin() + first_[v + 1]);
      sum += f(star_, false, [&](std::int64_t e, int k) { return corner(e, k) != static_cast<std::int32_t>(v); });
    }
    for (std::size_t i = 0; i < edge_uses_.size();) {
      std::size_t j = i;
      star_.clear();
      while (j < edge_uses_.size() && edge_uses_[j].first == edge_uses_[i].first) star_.push_back(edge_uses_[j++].second);
      const std::int32_t a = static_cast<std::int32_t>(edge_uses_[i].first >> 32), b = static_cast<std::int32_t>(edge_uses_[i].first & 0xffffffffu);
      sum += f(star_, true, [&](std::int64_t e, int k) {
        const std::int32_t c = corner(e, k);
        return c != a && c != b;
      });
      i = j;
    }
    return sum;
  }

private:
  std::int32_t corner(std::int64_t e, int k) const { return dense_[static_cast<std::size_t>(e) * corners_ + static_cast<std::size_t>(k)]; }
  std::size_t corners_;
  std::size_t n_vertices_ = 0;
  std::vector<std::int32_t> dense_;
  std::vector<std::int64_t> first_, stars_, star_;
  std::vector<std::pair<std::uint64_t, std::int64_t>> edge_uses_;
};

}  // namespace

std::size_t repair_manifold_parts(int dim, const std::vector<std::int64_t>& elements, const std::vector<std::int64_t>& neighbours,
                                  std::vector<int>& part, int max_passes, const std::vector<int>& regions) {
  Stars stars(dim, elements);
  const std::vector<std::int64_t> cut = cut_at_regions(dim, neighbours, regions);
  UnionFind uf;
  std::size_t total = 0;
  for (int pass = 0; pass < max_passes; ++pass) {
    const std::size_t moved = stars.for_each([&](const std::vector<std::int64_t>& star, bool is_edge, const auto& in_centre) {
      return repair_star(dim, is_edge ? cut : neighbours, star, part, uf, in_centre);
    });
    total += moved;
    if (moved == 0) return total;
  }
  // The passes can trade a group back and forth between two parts. Then each star that is still
  // not manifold goes whole to the smallest part number it holds: every move lowers a number, so
  // this ends, and it ends with every star manifold.
  for (;;) {
    const std::size_t moved = stars.for_each([&](const std::vector<std::int64_t>& star, bool is_edge, const auto& in_centre) {
      if (repair_star(dim, is_edge ? cut : neighbours, star, part, uf, in_centre, false) == 0) return std::size_t{0};
      int lowest = part[static_cast<std::size_t>(star.front())];
      for (std::int64_t e : star) lowest = std::min(lowest, part[static_cast<std::size_t>(e)]);
      std::size_t n = 0;
      for (std::int64_t e : star)
        if (part[static_cast<std::size_t>(e)] != lowest) {
          part[static_cast<std::size_t>(e)] = lowest;
          ++n;
        }
      return n;
    });
    total += moved;
    if (moved == 0) return total;
  }
}

std::vector<std::int64_t> cut_at_regions(int dim, std::vector<std::int64_t> neighbours, const std::vector<int>& regions) {
  if (regions.empty()) return neighbours;
  const std::size_t corners = static_cast<std::size_t>(dim + 1);
  for (std::size_t s = 0; s < neighbours.size(); ++s) {
    const std::int64_t f = neighbours[s];
    if (f >= 0 && regions[static_cast<std::size_t>(f)] != regions[s / corners]) neighbours[s] = -1;
  }
  return neighbours;
}

std::size_t grow_to_manifold(int dim, const std::vector<std::int64_t>& elements, const std::vector<std::int64_t>& neighbours,
                             std::vector<char>& in, const std::vector<int>& regions) {
  Stars stars(dim, elements);
  const std::vector<std::int64_t> cut = cut_at_regions(dim, neighbours, regions);
  UnionFind uf;
  // The groups of selected elements in a star; when more than one, the star joins.
  const auto close = [&](const std::vector<std::int64_t>& star, bool is_edge, const auto& in_centre) {
    const std::vector<std::int64_t>& nb = is_edge ? cut : neighbours;
    uf.reset(star.size());
    std::size_t selected = 0;
    for (std::size_t i = 0; i < star.size(); ++i) {
      const std::int64_t e = star[i];
      if (!in[static_cast<std::size_t>(e)]) continue;
      ++selected;
      for (int k = 0; k <= dim; ++k) {
        if (!in_centre(e, k)) continue;
        const std::int64_t f = nb[static_cast<std::size_t>(e * (dim + 1) + k)];
        if (f < 0 || !in[static_cast<std::size_t>(f)]) continue;
        const auto it = std::lower_bound(star.begin(), star.end(), f);
        if (it != star.end() && *it == f) uf.unite(static_cast<int>(i), static_cast<int>(it - star.begin()));
      }
    }
    if (selected == 0 || selected == star.size()) return std::size_t{0};
    int root = -1;
    bool several = false;
    for (std::size_t i = 0; i < star.size() && !several; ++i) {
      if (!in[static_cast<std::size_t>(star[i])]) continue;
      const int r = uf.find(static_cast<int>(i));
      if (root < 0) root = r;
      else if (r != root) several = true;
    }
    if (!several) return std::size_t{0};
    std::size_t added = 0;
    for (std::int64_t e : star)
      if (!in[static_cast<std::size_t>(e)]) {
        in[static_cast<std::size_t>(e)] = 1;
        ++added;
      }
    return added;
  };
  std::size_t total = 0;
  for (;;) {
    const std::size_t added = stars.for_each(close);
    total += added;
    if (added == 0) return total;
  }
}

std::vector<std::uint8_t> interface_masks(int dim, const std::vector<std::int64_t>& elements, const std::vector<std::int64_t>& neighbours,
                                          const std::vector<int>& part) {
  const std::size_t corners = static_cast<std::size_t>(dim + 1);
  const std::size_t n = elements.size() / corners;
  std::size_t n_vertices = 0;
  const std::vector<std::int32_t> dense = dense_vertices(elements, &n_vertices);
  std::vector<int> first_part(n_vertices, -1);
  std::vector<std::uint8_t> shared(n_vertices, 0);
  for (std::size_t e = 0; e < n; ++e)
    for (std::size_t k = 0; k < corners; ++k) {
      const std::size_t v = static_cast<std::size_t>(dense[e * corners + k]);
      if (first_part[v] < 0) first_part[v] = part[e];
      else if (first_part[v] != part[e]) shared[v] = 1;
    }
  std::vector<std::uint8_t> masks(n, 0);
  for (std::size_t e = 0; e < n; ++e)
    for (std::size_t k = 0; k < corners; ++k) {
      if (shared[static_cast<std::size_t>(dense[e * corners + k])]) masks[e] |= static_cast<std::uint8_t>(kSharedCorner << k);
      const std::int64_t f = neighbours[e * corners + k];
      if (f >= 0 && part[static_cast<std::size_t>(f)] != part[e]) masks[e] |= static_cast<std::uint8_t>(kInterfaceFacet << k);
    }
  return masks;
}

}  // namespace evomesh::distributed
