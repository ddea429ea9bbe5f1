// The one 2D mesh type of evomesh: an OpenMesh half-edge triangle mesh with double points, plus the
// attributes that every operator of the paper carries.
//
// Conventions
//  - Points are OpenMesh::Vec3d with z == 0 (Vec2d breaks OpenMesh's edge lengths and I/O).
//  - Triangles are counter-clockwise: orient2d of their three vertices, in OpenMesh's face order,
//    is Positive. The validity checker (check.h) proves it with the exact predicate.
//  - Status attributes are on for vertices, edges, halfedges and faces: operators delete elements
//    and `compact()` (OpenMesh's garbage collection) removes them between passes.
//
// Attributes (OpenMesh properties, so they follow the elements through garbage collection):
//  - per edge: `tag` (the file's physical tag of a boundary edge or of an internal curve; 0 =
//    untagged) and `curve` (index into curves() of the curve a constrained edge lies on; -1 for the
//    other edges);
//  - per vertex: `is_corner` (the curve turns sharper than a set angle, two tags meet, or more than
//    two constrained edges meet: such a vertex never moves along a curve), `vertex_curve` (the curve
//    a non-corner constrained vertex lies on; -1 for the other vertices and corners), `rho` (the length density function of the
//    paper's section 3: a target edge length), `id` (a stable identity that survives compaction:
//    events and reports name vertices by it, never by handle), and any number of named user fields;
//  - per face: `region` (the element's own physical tag, 0 when none).
//
// Constraints: every operator holds the boundary edges and the interface edges as constraints. An
// interface edge is an interior edge between two regions, or an interior edge the file tagged (an
// internal curve: a material line, a crack path). A constrained edge is never swapped, never crossed
// by an insertion cavity, split on its curve (exact or Hermite) and collapsed only along itself, so
// every triangle keeps its region and every region its shape. A new triangle takes the region of the
// triangle it replaces.
//
// Curves: a maximal chain of constrained edges between corners (or a closed loop without one) is one
// BoundaryCurve, exact (segment, circle) or reconstructed (polyline with vertex normals). The
// boundary's curves come first (in the order of its loops), then the interfaces'.
//
// The public API, and where mutation happens. TriMesh inherits OpenMesh privately, because
// OpenMesh's mutators know nothing of the attributes above (add_vertex gives no id, garbage_collection
// no old2new map: tri_mesh_editor.h lists what each one would break). Public are:
//  - OpenMesh's read API, re-exposed by name below: counts, handles, navigation, ranges and
//    circulators, points and edge geometry, status (read only), the legality checks is_flip_ok and
//    is_collapse_ok, reserve; and set_point, since moving a vertex bypasses no attribute;
//  - the attributes' own accessors, new_vertex (the only way to add a vertex) and compact (the only
//    garbage collection: it returns old2new, STYLE rule 11).
// Connectivity changes only in from_data and through the operators of core2d (edge_flip.h,
// edge_collapse.h, vertex_insert.h and what builds on them, the mesh builders rectangle_mesh.h and
// delaunay_mesher.h), which reach OpenMesh's mutators through the door of tri_mesh_editor.h and keep
// every attribute consistent; that header says how each one does it.
#pragma once

#include "common/point.h"
#include "core2d/boundary_curve.h"
#include "common/field_set.h"
#include "io/mesh_data.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace evomesh::core2d {

struct TriMeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
};

using OpenMeshTriMesh = OpenMesh::TriMesh_ArrayKernelT<TriMeshTraits>;
using VertexHandle = OpenMesh::VertexHandle;
using HalfedgeHandle = OpenMesh::HalfedgeHandle;
using EdgeHandle = OpenMesh::EdgeHandle;
using FaceHandle = OpenMesh::FaceHandle;

/// How a TriMesh is built from a MeshData.
struct BuildOptions {
  bool reorient = false;          // a consistently clockwise mesh is reversed instead of refused
  double corner_angle_deg = 30.0; // a boundary turn sharper than this makes a corner
};

class TriMesh : private OpenMeshTriMesh {
public:
  TriMesh();
  // Copies keep every attribute: OpenMesh copies its property containers index for index, so the
  // property handles stored here stay valid in the copy.
  TriMesh(const TriMesh& other) = default;
  TriMesh& operator=(const TriMesh& other) = default;

  // --- OpenMesh's read API (and set_point), re-exposed from the private base ----------------------
  // Moving a point bypasses no attribute, so set_point (and point's writable overload) stay public.
  // Everything here reads: OpenMesh's handles, iterators, ranges and circulators work unchanged.
  using OpenMeshTriMesh::Point;
  using OpenMeshTriMesh::n_vertices;
  using OpenMeshTriMesh::n_edges;
  using OpenMeshTriMesh::n_halfedges;
  using OpenMeshTriMesh::n_faces;
  using OpenMeshTriMesh::reserve;  // capacity only: no element is added
  using OpenMeshTriMesh::vertex_handle;
  using OpenMeshTriMesh::halfedge_handle;
  using OpenMeshTriMesh::edge_handle;
  using OpenMeshTriMesh::face_handle;
  using OpenMeshTriMesh::is_valid_handle;
  using OpenMeshTriMesh::next_halfedge_handle;
  using OpenMeshTriMesh::prev_halfedge_handle;
  using OpenMeshTriMesh::opposite_halfedge_handle;
  using OpenMeshTriMesh::ccw_rotated_halfedge_handle;
  using OpenMeshTriMesh::cw_rotated_halfedge_handle;
  using OpenMeshTriMesh::from_vertex_handle;
  using OpenMeshTriMesh::to_vertex_handle;
  using OpenMeshTriMesh::opposite_face_handle;
  using OpenMeshTriMesh::opposite_vh;
  using OpenMeshTriMesh::opposite_he_opposite_vh;
  using OpenMeshTriMesh::find_halfedge;
  using OpenMeshTriMesh::is_boundary;
  using OpenMeshTriMesh::is_isolated;
  using OpenMeshTriMesh::is_manifold;
  using OpenMeshTriMesh::valence;
  using OpenMeshTriMesh::is_flip_ok;
  // Not const in OpenMesh (it tags vertices as scratch, and clears them): it changes no
  // connectivity, geometry or attribute.
  using OpenMeshTriMesh::is_collapse_ok;
  using OpenMeshTriMesh::vertices;
  using OpenMeshTriMesh::halfedges;
  using OpenMeshTriMesh::edges;
  using OpenMeshTriMesh::faces;
  using OpenMeshTriMesh::all_vertices;
  using OpenMeshTriMesh::all_halfedges;
  using OpenMeshTriMesh::all_edges;
  using OpenMeshTriMesh::all_faces;
  using OpenMeshTriMesh::vertices_begin;
  using OpenMeshTriMesh::vertices_end;
  using OpenMeshTriMesh::halfedges_begin;
  using OpenMeshTriMesh::halfedges_end;
  using OpenMeshTriMesh::edges_begin;
  using OpenMeshTriMesh::edges_end;
  using OpenMeshTriMesh::faces_begin;
  using OpenMeshTriMesh::faces_end;
  using OpenMeshTriMesh::vv_range;
  using OpenMeshTriMesh::voh_range;
  using OpenMeshTriMesh::vih_range;
  using OpenMeshTriMesh::ve_range;
  using OpenMeshTriMesh::vf_range;
  using OpenMeshTriMesh::fv_range;
  using OpenMeshTriMesh::fh_range;
  using OpenMeshTriMesh::fe_range;
  using OpenMeshTriMesh::ff_range;
  using OpenMeshTriMesh::hl_range;
  using OpenMeshTriMesh::vf_begin;
  using OpenMeshTriMesh::vf_end;
  using OpenMeshTriMesh::point;
  using OpenMeshTriMesh::points;
  using OpenMeshTriMesh::set_point;
  using OpenMeshTriMesh::calc_edge_length;
  using OpenMeshTriMesh::calc_edge_sqr_length;
  using OpenMeshTriMesh::calc_edge_vector;
  using OpenMeshTriMesh::calc_edge_midpoint;
  using OpenMeshTriMesh::calc_face_centroid;
  /// Status, read only: deleting an element is an operator's work (tri_mesh_editor.h).
  const OpenMesh::Attributes::StatusInfo& status(VertexHandle v) const { return OpenMeshTriMesh::status(v); }
  const OpenMesh::Attributes::StatusInfo& status(HalfedgeHandle h) const { return OpenMeshTriMesh::status(h); }
  const OpenMesh::Attributes::StatusInfo& status(EdgeHandle e) const { return OpenMeshTriMesh::status(e); }
  const OpenMesh::Attributes::StatusInfo& status(FaceHandle f) const { return OpenMeshTriMesh::status(f); }

  /// Builds the mesh from a neutral element list. Throws InputError naming the file, the line and the
  /// element for anything that is not a valid planar triangulation: a node off the plane z = 0, a
  /// zero-area or clockwise triangle (unless options.reorient and every triangle is clockwise), a
  /// non-manifold edge or vertex, overlapping triangles, duplicate vertices, a boundary element
  /// that is not an edge. A tagged line element inside the domain makes its edge an internal curve
  /// (an interface, a constraint); the element tags are the triangles' regions. When every
  /// triangle is clockwise the error's reason() is ConsistentlyReversed (options.reorient would
  /// have reversed the mesh). Warnings (untagged boundary edges, ignored untagged interior lines, a
  /// reversal) are appended to `warnings`.
  static TriMesh from_data(const MeshData& data, std::vector<std::string>& warnings,
                           const BuildOptions& options = {});
  /// The neutral element list of the current mesh (deleted elements skipped): triangles with their
  /// regions, boundary edges and tagged interface edges with their tags, tag names, rho (as the
  /// point field "rho" when set) and the user fields.
  MeshData to_data() const;

  // --- vertices with stable identity -------------------------------------------------------------
  /// Adds a vertex with a fresh stable id, rho 0, no curve, not a corner, fields 0.
  VertexHandle new_vertex(const Vec3& p);
  std::int64_t id(VertexHandle v) const { return property(id_, v); }
  std::int64_t next_id() const { return next_id_; }

  // --- boundary attributes ------------------------------------------------------------------------
  int tag(EdgeHandle e) const { return property(tag_, e); }
  void set_tag(EdgeHandle e, int t) { property(tag_, e) = t; }
  int curve(EdgeHandle e) const { return property(curve_, e); }
  void set_curve(EdgeHandle e, int c) { property(curve_, e) = c; }
  bool is_corner(VertexHandle v) const { return property(corner_, v) != 0; }
  void set_corner(VertexHandle v, bool c) { property(corner_, v) = c ? 1 : 0; }
  int vertex_curve(VertexHandle v) const { return property(vertex_curve_, v); }
  void set_vertex_curve(VertexHandle v, int c) { property(vertex_curve_, v) = c; }
  int region(FaceHandle f) const { return property(region_, f); }
  void set_region(FaceHandle f, int r) { property(region_, f) = r; }
  /// A kept vertex is never removed and never moved: no collapse removes it or moves it. A frozen
  /// vertex is kept, and no split falls on a constrained edge between two frozen vertices. The
  /// distributed layer freezes the interface between two ranks' parts
  /// (distributed/distributed_adaptation.h) so that both sides keep it bit for bit, and keeps the
  /// vertices it adapted already; neither by default.
  bool is_kept(VertexHandle v) const { return property(frozen_, v) != 0; }
  bool is_frozen(VertexHandle v) const { return property(frozen_, v) == 2; }
  void set_kept(VertexHandle v, bool k) { property(frozen_, v) = k ? std::max<std::uint8_t>(property(frozen_, v), 1) : 0; }
  void set_frozen(VertexHandle v, bool f) { property(frozen_, v) = f ? 2 : 0; }

  const std::vector<BoundaryCurve>& curves() const { return curves_; }
  std::vector<BoundaryCurve>& curves() { return curves_; }
  const std::map<int, std::string>& tag_names() const { return tag_names_; }
  std::map<int, std::string>& tag_names() { return tag_names_; }

  /// An interior edge between two regions, or an interior edge with a tag (an internal curve).
  bool is_interface(EdgeHandle e) const {
    if (is_boundary(e)) return false;
    if (tag(e) != 0) return true;
    return region(face_handle(halfedge_handle(e, 0))) != region(face_handle(halfedge_handle(e, 1)));
  }
  /// A constraint of every operator: a boundary edge or an interface edge.
  bool is_constrained(EdgeHandle e) const { return is_boundary(e) || is_interface(e); }
  bool is_constrained(HalfedgeHandle h) const { return is_constrained(edge_handle(h)); }
  /// A vertex on a constrained edge (the boundary or an interface).
  bool is_constrained(VertexHandle v) const;
  /// How many constrained edges meet at v.
  int n_constrained_edges(VertexHandle v) const;

  /// Recomputes corners and curves from the tags, the regions and the geometry: a constrained vertex
  /// is a corner where two tags meet, where other than two constrained edges meet (an interface
  /// reaching the boundary, the end of an internal curve), or where its curve turns by more than
  /// corner_angle_deg; each chain between corners becomes a Polyline curve (exact descriptions are
  /// lost: built-in domains set their own).
  void detect_corners_and_curves(double corner_angle_deg = 30.0);
  /// The unit normal of the curve at a non-corner constrained vertex (the boundary or an
  /// interface), on the side of `side` (any vector not along the curve): the normal at v of the
  /// circle through v and its two neighbours on the curve, exact on a circle whatever the spacing
  /// (the discrete normal of Hermite interpolation, paper section 7; 0 at a vertex of other than
  /// two constrained edges).
  Vec3 curve_normal(VertexHandle v, const Vec3& side) const;

  // --- length density rho (paper section 3) -----------------------------------------------------
  double rho(VertexHandle v) const { return property(rho_, v); }
  void set_rho(VertexHandle v, double r) { property(rho_, v) = r; }
  bool has_rho() const { return has_rho_; }
  void set_has_rho(bool h) { has_rho_ = h; }

  // --- named user fields (per vertex) -------------------------------------------------------------
  int n_fields() const { return static_cast<int>(fields_.size()); }
  const FieldInfo& field_info(int i) const { return fields_[static_cast<std::size_t>(i)].info; }
  /// How field i travels from now on (a field read from a file starts as Interpolate).
  void set_field_rule(int i, TransferRule rule) { fields_[static_cast<std::size_t>(i)].info.rule = rule; }
  /// Adds a field (values 0); returns its index. A field of that name must not exist yet.
  int add_field(const FieldInfo& info);
  /// The index of the field called `name`, or -1.
  int find_field(const std::string& name) const;
  void remove_field(int i);
  const Vec3& field(VertexHandle v, int i) const { return property(fields_[static_cast<std::size_t>(i)].handle, v); }
  Vec3& field(VertexHandle v, int i) { return property(fields_[static_cast<std::size_t>(i)].handle, v); }

  // --- the interface of the generic drivers (common/simplex_mesh.h), the same as TetMesh's ----------
  static constexpr int dim = 2;
  std::size_t n_vertex_slots() const { return n_vertices(); }
  std::size_t n_element_slots() const { return n_faces(); }
  std::size_t n_elements() const { return n_live_faces(); }
  bool is_vertex_live(int v) const { return !status(VertexHandle(v)).deleted(); }
  bool is_element_live(int f) const { return !status(FaceHandle(f)).deleted(); }
  /// The three vertices of face f, counter-clockwise, in OpenMesh's face-vertex order (the to-vertex
  /// of halfedge_handle(f) first).
  std::array<int, 3> element_vertices(int f) const;
  /// The signed area of face f (positive on a valid mesh), from the origin of halfedge_handle(f).
  double element_measure(int f) const;
  int element_region(int f) const { return region(FaceHandle(f)); }
  Point3 position(int v) const {
    const Vec3& p = point(VertexHandle(v));
    return {p[0], p[1], p[2]};
  }
  void set_position(int v, const Point3& p) { set_point(VertexHandle(v), Vec3(p[0], p[1], p[2])); }
  std::int64_t id(int v) const { return id(VertexHandle(v)); }
  double rho(int v) const { return rho(VertexHandle(v)); }
  void set_rho(int v, double r) { set_rho(VertexHandle(v), r); }
  double field(int v, int i, int c) const { return field(VertexHandle(v), i)[c]; }
  double& field(int v, int i, int c) { return field(VertexHandle(v), i)[c]; }

  // --- named element fields (per face) and stable element ids ---------------------------------------
  // The same shape as the vertex fields; the values of element field i live in a face property, so
  // they follow the faces through compaction. How they travel: ElementRule (common/field_set.h),
  // applied by common/element_transfer.h in every operator.
  int n_element_fields() const { return static_cast<int>(element_fields_.size()); }
  const ElementFieldInfo& element_field_info(int i) const { return element_fields_[at(i)].info; }
  void set_element_field_rule(int i, ElementRule rule) { element_fields_[at(i)].info.rule = rule; }
  /// Adds an element field (values 0); returns its index. A field of that name must not exist yet.
  int add_element_field(const ElementFieldInfo& info);
  int find_element_field(const std::string& name) const;
  void remove_element_field(int i);
  double element_field(int e, int i, int c) const { return property(element_fields_[at(i)].handle, FaceHandle(e))[c]; }
  double& element_field(int e, int i, int c) { return property(element_fields_[at(i)].handle, FaceHandle(e))[c]; }
  /// A stable identity of element e: it survives compaction and movement; an operator that creates
  /// or reshapes an element gives it a fresh one (common/element_transfer.h), so a solver maps its
  /// old elements to the new mesh by id.
  std::int64_t element_id(int e) const { return property(element_id_, FaceHandle(e)); }
  std::int64_t next_element_id() const { return next_element_id_; }
  /// Gives element e a fresh id (the operators and builders, through common/element_transfer.h).
  void assign_element_id(int e) { property(element_id_, FaceHandle(e)) = next_element_id_++; }
  /// The live faces that share a vertex with face e, e first, each once, written to `out`: the
  /// stencil of a reconstruction (common/element_transfer.h), a dozen faces or so (`wide` is
  /// TetMesh's; in 2D this stencil is already the wide one).
  void elements_near(int e, std::vector<int>& out, bool wide = false) const;
  /// visit(std::array<int, 2>{from, to}, tag) for every boundary edge, in edge order (from and to of
  /// the edge's first halfedge).
  template <class Visit>
  void for_each_boundary_facet(Visit&& visit) const {
    for (EdgeHandle e : edges()) {
      if (!is_boundary(e)) continue;
      const HalfedgeHandle h = halfedge_handle(e, 0);
      visit(std::array<int, 2>{from_vertex_handle(h).idx(), to_vertex_handle(h).idx()}, tag(e));
    }
  }
  /// The same for every constrained edge: the boundary and the interfaces, in edge order.
  template <class Visit>
  void for_each_constrained_facet(Visit&& visit) const {
    for (EdgeHandle e : edges()) {
      if (!is_constrained(e)) continue;
      const HalfedgeHandle h = halfedge_handle(e, 0);
      visit(std::array<int, 2>{from_vertex_handle(h).idx(), to_vertex_handle(h).idx()}, tag(e));
    }
  }

  // --- counts and compaction ----------------------------------------------------------------------
  std::size_t n_live_vertices() const;
  std::size_t n_live_faces() const;
  std::size_t n_boundary_edges() const;
  std::size_t n_interface_edges() const;
  /// Removes deleted elements (OpenMesh garbage collection) and returns old2new: for each old vertex
  /// index its new index, or -1 for a deleted vertex. Every handle kept elsewhere is stale afterwards.
  std::vector<int> compact();

private:
  // The operators of core2d mutate the connectivity through this door (tri_mesh_editor.h).
  friend class TriMeshEditor;

  struct Field {
    FieldInfo info;
    OpenMesh::VPropHandleT<Vec3> handle;
  };
  struct ElementField {
    ElementFieldInfo info;
    OpenMesh::FPropHandleT<Vec3> handle;
  };

  OpenMesh::EPropHandleT<int> tag_;
  OpenMesh::EPropHandleT<int> curve_;
  OpenMesh::VPropHandleT<std::uint8_t> corner_;
  OpenMesh::VPropHandleT<std::uint8_t> frozen_;  // 0, 1 kept, 2 frozen
  OpenMesh::VPropHandleT<int> vertex_curve_;
  OpenMesh::VPropHandleT<double> rho_;
  OpenMesh::VPropHandleT<std::int64_t> id_;
  OpenMesh::FPropHandleT<int> region_;
  std::vector<Field> fields_;
  OpenMesh::FPropHandleT<std::int64_t> element_id_;
  std::vector<ElementField> element_fields_;
  std::int64_t next_element_id_ = 0;
  std::vector<BoundaryCurve> curves_;
  std::map<int, std::string> tag_names_;
  std::int64_t next_id_ = 0;
  bool has_rho_ = false;
};

}  // namespace evomesh::core2d
