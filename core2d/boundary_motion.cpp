#include "core2d/boundary_motion.h"

#include "core2d/mesh_traits.h"

#include "common/error.h"

#include <cmath>
#include <utility>

namespace evomesh::core2d {

Point3 rigid_map(const TagMotion& motion, const Point3& p, double s) {
  EVOMESH_ASSERT(motion.kind == TagMotionKind::Rigid);
  const double x = p[0] - motion.center[0];
  const double y = p[1] - motion.center[1];
  const double a = s * motion.angle;
  // Translations alone (the common case) stay exact: no rotation round-off when the angle is 0.
  if (a == 0.0) return {p[0] + s * motion.translation[0], p[1] + s * motion.translation[1], 0.0};
  const double c = std::cos(a), sn = std::sin(a);
  return {motion.center[0] + c * x - sn * y + s * motion.translation[0],
          motion.center[1] + sn * x + c * y + s * motion.translation[1], 0.0};
}

namespace {

Vec3 to_vec3(const Point3& p) { return Vec3(p[0], p[1], p[2]); }
Point3 to_point3(const Vec3& p) { return {p[0], p[1], p[2]}; }

}  // namespace

namespace {

// d(s) of `motion` at a vertex of base position p.
Vec3 motion_displacement(const TriMesh& mesh, const TagMotion& motion, int field, VertexHandle v, const Vec3& p,
                         double s) {
  switch (motion.kind) {
    case TagMotionKind::Fixed: return Vec3(0, 0, 0);
    case TagMotionKind::Rigid: {
      // A translation's displacement is s * translation exactly (no p + t - p round-off).
      if (motion.angle == 0.0) return Vec3(s * motion.translation[0], s * motion.translation[1], 0.0);
      const Point3 q = rigid_map(motion, to_point3(p), s);
      return Vec3(q[0] - p[0], q[1] - p[1], 0.0);
    }
    case TagMotionKind::Field: {
      const Vec3& d = mesh.field(v, field);
      const double f = s * motion.scale;
      return Vec3(f * d[0], f * d[1], 0.0);
    }
    case TagMotionKind::Callback: {
      const Point3 d = motion.callback(to_point3(p), mesh.id(v));
      const double f = s * motion.scale;
      return Vec3(f * d[0], f * d[1], 0.0);
    }
  }
  return Vec3(0, 0, 0);
}

// The part of d along the wall `curve` at base position p; prev and next are the base positions of
// the two boundary neighbours (the chord direction of a Polyline).
Vec3 slide_along(const BoundaryCurve& curve, const Vec3& p, const Vec3& prev, const Vec3& next, const Vec3& d) {
  Vec3 t(0, 0, 0);
  switch (curve.kind) {
    case CurveKind::Circle: {
      const Vec3 target(p[0] + d[0], p[1] + d[1], 0.0);
      const Vec3 r = target - curve.center;
      if (r.norm() == 0.0) return Vec3(0, 0, 0);
      const Vec3 q = project_to_curve(curve, target);
      return Vec3(q[0] - p[0], q[1] - p[1], 0.0);
    }
    case CurveKind::Segment: t = curve.b - curve.a; break;
    case CurveKind::Polyline: t = next - prev; break;
  }
  t[2] = 0.0;
  const double length = t.norm();
  if (length == 0.0) return Vec3(0, 0, 0);
  t /= length;
  const double along = d[0] * t[0] + d[1] * t[1];
  return Vec3(along * t[0], along * t[1], 0.0);
}

}  // namespace

ResolvedBoundaryMotion::ResolvedBoundaryMotion(const TriMesh& mesh, const BoundaryMotion& motion) {
  motions_ = named_motions(mesh, motion);
  const auto find = [&](int tag) { return motions_.find(tag); };

  const auto pushes = [&](int m) { return motions_.pushes(m); };
  const auto record = [&](VertexHandle v, int chosen, int curve, int prev, int next) {
    vertex_.push_back(v.idx());
    vertex_motion_.push_back(chosen);
    vertex_curve_.push_back(curve);
    vertex_prev_.push_back(prev);
    vertex_next_.push_back(next);
  };

  for (HalfedgeHandle in : mesh.halfedges()) {
    if (!mesh.is_boundary(in)) continue;
    // `in` arrives at v along the boundary (no face on its left), `outgoing` leaves it.
    const HalfedgeHandle outgoing = mesh.next_halfedge_handle(in);
    const VertexHandle v = mesh.to_vertex_handle(in);
    const EdgeHandle e_in = mesh.edge_handle(in);
    const int tag_in = mesh.tag(e_in), tag_out = mesh.tag(mesh.edge_handle(outgoing));
    // A part's cut (motion.cut_tag) is no boundary: a vertex between two cut edges is the interface
    // loop's below; a cut edge's tag is no say in the rule (the part across the cut has its own).
    if (tag_in == motion.cut_tag && tag_out == motion.cut_tag) continue;
    const int m_in = tag_in == motion.cut_tag ? -1 : find(tag_in), m_out = tag_out == motion.cut_tag ? -1 : find(tag_out);
    int chosen = -1, curve = -1;
    // Rule 1: a moving, non-sliding tag wins; between two, the smaller tag number.
    if (pushes(m_in)) chosen = m_in;
    if (pushes(m_out) && (chosen < 0 || tag_out < tag_in)) chosen = m_out;
    // Rule 2: a non-corner vertex inside one sliding wall.
    if (chosen < 0 && !mesh.is_corner(v) && tag_in == tag_out && tag_in != motion.cut_tag && m_in >= 0 &&
        motions_[m_in].moves()) {
      curve = mesh.vertex_curve(v);
      if (curve < 0) curve = mesh.curve(e_in);
      if (curve >= 0 && curve < static_cast<int>(mesh.curves().size()))
        chosen = m_in;
      else
        curve = -1;
    }
    // Rule 3: otherwise fixed (chosen = -1).
    record(v, chosen, curve, mesh.from_vertex_handle(in).idx(), mesh.to_vertex_handle(outgoing).idx());
  }
  // The vertices of the interfaces inside the domain, by the same rule on their interface edges (a
  // junction or the end of an internal curve is a corner: it moves only with a moving tag).
  const auto between_cuts = [&](VertexHandle v) {  // every boundary edge at v is a cut edge
    for (HalfedgeHandle h : mesh.voh_range(v)) {
      const EdgeHandle e = mesh.edge_handle(h);
      if (mesh.is_boundary(e) && mesh.tag(e) != motion.cut_tag) return false;
    }
    return true;
  };
  for (VertexHandle v : mesh.vertices()) {
    if ((mesh.is_boundary(v) && (motion.cut_tag == BoundaryMotion::kNoCutTag || !between_cuts(v))) || !mesh.is_constrained(v)) continue;
    int chosen = -1, chosen_tag = 0, curve = -1, n = 0;
    int tags[2] = {0, 0};
    VertexHandle ends[2];
    for (HalfedgeHandle h : mesh.voh_range(v)) {
      const EdgeHandle e = mesh.edge_handle(h);
      if (!mesh.is_interface(e)) continue;
      const int t = mesh.tag(e), m = find(t);
      if (pushes(m) && (chosen < 0 || t < chosen_tag)) {  // rule 1
        chosen = m;
        chosen_tag = t;
      }
      if (n < 2) {
        tags[n] = t;
        ends[n] = mesh.to_vertex_handle(h);
      }
      ++n;
    }
    const int m = find(tags[0]);
    if (chosen < 0 && !mesh.is_corner(v) && n == 2 && tags[0] == tags[1] && m >= 0 && motions_[m].moves() &&
        mesh.vertex_curve(v) >= 0) {  // rule 2 (check.h: a non-corner vertex is on a curve)
      chosen = m;
      curve = mesh.vertex_curve(v);
    }
    record(v, chosen, curve, n == 2 ? ends[1].idx() : v.idx(), n >= 1 ? ends[0].idx() : v.idx());
  }
}

void ResolvedBoundaryMotion::displacement(const TriMesh& mesh, double s, const std::vector<Point3>& base,
                                          std::vector<Point3>& out) const {
  EVOMESH_ASSERT(s >= 0.0 && s <= 1.0);
  EVOMESH_ASSERT(base.size() == mesh.n_vertices() && out.size() == mesh.n_vertices());
  for (std::size_t k = 0; k < vertex_.size(); ++k) {
    const std::size_t vi = static_cast<std::size_t>(vertex_[k]);
    const int m = vertex_motion_[k];
    if (m < 0) {
      out[vi] = {0, 0, 0};
      continue;
    }
    const TagMotion& motion = motions_[m];
    const Vec3 p = to_vec3(base[vi]);
    const Vec3 d =
        motion_displacement(mesh, motion, motions_.field[static_cast<std::size_t>(m)], VertexHandle(vertex_[k]), p, s);
    const int c = vertex_curve_[k];
    out[vi] = to_point3(c < 0 ? d
                              : slide_along(mesh.curves()[static_cast<std::size_t>(c)], p,
                                            to_vec3(base[static_cast<std::size_t>(vertex_prev_[k])]),
                                            to_vec3(base[static_cast<std::size_t>(vertex_next_[k])]), d));
  }
}

BoundaryCurve moved_curve(const BoundaryCurve& curve, const TagMotion* motion, double s) {
  if (motion == nullptr || !motion->moves() || motion->sliding || (curve.kind == CurveKind::Polyline && curve.points.empty())) return curve;
  if (motion->kind != TagMotionKind::Rigid) return BoundaryCurve::polyline(curve.tag);
  BoundaryCurve moved = curve;
  if (curve.kind == CurveKind::Polyline) {  // its samples move with the body
    for (Vec3& p : moved.points) p = to_vec3(rigid_map(*motion, to_point3(p), s));
  } else if (curve.kind == CurveKind::Segment) {
    moved.a = to_vec3(rigid_map(*motion, to_point3(curve.a), s));
    moved.b = to_vec3(rigid_map(*motion, to_point3(curve.b), s));
  } else {
    moved.center = to_vec3(rigid_map(*motion, to_point3(curve.center), s));
  }
  return moved;
}

void move_curves(TriMesh& mesh, const BoundaryMotion& motion, double s) {
  for (BoundaryCurve& curve : mesh.curves()) curve = moved_curve(curve, motion.find(curve.tag), s);
}

}  // namespace evomesh::core2d

namespace evomesh {

void MeshTraits<core2d::TriMesh>::move_shapes(core2d::TriMesh& mesh, const Shapes& start, const BoundaryMotion& motion, double s) {
  EVOMESH_ASSERT_MSG(mesh.curves().size() == start.size(), "the curves changed during a movement stage");
  for (std::size_t i = 0; i < start.size(); ++i) mesh.curves()[i] = core2d::moved_curve(start[i], motion.find(start[i].tag), s);
}

}  // namespace evomesh
