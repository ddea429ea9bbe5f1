#include "distributed/distributed_mesh.h"

#include "common/error.h"
#include "distributed/bytes.h"
#include "distributed/communicator.h"
#include "distributed/partition.h"

#include <algorithm>
#include <array>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace evomesh::distributed {

namespace {

using Key = FacetKey<std::int64_t>;  // a facet's sorted global ids
using KeyHash = FacetKeyHash;
Key sorted_key(const std::int64_t* ids, int n) { return facet_key(ids, n); }

constexpr std::uint32_t kMagic = 0x45564d31;  // "EVM1"

}  // namespace

std::vector<std::int64_t> Part::global_elements() const {
  std::vector<std::int64_t> out(data.elements.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = global_ids[static_cast<std::size_t>(data.elements[i])];
  return out;
}

std::vector<char> pack_elements(const Part& part, const std::vector<std::int64_t>& elements, const std::vector<std::uint8_t>& masks) {
  const MeshData& d = part.data;
  const int corners = d.dim + 1;
  std::vector<char> bytes;
  ByteWriter w(bytes);
  w.put(kMagic);
  w.put<std::int32_t>(d.dim);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(d.point_fields.size()));
  for (const PointField& f : d.point_fields) {
    w.put_string(f.name);
    w.put<std::int32_t>(f.components);
    w.put<std::int32_t>(f.rule);
  }
  w.put<std::uint32_t>(static_cast<std::uint32_t>(d.cell_fields.size()));
  for (const CellField& f : d.cell_fields) {
    w.put_string(f.name);
    w.put<std::int32_t>(f.components);
    w.put<std::int32_t>(f.rule);
  }
  // The vertices the elements use, in order of first use.
  std::vector<std::int32_t> points;
  {
    std::vector<char> used(d.n_points(), 0);
    for (std::int64_t e : elements)
      for (int k = 0; k < corners; ++k) {
        const std::int32_t v = d.elements[static_cast<std::size_t>(e * corners + k)];
        if (!used[static_cast<std::size_t>(v)]) {
          used[static_cast<std::size_t>(v)] = 1;
          points.push_back(v);
        }
      }
  }
  w.put<std::uint64_t>(points.size());
  for (std::int32_t v : points) {
    w.put(part.global_ids[static_cast<std::size_t>(v)]);
    w.put(d.points[static_cast<std::size_t>(v)]);
    for (const PointField& f : d.point_fields)
      w.put_array(&f.values[static_cast<std::size_t>(v) * static_cast<std::size_t>(f.components)], static_cast<std::size_t>(f.components));
  }
  w.put<std::uint64_t>(elements.size());
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const std::size_t e = static_cast<std::size_t>(elements[i]);
    for (int k = 0; k < corners; ++k) w.put(part.global_ids[static_cast<std::size_t>(d.elements[e * static_cast<std::size_t>(corners) + static_cast<std::size_t>(k)])]);
    w.put<std::int32_t>(e < d.element_tags.size() ? d.element_tags[e] : 0);
    w.put<std::uint8_t>(masks.empty() ? (e < part.masks.size() ? part.masks[e] : 0) : masks[i]);
    w.put<std::uint8_t>(e < part.band.size() ? part.band[e] : 0);
    for (const CellField& f : d.cell_fields)
      w.put_array(&f.values[e * static_cast<std::size_t>(f.components)], static_cast<std::size_t>(f.components));
  }
  // The facets of those elements.
  std::unordered_map<Key, std::size_t, KeyHash> facet_index;
  facet_index.reserve(d.n_facets());
  std::vector<std::int64_t> ids(static_cast<std::size_t>(d.dim));
  for (std::size_t f = 0; f < d.n_facets(); ++f) {
    for (int k = 0; k < d.dim; ++k) ids[static_cast<std::size_t>(k)] = part.global_ids[static_cast<std::size_t>(d.facets[f * static_cast<std::size_t>(d.dim) + static_cast<std::size_t>(k)])];
    facet_index.emplace(sorted_key(ids.data(), d.dim), f);
  }
  std::vector<std::size_t> facets;
  if (!facet_index.empty()) {
    std::vector<char> sent(d.n_facets(), 0);
    for (std::int64_t e : elements)
      for (int skip = 0; skip < corners; ++skip) {
        int n = 0;
        for (int k = 0; k < corners; ++k)
          if (k != skip) ids[static_cast<std::size_t>(n++)] = part.global_ids[static_cast<std::size_t>(d.elements[static_cast<std::size_t>(e * corners + k)])];
        const auto it = facet_index.find(sorted_key(ids.data(), d.dim));
        if (it == facet_index.end() || sent[it->second]) continue;
        sent[it->second] = 1;
        facets.push_back(it->second);
      }
  }
  w.put<std::uint64_t>(facets.size());
  for (std::size_t f : facets) {
    for (int k = 0; k < d.dim; ++k) w.put(part.global_ids[static_cast<std::size_t>(d.facets[f * static_cast<std::size_t>(d.dim) + static_cast<std::size_t>(k)])]);
    w.put<std::int32_t>(f < d.facet_tags.size() ? d.facet_tags[f] : 0);
  }
  return bytes;
}

Part unpack_parts(int dim, const std::vector<std::vector<char>>& buffers, const std::map<int, std::string>& tag_names) {
  Part out;
  MeshData& d = out.data;
  d.dim = dim;
  d.tag_names = tag_names;
  const int corners = dim + 1;
  bool layout_set = false;
  std::unordered_map<std::int64_t, std::int32_t> local;
  std::unordered_set<Key, KeyHash> facet_seen;
  std::vector<std::int64_t> ids(static_cast<std::size_t>(corners));
  for (const std::vector<char>& buffer : buffers) {
    if (buffer.empty()) continue;
    ByteReader r(buffer);
    EVOMESH_ASSERT_MSG(r.get<std::uint32_t>() == kMagic, "a message between ranks that is not a packed part");
    EVOMESH_ASSERT_MSG(r.get<std::int32_t>() == dim, "parts of two dimensions");
    std::vector<PointField> point_layout(r.get<std::uint32_t>());
    for (PointField& f : point_layout) {
      f.name = r.get_string();
      f.components = r.get<std::int32_t>();
      f.rule = r.get<std::int32_t>();
    }
    std::vector<CellField> cell_layout(r.get<std::uint32_t>());
    for (CellField& f : cell_layout) {
      f.name = r.get_string();
      f.components = r.get<std::int32_t>();
      f.rule = r.get<std::int32_t>();
    }
    const std::uint64_t n_points = r.get<std::uint64_t>();
    if (n_points == 0) continue;
    if (!layout_set) {
      d.point_fields = point_layout;
      d.cell_fields = cell_layout;
      layout_set = true;
    } else {
      bool same = point_layout.size() == d.point_fields.size() && cell_layout.size() == d.cell_fields.size();
      for (std::size_t i = 0; same && i < point_layout.size(); ++i)
        same = point_layout[i].name == d.point_fields[i].name && point_layout[i].components == d.point_fields[i].components &&
               point_layout[i].rule == d.point_fields[i].rule;
      for (std::size_t i = 0; same && i < cell_layout.size(); ++i)
        same = cell_layout[i].name == d.cell_fields[i].name && cell_layout[i].components == d.cell_fields[i].components &&
               cell_layout[i].rule == d.cell_fields[i].rule;
      if (!same) throw InternalError("two ranks' parts carry different fields");
    }
    std::vector<double> values(3);
    for (std::uint64_t i = 0; i < n_points; ++i) {
      const std::int64_t gid = r.get<std::int64_t>();
      const std::array<double, 3> p = r.get<std::array<double, 3>>();
      const auto [it, fresh] = local.emplace(gid, static_cast<std::int32_t>(d.points.size()));
      if (!fresh && d.points[static_cast<std::size_t>(it->second)] != p)
        throw InternalError("vertex " + std::to_string(gid) + " arrives from two ranks at two positions: the interface was not frozen");
      if (fresh) {
        d.points.push_back(p);
        out.global_ids.push_back(gid);
      }
      for (PointField& f : d.point_fields) {
        values.resize(static_cast<std::size_t>(f.components));
        r.get_array(values.data(), values.size());
        if (fresh) f.values.insert(f.values.end(), values.begin(), values.end());
      }
    }
    const std::uint64_t n_elements = r.get<std::uint64_t>();
    for (std::uint64_t i = 0; i < n_elements; ++i) {
      r.get_array(ids.data(), static_cast<std::size_t>(corners));
      for (int k = 0; k < corners; ++k) {
        const auto it = local.find(ids[static_cast<std::size_t>(k)]);
        EVOMESH_ASSERT_MSG(it != local.end(), "an element arrived without its vertex");
        d.elements.push_back(it->second);
      }
      d.element_tags.push_back(r.get<std::int32_t>());
      out.masks.push_back(r.get<std::uint8_t>());
      out.band.push_back(r.get<std::uint8_t>());
      for (CellField& f : d.cell_fields) {
        values.resize(static_cast<std::size_t>(f.components));
        r.get_array(values.data(), values.size());
        f.values.insert(f.values.end(), values.begin(), values.end());
      }
    }
    const std::uint64_t n_facets = r.get<std::uint64_t>();
    for (std::uint64_t i = 0; i < n_facets; ++i) {
      r.get_array(ids.data(), static_cast<std::size_t>(dim));
      const std::int32_t tag = r.get<std::int32_t>();
      if (!facet_seen.insert(sorted_key(ids.data(), dim)).second) continue;
      for (int k = 0; k < dim; ++k) d.facets.push_back(local.at(ids[static_cast<std::size_t>(k)]));
      d.facet_tags.push_back(tag);
    }
    EVOMESH_ASSERT_MSG(r.done(), "a message between ranks with trailing bytes");
  }
  return out;
}

Part migrate(const Part& part, const std::vector<int>& destination, const std::vector<std::uint8_t>& new_masks, const Communicator& comm) {
  const std::size_t n = part.n_elements();
  EVOMESH_ASSERT(destination.size() == n);
  std::vector<std::vector<std::int64_t>> lists(static_cast<std::size_t>(comm.size()));
  std::vector<std::vector<std::uint8_t>> masks(static_cast<std::size_t>(comm.size()));
  for (std::size_t e = 0; e < n; ++e) {
    const int to = destination[e];
    EVOMESH_ASSERT(to >= 0 && to < comm.size());
    lists[static_cast<std::size_t>(to)].push_back(static_cast<std::int64_t>(e));
    if (!new_masks.empty()) masks[static_cast<std::size_t>(to)].push_back(new_masks[e]);
  }
  std::vector<std::vector<char>> send(static_cast<std::size_t>(comm.size()));
  for (int r = 0; r < comm.size(); ++r)
    if (!lists[static_cast<std::size_t>(r)].empty())
      send[static_cast<std::size_t>(r)] = pack_elements(part, lists[static_cast<std::size_t>(r)], new_masks.empty() ? std::vector<std::uint8_t>() : masks[static_cast<std::size_t>(r)]);
  const int dim = static_cast<int>(comm.max(part.data.dim));
  return unpack_parts(dim, comm.exchange(send), part.data.tag_names);
}

Part gather(const Part& part, const Communicator& comm, int root) {
  std::vector<std::int64_t> all(part.n_elements());
  for (std::size_t e = 0; e < all.size(); ++e) all[e] = static_cast<std::int64_t>(e);
  const std::vector<char> bytes = all.empty() ? std::vector<char>() : pack_elements(part, all);
  const int dim = static_cast<int>(comm.max(part.data.dim));
  const std::vector<std::vector<char>> received = comm.gather(bytes, root);
  if (comm.rank() != root) {
    Part empty;
    empty.data.dim = dim;
    return empty;
  }
  return unpack_parts(dim, received, part.data.tag_names);
}

}  // namespace evomesh::distributed
