#include "core2d/boundary_triangulation.h"

#include "common/error.h"
#include "common/facet_intersection.h"
#include "common/predicates.h"
#include "core2d/check.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/point_location.h"
#include "core2d/spatial_sort.h"
#include "core2d/tri_mesh.h"
#include "core2d/vertex_insert.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace evomesh::core2d {

namespace {

// Names for messages: the file's own ids and lines.
struct Names {
  const MeshData& data;
  std::int64_t point_line(std::size_t i) const { return i < data.point_lines.size() ? data.point_lines[i] : 0; }
  std::int64_t segment_line(std::size_t s) const { return s < data.facet_lines.size() ? data.facet_lines[s] : 0; }
  std::string point(std::size_t i) const {
    const std::int64_t id = i < data.point_file_ids.size() ? data.point_file_ids[i] : static_cast<std::int64_t>(i) + 1;
    const std::int64_t line = point_line(i);
    return "node " + std::to_string(id) + (line > 0 ? " (line " + std::to_string(line) + ")" : "");
  }
  std::string segment(std::size_t s) const {
    const std::int64_t line = segment_line(s);
    return "segment " + std::to_string(s + 1) + " (" + point_id(data.facets[2 * s]) + "-" + point_id(data.facets[2 * s + 1]) +
           (line > 0 ? ", line " + std::to_string(line) : "") + ")";
  }
  std::string point_id(std::int32_t i) const {
    const auto k = static_cast<std::size_t>(i);
    return std::to_string(k < data.point_file_ids.size() ? data.point_file_ids[k] : static_cast<std::int64_t>(i) + 1);
  }
  std::string warning(std::int64_t line, const std::string& text) const {
    return data.source + (line > 0 ? ":" + std::to_string(line) : "") + ": " + text;
  }
};

const char* contact_words(FacetContact c) {
  switch (c) {
    case FacetContact::Crossing: return "cross";
    case FacetContact::Touching: return "touch (a point of one lies on the other)";
    case FacetContact::Overlapping: return "overlap";
    case FacetContact::None: break;
  }
  return "meet";
}

std::uint64_t pair_key(std::int32_t a, std::int32_t b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b)), hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(hi) << 32) | lo;
}

// Step 1 for the segments alone: the list without repeats (a repeat with the same tag warned about,
// with another tag refused), zero-length segments refused, then the exact contact search.
std::vector<std::size_t> checked_segments(const MeshData& data, const Names& names, std::vector<std::string>& warnings) {
  const std::size_t n = data.n_facets();
  std::vector<std::size_t> kept;
  kept.reserve(n);
  std::unordered_map<std::uint64_t, std::size_t> seen;
  seen.reserve(2 * n);
  std::size_t repeats = 0, first_repeat = 0;
  for (std::size_t s = 0; s < n; ++s) {
    const std::int32_t a = data.facets[2 * s], b = data.facets[2 * s + 1];
    if (a == b || data.points[static_cast<std::size_t>(a)] == data.points[static_cast<std::size_t>(b)])
      throw InputError(data.source, names.segment_line(s), names.segment(s) + " has zero length");
    const auto [it, fresh] = seen.emplace(pair_key(a, b), s);
    if (fresh) {
      kept.push_back(s);
      continue;
    }
    const std::size_t other = it->second;
    const int tag = s < data.facet_tags.size() ? data.facet_tags[s] : 0;
    const int other_tag = other < data.facet_tags.size() ? data.facet_tags[other] : 0;
    if (tag != other_tag)
      throw InputError(data.source, names.segment_line(s),
                       names.segment(s) + " repeats " + names.segment(other) + " with another tag (" + std::to_string(tag) + " and " +
                           std::to_string(other_tag) + ")");
    if (repeats++ == 0) first_repeat = s;
  }
  if (repeats > 0)
    warnings.push_back(names.warning(names.segment_line(first_repeat),
                                     std::to_string(repeats) + " segments given twice (first: " + names.segment(first_repeat) + "): kept once"));
  std::vector<std::array<int, 2>> list;
  list.reserve(kept.size());
  for (const std::size_t s : kept) list.push_back({data.facets[2 * s], data.facets[2 * s + 1]});
  const std::vector<FacetPair> bad = improper_segment_pairs(data.points, list, 4);
  if (!bad.empty()) {
    std::string text;
    for (const FacetPair& p : bad)
      text += std::string(text.empty() ? "" : "; ") + names.segment(kept[static_cast<std::size_t>(p.first)]) + " and " +
              names.segment(kept[static_cast<std::size_t>(p.second)]) + " " + contact_words(p.contact);
    throw InputError(data.source, names.segment_line(kept[static_cast<std::size_t>(bad.front().first)]),
                     "the boundary meets itself: " + text + (bad.size() == 4 ? "; ..." : ""));
  }
  return kept;
}

// Step 2: the Delaunay triangulation of every point inside an enclosing triangle; vertex[i] is
// point i's vertex. Two points at the same coordinates are refused.
TriMesh delaunay_of_points(const MeshData& data, const Names& names, std::vector<VertexHandle>& vertex, std::array<VertexHandle, 3>& enclosing) {
  double lo[2] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  double hi[2] = {-lo[0], -lo[1]};
  std::vector<std::array<double, 2>> flat(data.n_points());
  for (std::size_t i = 0; i < data.n_points(); ++i) {
    const Point3& p = data.points[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
      throw InputError(data.source, names.point_line(i), names.point(i) + " has a coordinate that is not finite");
    flat[i] = {p[0], p[1]};
    for (int c = 0; c < 2; ++c) {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
    }
  }
  TriMesh mesh;
  try {
    enclosing = add_enclosing_triangle(mesh, lo, hi);
  } catch (const RequestError& e) {
    throw InputError(data.source, 0, "the boundary's coordinates: " + std::string(e.what()));
  }
  FaceHandle last = *mesh.faces().begin();
  mesh.reserve(flat.size() + 3, 3 * flat.size() + 3, 2 * flat.size() + 1);
  vertex.assign(flat.size(), VertexHandle());
  std::vector<std::size_t> of_vertex(flat.size() + 3, 0);
  CavityInserter inserter(mesh);
  for (const std::size_t i : brio_order(flat)) {
    const Vec3 p(flat[i][0], flat[i][1], 0);
    const Location loc = locate_point(mesh, p, last);
    if (loc.kind == LocationKind::OnVertex)
      throw InputError(data.source, names.point_line(i),
                       names.point(i) + " has the same coordinates as " + names.point(of_vertex[static_cast<std::size_t>(loc.vertex.idx())]) +
                           ": a slit (a crack with duplicated nodes) is not supported; give a crack as an internal curve instead");
    EVOMESH_ASSERT_MSG(loc.kind == LocationKind::InFace || loc.kind == LocationKind::OnEdge, "a point outside the enclosing triangle");
    EVOMESH_ASSERT_MSG(inserter.find_cavity(p, loc.face) == Refusal::None, "Delaunay insertion of a boundary point failed");
    vertex[i] = inserter.insert(p);
    of_vertex[static_cast<std::size_t>(vertex[i].idx())] = i;
    last = inserter.new_faces().front();
  }
  return mesh;
}

// A kept triangle as flat as the checker's floor (core2d/check.h: 2A / l_max^2 below
// kMinNormalizedArea) comes from the input: a point that close to a segment or to the line of two
// others forces it, and no operator could work on it. Refused, naming the three points.
void refuse_flat_triangle(const TriMesh& mesh, FaceHandle f, const std::vector<std::size_t>& point_of, const MeshData& data, const Names& names) {
  std::array<std::size_t, 3> p{};
  std::array<Vec3, 3> x;
  int k = 0;
  for (VertexHandle v : mesh.fv_range(f)) {
    p[static_cast<std::size_t>(k)] = point_of[static_cast<std::size_t>(v.idx())];
    x[static_cast<std::size_t>(k++)] = mesh.point(v);
  }
  const double twice_area = (x[1][0] - x[0][0]) * (x[2][1] - x[0][1]) - (x[1][1] - x[0][1]) * (x[2][0] - x[0][0]);
  const double l2 = std::max({(x[1] - x[0]).sqrnorm(), (x[2] - x[1]).sqrnorm(), (x[0] - x[2]).sqrnorm()});
  if (twice_area >= kMinNormalizedArea * l2) return;
  throw InputError(data.source, names.point_line(p[1]),
                   names.point(p[0]) + ", " + names.point(p[1]) + " and " + names.point(p[2]) +
                       " are so nearly on one line (2A / l^2 = " + std::to_string(twice_area / l2) +
                       ", below 1e-10) that the triangle between them cannot be meshed: a point this close to a segment or to the line of "
                       "two others is a feature below the precision the operators need; move it onto the line or away from it");
}

}  // namespace

MeshData triangulate_segments(const MeshData& boundary, const RegionSeeds& seeds, std::vector<std::string>& warnings,
                              BoundaryTriangulationReport* report) {
  const MeshData& data = boundary;
  const Names names{data};
  if (data.dim != 2) throw InputError(data.source, 0, "not a planar boundary (dimension " + std::to_string(data.dim) + ")");
  if (data.n_facets() == 0) throw InputError(data.source, 0, "the boundary has no segments");
  const std::vector<std::size_t> segments = checked_segments(data, names, warnings);

  std::vector<VertexHandle> vertex;
  std::array<VertexHandle, 3> enclosing;
  TriMesh mesh = delaunay_of_points(data, names, vertex, enclosing);
  for (const std::size_t s : segments) {
    const VertexHandle u = vertex[static_cast<std::size_t>(data.facets[2 * s])], v = vertex[static_cast<std::size_t>(data.facets[2 * s + 1])];
    if (!recover_edge(mesh, u, v))
      throw InputError(data.source, names.segment_line(s), names.segment(s) + " passes through a point of the input that is not its end");
  }
  // The segment of each recovered edge (its index into the facets), -1 for the others.
  std::vector<std::int64_t> segment_of(mesh.n_edges(), -1);
  for (const std::size_t s : segments) {
    const HalfedgeHandle h = mesh.find_halfedge(vertex[static_cast<std::size_t>(data.facets[2 * s])], vertex[static_cast<std::size_t>(data.facets[2 * s + 1])]);
    EVOMESH_ASSERT(h.is_valid());
    segment_of[static_cast<std::size_t>(mesh.edge_handle(h).idx())] = static_cast<std::int64_t>(s);
  }

  // Step 3: components, flooded across the edges that are not segments; component 0 the outside.
  std::vector<int> component(mesh.n_faces(), -1);
  int n_components = 0;
  std::vector<FaceHandle> stack;
  const auto flood = [&](FaceHandle f0) {
    const int c = n_components++;
    component[static_cast<std::size_t>(f0.idx())] = c;
    stack.assign(1, f0);
    while (!stack.empty()) {
      const FaceHandle f = stack.back();
      stack.pop_back();
      for (HalfedgeHandle g : mesh.fh_range(f)) {
        if (segment_of[static_cast<std::size_t>(mesh.edge_handle(g).idx())] >= 0) continue;
        const FaceHandle n = mesh.face_handle(mesh.opposite_halfedge_handle(g));
        if (n.is_valid() && component[static_cast<std::size_t>(n.idx())] < 0) {
          component[static_cast<std::size_t>(n.idx())] = c;
          stack.push_back(n);
        }
      }
    }
  };
  for (FaceHandle f : mesh.vf_range(enclosing[0])) {
    flood(f);
    break;
  }
  for (FaceHandle f : mesh.faces())
    if (component[static_cast<std::size_t>(f.idx())] < 0) flood(f);

  // Step 4: the seeds, then the nesting rule for the rest.
  enum class Decision : char { Open, Hole, Region };
  std::vector<Decision> decision(static_cast<std::size_t>(n_components), Decision::Open);
  std::vector<int> region(static_cast<std::size_t>(n_components), 0);
  std::vector<const RegionSeed*> decided_by(static_cast<std::size_t>(n_components), nullptr);
  FaceHandle start = *mesh.faces().begin();
  for (const RegionSeed& seed : seeds) {
    const Vec3 p(seed.p[0], seed.p[1], 0);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) refuse_seeds(data.source, "the seed " + seed.origin + " is not a finite point", seed);
    const Location loc = locate_point(mesh, p, start);
    const char* what = seed.hole ? "hole seed " : "region seed ";
    if (loc.kind == LocationKind::Outside || loc.kind == LocationKind::OnVertex ||
        (loc.kind == LocationKind::OnEdge && segment_of[static_cast<std::size_t>(mesh.edge_handle(loc.halfedge).idx())] >= 0))
      refuse_seeds(data.source,
                   std::string("the ") + what + seed.origin + (loc.kind == LocationKind::OnVertex ? " lies on a point of the boundary" :
                                                               loc.kind == LocationKind::OnEdge   ? " lies on a boundary segment" :
                                                                                                    " lies outside every boundary"),
                   seed);
    const int c = component[static_cast<std::size_t>(loc.face.idx())];
    if (c == 0) refuse_seeds(data.source, std::string("the ") + what + seed.origin + " lies outside every boundary", seed);
    const Decision d = seed.hole ? Decision::Hole : Decision::Region;
    const RegionSeed* before = decided_by[static_cast<std::size_t>(c)];
    if (before && (before->hole != seed.hole || (!seed.hole && before->tag != seed.tag)))
      refuse_seeds(data.source, "the seeds " + before->origin + " and " + seed.origin + " lie in one region and disagree on it", seed, before);
    decision[static_cast<std::size_t>(c)] = d;
    region[static_cast<std::size_t>(c)] = seed.tag;
    decided_by[static_cast<std::size_t>(c)] = &seed;
    start = loc.face;
  }
  // Depth of each component from the outside, across segments (breadth first).
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(n_components));
  for (EdgeHandle e : mesh.edges()) {
    if (segment_of[static_cast<std::size_t>(e.idx())] < 0 || mesh.is_boundary(e)) continue;
    const int a = component[static_cast<std::size_t>(mesh.face_handle(mesh.halfedge_handle(e, 0)).idx())];
    const int b = component[static_cast<std::size_t>(mesh.face_handle(mesh.halfedge_handle(e, 1)).idx())];
    if (a == b) continue;
    neighbours[static_cast<std::size_t>(a)].push_back(b);
    neighbours[static_cast<std::size_t>(b)].push_back(a);
  }
  std::vector<int> depth(static_cast<std::size_t>(n_components), -1);
  std::vector<int> queue{0};
  depth[0] = 0;
  for (std::size_t k = 0; k < queue.size(); ++k)
    for (const int b : neighbours[static_cast<std::size_t>(queue[k])])
      if (depth[static_cast<std::size_t>(b)] < 0) {
        depth[static_cast<std::size_t>(b)] = depth[static_cast<std::size_t>(queue[k])] + 1;
        queue.push_back(b);
      }
  // Numbered regions start above every segment tag and seed tag, so that a region never takes a
  // boundary's tag (and with it the boundary's name in the file's tag names).
  bool any_region_seed = false;
  int next_tag = 1;
  for (const int t : data.facet_tags) next_tag = std::max(next_tag, t + 1);
  for (const RegionSeed& seed : seeds)
    if (!seed.hole) {
      any_region_seed = true;
      next_tag = std::max(next_tag, seed.tag + 1);
    }
  std::vector<char> kept(static_cast<std::size_t>(n_components), 0);
  std::size_t n_kept = 0;
  for (int c = 1; c < n_components; ++c) {
    const auto k = static_cast<std::size_t>(c);
    kept[k] = decision[k] == Decision::Region || (decision[k] == Decision::Open && depth[k] % 2 == 1);
    n_kept += kept[k];
  }
  // Step 5: regions of the unseeded kept components, in the order of their first triangle.
  const bool number_them = any_region_seed || n_kept > 1;
  for (int c = 1; c < n_components; ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (kept[k] && decision[k] == Decision::Open) region[k] = number_them ? next_tag++ : 0;
  }

  // The input point of each vertex (the enclosing triangle's are never named: no kept face has them).
  std::vector<std::size_t> point_of(mesh.n_vertices(), 0);
  for (std::size_t i = 0; i < vertex.size(); ++i) point_of[static_cast<std::size_t>(vertex[i].idx())] = i;

  // A point where the kept triangles around it fall into two or more separate fans (two regions, or
  // a region and a hole, touching only there) is refused: no planar mesh holds it.
  std::vector<char> ring;
  for (VertexHandle v : mesh.vertices()) {
    ring.clear();
    for (HalfedgeHandle h : mesh.voh_range(v)) {  // the faces around v, in order
      const FaceHandle f = mesh.face_handle(h);
      ring.push_back(f.is_valid() && kept[static_cast<std::size_t>(component[static_cast<std::size_t>(f.idx())])]);
    }
    int runs = 0;  // the kept fans: a kept face after one that is not, cyclically
    for (std::size_t k = 0; k < ring.size(); ++k) runs += ring[k] && !ring[(k + ring.size() - 1) % ring.size()];
    if (runs > 1) {
      const std::size_t i = point_of[static_cast<std::size_t>(v.idx())];
      throw InputError(data.source, names.point_line(i),
                       "the domain pinches at " + names.point(i) +
                           ": two parts of it (or a part and a hole) touch only at this point, which no mesh can hold; move them apart or "
                           "join them along a segment");
    }
  }

  // Step 6: the kept triangles and the segments beside them.
  MeshData out;
  out.dim = 2;
  out.source = data.source;
  out.tag_names = data.tag_names;
  std::vector<std::int32_t> index(mesh.n_vertices(), -1);
  const auto out_index = [&](VertexHandle v) {
    std::int32_t& k = index[static_cast<std::size_t>(v.idx())];
    if (k < 0) {
      const std::size_t i = point_of[static_cast<std::size_t>(v.idx())];
      k = static_cast<std::int32_t>(out.points.size());
      out.points.push_back(data.points[i]);
      if (i < data.point_lines.size()) out.point_lines.push_back(data.point_lines[i]);
      if (i < data.point_file_ids.size()) out.point_file_ids.push_back(data.point_file_ids[i]);
    }
    return k;
  };
  for (FaceHandle f : mesh.faces()) {
    const auto c = static_cast<std::size_t>(component[static_cast<std::size_t>(f.idx())]);
    if (!kept[c]) continue;
    refuse_flat_triangle(mesh, f, point_of, data, names);
    for (VertexHandle v : mesh.fv_range(f)) out.elements.push_back(out_index(v));
    out.element_tags.push_back(region[c]);
  }
  std::vector<int> n_segments_at(data.n_points(), 0);
  for (const std::size_t s : segments) {
    ++n_segments_at[static_cast<std::size_t>(data.facets[2 * s])];
    ++n_segments_at[static_cast<std::size_t>(data.facets[2 * s + 1])];
  }
  std::size_t dropped = 0, first_dropped = 0;
  for (EdgeHandle e : mesh.edges()) {
    const std::int64_t s = segment_of[static_cast<std::size_t>(e.idx())];
    if (s < 0) continue;
    bool inside = false;
    for (int side = 0; side < 2; ++side) {
      const FaceHandle f = mesh.face_handle(mesh.halfedge_handle(e, side));
      inside = inside || (f.is_valid() && kept[static_cast<std::size_t>(component[static_cast<std::size_t>(f.idx())])]);
    }
    const auto su = static_cast<std::size_t>(s);
    if (!inside) {
      for (int k = 0; k < 2; ++k) {
        const auto p = static_cast<std::size_t>(data.facets[2 * su + static_cast<std::size_t>(k)]);
        if (n_segments_at[p] == 1)
          throw InputError(data.source, names.point_line(p),
                           "the boundary is not closed: " + names.point(p) + " ends " + names.segment(su) + ", which bounds no region");
      }
      if (dropped++ == 0) first_dropped = su;
      continue;
    }
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    out.facets.push_back(out_index(mesh.from_vertex_handle(h)));
    out.facets.push_back(out_index(mesh.to_vertex_handle(h)));
    out.facet_tags.push_back(su < data.facet_tags.size() ? data.facet_tags[su] : 0);
    out.facet_lines.push_back(names.segment_line(su));
  }
  if (out.elements.empty())
    throw InputError(data.source, 0, "the boundary encloses no region to mesh (every component is outside or a hole: is a loop open, or a hole seed misplaced?)");
  if (dropped > 0)
    warnings.push_back(names.warning(names.segment_line(first_dropped), std::to_string(dropped) + " segments bound no kept region (first: " +
                                                                           names.segment(first_dropped) + "): dropped"));
  if (out.point_lines.size() != out.points.size()) out.point_lines.clear();
  if (out.point_file_ids.size() != out.points.size()) out.point_file_ids.clear();
  if (report) {
    report->n_points = data.n_points();
    report->n_segments = segments.size();
    report->n_components = static_cast<std::size_t>(n_components);
    report->n_regions = n_kept;
    report->n_triangles = out.element_tags.size();
  }
  return out;
}

void keep_curves_on_polylines(TriMesh& mesh) {
  const std::size_t n_curves = mesh.curves().size();
  // Each curve's edges, then its chain from an end (a vertex with one edge of the curve) or, on a
  // closed curve, from any vertex.
  std::vector<std::vector<EdgeHandle>> edges(n_curves);
  for (EdgeHandle e : mesh.edges()) {
    const int c = mesh.curve(e);
    if (c >= 0 && mesh.curves()[static_cast<std::size_t>(c)].kind == CurveKind::Polyline && mesh.curves()[static_cast<std::size_t>(c)].points.empty())
      edges[static_cast<std::size_t>(c)].push_back(e);
  }
  std::unordered_map<int, std::array<int, 2>> at;  // vertex -> up to two edges of the curve
  for (std::size_t c = 0; c < n_curves; ++c) {
    if (edges[c].empty()) continue;
    at.clear();
    for (std::size_t k = 0; k < edges[c].size(); ++k) {
      const HalfedgeHandle h = mesh.halfedge_handle(edges[c][k], 0);
      for (VertexHandle v : {mesh.from_vertex_handle(h), mesh.to_vertex_handle(h)}) {
        auto [it, fresh] = at.emplace(v.idx(), std::array<int, 2>{static_cast<int>(k), -1});
        if (!fresh) it->second[1] = static_cast<int>(k);
      }
    }
    int start = mesh.from_vertex_handle(mesh.halfedge_handle(edges[c][0], 0)).idx();
    for (const auto& [v, ends] : at)
      if (ends[1] < 0) { start = v; break; }
    std::vector<Vec3> chain{mesh.point(VertexHandle(start))};
    int v = start, came = -1;
    for (std::size_t step = 0; step < edges[c].size(); ++step) {
      const std::array<int, 2>& ends = at.at(v);
      const int k = ends[0] != came ? ends[0] : ends[1];
      if (k < 0) break;
      const HalfedgeHandle h = mesh.halfedge_handle(edges[c][static_cast<std::size_t>(k)], 0);
      v = mesh.from_vertex_handle(h).idx() == v ? mesh.to_vertex_handle(h).idx() : mesh.from_vertex_handle(h).idx();
      chain.push_back(mesh.point(VertexHandle(v)));
      came = k;
    }
    mesh.curves()[c].points = std::move(chain);
  }
}

}  // namespace evomesh::core2d
