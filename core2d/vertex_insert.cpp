#include "core2d/vertex_insert.h"

#include "common/element_transfer.h"
#include "common/error.h"
#include "common/predicates.h"
#include "core2d/tri_mesh_editor.h"

#include <algorithm>
#include <cmath>

namespace evomesh::core2d {

CavityInserter::CavityInserter(TriMesh& mesh) : mesh_(mesh) {}

void CavityInserter::set_mark(FaceHandle f, bool on) {
  const std::size_t i = static_cast<std::size_t>(f.idx());
  if (i >= mark_.size()) mark_.resize(std::max(mesh_.n_faces(), i + 1) + 64, 0);
  mark_[i] = on ? 1 : 0;
}

void CavityInserter::clear_marks() {
  for (FaceHandle f : cavity_) set_mark(f, false);
  for (FaceHandle f : scratch_faces_) set_mark(f, false);
}

// Keeps the faces reachable from the seed through interior edges between cavity faces.
void CavityInserter::reconnect_from_seed() {
  scratch_faces_.swap(cavity_);  // the old members, still marked
  cavity_.clear();
  for (FaceHandle f : scratch_faces_) set_mark(f, false);
  std::vector<char>& m = mark_;
  // Mark the old members as candidates with value 2, then grow from the seed over candidates.
  for (FaceHandle f : scratch_faces_) m[static_cast<std::size_t>(f.idx())] = 2;
  cavity_.push_back(seed_);
  m[static_cast<std::size_t>(seed_.idx())] = 1;
  for (std::size_t i = 0; i < cavity_.size(); ++i) {
    for (HalfedgeHandle h : mesh_.fh_range(cavity_[i])) {
      const FaceHandle g = mesh_.face_handle(mesh_.opposite_halfedge_handle(h));
      if (g.is_valid() && m[static_cast<std::size_t>(g.idx())] == 2) {
        m[static_cast<std::size_t>(g.idx())] = 1;
        cavity_.push_back(g);
      }
    }
  }
  for (FaceHandle f : scratch_faces_)
    if (m[static_cast<std::size_t>(f.idx())] == 2) m[static_cast<std::size_t>(f.idx())] = 0;
  scratch_faces_.clear();
}

void CavityInserter::collect_boundary() {
  boundary_.clear();
  for (FaceHandle f : cavity_) {
    HalfedgeHandle h = mesh_.halfedge_handle(f);
    for (int k = 0; k < 3; ++k, h = mesh_.next_halfedge_handle(h)) {
      if (h == split_) continue;
      const FaceHandle g = mesh_.face_handle(mesh_.opposite_halfedge_handle(h));
      if (!g.is_valid() || !in_cavity(g)) boundary_.push_back(h);
    }
  }
}

bool CavityInserter::remove_face(FaceHandle f) {
  if (f == seed_ || f == partner_) return false;
  set_mark(f, false);
  cavity_.erase(std::find(cavity_.begin(), cavity_.end(), f));
  shrunk_ = true;
  reconnect_from_seed();
  return true;
}

Refusal CavityInserter::find_cavity(const Vec3& p, FaceHandle seed, HalfedgeHandle split) {
  clear_marks();
  cavity_.clear();
  found_ = false;
  shrunk_ = false;
  seed_ = seed;
  split_ = HalfedgeHandle();
  interface_split_ = HalfedgeHandle();
  partner_ = FaceHandle();
  point_ = p;
  EVOMESH_ASSERT(seed.is_valid() && !mesh_.status(seed).deleted());
  EVOMESH_ASSERT(!split.is_valid() || (mesh_.face_handle(split) == seed && mesh_.is_constrained(mesh_.edge_handle(split))));
  if (split.is_valid()) {
    if (mesh_.is_boundary(mesh_.edge_handle(split))) {
      split_ = split;
    } else {  // an interface edge: the face beyond it belongs to the cavity too
      interface_split_ = split;
      partner_ = mesh_.face_handle(mesh_.opposite_halfedge_handle(split));
    }
  }

  // 1. Grow through interior edges while the neighbour's circumcircle holds p. The neighbour across
  //    h (u -> w) is (w, u, c) counter-clockwise, c the end of the halfedge after h's opposite.
  if (mark_.size() < mesh_.n_faces()) mark_.resize(mesh_.n_faces() + mesh_.n_faces() / 2 + 64, 0);
  cavity_.push_back(seed);
  set_mark(seed, true);
  if (partner_.is_valid()) {
    cavity_.push_back(partner_);
    set_mark(partner_, true);
  }
  for (std::size_t i = 0; i < cavity_.size(); ++i) {
    HalfedgeHandle h = mesh_.halfedge_handle(cavity_[i]);
    for (int k = 0; k < 3; ++k, h = mesh_.next_halfedge_handle(h)) {
      const HalfedgeHandle o = mesh_.opposite_halfedge_handle(h);
      const FaceHandle g = mesh_.face_handle(o);
      if (!g.is_valid() || in_cavity(g) || mesh_.is_interface(mesh_.edge_handle(h))) continue;
      const VertexHandle w = mesh_.to_vertex_handle(h), u = mesh_.to_vertex_handle(o);
      const VertexHandle c = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(o));
      if (incircle(mesh_.point(w).data(), mesh_.point(u).data(), mesh_.point(c).data(), p.data()) == Orientation::Positive) {
        set_mark(g, true);
        cavity_.push_back(g);
      }
    }
  }

  // 2. Shrink until p sees every boundary edge, no vertex is inside, and the loop is simple.
  for (;;) {
    collect_boundary();
    bool changed = false;
    for (HalfedgeHandle h : boundary_) {
      const VertexHandle u = mesh_.from_vertex_handle(h), w = mesh_.to_vertex_handle(h);
      if (orient2d(mesh_.point(u).data(), mesh_.point(w).data(), p.data()) != Orientation::Positive) {
        if (!remove_face(mesh_.face_handle(h))) return Refusal::NoCavity;
        changed = true;
        break;
      }
    }
    if (changed) continue;
    // Loop vertices: each the start of at most one boundary halfedge; every cavity vertex on the loop.
    if (vertex_count_.size() < mesh_.n_vertices()) vertex_count_.resize(mesh_.n_vertices() + 64, 0);
    scratch_vertices_.clear();
    VertexHandle bad;
    for (HalfedgeHandle h : boundary_) {
      const VertexHandle u = mesh_.from_vertex_handle(h);
      if (++vertex_count_[static_cast<std::size_t>(u.idx())] == 2 && !bad.is_valid()) bad = u;
      scratch_vertices_.push_back(u);
    }
    if (split_.is_valid()) {  // the open chain ends at the split edge's first vertex
      const VertexHandle a = mesh_.from_vertex_handle(split_);
      ++vertex_count_[static_cast<std::size_t>(a.idx())];
      scratch_vertices_.push_back(a);
    }
    // p sees every loop edge, so the loops cannot surround a hole (the angles the edges subtend at
    // p would sum to 0 or -2 pi, not more): the cavity is a disk, and Euler's formula gives
    // loop vertices = faces + 2 - 2 (inner vertices). A loop of k + 2 vertices has none inside.
    if (!bad.is_valid() && scratch_vertices_.size() != cavity_.size() + 2) {
      for (FaceHandle f : cavity_) {
        HalfedgeHandle h = mesh_.halfedge_handle(f);
        for (int k = 0; k < 3; ++k, h = mesh_.next_halfedge_handle(h)) {
          const VertexHandle v = mesh_.to_vertex_handle(h);
          if (vertex_count_[static_cast<std::size_t>(v.idx())] == 0 && !bad.is_valid()) bad = v;
        }
      }
    }
    for (VertexHandle v : scratch_vertices_) vertex_count_[static_cast<std::size_t>(v.idx())] = 0;
    if (!bad.is_valid()) break;
    // Remove a non-seed cavity face at the offending vertex.
    FaceHandle victim;
    for (FaceHandle f : mesh_.vf_range(bad))
      if (in_cavity(f) && f != seed_ && f != partner_) { victim = f; break; }
    if (!victim.is_valid() || !remove_face(victim)) return Refusal::NoCavity;
  }
  found_ = true;
  return Refusal::None;
}

HalfedgeHandle CavityInserter::encroached_boundary_edge(const Vec3& p) const {
  for (HalfedgeHandle h : boundary_) {
    if (!mesh_.is_constrained(mesh_.edge_handle(h))) continue;
    const Vec3& a = mesh_.point(mesh_.from_vertex_handle(h));
    const Vec3& b = mesh_.point(mesh_.to_vertex_handle(h));
    if (in_diametral_circle(a.data(), b.data(), p.data()) == Orientation::Positive) return h;
  }
  return HalfedgeHandle();
}

const std::vector<std::int64_t>& CavityInserter::cavity_ids() {
  cavity_ids_.clear();
  for (FaceHandle f : cavity_)
    for (VertexHandle v : mesh_.fv_range(f)) cavity_ids_.push_back(mesh_.id(v));
  return cavity_ids_;
}

bool CavityInserter::on_perimeter(HalfedgeHandle h) const {
  if (h == split_) return true;
  const FaceHandle g = mesh_.face_handle(mesh_.opposite_halfedge_handle(h));
  return !g.is_valid() || !in_cavity(g);
}

// The cavity is a disk of k faces whose m = k + 2 perimeter edges (the split edge included) hold every
// one of its vertices (find_cavity made sure), so it has k - 1 interior edges (Euler: V = m,
// E = m + k - 1, F = k). The fan has m spokes and m triangles (m - 1 in split mode): the k faces and
// k - 1 interior edges (and the split edge) are relinked in place as fan elements, and only the
// missing ones are appended (2 faces and 3 edges; split mode 1 face and 2 edges). Nothing is deleted.
//
//            u_{i+1}                 perimeter halfedge e_i = u_i -> u_{i+1}, triangle T_i:
//            /  ^  \                   e_i -> in_i -> out_i, with in_i = u_{i+1} -> v
//        in_i  e_i  ...                and out_i = v -> u_i; spoke_in_[i] is the halfedge u_i -> v
//          v   |                       (out_i is its opposite).
//        out_i |
//            \ u_i
void CavityInserter::retriangulate(VertexHandle v) {
  TriMeshEditor edit(mesh_);
  const std::size_t k = cavity_.size();
  ElementPatch<TriMesh> patch(mesh_);  // the element fields: the cavity's triangles become the fan's
  for (FaceHandle f : cavity_) patch.add_old(f.idx());
  // 1. The perimeter in order (ccw, the cavity on its left), from the split edge a->b in split mode:
  //    boundary_ holds it unordered, and the successor of a halfedge is the one starting where it
  //    ends (every loop vertex starts one, find_cavity made sure; vertex_count_, all 0 between
  //    calls, maps a vertex to 1 + the position of the halfedge it starts). In split mode the chain
  //    ends at a, which starts no halfedge of boundary_: the split edge closes the loop.
  perimeter_.clear();
  perimeter_vertices_.clear();
  perimeter_regions_.clear();
  for (std::size_t i = 0; i < boundary_.size(); ++i)
    vertex_count_[static_cast<std::size_t>(mesh_.from_vertex_handle(boundary_[i]).idx())] = static_cast<int>(i + 1);
  const HalfedgeHandle first = split_.is_valid() ? split_ : boundary_.front();
  HalfedgeHandle h = first;
  do {
    perimeter_.push_back(h);
    perimeter_vertices_.push_back(mesh_.from_vertex_handle(h));
    perimeter_regions_.push_back(mesh_.region(mesh_.face_handle(h)));  // the region of T_i (step 4)
    EVOMESH_ASSERT_MSG(perimeter_.size() <= k + 2, "the cavity is not a disk with every vertex on its perimeter");
    const int next = vertex_count_[static_cast<std::size_t>(mesh_.to_vertex_handle(h).idx())];
    EVOMESH_ASSERT_MSG(next > 0 || split_.is_valid(), "the cavity's boundary is not a closed loop");
    h = next > 0 ? boundary_[static_cast<std::size_t>(next - 1)] : split_;
  } while (h != first);
  for (VertexHandle u : perimeter_vertices_) vertex_count_[static_cast<std::size_t>(u.idx())] = 0;
  const std::size_t m = perimeter_.size();
  EVOMESH_ASSERT_MSG(m == k + 2, "the cavity is not a disk with every vertex on its perimeter");
  int split_tag = 0, split_curve = -1;
  const HalfedgeHandle along = split_.is_valid() ? split_ : interface_split_;
  VertexHandle split_a, split_b;  // an interface split: the ends of the edge, whose spokes are its halves
  if (along.is_valid()) {
    split_tag = mesh_.tag(mesh_.edge_handle(along));
    split_curve = mesh_.curve(mesh_.edge_handle(along));
  }
  if (interface_split_.is_valid()) {
    split_a = mesh_.from_vertex_handle(interface_split_);
    split_b = mesh_.to_vertex_handle(interface_split_);
  }

  // 2. The edges to reuse as spokes: the split edge, then the cavity's interior edges (once each).
  spare_edges_.clear();
  HalfedgeHandle outer_prev, outer_next;  // split mode: the domain boundary around the split edge
  if (split_.is_valid()) {
    const HalfedgeHandle outer = mesh_.opposite_halfedge_handle(split_);
    outer_prev = mesh_.prev_halfedge_handle(outer);
    outer_next = mesh_.next_halfedge_handle(outer);
    spare_edges_.push_back(mesh_.edge_handle(split_));
  }
  for (FaceHandle f : cavity_) {
    const HalfedgeHandle g0 = mesh_.halfedge_handle(f);
    const HalfedgeHandle g1 = mesh_.next_halfedge_handle(g0);
    const HalfedgeHandle g2 = mesh_.next_halfedge_handle(g1);
    for (HalfedgeHandle g : {g0, g1, g2})
      if ((g.idx() & 1) == 0 && !on_perimeter(g)) spare_edges_.push_back(mesh_.edge_handle(g));
  }
  EVOMESH_ASSERT(spare_edges_.size() == (split_.is_valid() ? k : k - 1));
  for (FaceHandle f : cavity_) mark_[static_cast<std::size_t>(f.idx())] = 0;

  // 3. The spokes u_i -> v: reused edges get both ends rewritten, the rest are appended.
  spoke_in_.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    const VertexHandle u = perimeter_vertices_[i];
    HalfedgeHandle in;
    if (i < spare_edges_.size()) {
      in = mesh_.halfedge_handle(spare_edges_[i], 0);
      edit.set_vertex_handle(in, v);
      edit.set_vertex_handle(mesh_.opposite_halfedge_handle(in), u);
    } else {
      in = edit.new_edge(u, v);
    }
    spoke_in_[i] = in;
    const EdgeHandle e = mesh_.edge_handle(in);
    // a-v and b-v: the split edge's halves (in split mode the first two spokes)
    const bool halves = split_.is_valid() ? i < 2 : (interface_split_.is_valid() && (u == split_a || u == split_b));
    mesh_.set_tag(e, halves ? split_tag : 0);
    mesh_.set_curve(e, halves ? split_curve : -1);
  }

  // 4. The triangles T_i = (u_i, u_{i+1}, v): the cavity's faces first, then new ones. In split mode
  //    the split edge a->b is e_0 and has no triangle: a-v and v-b become domain boundary edges.
  new_faces_.clear();
  const std::size_t i0 = split_.is_valid() ? 1 : 0;
  for (std::size_t i = i0; i < m; ++i) {
    const std::size_t slot = i - i0;
    const FaceHandle f = slot < k ? cavity_[slot] : edit.new_face();
    const HalfedgeHandle e = perimeter_[i];
    const HalfedgeHandle in = spoke_in_[(i + 1) % m];
    const HalfedgeHandle out = mesh_.opposite_halfedge_handle(spoke_in_[i]);
    edit.set_next_halfedge_handle(e, in);
    edit.set_next_halfedge_handle(in, out);
    edit.set_next_halfedge_handle(out, e);
    edit.set_face_handle(e, f);
    edit.set_face_handle(in, f);
    edit.set_face_handle(out, f);
    edit.set_halfedge_handle(f, out);  // as OpenMesh's add_face(u_i, u_{i+1}, v) does
    mesh_.set_region(f, perimeter_regions_[i]);
    new_faces_.push_back(f);
  }
  cavity_.clear();
  fan_ids_.clear();
  for (FaceHandle f : new_faces_) fan_ids_.push_back(f.idx());
  patch.finish(fan_ids_.data(), static_cast<int>(fan_ids_.size()));

  // 5. The new vertex's outgoing halfedge (on the domain boundary in split mode: v -> a), the domain
  //    boundary loop through b -> v -> a in split mode, and the perimeter vertices' outgoing
  //    halfedges where theirs was relinked (a boundary vertex keeps its boundary halfedge).
  if (split_.is_valid()) {
    const HalfedgeHandle b_to_v = spoke_in_[1];
    const HalfedgeHandle v_to_a = mesh_.opposite_halfedge_handle(spoke_in_[0]);
    edit.set_boundary(b_to_v);
    edit.set_boundary(v_to_a);
    edit.set_next_halfedge_handle(outer_prev, b_to_v);
    edit.set_next_halfedge_handle(b_to_v, v_to_a);
    edit.set_next_halfedge_handle(v_to_a, outer_next);
    edit.set_halfedge_handle(v, v_to_a);
    mesh_.set_vertex_curve(v, split_curve);
  } else {
    edit.set_halfedge_handle(v, mesh_.opposite_halfedge_handle(spoke_in_[0]));
    if (interface_split_.is_valid()) mesh_.set_vertex_curve(v, split_curve);
  }
  for (std::size_t i = 0; i < m; ++i) {
    const VertexHandle u = perimeter_vertices_[i];
    const HalfedgeHandle hu = mesh_.halfedge_handle(u);
    if (!mesh_.face_handle(hu).is_valid() && mesh_.from_vertex_handle(hu) == u) continue;
    edit.set_halfedge_handle(u, spoke_in_[i]);
  }
}

namespace {

// The image of p under the similarity of the plane (a rotation, a scaling, a translation) that
// carries the ends a and b of a split edge to their values of vertex field i (FieldInfo::
// boundary_map): in complex numbers X(p) = X_a + (X_b - X_a) / (b - a) (p - a). It is the chord's
// interpolation on the chord and exact for any rigid motion of the edge off it; z along the chord.
Vec3 similar_image(const TriMesh& mesh, VertexHandle a, VertexHandle b, const Vec3& p, int i) {
  const Vec3 &xa = mesh.point(a), &xb = mesh.point(b), Xa = mesh.field(a, i), Xb = mesh.field(b, i);
  const double dx = xb[0] - xa[0], dy = xb[1] - xa[1], dX = Xb[0] - Xa[0], dY = Xb[1] - Xa[1];
  const double length2 = dx * dx + dy * dy;  // > 0: an edge of the mesh
  const double re = (dX * dx + dY * dy) / length2, im = (dY * dx - dX * dy) / length2;
  const double qx = p[0] - xa[0], qy = p[1] - xa[1];
  const double t = std::clamp((qx * dx + qy * dy) / length2, 0.0, 1.0);
  return Vec3(Xa[0] + re * qx - im * qy, Xa[1] + im * qx + re * qy, Xa[2] + t * (Xb[2] - Xa[2]));
}

}  // namespace

VertexHandle CavityInserter::insert(const Vec3& p) {
  EVOMESH_ASSERT_MSG(found_ && p == point_, "insert() needs a successful find_cavity() for the same point");
  found_ = false;

  // The barycentric weights of p in face f (unclamped: outside f, its linear extension); false for
  // a degenerate face.
  auto weights_in = [&](FaceHandle f, VertexHandle (&vs)[3], double (&ws)[3]) {
    int k = 0;
    for (VertexHandle x : mesh_.fv_range(f)) vs[k++] = x;
    const Vec3 &a = mesh_.point(vs[0]), &b = mesh_.point(vs[1]), &c = mesh_.point(vs[2]);
    const double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (area == 0.0) return false;
    ws[0] = ((b[0] - p[0]) * (c[1] - p[1]) - (b[1] - p[1]) * (c[0] - p[0])) / area;
    ws[1] = ((c[0] - p[0]) * (a[1] - p[1]) - (c[1] - p[1]) * (a[0] - p[0])) / area;
    ws[2] = 1.0 - ws[0] - ws[1];
    return true;
  };

  // Interpolation weights of p: barycentric in the seed (split mode: along the split edge).
  VertexHandle wv[3];
  double w[3] = {0, 0, 0};
  int n_w = 0;
  const HalfedgeHandle along = split_.is_valid() ? split_ : interface_split_;
  if (along.is_valid()) {
    wv[0] = mesh_.from_vertex_handle(along);
    wv[1] = mesh_.to_vertex_handle(along);
    const Vec3 d = mesh_.point(wv[1]) - mesh_.point(wv[0]);
    const double t = std::clamp(((p - mesh_.point(wv[0])) | d) / (d | d), 0.0, 1.0);
    w[0] = 1 - t;
    w[1] = t;
    n_w = 2;
  } else {
    weights_in(seed_, wv, w);
    double sum = 0;
    for (double& x : w) { x = std::max(0.0, x); sum += x; }
    for (double& x : w) x /= sum;
    n_w = 3;
  }
  int nearest = 0;
  for (int k = 1; k < n_w; ++k)
    if (w[k] > w[nearest]) nearest = k;
  double rho = 0;
  for (int k = 0; k < n_w; ++k) rho += w[k] * mesh_.rho(wv[k]);

  // The fields of space on a split: a point on the true curve lies off the chord, so the linear
  // extension of the triangle beside the edge gives the value a linear field has there; rho,
  // MoveWithVertex (a material quantity of the edge: a rigidly moved body's velocity stays exact)
  // and KeepSurvivor keep the weights along the chord.
  VertexHandle fv[3] = {wv[0], wv[1], wv[2]};
  double fw[3] = {w[0], w[1], w[2]};
  int n_fw = n_w;
  if (along.is_valid()) {
    FaceHandle beside = mesh_.face_handle(along);
    if (!beside.is_valid()) beside = mesh_.face_handle(mesh_.opposite_halfedge_handle(along));
    VertexHandle bv[3];
    double bw[3];
    if (beside.is_valid() && weights_in(beside, bv, bw)) {
      for (int k = 0; k < 3; ++k) {
        fv[k] = bv[k];
        fw[k] = bw[k];
      }
      n_fw = 3;
    }
  }

  // The new vertex's fields are written in place, any number of them: the old vertices' values are
  // read through their handles, which new_vertex does not invalidate (it may move the property
  // arrays, so no reference into them is held across it).
  const VertexHandle v = mesh_.new_vertex(p);
  mesh_.set_rho(v, rho);
  for (int i = 0; i < mesh_.n_fields(); ++i) {
    switch (mesh_.field_info(i).rule) {
      case TransferRule::Interpolate: {  // a field of space: its value at p
        Vec3 x(0, 0, 0);
        for (int k = 0; k < n_fw; ++k) x += fw[k] * mesh_.field(fv[k], i);
        if (along.is_valid() && mesh_.field_info(i).boundary_map) x = similar_image(mesh_, wv[0], wv[1], p, i);
        mesh_.field(v, i) = x;
        break;
      }
      case TransferRule::MoveWithVertex: {  // a material quantity: from the split edge's ends
        Vec3 x(0, 0, 0);
        for (int k = 0; k < n_w; ++k) x += w[k] * mesh_.field(wv[k], i);
        mesh_.field(v, i) = x;
        break;
      }
      case TransferRule::KeepSurvivor: mesh_.field(v, i) = mesh_.field(wv[nearest], i); break;
      case TransferRule::Recompute: mesh_.field(v, i) = Vec3(0, 0, 0); break;
    }
  }
  retriangulate(v);
  split_ = HalfedgeHandle();
  interface_split_ = HalfedgeHandle();
  partner_ = FaceHandle();
  return v;
}

}  // namespace evomesh::core2d
