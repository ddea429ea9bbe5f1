#include "core2d/edge_collapse.h"

#include "common/element_transfer.h"
#include "common/error.h"
#include "common/predicates.h"
#include "core2d/tri_mesh_editor.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh::core2d {

namespace {

double min_angle_deg(const Vec3& a, const Vec3& b, const Vec3& c) {
  auto angle = [](const Vec3& p, const Vec3& q, const Vec3& r) {
    const Vec3 u = q - p, w = r - p;
    return std::atan2(std::fabs(u[0] * w[1] - u[1] * w[0]), u[0] * w[0] + u[1] * w[1]);
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)}) * 180.0 / M_PI;
}

// The far ends of the two constrained edges at a non-corner constrained vertex v (its neighbours
// along its curve).
void curve_neighbours(const TriMesh& m, VertexHandle v, VertexHandle* next, VertexHandle* prev) {
  int k = 0;
  for (HalfedgeHandle h : m.voh_range(v)) {
    if (!m.is_constrained(m.edge_handle(h))) continue;
    *(k++ == 0 ? next : prev) = m.to_vertex_handle(h);
    if (k == 2) return;
  }
}

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double len2 = d | d;
  const double t = len2 > 0 ? std::clamp(((p - a) | d) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

}  // namespace

Refusal can_collapse_edge(const TriMesh& mesh, HalfedgeHandle h, const Vec3& position, const CollapseOptions& options,
                          double* min_angle_after) {
  const VertexHandle v0 = mesh.from_vertex_handle(h), v1 = mesh.to_vertex_handle(h);
  const EdgeHandle e = mesh.edge_handle(h);
  // Constrained vertices and edges: the boundary and the interfaces (tri_mesh.h).
  const bool b0 = mesh.is_constrained(v0), b1 = mesh.is_constrained(v1);
  const bool boundary_edge = mesh.is_constrained(e);

  // A kept (or frozen) vertex is never removed and never moved.
  if (mesh.is_kept(v0)) return Refusal::Boundary;
  if (mesh.is_kept(v1) && !(position == mesh.point(v1))) return Refusal::Boundary;
  // Boundary rules (the same for interfaces).
  if (b0) {
    if (mesh.is_corner(v0)) return Refusal::Boundary;                     // a corner never goes
    if (!boundary_edge) return Refusal::Boundary;                         // only along its curve
    if (mesh.curve(e) != mesh.vertex_curve(v0)) return Refusal::Boundary;
    if (!(position == mesh.point(v1))) return Refusal::Boundary;          // the survivor stays
  } else if (b1) {
    if (!(position == mesh.point(v1))) return Refusal::Boundary;          // constrained vertices stay put
  }
  if (!b0 && boundary_edge) return Refusal::Boundary;  // (cannot happen: a constrained edge has constrained ends)
  if (b0 && b1 && !boundary_edge) return Refusal::Boundary;
  // OpenMesh's is_collapse_ok is not const (it tags vertices as scratch, and clears them): it
  // changes no connectivity or geometry.
  if (!const_cast<TriMesh&>(mesh).is_collapse_ok(h)) return Refusal::Topology;

  // Boundary shape: the path u - v0 - v1 becomes u - v1.
  if (b0) {
    VertexHandle next, prev;
    curve_neighbours(mesh, v0, &next, &prev);
    const VertexHandle u = next == v1 ? prev : next;
    if (u == v1) return Refusal::Topology;  // a loop of two edges would remain
    const double deviation = point_segment_distance(mesh.point(v0), mesh.point(u), mesh.point(v1));
    if (deviation > options.hausdorff || deviation > options.hausdorff_ratio * (mesh.point(v1) - mesh.point(u)).norm())
      return Refusal::Boundary;
  }

  // Geometry and quality of the triangles that survive with a moved or replaced corner.
  const FaceHandle f0 = mesh.face_handle(h), f1 = mesh.face_handle(mesh.opposite_halfedge_handle(h));
  double worst_before = std::numeric_limits<double>::infinity(), worst_after = std::numeric_limits<double>::infinity();
  for (VertexHandle centre : {v0, v1}) {
    for (HalfedgeHandle g : mesh.voh_range(centre)) {
      const FaceHandle f = mesh.face_handle(g);
      if (!f.is_valid() || f == f0 || f == f1) continue;
      const HalfedgeHandle n = mesh.next_halfedge_handle(g);
      const VertexHandle a = mesh.to_vertex_handle(g), b = mesh.to_vertex_handle(n);
      // Triangle (centre, a, b) counter-clockwise; after the collapse centre is at `position`
      // (v0 is replaced by v1 there), a and b are unchanged (neither is v0 or v1 here, since the
      // two triangles containing the edge are skipped).
      const Vec3& pa = mesh.point(a);
      const Vec3& pb = mesh.point(b);
      if (orient2d(position.data(), pa.data(), pb.data()) != Orientation::Positive) return Refusal::Inversion;
      worst_before = std::min(worst_before, min_angle_deg(mesh.point(centre), pa, pb));
      worst_after = std::min(worst_after, min_angle_deg(position, pa, pb));
    }
  }
  if (worst_after < options.min_angle_deg && worst_after < worst_before) return Refusal::Quality;
  if (min_angle_after) *min_angle_after = worst_after;
  return Refusal::None;
}

Refusal plan_collapse(const TriMesh& mesh, EdgeHandle e, const CollapseOptions& options, CollapsePlan* plan) {
  Refusal first = Refusal::Boundary;
  bool found = false;
  double best = -1.0;
  auto consider = [&](HalfedgeHandle h, const Vec3& position) {
    double after = 0.0;
    const Refusal why = can_collapse_edge(mesh, h, position, options, &after);
    if (why != Refusal::None) {
      if (!found && first == Refusal::Boundary) first = why;
      return;
    }
    if (!found || after > best) {
      found = true;
      best = after;
      plan->halfedge = h;
      plan->position = position;
      plan->min_angle_after = after;
    }
  };
  for (unsigned k = 0; k < 2; ++k) {
    const HalfedgeHandle h = mesh.halfedge_handle(e, k);
    consider(h, mesh.point(mesh.to_vertex_handle(h)));
  }
  const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
  if (options.allow_midpoint && !mesh.is_constrained(mesh.from_vertex_handle(h)) && !mesh.is_constrained(mesh.to_vertex_handle(h)))
    consider(h, 0.5 * (mesh.point(mesh.from_vertex_handle(h)) + mesh.point(mesh.to_vertex_handle(h))));
  return found ? Refusal::None : first;
}

VertexHandle collapse_edge(TriMesh& mesh, const CollapsePlan& plan) {
  const HalfedgeHandle h = plan.halfedge;
  CollapseOptions relaxed;
  relaxed.min_angle_deg = 0.0;
  relaxed.hausdorff = relaxed.hausdorff_ratio = std::numeric_limits<double>::infinity();
  EVOMESH_ASSERT(can_collapse_edge(mesh, h, plan.position, relaxed) == Refusal::None);
  const VertexHandle v0 = mesh.from_vertex_handle(h), v1 = mesh.to_vertex_handle(h);
  // Constrained edges at v0 and v1 (other than the collapsed one), by their far end: OpenMesh merges
  // the edges of the two removed triangles and may keep either handle. v0 has at most two (it is
  // not a corner when constrained); v1 may be a junction of any number of them, so the list is a
  // scratch array that keeps its capacity between calls.
  struct Saved { VertexHandle far; int tag, curve; };
  thread_local std::vector<Saved> saved;
  saved.clear();
  for (VertexHandle centre : {v0, v1})
    for (HalfedgeHandle g : mesh.voh_range(centre)) {
      const EdgeHandle e = mesh.edge_handle(g);
      if (!mesh.is_constrained(e) || mesh.to_vertex_handle(g) == v0 || mesh.to_vertex_handle(g) == v1) continue;
      saved.push_back({mesh.to_vertex_handle(g), mesh.tag(e), mesh.curve(e)});
    }
  // The element fields: the triangles of v0 change (two vanish, the others take v1), and so do v1's
  // when v1 moves; OpenMesh keeps the handles of the ones that stay.
  thread_local std::vector<int> changed;
  changed.clear();
  const FaceHandle gone[2] = {mesh.face_handle(h), mesh.face_handle(mesh.opposite_halfedge_handle(h))};
  const bool moves = plan.position != mesh.point(v1);
  ElementPatch<TriMesh> patch(mesh);
  for (VertexHandle centre : {v0, v1}) {
    if (centre == v1 && !moves) break;
    for (FaceHandle f : mesh.vf_range(centre)) {
      if (std::find(changed.begin(), changed.end(), f.idx()) != changed.end()) continue;
      patch.add_old(f.idx());
      changed.push_back(f.idx());
    }
  }
  TriMeshEditor(mesh).collapse(h);
  // rho and the fields by their rules (common/field_set.h): the removed vertex keeps its values
  // until compaction, so the interpolation along the edge can still read them.
  transfer_on_collapse(mesh, v0.idx(), v1.idx(), Point3{plan.position[0], plan.position[1], plan.position[2]});
  mesh.set_point(v1, plan.position);
  for (HalfedgeHandle g : mesh.voh_range(v1)) {
    const EdgeHandle e = mesh.edge_handle(g);
    int tag = 0, curve = -1;
    for (const Saved& s : saved)
      if (s.far == mesh.to_vertex_handle(g)) {
        tag = s.tag;
        curve = s.curve;
      }
    mesh.set_tag(e, tag);
    mesh.set_curve(e, curve);
  }
  changed.erase(std::remove_if(changed.begin(), changed.end(), [&](int f) { return f == gone[0].idx() || f == gone[1].idx(); }), changed.end());
  patch.finish(changed.data(), static_cast<int>(changed.size()));
  return v1;
}

HalfedgeHandle EdgeCollapser::halfedge(int f, int k) const {
  HalfedgeHandle h = mesh_.halfedge_handle(FaceHandle(f));
  for (int i = 0; i < k; ++i) h = mesh_.next_halfedge_handle(h);
  return h;
}

std::array<int, 2> EdgeCollapser::edge(int f, int k) const {
  const HalfedgeHandle h = halfedge(f, k);
  return {mesh_.from_vertex_handle(h).idx(), mesh_.to_vertex_handle(h).idx()};
}

Refusal EdgeCollapser::plan(int f, int k, Plan* plan) const { return plan_collapse(mesh_, mesh_.edge_handle(halfedge(f, k)), options_, plan); }

void EdgeCollapser::apply(int, int, const Plan& plan, std::vector<int>& changed, std::vector<std::int64_t>* ring_ids) {
  if (ring_ids) ring_ids->clear();
  const VertexHandle survivor = collapse_edge(mesh_, plan);
  changed.clear();
  for (FaceHandle g : mesh_.vf_range(survivor)) changed.push_back(g.idx());
}

}  // namespace evomesh::core2d
