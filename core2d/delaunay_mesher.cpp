#include "core2d/delaunay_mesher.h"

#include "common/error.h"
#include "common/predicates.h"
#include "core2d/edge_flip.h"
#include "core2d/length_density.h"
#include "core2d/pipeline.h"
#include "core2d/point_location.h"
#include "core2d/spatial_sort.h"
#include "core2d/tri_mesh_editor.h"
#include "core2d/vertex_insert.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>

namespace evomesh::core2d {

namespace {

bool crosses(const TriMesh& m, EdgeHandle e, const Vec3& u, const Vec3& v) {
  const HalfedgeHandle h = m.halfedge_handle(e, 0);
  const Vec3& p = m.point(m.from_vertex_handle(h));
  const Vec3& q = m.point(m.to_vertex_handle(h));
  const int a = static_cast<int>(orient2d(u.data(), v.data(), p.data()));
  const int b = static_cast<int>(orient2d(u.data(), v.data(), q.data()));
  const int c = static_cast<int>(orient2d(p.data(), q.data(), u.data()));
  const int d = static_cast<int>(orient2d(p.data(), q.data(), v.data()));
  return a * b < 0 && c * d < 0;
}

}  // namespace

bool recover_edge(TriMesh& mesh, VertexHandle u, VertexHandle v) {
  if (mesh.find_halfedge(u, v).is_valid()) return true;
  const Vec3 pu = mesh.point(u), pv = mesh.point(v);
  // Walk from u to v collecting the edges the segment crosses.
  std::deque<EdgeHandle> crossing;
  HalfedgeHandle across;  // a halfedge crossed by the segment, in the face the segment leaves
  for (HalfedgeHandle h : mesh.voh_range(u)) {
    if (!mesh.face_handle(h).is_valid()) continue;
    const HalfedgeHandle n = mesh.next_halfedge_handle(h);
    const VertexHandle a = mesh.to_vertex_handle(h), b = mesh.to_vertex_handle(n);
    const Orientation oa = orient2d(pu.data(), mesh.point(a).data(), pv.data());
    const Orientation ob = orient2d(pu.data(), mesh.point(b).data(), pv.data());
    if (oa == Orientation::Zero && ((mesh.point(a) - pu) | (pv - pu)) > 0) return false;  // through vertex a
    if (oa == Orientation::Positive && ob == Orientation::Negative) { across = n; break; }
  }
  if (!across.is_valid()) return false;
  // `across` (a->b) has the segment's current face on its left; its opposite o (b->a) lies in the
  // next face (b, a, c). The segment leaves that face through a->c when c is on b's side of the
  // segment, else through c->b.
  for (std::size_t guard = 0; guard < mesh.n_faces() + 8; ++guard) {
    crossing.push_back(mesh.edge_handle(across));
    const HalfedgeHandle o = mesh.opposite_halfedge_handle(across);
    if (!mesh.face_handle(o).is_valid()) return false;  // left the triangulation
    const HalfedgeHandle a_to_c = mesh.next_halfedge_handle(o);
    const VertexHandle c = mesh.to_vertex_handle(a_to_c);
    if (c == v) break;
    const Orientation side_c = orient2d(pu.data(), pv.data(), mesh.point(c).data());
    if (side_c == Orientation::Zero) return false;  // the segment passes through c
    const Orientation side_a = orient2d(pu.data(), pv.data(), mesh.point(mesh.to_vertex_handle(o)).data());
    across = side_c == side_a ? mesh.next_halfedge_handle(a_to_c) : a_to_c;
  }
  // Flip until no edge crosses (Sloan 1993): a convex crossing edge is flipped; its new diagonal,
  // if it still crosses, goes back into the list; a non-convex one waits.
  std::size_t budget = 64 * (crossing.size() + 4) * (crossing.size() + 4);
  while (!crossing.empty()) {
    if (budget-- == 0) return false;
    const EdgeHandle e = crossing.front();
    crossing.pop_front();
    if (!crosses(mesh, e, pu, pv)) continue;
    if (can_flip_edge(mesh, e) != Refusal::None) {
      crossing.push_back(e);
      continue;
    }
    flip_edge(mesh, e);
    if (crosses(mesh, e, pu, pv)) crossing.push_back(e);
  }
  return mesh.find_halfedge(u, v).is_valid();
}

std::array<VertexHandle, 3> add_enclosing_triangle(TriMesh& mesh, const double lo[2], const double hi[2]) {
  const double cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]);
  const double s = std::max(hi[0] - lo[0], hi[1] - lo[1]) * 20.0 + 1.0;
  if (!std::isfinite(s * 4.0) || !std::isfinite(cx) || !std::isfinite(cy))
    throw RequestError("the points span more than the range of doubles allows (an enclosing triangle 20 times their extent)");
  const std::array<VertexHandle, 3> v = {mesh.new_vertex(Vec3(cx - s, cy - s, 0)), mesh.new_vertex(Vec3(cx + s, cy - s, 0)),
                                         mesh.new_vertex(Vec3(cx, cy + s, 0))};
  TriMeshEditor(mesh).add_face(v[0], v[1], v[2]);
  for (EdgeHandle e : mesh.edges()) {
    mesh.set_tag(e, 0);
    mesh.set_curve(e, -1);
  }
  return v;
}

TriMesh triangulate_boundary(const PlanarDomain& domain, double h, const std::map<int, double>& tag_size) {
  EVOMESH_ASSERT(h > 0 && std::isfinite(h));
  EVOMESH_ASSERT(!domain.loops.empty());
  struct BoundaryPoint {
    Vec3 p;
    int piece;      // global piece (curve) index of the segment starting here
    bool corner;
  };
  std::vector<std::vector<BoundaryPoint>> loops;
  std::vector<const DomainPiece*> pieces;
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const auto& loop : domain.loops) {
    loops.emplace_back();
    for (const DomainPiece& piece : loop) {
      const int index = static_cast<int>(pieces.size());
      pieces.push_back(&piece);
      const bool closed = loop.size() == 1;
      const auto own = tag_size.find(piece.tag);
      const double spacing = own != tag_size.end() ? own->second : h;
      EVOMESH_ASSERT(spacing > 0 && std::isfinite(spacing));
      int n = std::max(1, static_cast<int>(std::ceil(piece.length() / spacing - 1e-9)));
      if (closed) n = std::max(n, 8);
      else if (piece.kind != CurveKind::Segment) n = std::max(n, 2);
      for (int k = 0; k < n; ++k) {
        const Vec3 p = piece.at(static_cast<double>(k) / n);
        loops.back().push_back({p, index, k == 0 && !closed});
        for (int c = 0; c < 2; ++c) {
          lo[c] = std::min(lo[c], p[c]);
          hi[c] = std::max(hi[c], p[c]);
        }
      }
    }
  }

  // The enclosing triangle.
  TriMesh mesh;
  const std::array<VertexHandle, 3> enclosing = add_enclosing_triangle(mesh, lo, hi);
  const VertexHandle s0 = enclosing[0], s1 = enclosing[1], s2 = enclosing[2];
  FaceHandle last = *mesh.faces().begin();
  for (VertexHandle v : {s0, s1, s2}) mesh.set_rho(v, h);

  // Insert the boundary points (Delaunay) in the BRIO order (spatial_sort.h), each located by a walk
  // from the last insertion: in boundary order the points of a straight side come in a line, and the
  // cavity of each would reach back along the whole side (quadratic time).
  std::vector<std::array<double, 2>> flat;
  std::vector<std::pair<std::size_t, std::size_t>> flat2loop;
  for (std::size_t l = 0; l < loops.size(); ++l)
    for (std::size_t i = 0; i < loops[l].size(); ++i) {
      flat.push_back({loops[l][i].p[0], loops[l][i].p[1]});
      flat2loop.emplace_back(l, i);
    }
  CavityInserter inserter(mesh);
  mesh.reserve(flat.size() + 3, 3 * flat.size() + 3, 2 * flat.size() + 1);
  std::vector<std::vector<VertexHandle>> loop_vertices(loops.size());
  for (std::size_t l = 0; l < loops.size(); ++l) loop_vertices[l].resize(loops[l].size());
  for (const std::size_t k : brio_order(flat)) {
    const auto [l, i] = flat2loop[k];
    const BoundaryPoint& bp = loops[l][i];
    const Location loc = locate_point(mesh, bp.p, last);
    EVOMESH_ASSERT_MSG(loc.kind == LocationKind::InFace || loc.kind == LocationKind::OnEdge, "boundary points must be distinct and inside the enclosing triangle");
    const Refusal why = inserter.find_cavity(bp.p, loc.face);
    EVOMESH_ASSERT_MSG(why == Refusal::None, "Delaunay insertion of a boundary point failed");
    const VertexHandle v = inserter.insert(bp.p);
    mesh.set_corner(v, bp.corner);
    mesh.set_vertex_curve(v, bp.corner ? -1 : bp.piece);
    loop_vertices[l][i] = v;
    last = inserter.new_faces().front();
  }

  // Recover the boundary segments and mark them.
  std::vector<char> constrained;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const auto& lv = loop_vertices[l];
    for (std::size_t i = 0; i < lv.size(); ++i) {
      const VertexHandle u = lv[i], v = lv[(i + 1) % lv.size()];
      EVOMESH_ASSERT_MSG(recover_edge(mesh, u, v), "a boundary segment could not be recovered: is the domain self-intersecting?");
    }
  }
  constrained.assign(mesh.n_edges(), 0);
  std::vector<FaceHandle> outside;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const auto& lv = loop_vertices[l];
    for (std::size_t i = 0; i < lv.size(); ++i) {
      const VertexHandle u = lv[i], v = lv[(i + 1) % lv.size()];
      const HalfedgeHandle hu = mesh.find_halfedge(u, v);
      const EdgeHandle e = mesh.edge_handle(hu);
      constrained[static_cast<std::size_t>(e.idx())] = 1;
      const int piece = loops[l][i].piece;
      mesh.set_tag(e, pieces[static_cast<std::size_t>(piece)]->tag);
      mesh.set_curve(e, piece);
      const FaceHandle right = mesh.face_handle(mesh.opposite_halfedge_handle(hu));
      if (right.is_valid()) outside.push_back(right);
    }
  }
  for (VertexHandle sv : {s0, s1, s2})
    for (FaceHandle f : mesh.vf_range(sv)) outside.push_back(f);

  // Flood the exterior and the holes, stopping at the boundary segments.
  std::vector<char> out(mesh.n_faces(), 0);
  {
    std::vector<FaceHandle> seeds;
    seeds.swap(outside);
    for (FaceHandle f : seeds)
      if (!out[static_cast<std::size_t>(f.idx())]) {
        out[static_cast<std::size_t>(f.idx())] = 1;
        outside.push_back(f);
      }
  }
  for (std::size_t i = 0; i < outside.size(); ++i) {
    for (HalfedgeHandle g : mesh.fh_range(outside[i])) {
      if (constrained[static_cast<std::size_t>(mesh.edge_handle(g).idx())]) continue;
      const FaceHandle n = mesh.face_handle(mesh.opposite_halfedge_handle(g));
      if (n.is_valid() && !out[static_cast<std::size_t>(n.idx())]) {
        out[static_cast<std::size_t>(n.idx())] = 1;
        outside.push_back(n);
      }
    }
  }
  TriMeshEditor edit(mesh);
  for (FaceHandle f : outside) edit.delete_face(f, true);
  mesh.compact();

  mesh.curves().clear();
  for (const DomainPiece* piece : pieces) {
    switch (piece->kind) {
      case CurveKind::Segment: mesh.curves().push_back(BoundaryCurve::segment(piece->tag, piece->a, piece->b)); break;
      case CurveKind::Circle: mesh.curves().push_back(BoundaryCurve::circle(piece->tag, piece->center, piece->radius)); break;
      case CurveKind::Polyline: mesh.curves().push_back(BoundaryCurve::polyline(piece->tag, piece->samples)); break;
    }
  }
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, h);
  mesh.set_has_rho(true);
  mesh.tag_names() = domain.tag_names;
  return mesh;
}

namespace {

// rho from the boundary was solved on the triangulation of the boundary alone, which has no interior
// vertex: inside it is the linear interpolation across triangles that span the domain, finer than
// Laplace's solution (which rises like a logarithm away from a small body). Solved again on the
// enriched mesh and the mesh coarsened and enriched to it (twice: the second solve is on a mesh at
// the first's sizes), the result is at the paper's rho, which the dynamic cycle keeps: the rotating
// ellipse meshed by the boundary-only rho lost 18% of its triangles in its first cycle.
void settle_to_laplace(TriMesh& mesh, const MesherOptions& options, OperationObserver* observer) {
  for (int pass = 0; pass < 2; ++pass) {
    solve_laplace_interior(mesh);
    PipelineOptions<TriMesh> settle = refine_pipeline<TriMesh>();
    settle.stages = {PipelineStage::Coarsen, PipelineStage::Swap, PipelineStage::Enrich};
    settle.rho.source = DensitySource::Carried;
    settle.enrichment = options.enrichment;
    Pipeline<TriMesh>(mesh, settle, observer).run();
    mesh.compact();
  }
}

}  // namespace

TriMesh mesh_domain(const PlanarDomain& domain, const MesherOptions& options, OperationObserver* observer) {
  const double size = options.size > 0 ? options.size : domain.default_size;
  const double boundary_size = options.boundary_size > 0 ? options.boundary_size : size;
  TriMesh mesh = triangulate_boundary(domain, boundary_size, options.tag_size);
  if (options.rho_from_boundary) compute_boundary_density(mesh);
  else
    for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, size);
  if (options.enrich) {
    // Reserve for the expected result (area / (sqrt(3)/4 H^2) triangles, about half as many vertices
    // and 1.5 times as many edges; cavity insertion deletes nothing): growing OpenMesh's arrays costs
    // page faults and copies.
    double area = 0;
    for (FaceHandle f : mesh.faces()) {
      const HalfedgeHandle h = mesh.halfedge_handle(f);
      const Vec3& a = mesh.point(mesh.from_vertex_handle(h));
      const Vec3& b = mesh.point(mesh.to_vertex_handle(h));
      const Vec3& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
      area += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    }
    const double expected = area / (std::sqrt(3.0) / 4.0 * size * size);
    if (expected < 5e7) {
      const auto faces = static_cast<std::size_t>(1.2 * expected) + mesh.n_faces();
      mesh.reserve(faces / 2 + mesh.n_vertices() + 16, faces + faces / 2 + mesh.n_edges() + 16, faces);
    }
    Enricher enricher(mesh, options.enrichment, observer);
    enricher.run();
    // Enrichment deletes nothing: compaction (a full garbage collection) only when something was.
    bool deleted = false;
    for (std::size_t i = 0; i < mesh.n_faces() && !deleted; ++i) deleted = mesh.status(FaceHandle(static_cast<int>(i))).deleted();
    for (std::size_t i = 0; i < mesh.n_edges() && !deleted; ++i) deleted = mesh.status(EdgeHandle(static_cast<int>(i))).deleted();
    for (std::size_t i = 0; i < mesh.n_vertices() && !deleted; ++i) deleted = mesh.status(VertexHandle(static_cast<int>(i))).deleted();
    if (deleted) mesh.compact();
    if (options.rho_from_boundary) settle_to_laplace(mesh, options, observer);
  }
  return mesh;
}

}  // namespace evomesh::core2d
