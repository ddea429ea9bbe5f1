#include "distributed/distributed_adaptation.h"

#include "common/element_quality.h"
#include "common/error.h"
#include "core2d/pipeline.h"
#include "core2d/tri_mesh.h"
#include "core3d/pipeline.h"
#include "core2d/static_adaptation.h"
#include "core3d/static_adaptation.h"
#include "core3d/tet_mesh.h"
#include "distributed/bytes.h"
#include "distributed/communicator.h"
#include "distributed/interface_split.h"
#include "distributed/partition.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <climits>
#include <limits>
#include <cmath>
#include <numeric>
#include <unordered_set>

namespace evomesh::distributed {

namespace {

constexpr int kInterfaceTag = kPartInterfaceTag;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The point field `name` of d, or nullptr; rho is the scalar "rho".
const PointField* point_field(const MeshData& d, const std::string& name) {
  for (const PointField& f : d.point_fields)
    if (f.name == name) return &f;
  return nullptr;
}
PointField* point_field(MeshData& d, const std::string& name) { return const_cast<PointField*>(point_field(static_cast<const MeshData&>(d), name)); }
const PointField* rho_field(const MeshData& d) {
  const PointField* f = point_field(d, "rho");
  return f && f->components == 1 ? f : nullptr;
}

// The measure of element e of d (area or volume).
double element_measure(const MeshData& d, std::size_t e) {
  const std::int32_t* c = &d.elements[e * static_cast<std::size_t>(d.dim + 1)];
  const auto& a = d.points[static_cast<std::size_t>(c[0])];
  const auto& b = d.points[static_cast<std::size_t>(c[1])];
  const auto& p = d.points[static_cast<std::size_t>(c[2])];
  if (d.dim == 2) return 0.5 * std::fabs((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]));
  const auto& q = d.points[static_cast<std::size_t>(c[3])];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]},
               w[3] = {q[0] - a[0], q[1] - a[1], q[2] - a[2]};
  return std::fabs(u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])) / 6.0;
}

// The elements rho asks for in each element of the part: its measure over the measure of the
// regular element of edge rho (the mean of its corners'), at least 1; 1 everywhere without rho.
std::vector<std::int32_t> element_weights(const MeshData& d) {
  const std::size_t corners = static_cast<std::size_t>(d.dim + 1);
  const std::size_t n = d.n_elements();
  std::vector<std::int32_t> weights(n, 1);
  const PointField* rho = rho_field(d);
  if (!rho) return weights;
  for (std::size_t e = 0; e < n; ++e) {
    const std::int32_t* c = &d.elements[e * corners];
    double r = 0.0;
    for (std::size_t k = 0; k < corners; ++k) r += rho->values[static_cast<std::size_t>(c[k])];
    r /= static_cast<double>(corners);
    const double measure = element_measure(d, e);
    const double ideal = d.dim == 2 ? std::sqrt(3.0) / 4.0 * r * r : r * r * r / (6.0 * std::sqrt(2.0));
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
    const std::size_t g = popts.regions.size();
    popts.regions.resize(g + n);
    r.get_array(&popts.regions[g], n);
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

// Facet `skip` of element e of d (its corners but corner skip), in the element's order; its key.
FacetKey<std::int32_t> element_facet(const MeshData& d, std::size_t e, int skip, std::int32_t* out) {
  int n = 0;
  for (int k = 0; k <= d.dim; ++k)
    if (k != skip) out[n++] = d.elements[e * static_cast<std::size_t>(d.dim + 1) + static_cast<std::size_t>(k)];
  return facet_key(out, d.dim);
}


// Completes the facets of `data` (elements of `source`, its points mapped by `local`, -1 where
// absent): the facets of `source` that are facets of data's elements, with their tags; then every
// facet of one element only that is none of them (the border to another part, or to the part's
// elements outside a region), tagged kInterfaceTag.
void append_facets(MeshData& data, const MeshData& source, const std::vector<std::int32_t>& local) {
  const int dim = data.dim;
  const std::size_t n_elements = data.n_elements();
  // The elements' facets, and how many of the elements hold each.
  std::unordered_map<FacetKey<std::int32_t>, int, FacetKeyHash> uses;
  uses.reserve(static_cast<std::size_t>(dim + 1) * n_elements);
  std::int32_t facet[3];
  for (std::size_t t = 0; t < n_elements; ++t)
    for (int k = 0; k <= dim; ++k) ++uses[element_facet(data, t, k, facet)];
  // The source's facets that are facets of the elements; then the border facets that are none.
  std::unordered_set<FacetKey<std::int32_t>, FacetKeyHash> present;
  for (std::size_t f = 0; f < source.n_facets(); ++f) {
    bool inside = true;
    for (int k = 0; k < dim; ++k) {
      facet[k] = local[static_cast<std::size_t>(source.facets[f * static_cast<std::size_t>(dim) + static_cast<std::size_t>(k)])];
      inside = inside && facet[k] >= 0;
    }
    if (!inside || !uses.count(facet_key(facet, dim))) continue;
    data.facets.insert(data.facets.end(), facet, facet + dim);
    data.facet_tags.push_back(f < source.facet_tags.size() ? source.facet_tags[f] : 0);
    present.insert(facet_key(facet, dim));
  }
  for (std::size_t t = 0; t < n_elements; ++t)
    for (int k = 0; k <= dim; ++k) {
      // A border facet: of the domain's boundary (always a facet: parts come from to_data), or to
      // another part, or to the part's elements outside the region. Written outward (3D wants it).
      const FacetKey<std::int32_t> key = element_facet(data, t, k, facet);
      if (uses[key] != 1 || !present.insert(key).second) continue;
      if (dim == 3) {
        const std::int32_t* c = &data.elements[4 * t];
        const int fv[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};  // (core3d/tet_mesh.h: outward)
        for (int i = 0; i < 3; ++i) facet[i] = c[fv[k][i]];
      }
      data.facets.insert(data.facets.end(), facet, facet + dim);
      data.facet_tags.push_back(kInterfaceTag);
    }
}

double mean_rho(const MeshData& d, const PointField* rho, std::size_t e) {
  const std::size_t corners = static_cast<std::size_t>(d.dim + 1);
  double r = 0.0;
  for (std::size_t k = 0; k < corners; ++k) r += rho->values[static_cast<std::size_t>(d.elements[e * corners + k])];
  return r / static_cast<double>(corners);
}

// An element the pipeline would still change (core2d/enrichment.h's, core3d/enrichment.h's and
// core3d/sliver_removal.h's bounds): a triangle with an angle below its shape bound or a
// circumradius above size_factor rho / sqrt(3); a tetrahedron with a dihedral angle below the
// sliver removal's bound or above the enrichment's size test (core3d::tetrahedron_size_ratio; rho
// the mean of its corners'; a serial run leaves tetrahedra of radius-edge ratio above 2 once sliver
// removal is done, so that is no criterion). Without rho, the shape test alone.
bool unfinished_element(const MeshData& d, const PointField* rho, std::size_t e, const core2d::EnrichmentOptions& o) {
  const std::int32_t* c = &d.elements[3 * e];
  const Point3 &a = d.points[static_cast<std::size_t>(c[0])], &b = d.points[static_cast<std::size_t>(c[1])], &p = d.points[static_cast<std::size_t>(c[2])];
  const double ab = std::hypot(b[0] - a[0], b[1] - a[1]), bp = std::hypot(p[0] - b[0], p[1] - b[1]), pa = std::hypot(a[0] - p[0], a[1] - p[1]);
  const double area2 = std::fabs((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]));
  if (!(area2 > 0.0)) return true;
  const double radius = ab * bp * pa / (2.0 * area2);
  // The shape bound: R / shortest > 1 / (2 sin(min_angle)).
  if (radius / std::min({ab, bp, pa}) > (1.0 + 1e-9) / (2.0 * std::sin(o.min_angle_deg * M_PI / 180.0))) return true;
  return rho && radius > (1.0 + 1e-9) * o.size_factor * mean_rho(d, rho, e) / std::sqrt(3.0);
}

bool unfinished_element(const MeshData& d, const PointField* rho, std::size_t e, const core3d::EnrichmentOptions& o) {
  const std::int32_t* c = &d.elements[4 * e];
  const TetrahedronQuality q = tetrahedron_quality(d.points[static_cast<std::size_t>(c[0])], d.points[static_cast<std::size_t>(c[1])],
                                                   d.points[static_cast<std::size_t>(c[2])], d.points[static_cast<std::size_t>(c[3])]);
  if (!(std::fabs(q.signed_volume) > 0.0)) return true;
  if (q.min_dihedral_deg < o.sliver.min_dihedral_deg * (1.0 - 1e-9)) return true;
  return rho && core3d::tetrahedron_size_ratio(q, mean_rho(d, rho, e), o) > 1.0 + 1e-9;
}

// How a part's mesh of each dimension is locked and read back.
void lock(core2d::TriMesh& mesh, int v, bool frozen) {
  if (frozen) mesh.set_frozen(mesh.vertex_handle(v), true);
  else mesh.set_kept(mesh.vertex_handle(v), true);
}
void lock(core3d::TetMesh& mesh, int v, bool frozen) {
  if (frozen) mesh.set_frozen(v, true);
  else mesh.set_kept(v, true);
}
// The stable ids of the vertices of a compacted mesh, in to_data's order.
std::vector<std::int64_t> vertex_ids(const core2d::TriMesh& mesh) {
  std::vector<std::int64_t> ids;
  for (core2d::VertexHandle v : mesh.vertices()) ids.push_back(mesh.id(v));
  return ids;
}
std::vector<std::int64_t> vertex_ids(const core3d::TetMesh& mesh) {
  std::vector<std::int64_t> ids;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
    if (!mesh.is_vertex_deleted(v)) ids.push_back(mesh.id(v));
  return ids;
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
  const std::vector<int> regions(part.data.element_tags.begin(), part.data.element_tags.end());
  grow_to_manifold(part.data.dim, elements, neighbours, in, part.data.dim == 3 ? regions : std::vector<int>());
  return in;
}

// Global ids for vertices that several ranks created at the same positions (split_interface_edges'
// midpoints): every rank's positions gathered, sorted and numbered from next_id, so the copies of a
// vertex get one id. Returns this rank's ids; *total the number given out. Collective.
std::vector<std::int64_t> number_by_position(const std::vector<Point3>& mine, std::int64_t next_id, const Communicator& comm, std::int64_t* total) {
  std::vector<char> bytes;
  ByteWriter(bytes).put_array(mine.data(), mine.size());
  std::vector<Point3> all;
  for (const std::vector<char>& b : comm.all_gather(bytes)) {
    const std::size_t at = all.size();
    all.resize(at + b.size() / sizeof(Point3));
    ByteReader(b).get_array(all.data() + at, all.size() - at);
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  *total = static_cast<std::int64_t>(all.size());
  std::vector<std::int64_t> ids;
  for (const Point3& p : mine) ids.push_back(next_id + (std::lower_bound(all.begin(), all.end(), p) - all.begin()));
  return ids;
}

// The interface faces of the region (facets of its elements shared with another part), by the
// region mesh's vertex indices; 3D splits their long edges before the part adapts
// (interface_split.h), 2D leaves them.
std::vector<int> split_interface(core2d::TriMesh&, const std::vector<std::array<int, 3>>&) { return {}; }
std::vector<int> split_interface(core3d::TetMesh& mesh, const std::vector<std::array<int, 3>>& faces) { return split_interface_edges(mesh, faces); }
Point3 point_of(const core2d::TriMesh& mesh, int v) { return mesh.position(v); }
Point3 point_of(const core3d::TetMesh& mesh, int v) { return mesh.point(v); }

// The region of a part adapted: its elements as a mesh of their own, whose border (the interface
// to the other parts, and the facets to the part's elements outside the region) is tagged and
// frozen; the pipeline run with the part's rho kept. Returns the adapted region with, per vertex,
// its global id (-1: a new vertex) in global_ids and whether it was on the frozen border in
// `frozen` (kOnInterface, kOnRegionBorder or 0).
template <class Mesh>
Part adapt_region(const Part& part, const std::vector<char>& in_region, bool band_only, const PipelineOptions<Mesh>& options,
                  const FirstRound<Mesh>* run_first, std::int64_t next_id, const Communicator& comm, std::int64_t* numbered,
                  std::vector<char>* frozen, DistributedRound* round) {
  const MeshData& whole = part.data;
  const int dim = whole.dim;
  const std::size_t corners = static_cast<std::size_t>(dim + 1);
  MeshData data;
  data.dim = dim;
  data.source = "a part";
  data.tag_names = whole.tag_names;
  std::vector<std::int32_t> local(whole.n_points(), -1);
  std::vector<std::int64_t> local_gid;
  std::vector<char> outside_use(whole.n_points(), 0), shared(whole.n_points(), 0), in_band(whole.n_points(), band_only ? 0 : 1);
  for (std::size_t e = 0; e < whole.n_elements(); ++e)
    for (std::size_t k = 0; k < corners; ++k) {
      const std::int32_t v = whole.elements[corners * e + k];
      if (!in_region[e]) outside_use[static_cast<std::size_t>(v)] = 1;
      if (part.masks[e] & (kSharedCorner << k)) shared[static_cast<std::size_t>(v)] = 1;
      if (band_only && e < part.band.size() && (part.band[e] & (1u << k))) in_band[static_cast<std::size_t>(v)] = 1;
    }
  std::vector<std::size_t> elements;
  for (std::size_t e = 0; e < whole.n_elements(); ++e) {
    if (!in_region[e]) continue;
    elements.push_back(e);
    for (std::size_t k = 0; k < corners; ++k) {
      const std::int32_t v = whole.elements[corners * e + k];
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
    PointField g{f.name, f.components, {}, f.rule};
    const std::size_t nc = static_cast<std::size_t>(f.components);
    g.values.resize(data.points.size() * nc);
    for (std::size_t v = 0; v < whole.n_points(); ++v)
      if (local[v] >= 0)
        for (std::size_t c = 0; c < nc; ++c) g.values[static_cast<std::size_t>(local[v]) * nc + c] = f.values[v * nc + c];
    data.point_fields.push_back(std::move(g));
  }
  for (const CellField& f : whole.cell_fields) {
    CellField g{f.name, f.components, {}, f.rule};
    const std::size_t nc = static_cast<std::size_t>(f.components);
    for (std::size_t e : elements)
      for (std::size_t c = 0; c < nc; ++c) g.values.push_back(f.values[e * nc + c]);
    data.cell_fields.push_back(std::move(g));
  }
  append_facets(data, whole, local);
  std::vector<std::string> warnings;
  Mesh mesh = Mesh::from_data(data, warnings);
  // A fresh mesh: vertex i is point i, with id i. Frozen: the border (the interface, the facets to
  // the part's elements outside the region); kept, after the first round, every vertex the last
  // round did not freeze (it was adapted then: a collapse now would only trade it again).
  // The interface faces' long edges split the same way on both sides (before any lock), the new
  // vertices numbered by position (collective, below) and frozen with the interface.
  // Only in the first round, where every element is in a region: later, a face's two sides may not
  // both be in their part's region.
  std::vector<std::array<int, 3>> cut;
  if (dim == 3 && !band_only)
    for (std::size_t e = 0; e < whole.n_elements(); ++e)
      for (int k = 0; k <= dim && in_region[e]; ++k) {
        if (!(part.masks[e] & (kInterfaceFacet << k))) continue;
        std::array<int, 3> f{};
        int n = 0;
        for (int i = 0; i <= dim; ++i)
          if (i != k) f[static_cast<std::size_t>(n++)] = local[static_cast<std::size_t>(whole.elements[corners * e + static_cast<std::size_t>(i)])];
        cut.push_back(f);
      }
  const std::vector<int> made = split_interface(mesh, cut);
  std::vector<char> border(data.points.size(), 0);
  for (std::size_t v = 0; v < whole.n_points(); ++v) {
    if (local[v] < 0) continue;
    char& b = border[static_cast<std::size_t>(local[v])];
    b = shared[v] ? kOnInterface : outside_use[v] ? kOnRegionBorder : 0;
    if (b || !in_band[v]) lock(mesh, local[v], b != 0);
  }
  std::vector<Point3> made_points;
  for (int m : made) made_points.push_back(point_of(mesh, m));
  const std::vector<std::int64_t> made_ids = number_by_position(made_points, next_id, comm, numbered);
  for (std::size_t j = 0; j < made.size(); ++j) {
    const std::size_t id = static_cast<std::size_t>(mesh.id(made[j]));
    if (border.size() <= id) border.resize(id + 1, 0);
    if (local_gid.size() <= id) local_gid.resize(id + 1, -1);
    border[id] = kOnInterface;
    local_gid[id] = made_ids[j];
    lock(mesh, made[j], true);
  }
  if (run_first) {
    std::vector<char> on_interface(border.size());
    for (std::size_t v = 0; v < border.size(); ++v) on_interface[v] = border[v] == kOnInterface;
    (*run_first)(mesh, local_gid, on_interface, round);
  } else {
    PipelineOptions<Mesh> run = options;
    run.keep_rho = true;
    Pipeline<Mesh> pipeline(mesh, run);
    pipeline.run();
    const PipelineRecord totals = pipeline.totals();
    round->collapses += totals.collapses;
    round->swaps += totals.swaps;
    round->insertions += totals.insertions;
    round->boundary_splits += totals.boundary_splits;
    for (const PipelineRecord& r : pipeline.records())
      if (r.exhausted) round->exhausted = true;
  }

  Part out;
  out.data = mesh.to_data();
  MeshData& d = out.data;
  const std::size_t nd = static_cast<std::size_t>(dim);
  std::size_t kept = 0;
  for (std::size_t f = 0; f < d.n_facets(); ++f) {
    if (d.facet_tags[f] == kInterfaceTag) continue;
    std::copy(d.facets.begin() + static_cast<std::ptrdiff_t>(f * nd), d.facets.begin() + static_cast<std::ptrdiff_t>((f + 1) * nd),
              d.facets.begin() + static_cast<std::ptrdiff_t>(kept * nd));
    d.facet_tags[kept] = d.facet_tags[f];
    ++kept;
  }
  d.facets.resize(nd * kept);
  d.facet_tags.resize(kept);
  d.facet_lines.clear();
  frozen->clear();
  for (std::int64_t id : vertex_ids(mesh)) {
    const bool old = id < static_cast<std::int64_t>(local_gid.size());
    out.global_ids.push_back(old ? local_gid[static_cast<std::size_t>(id)] : -1);
    frozen->push_back(old ? border[static_cast<std::size_t>(id)] : 0);
  }
  EVOMESH_ASSERT(out.global_ids.size() == d.n_points());
  return out;
}

// The part again: the adapted region and the elements outside it, merged by global id (which checks
// that the region's frozen border did not move). The band: the elements that touch a vertex frozen
// in this round, with bit k for its corner k on the interface (a vertex the next round may remove)
// and kRevisit when it touches a region's border (the next round may refine it, but the vertex was
// adapted already and stays).
template <class Enrichment>
Part reassemble(const Part& part, const std::vector<char>& in_region, const Part& region, const std::vector<char>& frozen,
                const Enrichment* enrichment, std::int64_t* unfinished) {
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
  // And an element below the shape bound anywhere (3D: a sliver the sliver removal left, which a
  // serial run does not leave): its corners are marked as if frozen, so that the next round adapts
  // around it with its vertices free to move (a sliver beside the frozen interface, one ring off
  // it, was left by the first round and its vertices kept by the next: 5.9 degrees on 4 ranks).
  const PointField* rho = rho_field(merged.data);
  *unfinished = 0;
  if (!enrichment) return merged;
  const std::uint8_t all_corners = static_cast<std::uint8_t>((1u << corners) - 1u);
  for (std::size_t e = 0; e < merged.n_elements(); ++e) {
    if (merged.band[e]) {
      if (unfinished_element(merged.data, rho, e, *enrichment)) ++*unfinished;
    } else if (unfinished_element(merged.data, nullptr, e, *enrichment)) {  // the shape test alone
      merged.band[e] |= all_corners;
      ++*unfinished;
    }
  }
  return merged;
}

// The options of the rounds after the first, and what is counted unfinished at a round's end. 2D:
// no collapse may leave an angle below the enrichment's shape bound (at a region's frozen border the
// enrichment could not repair it). 3D: the enrichment refines to size only (its radius-edge bound
// would refine again what the first round's sliver removal accepted: a serial run leaves such
// tetrahedra too), the sliver removal repairs shape, and "too large" has a slack: the serial
// refinement leaves tetrahedra above its size bound after its sliver removal (the sphere in its box
// at rho 0.12: 976 of 34,046, 10 above 1.3 times), and refined again round after round they added
// 13% (38,567 tetrahedra on 2 ranks: every round's insertions made slivers whose removal left
// others); with the slack the later rounds refine what the first left coarse beside the frozen
// interface and little else (README, distributed adaptation, has the counts). Only where the rounds
// refine without coarsening: where they coarsen too (adapt, the dynamic cycle) the collapses take
// back what a round refined twice, and the slack would leave the mesh coarse (the sphere moved 3
// cycles on 4 ranks: 0.918 of the serial count with it, 0.984 without).
constexpr double kLaterRoundSizeSlack = 1.25;
void later_round_options(PipelineOptions<core2d::TriMesh>& o) {
  o.coarsening.collapse.min_angle_deg = std::max(o.coarsening.collapse.min_angle_deg, o.enrichment.min_angle_deg);
}
void later_round_options(PipelineOptions<core3d::TetMesh>& o) {
  o.enrichment.max_radius_edge = std::numeric_limits<double>::infinity();
  if (std::find(o.stages.begin(), o.stages.end(), PipelineStage::Coarsen) == o.stages.end()) o.enrichment.size_factor *= kLaterRoundSizeSlack;
  o.enrichment.sliver.max_dihedral_deg = 180.0;
  o.swaps.max_dihedral_deg = 180.0;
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

MeshData part_with_border(const Part& part) {
  MeshData data = part.data;
  data.facets.clear();
  data.facet_tags.clear();
  data.facet_lines.clear();
  std::vector<std::int32_t> local(part.data.n_points());
  for (std::size_t v = 0; v < local.size(); ++v) local[v] = static_cast<std::int32_t>(v);
  append_facets(data, part.data, local);
  return data;
}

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
    popts.regions.assign(whole.element_tags.begin(), whole.element_tags.end());
    popts.regions.resize(whole.n_elements(), 0);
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

void refresh_interface(Part& part, const Communicator& comm) {
  const std::size_t n = part.n_elements();
  std::vector<char> bytes;
  const std::vector<std::int64_t> mine = part.global_elements();
  ByteWriter(bytes).put_array(mine.data(), mine.size());
  const int dim = static_cast<int>(comm.max(part.data.dim));
  const std::vector<std::vector<char>> gathered = comm.gather(bytes, 0);
  std::vector<std::vector<char>> replies;
  if (comm.rank() == 0) {
    const std::size_t corners = static_cast<std::size_t>(dim + 1);
    std::vector<std::int64_t> elements;
    std::vector<int> owner;
    std::vector<std::size_t> counts;
    for (std::size_t r = 0; r < gathered.size(); ++r) {
      const std::size_t m = gathered[r].size() / sizeof(std::int64_t) / corners;
      counts.push_back(m);
      const std::size_t at = elements.size();
      elements.resize(at + m * corners);
      ByteReader(gathered[r]).get_array(elements.data() + at, m * corners);
      owner.insert(owner.end(), m, static_cast<int>(r));
    }
    const std::vector<std::uint8_t> masks = interface_masks(dim, elements, facet_neighbours(dim, elements), owner);
    std::size_t at = 0;
    for (std::size_t r = 0; r < gathered.size(); ++r) {
      replies.emplace_back();
      ByteWriter(replies.back()).put_array(masks.data() + at, counts[r]);
      at += counts[r];
    }
  }
  const std::vector<char> reply = comm.scatter(replies, 0);
  part.masks.resize(n);
  ByteReader(reply).get_array(part.masks.data(), n);
}

Part repartition(const Part& part, const DistributedOptions& options, const Communicator& comm, std::int64_t* migrated, double* root_seconds) {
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
    std::vector<std::int32_t> regions(n, 0);
    for (std::size_t e = 0; e < n && e < part.data.element_tags.size(); ++e) regions[e] = part.data.element_tags[e];
    w.put_array(regions.data(), regions.size());
  }
  const int dim = static_cast<int>(comm.max(part.data.dim));
  const std::vector<std::vector<char>> gathered = comm.gather(bytes, 0);
  std::vector<std::vector<char>> replies;
  const auto start = std::chrono::steady_clock::now();
  if (comm.rank() == 0) partition_gathered(gathered, dim, options, comm.size(), &replies);
  if (root_seconds) *root_seconds = seconds_since(start);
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

template <class Mesh>
Part adapt_distributed(Part part, const PipelineOptions<Mesh>& options, const DistributedOptions& distributed, const Communicator& comm,
                       DistributedReport* report, const FirstRound<Mesh>& first) {
  DistributedReport local_report;
  DistributedReport& rep = report ? *report : local_report;
  rep.partitions = comm.size();
  rep.rounds.clear();
  const bool enriches = std::find(options.stages.begin(), options.stages.end(), PipelineStage::Enrich) != options.stages.end();
  PipelineOptions<Mesh> later = options;  // what the later rounds refine is what is left unfinished
  later_round_options(later);
  for (int round_index = 0; round_index < distributed.max_iterations; ++round_index) {
    const auto start = std::chrono::steady_clock::now();
    DistributedRound round;
    const std::int64_t bytes_before = comm.bytes_sent();
    if (round_index > 0) part = repartition(part, distributed, comm, &round.migrated_elements, &round.partition_seconds);
    round.elements_before = comm.all_gather(static_cast<std::int64_t>(part.n_elements()));
    count_vertices(part, comm, &round);
    const std::int64_t next_id = next_global_id(part, comm);
    const auto adapt_start = std::chrono::steady_clock::now();
    const std::vector<char> in_region = region_of(part, round_index == 0, distributed.region_layers);
    Part region;
    std::vector<char> frozen;
    const bool any = std::find(in_region.begin(), in_region.end(), 1) != in_region.end();
    PipelineOptions<Mesh> round_options = options;
    if (round_index > 0) round_options = later;
    const FirstRound<Mesh>* run_first = round_index == 0 && first ? &first : nullptr;
    if (round_index == 0 && first && comm.min_real(any ? 1.0 : 0.0) == 0.0)
      throw RequestError("a part holds no element: the first round's work is collective (use fewer ranks)");
    std::int64_t numbered = 0;  // the interface's new vertices (adapt_region)
    if (any)
      region = adapt_region(part, in_region, round_index > 0, round_options, run_first, next_id, comm, &numbered, &frozen, &round);
    else
      number_by_position({}, next_id, comm, &numbered);
    number_new_vertices(region.global_ids, next_id + numbered, comm);
    std::int64_t unfinished = 0;
    if (any) part = reassemble(part, in_region, region, frozen, enriches ? &later.enrichment : nullptr, &unfinished);
    round.unfinished = comm.sum(unfinished);
    const double adapt_seconds = seconds_since(adapt_start);
    round.collapses = static_cast<std::size_t>(comm.sum(static_cast<std::int64_t>(round.collapses)));
    round.swaps = static_cast<std::size_t>(comm.sum(static_cast<std::int64_t>(round.swaps)));
    round.insertions = static_cast<std::size_t>(comm.sum(static_cast<std::int64_t>(round.insertions)));
    round.boundary_splits = static_cast<std::size_t>(comm.sum(static_cast<std::int64_t>(round.boundary_splits)));
    round.exhausted = comm.max(round.exhausted ? 1 : 0) != 0;
    round.elements_after = comm.all_gather(static_cast<std::int64_t>(part.n_elements()));
    round.adapt_seconds_max = static_cast<double>(comm.max(std::llround(adapt_seconds * 1e6))) * 1e-6;
    round.bytes_sent = comm.sum(comm.bytes_sent() - bytes_before);
    round.seconds = seconds_since(start);
    const bool finished = round.unfinished == 0 && round_index + 1 >= distributed.iterations;
    rep.rounds.push_back(std::move(round));
    if (finished) break;
  }
  rep.partition_elements = comm.all_gather(static_cast<std::int64_t>(part.n_elements()));
  return part;
}

template <class Mesh>
Part adapt_to_error_distributed(Part part, const std::string& error, const StaticAdaptationOptions<Mesh>& options,
                                const DistributedOptions& distributed, const Communicator& comm, DistributedReport* report) {
  const std::string base_name = "evomesh_base_rho";
  if (part.data.n_points() > 0) {
    const PointField* rho = point_field(part.data, "rho");
    if (!rho) throw RequestError("distributed adaptation needs rho on the mesh");
    if (point_field(part.data, base_name)) throw RequestError("the mesh has a field named " + base_name + ", which distributed adaptation uses");
    PointField base = *rho;
    base.name = base_name;
    part.data.point_fields.push_back(std::move(base));
  }
  PipelineOptions<Mesh> pass;
  pass.stages = {PipelineStage::Coarsen, PipelineStage::Swap, PipelineStage::Enrich};
  pass.coarsening = options.coarsening;
  pass.swaps = options.swaps;
  pass.enrichment = options.enrichment;
  DistributedReport all;
  all.partitions = comm.size();
  for (int k = 0; k < options.passes; ++k) {
    // The estimate: the dual-measure sums over this rank's elements, reduced.
    MeshData& d = part.data;
    const std::size_t corners = static_cast<std::size_t>(d.dim + 1);
    PointField* e = point_field(d, error);
    PointField* base = point_field(d, base_name);
    PointField* rho = point_field(d, "rho");
    if (d.n_points() > 0 && (!e || e->components != 1)) throw RequestError("no scalar vertex field '" + error + "' for the error estimator");
    std::vector<double> sums(3, 0.0);
    for (std::size_t t = 0; t < d.n_elements(); ++t) {
      const double share = element_measure(d, t) / static_cast<double>(corners);
      for (std::size_t c = 0; c < corners; ++c) {
        const double x = e->values[static_cast<std::size_t>(d.elements[t * corners + c])];
        sums[0] += share;
        sums[1] += share * x;
        sums[2] += share * x * x;
      }
    }
    sums = comm.sum(sums);
    ErrorStatistics stats;
    if (sums[0] > 0) {
      stats.mean = sums[1] / sums[0];
      stats.sigma = std::sqrt(std::max(0.0, sums[2] / sums[0] - stats.mean * stats.mean));
    }
    for (std::size_t v = 0; v < d.n_points(); ++v) rho->values[v] = adapted_density(base->values[v], e->values[v], stats, options.parameters);
    DistributedReport r;
    if (k > 0) refresh_interface(part, comm);  // (adapt_distributed leaves no interface masks)
    part = adapt_distributed<Mesh>(std::move(part), pass, distributed, comm, &r);
    all.rounds.insert(all.rounds.end(), r.rounds.begin(), r.rounds.end());
    all.partition_elements = r.partition_elements;
  }
  auto& fields = part.data.point_fields;
  fields.erase(std::remove_if(fields.begin(), fields.end(), [&](const PointField& f) { return f.name == base_name; }), fields.end());
  if (report) *report = std::move(all);
  return part;
}

template Part adapt_distributed<core2d::TriMesh>(Part, const PipelineOptions<core2d::TriMesh>&, const DistributedOptions&, const Communicator&,
                                                DistributedReport*, const FirstRound<core2d::TriMesh>&);
template Part adapt_distributed<core3d::TetMesh>(Part, const PipelineOptions<core3d::TetMesh>&, const DistributedOptions&, const Communicator&,
                                                DistributedReport*, const FirstRound<core3d::TetMesh>&);
template Part adapt_to_error_distributed<core2d::TriMesh>(Part, const std::string&, const StaticAdaptationOptions<core2d::TriMesh>&,
                                                         const DistributedOptions&, const Communicator&, DistributedReport*);
template Part adapt_to_error_distributed<core3d::TetMesh>(Part, const std::string&, const StaticAdaptationOptions<core3d::TetMesh>&,
                                                         const DistributedOptions&, const Communicator&, DistributedReport*);

}  // namespace evomesh::distributed
