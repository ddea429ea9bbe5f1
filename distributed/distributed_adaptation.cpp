#include "distributed/distributed_adaptation.h"

#include "common/error.h"
#include "core2d/pipeline.h"
#include "core2d/tri_mesh.h"
#include "distributed/bytes.h"
#include "distributed/communicator.h"
#include "distributed/partition.h"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <numeric>
#include <unordered_set>

namespace evomesh::distributed {

namespace {

// The tag a part gives its interface facets while it adapts (never a user's: they are dropped after).
constexpr int kInterfaceTag = INT_MAX - 17;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The elements rho asks for in each element of the part: its measure over the measure of the
// regular element of edge rho (the mean of its corners'), at least 1; 1 everywhere without rho.
std::vector<std::int32_t> element_weights(const MeshData& d) {
  const std::size_t corners = static_cast<std::size_t>(d.dim + 1);
  const std::size_t n = d.n_elements();
  std::vector<std::int32_t> weights(n, 1);
  const PointField* rho = nullptr;
  for (const PointField& f : d.point_fields)
    if (f.name == "rho" && f.components == 1) rho = &f;
  if (!rho) return weights;
  for (std::size_t e = 0; e < n; ++e) {
    const std::int32_t* c = &d.elements[e * corners];
    double r = 0.0;
    for (std::size_t k = 0; k < corners; ++k) r += rho->values[static_cast<std::size_t>(c[k])];
    r /= static_cast<double>(corners);
    const auto& a = d.points[static_cast<std::size_t>(c[0])];
    const auto& b = d.points[static_cast<std::size_t>(c[1])];
    const auto& p = d.points[static_cast<std::size_t>(c[2])];
    double measure = 0.0, ideal = 0.0;
    if (d.dim == 2) {
      measure = 0.5 * std::fabs((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]));
      ideal = std::sqrt(3.0) / 4.0 * r * r;
    } else {
      const auto& q = d.points[static_cast<std::size_t>(c[3])];
      const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]},
                   w[3] = {q[0] - a[0], q[1] - a[1], q[2] - a[2]};
      measure = std::fabs(u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])) / 6.0;
      ideal = r * r * r / (6.0 * std::sqrt(2.0));
    }
    const double estimate = ideal > 0.0 ? measure / ideal : 1.0;
    weights[e] = static_cast<std::int32_t>(std::clamp(std::llround(estimate), 1LL, 1000000LL));
  }
  return weights;
}

// METIS numbers its parts as it likes: part p goes to the rank that holds most of its elements
// (greedy on the overlaps, largest first), so that a repartition moves what it must and no more.
void relabel_to_stay(const std::vector<std::size_t>& counts, std::vector<int>& part) {
  const std::size_t ranks = counts.size();
  std::vector<std::int64_t> overlap(ranks * ranks, 0);  // [rank][part]
  std::size_t at = 0;
  for (std::size_t r = 0; r < ranks; ++r)
    for (std::size_t i = 0; i < counts[r]; ++i) ++overlap[r * ranks + static_cast<std::size_t>(part[at++])];
  std::vector<std::size_t> order(ranks * ranks);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return overlap[a] > overlap[b]; });
  std::vector<int> label(ranks, -1);
  std::vector<char> rank_taken(ranks, 0);
  for (std::size_t k : order) {
    const std::size_t r = k / ranks, p = k % ranks;
    if (label[p] >= 0 || rank_taken[r]) continue;
    label[p] = static_cast<int>(r);
    rank_taken[r] = 1;
  }
  for (int& p : part) p = label[static_cast<std::size_t>(p)];
}

// The root's partition of the gathered elements, scattered back: for each rank's elements, in
// order, the destination and the new mask.
void partition_gathered(const std::vector<std::vector<char>>& gathered, int dim, const DistributedOptions& options, int parts,
                        std::vector<std::vector<char>>* replies) {
  std::vector<std::int64_t> elements;
  PartitionOptions popts;
  popts.parts = parts;
  popts.band_weight = options.band_weight;
  std::vector<std::size_t> counts;
  const std::size_t corners = static_cast<std::size_t>(dim + 1);
  for (const std::vector<char>& bytes : gathered) {
    ByteReader r(bytes);
    const std::uint64_t n = bytes.empty() ? 0 : r.get<std::uint64_t>();
    counts.push_back(n);
    const std::size_t at = elements.size();
    elements.resize(at + n * corners);
    if (n == 0) continue;
    r.get_array(&elements[at], n * corners);
    const std::size_t w = popts.element_weights.size();
    popts.element_weights.resize(w + n);
    r.get_array(&popts.element_weights[w], n);
    const std::size_t b = popts.band.size();
    popts.band.resize(b + n);
    r.get_array(&popts.band[b], n);
  }
  const std::vector<std::int64_t> neighbours = facet_neighbours(dim, elements);
  std::vector<int> part = partition_elements(dim, elements, neighbours, popts);
  relabel_to_stay(counts, part);
  const std::vector<std::uint8_t> masks = interface_masks(dim, elements, neighbours, part);
  replies->assign(gathered.size(), {});
  std::size_t at = 0;
  for (std::size_t r = 0; r < gathered.size(); ++r) {
    ByteWriter w((*replies)[r]);
    for (std::size_t i = 0; i < counts[r]; ++i) w.put<std::int32_t>(part[at + i]);
    w.put_array(&masks[at], counts[r]);
    at += counts[r];
  }
}

// What froze a vertex of a region (adapt_region's `frozen`), and the band bit of an element that
// touched a region's border (Part::band's bits 0-3 are its corners on the interface).
constexpr char kOnRegionBorder = 1, kOnInterface = 2;
constexpr std::uint8_t kRevisit = 0x80;

std::uint64_t edge_key(std::int32_t a, std::int32_t b) {
  const std::uint64_t x = static_cast<std::uint32_t>(a), y = static_cast<std::uint32_t>(b);
  return std::min(x, y) << 32 | std::max(x, y);
}

// A triangle the enrichment would refine (core2d/enrichment.h's bounds): an angle below its shape
// bound, or a circumradius above size_factor rho / sqrt(3) (rho the mean of its corners').
bool unfinished_triangle(const MeshData& d, const PointField* rho, std::size_t e, const core2d::EnrichmentOptions& o) {
  const std::int32_t* c = &d.elements[3 * e];
  const auto& a = d.points[static_cast<std::size_t>(c[0])];
  const auto& b = d.points[static_cast<std::size_t>(c[1])];
  const auto& p = d.points[static_cast<std::size_t>(c[2])];
  const double ab = std::hypot(b[0] - a[0], b[1] - a[1]), bp = std::hypot(p[0] - b[0], p[1] - b[1]), pa = std::hypot(a[0] - p[0], a[1] - p[1]);
  const double area2 = std::fabs((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]));
  if (!(area2 > 0.0)) return true;
  const double radius = ab * bp * pa / (2.0 * area2);
  const double shortest = std::min({ab, bp, pa});
  // The shape bound: R / shortest > 1 / (2 sin(min_angle)).
  if (radius / shortest > (1.0 + 1e-9) / (2.0 * std::sin(o.min_angle_deg * M_PI / 180.0))) return true;
  if (!rho) return false;
  const double r = (rho->values[static_cast<std::size_t>(c[0])] + rho->values[static_cast<std::size_t>(c[1])] + rho->values[static_cast<std::size_t>(c[2])]) / 3.0;
  return radius > (1.0 + 1e-9) * o.size_factor * r / std::sqrt(3.0);
}

const PointField* rho_field(const MeshData& d) {
  for (const PointField& f : d.point_fields)
    if (f.name == "rho" && f.components == 1) return &f;
  return nullptr;
}

// The elements to adapt in this round: every element in the first; later, those within `layers`
// vertex rings of an element of the band (the last round's frozen vertices: the old interface,
// which the repartition moved inside the parts, the old regions' borders, and the elements the
// enrichment would still refine). The selection is made manifold (partition.h's grow_to_manifold),
// since the region becomes a mesh of its own.
std::vector<char> region_of(const Part& part, bool first, int layers) {
  const std::size_t n = part.n_elements();
  const std::size_t corners = static_cast<std::size_t>(part.data.dim + 1);
  std::vector<char> in(n, first ? 1 : 0);
  if (first) return in;
  for (std::size_t e = 0; e < n; ++e) in[e] = e < part.band.size() && part.band[e];
  std::vector<char> marked(part.data.n_points(), 0);
  for (int layer = 0; layer < layers; ++layer) {
    for (std::size_t e = 0; e < n; ++e)
      if (in[e])
        for (std::size_t k = 0; k < corners; ++k) marked[static_cast<std::size_t>(part.data.elements[e * corners + k])] = 1;
    for (std::size_t e = 0; e < n; ++e)
      for (std::size_t k = 0; k < corners && !in[e]; ++k)
        if (marked[static_cast<std::size_t>(part.data.elements[e * corners + k])]) in[e] = 1;
  }
  std::vector<std::int64_t> elements(part.data.elements.begin(), part.data.elements.end());
  const std::vector<std::int64_t> neighbours = facet_neighbours(part.data.dim, elements);
  grow_to_manifold(part.data.dim, elements, neighbours, in);
  return in;
}

// The region of a part adapted (2D): its elements as a mesh of their own, whose border (the
// interface to the other parts, and the edges to the part's elements outside the region) is tagged
// and frozen; the pipeline run with the part's rho kept. Returns the adapted region with, per
// vertex, its global id (-1: a new vertex) in global_ids and whether it was on the frozen border
// in `frozen` (kOnInterface, kOnRegionBorder or 0).
Part adapt_region(const Part& part, const std::vector<char>& in_region, bool band_only, const PipelineOptions<core2d::TriMesh>& options,
                  std::vector<char>* frozen, DistributedRound* round) {
  const MeshData& whole = part.data;
  MeshData data;
  data.dim = 2;
  data.source = "a part";
  data.tag_names = whole.tag_names;
  std::vector<std::int32_t> local(whole.n_points(), -1);
  std::vector<std::int64_t> local_gid;
  std::vector<char> outside_use(whole.n_points(), 0), shared(whole.n_points(), 0), in_band(whole.n_points(), band_only ? 0 : 1);
  for (std::size_t e = 0; e < whole.n_elements(); ++e)
    for (int k = 0; k < 3; ++k) {
      const std::int32_t v = whole.elements[3 * e + static_cast<std::size_t>(k)];
      if (!in_region[e]) outside_use[static_cast<std::size_t>(v)] = 1;
      if (band_only && e < part.band.size() && (part.band[e] & (1u << k))) in_band[static_cast<std::size_t>(v)] = 1;
      if (part.masks[e] & (kSharedCorner << k)) shared[static_cast<std::size_t>(v)] = 1;
    }
  std::vector<std::size_t> elements;
  for (std::size_t e = 0; e < whole.n_elements(); ++e) {
    if (!in_region[e]) continue;
    elements.push_back(e);
    for (int k = 0; k < 3; ++k) {
      const std::int32_t v = whole.elements[3 * e + static_cast<std::size_t>(k)];
      if (local[static_cast<std::size_t>(v)] < 0) {
        local[static_cast<std::size_t>(v)] = static_cast<std::int32_t>(data.points.size());
        data.points.push_back(whole.points[static_cast<std::size_t>(v)]);
        local_gid.push_back(part.global_ids[static_cast<std::size_t>(v)]);
      }
      data.elements.push_back(local[static_cast<std::size_t>(v)]);
    }
    data.element_tags.push_back(e < whole.element_tags.size() ? whole.element_tags[e] : 0);
  }
  for (const PointField& f : whole.point_fields) {
    PointField g{f.name, f.components, {}};
    g.values.resize(data.points.size() * static_cast<std::size_t>(f.components));
    for (std::size_t v = 0; v < whole.n_points(); ++v)
      if (local[v] >= 0)
        for (int c = 0; c < f.components; ++c)
          g.values[static_cast<std::size_t>(local[v]) * static_cast<std::size_t>(f.components) + static_cast<std::size_t>(c)] =
              f.values[v * static_cast<std::size_t>(f.components) + static_cast<std::size_t>(c)];
    data.point_fields.push_back(std::move(g));
  }
  for (const CellField& f : whole.cell_fields) {
    CellField g{f.name, f.components, {}};
    for (std::size_t e : elements)
      for (int c = 0; c < f.components; ++c) g.values.push_back(f.values[e * static_cast<std::size_t>(f.components) + static_cast<std::size_t>(c)]);
    data.cell_fields.push_back(std::move(g));
  }
  // The region's edges, and how many of its triangles use each.
  std::unordered_map<std::uint64_t, int> uses;
  uses.reserve(3 * elements.size());
  for (std::size_t t = 0; t < elements.size(); ++t)
    for (int k = 0; k < 3; ++k) ++uses[edge_key(data.elements[3 * t + static_cast<std::size_t>(k)], data.elements[3 * t + static_cast<std::size_t>((k + 1) % 3)])];
  // The part's facets that are edges of the region; then the region's border edges that are none.
  std::unordered_set<std::uint64_t> present;
  for (std::size_t f = 0; f < whole.n_facets(); ++f) {
    const std::int32_t a = local[static_cast<std::size_t>(whole.facets[2 * f])], b = local[static_cast<std::size_t>(whole.facets[2 * f + 1])];
    if (a < 0 || b < 0 || !uses.count(edge_key(a, b))) continue;
    data.facets.push_back(a);
    data.facets.push_back(b);
    data.facet_tags.push_back(f < whole.facet_tags.size() ? whole.facet_tags[f] : 0);
    present.insert(edge_key(a, b));
  }
  for (std::size_t t = 0; t < elements.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = data.elements[3 * t + static_cast<std::size_t>(k)], b = data.elements[3 * t + static_cast<std::size_t>((k + 1) % 3)];
      if (uses[edge_key(a, b)] != 1 || !present.insert(edge_key(a, b)).second) continue;
      // A border edge: of the domain's boundary (always a facet: parts come from to_data), or to
      // another part, or to the part's elements outside the region.
      data.facets.push_back(a);
      data.facets.push_back(b);
      data.facet_tags.push_back(kInterfaceTag);
    }
  std::vector<std::string> warnings;
  core2d::TriMesh mesh = core2d::TriMesh::from_data(data, warnings);
  // A fresh mesh: vertex i is point i, with id i. Frozen: the border (the interface, the edges to
  // the part's elements outside the region); kept, after the first round, every vertex the last
  // round did not freeze (it was adapted then: a collapse now would only trade it again).
  std::vector<char> border(data.points.size(), 0);
  for (std::size_t v = 0; v < whole.n_points(); ++v) {
    if (local[v] < 0) continue;
    border[static_cast<std::size_t>(local[v])] = shared[v] ? kOnInterface : outside_use[v] ? kOnRegionBorder : 0;
    if (border[static_cast<std::size_t>(local[v])]) mesh.set_frozen(mesh.vertex_handle(local[v]), true);
    else if (!in_band[v]) mesh.set_kept(mesh.vertex_handle(local[v]), true);
  }
  PipelineOptions<core2d::TriMesh> run = options;
  run.keep_rho = true;
  Pipeline<core2d::TriMesh> pipeline(mesh, run);
  pipeline.run();
  const PipelineRecord totals = pipeline.totals();
  round->collapses += totals.collapses;
  round->swaps += totals.swaps;
  round->insertions += totals.insertions;
  round->boundary_splits += totals.boundary_splits;
  for (const PipelineRecord& r : pipeline.records())
    if (r.exhausted) round->exhausted = true;

  Part out;
  out.data = mesh.to_data();
  MeshData& d = out.data;
  std::size_t kept = 0;
  for (std::size_t f = 0; f < d.n_facets(); ++f) {
    if (d.facet_tags[f] == kInterfaceTag) continue;
    d.facets[2 * kept] = d.facets[2 * f];
    d.facets[2 * kept + 1] = d.facets[2 * f + 1];
    d.facet_tags[kept] = d.facet_tags[f];
    ++kept;
  }
  d.facets.resize(2 * kept);
  d.facet_tags.resize(kept);
  d.facet_lines.clear();
  frozen->clear();
  for (core2d::VertexHandle v : mesh.vertices()) {
    const std::int64_t id = mesh.id(v);
    out.global_ids.push_back(id < static_cast<std::int64_t>(local_gid.size()) ? local_gid[static_cast<std::size_t>(id)] : -1);
    frozen->push_back(id < static_cast<std::int64_t>(border.size()) ? border[static_cast<std::size_t>(id)] : 0);
  }
  return out;
}

// The part again: the adapted region and the elements outside it, merged by global id (which checks
// that the region's frozen border did not move). The band: the elements that touch a vertex frozen
// in this round, with bit k for its corner k on the interface (a vertex the next round may remove)
// and kRevisit when it touches a region's border (the next round may refine it, but the vertex was
// adapted already and stays).
Part reassemble(const Part& part, const std::vector<char>& in_region, const Part& region, const std::vector<char>& frozen,
                const core2d::EnrichmentOptions* enrichment, std::int64_t* unfinished) {
  std::vector<std::int64_t> outside;
  for (std::size_t e = 0; e < part.n_elements(); ++e)
    if (!in_region[e]) outside.push_back(static_cast<std::int64_t>(e));
  std::vector<std::int64_t> all(region.n_elements());
  for (std::size_t e = 0; e < all.size(); ++e) all[e] = static_cast<std::int64_t>(e);
  std::vector<std::vector<char>> buffers;
  if (!all.empty()) buffers.push_back(pack_elements(region, all));
  if (!outside.empty()) buffers.push_back(pack_elements(part, outside));
  Part merged = unpack_parts(part.data.dim, buffers, part.data.tag_names);
  std::unordered_set<std::int64_t> frozen_ids, border_ids;
  for (std::size_t v = 0; v < frozen.size(); ++v) {
    if (frozen[v] == kOnInterface) frozen_ids.insert(region.global_ids[v]);
    if (frozen[v] == kOnRegionBorder) border_ids.insert(region.global_ids[v]);
  }
  const std::size_t corners = static_cast<std::size_t>(part.data.dim + 1);
  for (std::int64_t e : outside)
    for (std::size_t k = 0; k < corners; ++k)
      if (part.masks[static_cast<std::size_t>(e)] & (kSharedCorner << k))
        frozen_ids.insert(part.global_ids[static_cast<std::size_t>(part.data.elements[static_cast<std::size_t>(e) * corners + k])]);
  merged.masks.assign(merged.n_elements(), 0);
  merged.band.assign(merged.n_elements(), 0);
  for (std::size_t e = 0; e < merged.n_elements(); ++e)
    for (std::size_t k = 0; k < corners; ++k) {
      const std::int64_t id = merged.global_ids[static_cast<std::size_t>(merged.data.elements[e * corners + k])];
      if (frozen_ids.count(id)) merged.band[e] |= static_cast<std::uint8_t>(1u << k);
      if (border_ids.count(id)) merged.band[e] |= kRevisit;
    }
  // The elements the enrichment would still refine, where a frozen vertex stopped it (elsewhere it
  // stopped by its own rules, as it does in a serial run); none for a pipeline without enrichment.
  const PointField* rho = rho_field(merged.data);
  *unfinished = 0;
  for (std::size_t e = 0; e < merged.n_elements(); ++e)
    if (enrichment && merged.band[e] && unfinished_triangle(merged.data, rho, e, *enrichment)) ++*unfinished;
  return merged;
}

// Gives the new vertices (-1 in ids) global ids above every id in use, numbered by rank. Collective.
void number_new_vertices(std::vector<std::int64_t>& ids, std::int64_t next_id, const Communicator& comm) {
  std::int64_t fresh = 0;
  for (std::int64_t id : ids) fresh += id < 0 ? 1 : 0;
  std::int64_t at = next_id + comm.exclusive_prefix_sum(fresh);
  for (std::int64_t& id : ids)
    if (id < 0) id = at++;
}

std::int64_t next_global_id(const Part& part, const Communicator& comm) {
  std::int64_t high = -1;
  for (std::int64_t id : part.global_ids) high = std::max(high, id);
  return comm.max(high) + 1;
}

// The vertex copies on an interface (a vertex held by k ranks counts k times there) and all copies.
void count_vertices(const Part& part, const Communicator& comm, DistributedRound* round) {
  std::vector<char> shared(part.data.n_points(), 0);
  const std::size_t corners = static_cast<std::size_t>(part.data.dim + 1);
  for (std::size_t e = 0; e < part.n_elements(); ++e)
    for (std::size_t k = 0; k < corners; ++k)
      if (part.masks[e] & (kSharedCorner << k)) shared[static_cast<std::size_t>(part.data.elements[e * corners + k])] = 1;
  std::int64_t n_shared = 0;
  for (char s : shared) n_shared += s;
  round->interface_vertex_copies = comm.sum(n_shared);
  round->vertex_copies = comm.sum(static_cast<std::int64_t>(part.data.n_points()));
}

}  // namespace

Part distribute(const MeshData& whole, const DistributedOptions& options, const Communicator& comm) {
  Part part;
  part.data = whole;
  part.global_ids.resize(whole.n_points());
  for (std::size_t i = 0; i < whole.n_points(); ++i) part.global_ids[i] = static_cast<std::int64_t>(i);
  part.masks.assign(whole.n_elements(), 0);
  std::vector<int> destination(whole.n_elements(), 0);
  std::vector<std::uint8_t> masks;
  if (comm.rank() == 0 && whole.n_elements() > 0) {
    const std::vector<std::int64_t> elements = part.global_elements();
    const std::vector<std::int64_t> neighbours = facet_neighbours(whole.dim, elements);
    PartitionOptions popts;
    popts.parts = comm.size();
    popts.band_weight = options.band_weight;
    popts.element_weights = element_weights(whole);
    destination = partition_elements(whole.dim, elements, neighbours, popts);
    masks = interface_masks(whole.dim, elements, neighbours, destination);
  }
  std::vector<char> names;
  {
    ByteWriter w(names);
    w.put<std::uint64_t>(whole.tag_names.size());
    for (const auto& [tag, name] : whole.tag_names) {
      w.put<std::int32_t>(tag);
      w.put_string(name);
    }
  }
  comm.broadcast(names, 0);
  ByteReader r(names);
  const std::uint64_t n_names = r.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n_names; ++i) {
    const int tag = r.get<std::int32_t>();
    part.data.tag_names[tag] = r.get_string();
  }
  return migrate(part, destination, masks, comm);
}

Part repartition(const Part& part, const DistributedOptions& options, const Communicator& comm, std::int64_t* migrated) {
  const std::size_t n = part.n_elements();
  std::vector<char> bytes;
  {
    ByteWriter w(bytes);
    w.put<std::uint64_t>(n);
    const std::vector<std::int64_t> elements = part.global_elements();
    w.put_array(elements.data(), elements.size());
    const std::vector<std::int32_t> weights = element_weights(part.data);
    w.put_array(weights.data(), weights.size());
    std::vector<std::uint8_t> band(n, 0);
    for (std::size_t e = 0; e < n && e < part.band.size(); ++e) band[e] = part.band[e];
    w.put_array(band.data(), band.size());
  }
  const int dim = static_cast<int>(comm.max(part.data.dim));
  const std::vector<std::vector<char>> gathered = comm.gather(bytes, 0);
  std::vector<std::vector<char>> replies;
  if (comm.rank() == 0) partition_gathered(gathered, dim, options, comm.size(), &replies);
  const std::vector<char> reply = comm.scatter(replies, 0);
  ByteReader r(reply);
  std::vector<int> destination(n);
  std::int64_t moving = 0;
  for (std::size_t e = 0; e < n; ++e) {
    destination[e] = r.get<std::int32_t>();
    moving += destination[e] != comm.rank() ? 1 : 0;
  }
  std::vector<std::uint8_t> masks(n);
  r.get_array(masks.data(), n);
  if (migrated) *migrated = comm.sum(moving);
  return migrate(part, destination, masks, comm);
}

template <>
Part adapt_distributed<core2d::TriMesh>(Part part, const PipelineOptions<core2d::TriMesh>& options, const DistributedOptions& distributed,
                                         const Communicator& comm, DistributedReport* report) {
  DistributedReport local_report;
  DistributedReport& rep = report ? *report : local_report;
  rep.partitions = comm.size();
  rep.rounds.clear();
  const bool enriches = std::find(options.stages.begin(), options.stages.end(), PipelineStage::Enrich) != options.stages.end();
  for (int round_index = 0; round_index < distributed.max_iterations; ++round_index) {
    const auto start = std::chrono::steady_clock::now();
    DistributedRound round;
    if (round_index > 0) part = repartition(part, distributed, comm, &round.migrated_elements);
    round.elements_before = comm.all_gather(static_cast<std::int64_t>(part.n_elements()));
    count_vertices(part, comm, &round);
    const std::int64_t next_id = next_global_id(part, comm);
    const auto adapt_start = std::chrono::steady_clock::now();
    const std::vector<char> in_region = region_of(part, round_index == 0, distributed.region_layers);
    Part region;
    std::vector<char> frozen;
    const bool any = std::find(in_region.begin(), in_region.end(), 1) != in_region.end();
    // After the first round, no collapse may leave an angle below the enrichment's bound: at a
    // region's frozen border the enrichment could not repair it.
    PipelineOptions<core2d::TriMesh> round_options = options;
    if (round_index > 0)
      round_options.coarsening.collapse.min_angle_deg = std::max(round_options.coarsening.collapse.min_angle_deg, options.enrichment.min_angle_deg);
    if (any) region = adapt_region(part, in_region, round_index > 0, round_options, &frozen, &round);
    number_new_vertices(region.global_ids, next_id, comm);
    std::int64_t unfinished = 0;
    if (any) part = reassemble(part, in_region, region, frozen, enriches ? &options.enrichment : nullptr, &unfinished);
    round.unfinished = comm.sum(unfinished);
    const double adapt_seconds = seconds_since(adapt_start);
    round.collapses = static_cast<std::size_t>(comm.sum(static_cast<std::int64_t>(round.collapses)));
    round.swaps = static_cast<std::size_t>(comm.sum(static_cast<std::int64_t>(round.swaps)));
    round.insertions = static_cast<std::size_t>(comm.sum(static_cast<std::int64_t>(round.insertions)));
    round.boundary_splits = static_cast<std::size_t>(comm.sum(static_cast<std::int64_t>(round.boundary_splits)));
    round.exhausted = comm.max(round.exhausted ? 1 : 0) != 0;
    round.elements_after = comm.all_gather(static_cast<std::int64_t>(part.n_elements()));
    round.adapt_seconds_max = static_cast<double>(comm.max(std::llround(adapt_seconds * 1e6))) * 1e-6;
    round.seconds = seconds_since(start);
    const bool finished = round.unfinished == 0 && round_index + 1 >= distributed.iterations;
    rep.rounds.push_back(std::move(round));
    if (finished) break;
  }
  rep.partition_elements = comm.all_gather(static_cast<std::int64_t>(part.n_elements()));
  return part;
}

}  // namespace evomesh::distributed
