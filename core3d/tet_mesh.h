// The one 3D mesh type of evomesh: tetrahedra on flat arrays (OpenMesh stays planar).
//
// Conventions
//  - tet2vert[t] = {v0, v1, v2, v3}, positively oriented: orient3d(v0, v1, v2, v3) == Positive, i.e.
//    det[v1 - v0, v2 - v0, v3 - v0] > 0 (a right-handed tetrahedron, the paper's |T_0| > 0, eq 14).
//  - Face i of a tetrahedron is the face opposite vertex i; kFaceVertices[i] lists its local vertices
//    in the order whose right-hand normal points OUT of the tetrahedron:
//        face 0: (1 2 3)   face 1: (0 3 2)   face 2: (0 1 3)   face 3: (0 2 1)
//  - tet2tet[t][i] is the neighbour across face i: an index >= 0 for a tetrahedron, or a negative
//    value encoding a boundary face, boundary_face_of(value) = -1 - value. A valid mesh has no other
//    values: every face of the boundary is a BoundaryFace, tagged (0 when the file gave no tag).
//  - BoundaryFace::v is ordered with its right-hand normal pointing out of the domain.
//  - Deleted tetrahedra have tet2vert[t] == {-1, -1, -1, -1} and sit on a free list; add_tet reuses
//    their slots (last deleted first) and compact() removes them between passes (STYLE rule 11).
//  - A freshly added tetrahedron has every neighbour kNoNeighbour until the operator links it; the
//    checker reports a face left so. Operators link faces with set_neighbour (one side) or
//    link_faces (both sides), and boundary faces with set_boundary_face, which also updates the
//    face's (tet, local) record: a boundary face always names the live tetrahedron it bounds.
//  - vertex_tet(v) is a live tetrahedron holding v (a seed for walks and stars). add_tet and
//    set_tet_vertex make each corner they name point at the tetrahedron, so an operator that replaces
//    a set of tetrahedra by another set with the same vertices keeps every seed current; the edge
//    collapse (core3d/edge_collapse.h) reseeds the vertices whose seed it removes.
//  - Vertices are deleted only by the edge collapse: delete_vertex marks the slot (is_vertex_deleted),
//    which keeps its index, coordinates and attributes until compact() removes it. n_vertices()
//    counts slots, deleted ones included (as n_tet_slots() does for tetrahedra); n_live_vertices()
//    counts the others. A deleted vertex belongs to no tetrahedron and no boundary face; new vertices
//    are always appended (their slots are not reused), so a vertex index is stable until compact().
//  - Boundary faces are kept dense: remove_boundary_face moves the last face into the hole (and
//    relinks its tetrahedron), so it invalidates the index of the last face only.
//  - Interfaces (issue 17): where two regions meet the mesh is cut. The two tetrahedra on a face
//    between regions are not neighbours: each sees a boundary face of its own, outward for it, and
//    the two faces are twins (BoundaryFace::twin names the other, with the same vertices in the
//    opposite order and the same tag). So every operator that stops at the boundary stops at an
//    interface: a cavity, a swap and a walk never cross it, and each region's boundary (its outer
//    faces and its side of the interfaces) is a closed surface. The walks that gather the star of a
//    vertex or an edge (vertex_star, edge_star) step across a twin to the other side, so the
//    operators that change an interface vertex or edge (split, collapse) change both sides alike.
//    A face is an interface face when twin >= 0; of a pair, the one with the smaller index is its
//    "primary" face (written to files, counted once).
//
// Attributes, as in 2D: per vertex rho (a target edge length), a stable id that survives compaction
// and any number of named user fields (FieldInfo: name, components, transfer rule); per boundary
// face its tag; per tetrahedron its region (the element's physical tag).
#pragma once

#include "common/field_set.h"
#include "common/point.h"
#include "io/mesh_data.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace evomesh::core3d {

using evomesh::Point3;  // (common/point.h)

constexpr int kFaceVertices[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

/// Neighbour value for boundary face f, and back.
constexpr int encode_boundary_face(int f) { return -1 - f; }
constexpr int boundary_face_of(int neighbour) { return -1 - neighbour; }
constexpr bool is_tet(int neighbour) { return neighbour >= 0; }
/// The neighbour value of a face not linked yet (neither a tetrahedron nor a valid boundary face).
constexpr int kNoNeighbour = -2147483647 - 1;

struct BoundaryFace {
  std::array<int, 3> v{};  // outward orientation
  int tag = 0;
  int tet = -1;            // the tetrahedron it bounds
  int local = -1;          // which face of that tetrahedron
  int twin = -1;           // on an interface: the other side's face (-1 on the outer boundary)
};

/// The exact shape a boundary tag lies on (core3d/boundary_surface.h has the projections). Faceted
/// has no geometry of its own: the tag's surface is its faces as they are (the input's facets).
enum class SurfaceKind { None, Plane, Sphere, Cylinder, Faceted };
struct SurfaceShape {
  SurfaceKind kind = SurfaceKind::None;
  Point3 point{0, 0, 0};  // Plane: a point of it; Sphere: the centre; Cylinder: a point of the axis
  Point3 axis{0, 0, 1};   // Plane: the unit normal; Cylinder: the unit axis direction
  double radius = 0.0;    // Sphere, Cylinder
  static SurfaceShape plane(const Point3& p, const Point3& n) { SurfaceShape s; s.kind = SurfaceKind::Plane; s.point = p; s.axis = n; return s; }
  static SurfaceShape sphere(const Point3& c, double r) { SurfaceShape s; s.kind = SurfaceKind::Sphere; s.point = c; s.radius = r; return s; }
  static SurfaceShape cylinder(const Point3& p, const Point3& a, double r) { SurfaceShape s; s.kind = SurfaceKind::Cylinder; s.point = p; s.axis = a; s.radius = r; return s; }
  static SurfaceShape faceted() { SurfaceShape s; s.kind = SurfaceKind::Faceted; return s; }
};

struct BuildOptions {
  bool reorient = false;  // a consistently negative mesh is reversed instead of refused
};

class TetMesh {
public:
  /// Builds the mesh from a neutral element list. Throws InputError naming the file, line and element
  /// for anything that is not a valid tetrahedral mesh: invalid or repeated nodes, a zero-volume or
  /// negative tetrahedron (unless options.reorient and every one is negative), a face shared by more
  /// than two tetrahedra, overlapping tetrahedra, a boundary edge of a region not shared by exactly
  /// two of its boundary faces, duplicate vertices, a boundary triangle that is not a face of the
  /// mesh. When every tetrahedron is negative the error's reason() is ConsistentlyReversed
  /// (options.reorient would have reversed the mesh). Every face between tetrahedra of two regions
  /// becomes an interface (a twin pair, tagged by the file's triangle on it). Warnings (untagged
  /// boundary or interface faces, triangles inside a region ignored, a reversal) are appended to
  /// `warnings`.
  static TetMesh from_data(const MeshData& data, std::vector<std::string>& warnings, const BuildOptions& options = {});
  MeshData to_data() const;

  // --- counts -----------------------------------------------------------------------------------
  std::size_t n_vertices() const { return points_.size(); }  // including deleted ones
  std::size_t n_live_vertices() const { return points_.size() - n_deleted_vertices_; }
  std::size_t n_tet_slots() const { return tet2vert_.size(); }  // including deleted ones
  std::size_t n_tets() const { return tet2vert_.size() - free_tets_.size(); }
  std::size_t n_boundary_faces() const { return boundary_faces_.size(); }

  // --- geometry and connectivity ----------------------------------------------------------------
  const Point3& point(int v) const { return points_[static_cast<std::size_t>(v)]; }
  void set_point(int v, const Point3& p) { points_[static_cast<std::size_t>(v)] = p; }
  const std::vector<Point3>& points() const { return points_; }
  const std::array<int, 4>& tet(int t) const { return tet2vert_[static_cast<std::size_t>(t)]; }
  const std::array<int, 4>& neighbours(int t) const { return tet2tet_[static_cast<std::size_t>(t)]; }
  bool is_deleted(int t) const { return tet2vert_[static_cast<std::size_t>(t)][0] < 0; }
  bool is_vertex_deleted(int v) const { return vertex_deleted_[static_cast<std::size_t>(v)] != 0; }
  const BoundaryFace& boundary_face(int f) const { return boundary_faces_[static_cast<std::size_t>(f)]; }
  const std::vector<BoundaryFace>& boundary_faces() const { return boundary_faces_; }
  int region(int t) const { return tet_region_[static_cast<std::size_t>(t)]; }
  /// The other side's face of interface face f (-1 for a face of the outer boundary).
  int twin(int f) const { return boundary_faces_[static_cast<std::size_t>(f)].twin; }
  bool is_interface_face(int f) const { return twin(f) >= 0; }
  /// Whether face f is the one of its pair written and counted (an outer face always is).
  bool is_primary_face(int f) const { return twin(f) < 0 || f < twin(f); }
  /// The number of interface face pairs.
  std::size_t n_interface_faces() const;

  // --- attributes -------------------------------------------------------------------------------
  std::int64_t id(int v) const { return vertex_id_[static_cast<std::size_t>(v)]; }
  /// A kept vertex is never removed and never moved (no collapse removes or moves it, no smoothing or
  /// projection moves it); a frozen vertex is kept, is a corner of the boundary classification
  /// (core3d/features.h), and no boundary edge between two frozen vertices is split, no boundary face
  /// of three is swapped. The distributed layer freezes the interface between two ranks' parts
  /// (distributed/distributed_adaptation.h); neither by default.
  /// A pinned vertex is kept, and no boundary edge between two pinned (or frozen) vertices is split,
  /// but its boundary faces may be swapped where they are coplanar (the dynamic cycle's rigid
  /// surfaces, DynamicCycleOptions::keep_rigid_surfaces: a sliver on a flat face stays removable).
  bool is_kept(int v) const { return frozen_[static_cast<std::size_t>(v)] != 0; }
  bool is_frozen(int v) const { return frozen_[static_cast<std::size_t>(v)] == 2; }
  bool is_pinned(int v) const { return frozen_[static_cast<std::size_t>(v)] >= 2; }
  void set_pinned(int v, bool p) { frozen_[static_cast<std::size_t>(v)] = p ? 3 : 0; }
  void set_kept(int v, bool k) { auto& f = frozen_[static_cast<std::size_t>(v)]; f = k ? std::max<std::uint8_t>(f, 1) : 0; }
  void set_frozen(int v, bool f) { frozen_[static_cast<std::size_t>(v)] = f ? 2 : 0; }
  double rho(int v) const { return rho_[static_cast<std::size_t>(v)]; }
  void set_rho(int v, double r) { rho_[static_cast<std::size_t>(v)] = r; }
  bool has_rho() const { return has_rho_; }
  void set_has_rho(bool h) { has_rho_ = h; }
  const std::map<int, std::string>& tag_names() const { return tag_names_; }
  void set_tag_name(int tag, const std::string& name) { tag_names_[tag] = name; }
  /// The exact shape of the boundary faces tagged `tag` (kind None when none was set). Shapes are
  /// per tag, so they survive every operator and compaction; files do not carry them.
  SurfaceShape surface(int tag) const {
    auto it = surfaces_.find(tag);
    return it == surfaces_.end() ? SurfaceShape{} : it->second;
  }
  void set_surface(int tag, const SurfaceShape& shape) { surfaces_[tag] = shape; }
  const std::map<int, SurfaceShape>& surfaces() const { return surfaces_; }

  int n_fields() const { return static_cast<int>(fields_.size()); }
  const FieldInfo& field_info(int i) const { return fields_[static_cast<std::size_t>(i)]; }
  /// How field i travels from now on (a field read from a file starts as Interpolate).
  void set_field_rule(int i, TransferRule rule) { fields_[static_cast<std::size_t>(i)].rule = rule; }
  int add_field(const FieldInfo& info);
  int find_field(const std::string& name) const;
  /// Removes field i (the indices of the fields after it shift down by one).
  void remove_field(int i);
  /// Component c of field i at vertex v (fields are stored with 3 components per vertex).
  double field(int v, int i, int c) const { return field_values_[static_cast<std::size_t>(i)][3 * static_cast<std::size_t>(v) + static_cast<std::size_t>(c)]; }
  double& field(int v, int i, int c) { return field_values_[static_cast<std::size_t>(i)][3 * static_cast<std::size_t>(v) + static_cast<std::size_t>(c)]; }

  // Element fields and stable element ids (as TriMesh's): values per tetrahedron slot, moved by
  // compact(); how they travel is ElementRule (common/field_set.h), applied by
  // common/element_transfer.h in every operator.
  int n_element_fields() const { return static_cast<int>(element_fields_.size()); }
  const ElementFieldInfo& element_field_info(int i) const { return element_fields_[at(i)]; }
  void set_element_field_rule(int i, ElementRule rule) { element_fields_[at(i)].rule = rule; }
  int add_element_field(const ElementFieldInfo& info);
  int find_element_field(const std::string& name) const;
  void remove_element_field(int i);
  double element_field(int t, int i, int c) const { return element_values_[at(i)][3 * at(t) + at(c)]; }
  double& element_field(int t, int i, int c) { return element_values_[at(i)][3 * at(t) + at(c)]; }
  /// The stable identity of tetrahedron t (survives compaction and movement; add_tet and an operator
  /// that reshapes a tetrahedron give a fresh one).
  std::int64_t element_id(int t) const { return element_id_[at(t)]; }
  std::int64_t next_element_id() const { return next_element_id_; }
  void assign_element_id(int t) { element_id_[at(t)] = next_element_id_++; }
  /// The neighbours of tetrahedron e and theirs (across faces, never across a boundary or interface
  /// face: e's side of an interface), e first, each once, written to `out`: the stencil of a
  /// reconstruction (common/element_transfer.h), at most 17 tetrahedra. With `wide`, every
  /// tetrahedron of e's side that shares a vertex with e (some 50 to 100: where the narrow stencil
  /// is flat, at a corner of the boundary).
  void elements_near(int e, std::vector<int>& out, bool wide = false) const;

  /// The four corner points of tetrahedron t.
  std::array<Point3, 4> tet_points(int t) const;

  // --- the interface of the generic drivers (common/simplex_mesh.h), the same as TriMesh's ----------
  static constexpr int dim = 3;
  std::size_t n_vertex_slots() const { return n_vertices(); }
  std::size_t n_element_slots() const { return n_tet_slots(); }
  std::size_t n_elements() const { return n_tets(); }
  bool is_vertex_live(int v) const { return !is_vertex_deleted(v); }
  bool is_element_live(int t) const { return !is_deleted(t); }
  const std::array<int, 4>& element_vertices(int t) const { return tet(t); }
  /// The signed volume of tetrahedron t (positive on a valid mesh).
  double element_measure(int t) const;
  int element_region(int t) const { return region(t); }
  const Point3& position(int v) const { return point(v); }
  void set_position(int v, const Point3& p) { set_point(v, p); }
  /// visit(face.v, face.tag) for every face of the outer boundary, in order.
  template <class Visit>
  void for_each_boundary_facet(Visit&& visit) const {
    for (const BoundaryFace& face : boundary_faces_)
      if (face.twin < 0) visit(face.v, face.tag);
  }
  /// The same for every constrained face: the outer boundary and, once per pair, the interfaces.
  template <class Visit>
  void for_each_constrained_facet(Visit&& visit) const {
    for (std::size_t f = 0; f < boundary_faces_.size(); ++f)
      if (boundary_faces_[f].twin < 0 || static_cast<int>(f) < boundary_faces_[f].twin) visit(boundary_faces_[f].v, boundary_faces_[f].tag);
  }

  // --- mutation (the operators of core3d: vertex_insert, face_swap, edge_swap, edge_collapse) -----
  /// A live tetrahedron holding vertex v, kept current by every operator (-1 before the vertex has
  /// a tetrahedron).
  int vertex_tet(int v) const { return vertex_tet_[static_cast<std::size_t>(v)]; }
  /// Appends a vertex at p with a fresh stable id, rho 0 and every field 0; returns its index.
  int add_vertex(const Point3& p);
  /// Adds tetrahedron v (positively oriented: the caller decides it with orient3d) in region
  /// `region`, in a free slot when there is one; its neighbours are kNoNeighbour. Returns its index.
  int add_tet(const std::array<int, 4>& v, int region = 0);
  /// Deletes tetrahedron t (its slot goes on the free list). Neighbours naming t and a boundary face
  /// recording t are the caller's to relink before the mesh is checked.
  void delete_tet(int t);
  /// Replaces corner `local` of live tetrahedron t by vertex v in place (the edge collapse moves the
  /// tetrahedra of the removed vertex onto the survivor this way): the neighbours stay, v's seed
  /// becomes t. The caller decides the orientation (orient3d) and updates the boundary faces of t.
  void set_tet_vertex(int t, int local, int v);
  /// Makes live tetrahedron t, which holds v (asserted), the seed of vertex v.
  void set_vertex_tet(int v, int t);
  /// Marks vertex v deleted (precondition, asserted where cheap: no live tetrahedron holds it; its seed
  /// is dropped). Its slot stays until compact().
  void delete_vertex(int v);
  /// Sets the value across face `local` of t (a tetrahedron index, encode_boundary_face(f) or
  /// kNoNeighbour), on t's side only.
  void set_neighbour(int t, int local, int neighbour) { tet2tet_[static_cast<std::size_t>(t)][static_cast<std::size_t>(local)] = neighbour; }
  /// The face (local index) of tetrahedron n whose neighbour is t; -1 when n does not name t.
  int face_towards(int n, int t) const {
    for (int j = 0; j < 4; ++j)
      if (tet2tet_[static_cast<std::size_t>(n)][static_cast<std::size_t>(j)] == t) return j;
    return -1;
  }
  /// Links face la of a and face lb of b both ways.
  void link_faces(int a, int la, int b, int lb) {
    set_neighbour(a, la, b);
    set_neighbour(b, lb, a);
  }
  /// Attaches boundary face f to face `local` of t, both ways (the face keeps its vertices, tag and
  /// orientation; they must be the same triangle as t's face, outward).
  void set_boundary_face(int t, int local, int f);
  /// Appends a boundary face with vertices v (outward) and tag `tag`, attached to no tetrahedron yet
  /// (tet = local = -1): the operator attaches it with set_boundary_face before the mesh is checked.
  /// Returns its index (the boundary split of core3d/edge_split.h adds one per split face).
  int add_boundary_face(const std::array<int, 3>& v, int tag);
  /// Makes boundary faces f and g twins (the two sides of one interface face: the same vertices in
  /// the opposite order, the same tag; asserted).
  void set_twins(int f, int g);
  /// Replaces the vertices of boundary face f (outward; its tag stays), e.g. when a split keeps one
  /// half of the face in the old slot. The caller reattaches it with set_boundary_face.
  void set_boundary_face_vertices(int f, const std::array<int, 3>& v);
  /// Removes boundary face f (the edge collapse removes the two faces on a collapsed boundary edge):
  /// the last face moves into slot f and its tetrahedron's neighbour value (and its twin's twin) is
  /// rewritten to name it there; the tetrahedron that face f bounded, if any, is the caller's to
  /// relink (or delete), and so is f's twin (the collapse removes both sides of an interface edge).
  /// Returns the former index of the moved face (== f when f was the last one).
  int remove_boundary_face(int f);
  /// Sets neighbour `value` across face `local` of t and, when it is a tetrahedron or a boundary
  /// face, makes it name t back: `back` is the face of that tetrahedron (ignored for a boundary face).
  void attach(int t, int local, int value, int back);
  /// Replaces the n_old tetrahedra `old_tets` (a connected set) by the n_new tetrahedra `new_tets`
  /// (positive, covering the same region, with the same outer faces): the old ones are deleted, the
  /// new ones linked to each other across their common faces and to the old set's outside
  /// neighbours and boundary faces (asserted: every outer face is matched). The new tetrahedra take
  /// the region of old_tets[0]; their indices are written to `created`. For the small sets of the
  /// swaps (quadratic search; no hashing).
  void replace_tets(const int* old_tets, int n_old, const std::array<int, 4>* new_tets, int n_new, int* created);
  /// Removes deleted tetrahedra and deleted vertices, keeping the order of the live ones. Returns
  /// old2new for tetrahedra (-1 for deleted slots); when `vertex_old2new` is given it receives the
  /// same map for vertices (-1 for deleted vertices; the identity when none was deleted). Stable ids,
  /// rho, fields, seeds and boundary faces follow. Invalidates tetrahedron and vertex indices held
  /// elsewhere (events name vertices by stable id, STYLE rule 11).
  std::vector<int> compact(std::vector<int>* vertex_old2new = nullptr);
  /// Recomputes every vertex_tet from scratch (after an external edit of the arrays).
  void rebuild_vertex_tets();

private:
  std::vector<Point3> points_;
  std::vector<std::int64_t> vertex_id_;
  std::vector<double> rho_;
  std::vector<std::uint8_t> frozen_;  // 0, 1 kept, 2 frozen
  std::vector<std::array<int, 4>> tet2vert_;
  std::vector<std::array<int, 4>> tet2tet_;
  std::vector<int> tet_region_;
  std::vector<int> free_tets_;
  std::vector<int> vertex_tet_;
  std::vector<char> vertex_deleted_;
  std::size_t n_deleted_vertices_ = 0;
  std::vector<BoundaryFace> boundary_faces_;
  std::vector<FieldInfo> fields_;
  std::vector<std::vector<double>> field_values_;
  std::vector<std::int64_t> element_id_;
  std::vector<ElementFieldInfo> element_fields_;
  std::vector<std::vector<double>> element_values_;
  std::int64_t next_element_id_ = 0;
  std::map<int, std::string> tag_names_;
  std::map<int, SurfaceShape> surfaces_;
  std::int64_t next_id_ = 0;
  bool has_rho_ = false;
};

}  // namespace evomesh::core3d
