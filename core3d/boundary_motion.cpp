#include "core3d/boundary_motion.h"

#include "core3d/mesh_traits.h"

#include "common/error.h"
#include "common/predicates.h"
#include "core3d/boundary_surface.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace evomesh::core3d {

namespace {


// a / |a|, or 0 for the zero vector. A vector along a coordinate axis becomes that unit axis exactly
// (sqrt(x * x) == |x| in binary floating point).
Point3 unit(const Point3& a) {
  const double length = norm(a);
  if (!(length > 0.0)) return {0, 0, 0};
  return {a[0] / length, a[1] / length, a[2] / length};
}

bool curved(const SurfaceShape& shape) {
  return shape.kind == SurfaceKind::Sphere || shape.kind == SurfaceKind::Cylinder;
}

bool same_shape(const SurfaceShape& a, const SurfaceShape& b) {
  return a.kind == b.kind && a.point == b.point && a.axis == b.axis && a.radius == b.radius;
}

// The unit outward normal of a curved shape at p (the radial direction; 0 on its centre or axis).
Point3 shape_normal(const SurfaceShape& shape, const Point3& p) {
  const Point3 d = sub(p, shape.point);
  if (shape.kind == SurfaceKind::Sphere) return unit(d);
  const double along = dot(d, shape.axis);
  return unit(sub(d, times(along, shape.axis)));
}

}  // namespace

std::array<double, 9> rotation_matrix(const TagMotion& motion, double s) {
  const double a = s * motion.angle;
  if (a == 0.0) return {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double c = std::cos(a), sn = std::sin(a), v = 1.0 - c;
  const double x = motion.axis[0], y = motion.axis[1], z = motion.axis[2];
  // Rodrigues: R = c I + sin(a) [k]_x + (1 - c) k k^T.
  return {c + x * x * v,      x * y * v - z * sn, x * z * v + y * sn,
          y * x * v + z * sn, c + y * y * v,      y * z * v - x * sn,
          z * x * v - y * sn, z * y * v + x * sn, c + z * z * v};
}

Point3 rigid_map(const TagMotion& motion, const Point3& p, double s) {
  EVOMESH_ASSERT(motion.kind == TagMotionKind::Rigid);
  // Translations alone (the common case) stay exact: no rotation round-off when the angle is 0.
  if (s * motion.angle == 0.0) return add(p, times(s, motion.translation));
  const std::array<double, 9> R = rotation_matrix(motion, s);
  const Point3 x = sub(p, motion.center);
  return {motion.center[0] + R[0] * x[0] + R[1] * x[1] + R[2] * x[2] + s * motion.translation[0],
          motion.center[1] + R[3] * x[0] + R[4] * x[1] + R[5] * x[2] + s * motion.translation[1],
          motion.center[2] + R[6] * x[0] + R[7] * x[1] + R[8] * x[2] + s * motion.translation[2]};
}

namespace {

// d(s) of `motion` at vertex v of base position p.
Point3 motion_displacement(const TetMesh& mesh, const TagMotion& motion, int field, int v, const Point3& p, double s) {
  switch (motion.kind) {
    case TagMotionKind::Fixed: return {0, 0, 0};
    case TagMotionKind::Rigid:
      // A translation's displacement is s * translation exactly (no p + t - p round-off).
      if (s * motion.angle == 0.0) return times(s, motion.translation);
      return sub(rigid_map(motion, p, s), p);
    case TagMotionKind::Field: {
      const double f = s * motion.scale;
      const double z = mesh.field_info(field).components >= 3 ? mesh.field(v, field, 2) : 0.0;
      return {f * mesh.field(v, field, 0), f * mesh.field(v, field, 1), f * z};
    }
    case TagMotionKind::Callback: return times(s * motion.scale, motion.callback(p, mesh.id(v)));
  }
  return {0, 0, 0};
}

// One wall around a sliding vertex (rule 2 of the header essay).
struct Wall {
  bool curved = false;     // the faces of one Sphere or Cylinder tag
  int tag = -1;            // the tag of its faces, -1 when they carry several
  int reference_face = -1; // its first face: the plane coplanarity is decided against
  Point3 reference_normal{0, 0, 0};
  Point3 normal_sum{0, 0, 0};  // area-weighted (twice the area) normal sum
  bool exact = true;       // every face exactly coplanar with the reference face
};

}  // namespace

ResolvedBoundaryMotion::ResolvedBoundaryMotion(const TetMesh& mesh, const BoundaryMotion& motion) {
  motions_ = named_motions(mesh, motion);
  const auto find = [&](int tag) { return motions_.find(tag); };

  const auto motion_of = [&](int m) -> const TagMotion& { return motions_[m]; };

  // vertex -> boundary faces, compressed rows.
  const std::size_t n = mesh.n_vertices();
  std::vector<int> face_start(n + 1, 0);
  // (An interface face once: its twin is the same triangle, seen from the other side.)
  for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()); ++f)
    if (mesh.is_primary_face(f))
      for (int v : mesh.boundary_face(f).v) ++face_start[static_cast<std::size_t>(v) + 1];
  for (std::size_t v = 0; v < n; ++v) face_start[v + 1] += face_start[v];
  std::vector<int> vertex2face(static_cast<std::size_t>(face_start[n]));
  {
    std::vector<int> fill(face_start.begin(), face_start.end() - 1);
    for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()); ++f)
      if (mesh.is_primary_face(f))
        for (int v : mesh.boundary_face(f).v) vertex2face[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = f;
  }

  const double cos_feature = std::cos(motion.feature_angle);
  std::vector<Wall> walls;
  for (std::size_t vi = 0; vi < n; ++vi) {
    const int first = face_start[vi], last = face_start[vi + 1];
    if (first == last) continue;
    const int v = static_cast<int>(vi);
    int chosen = -1, chosen_tag = 0;
    // Rule 1: a moving, non-sliding tag wins; among several, the smallest tag number.
    for (int k = first; k < last; ++k) {
      const int tag = mesh.boundary_face(vertex2face[static_cast<std::size_t>(k)]).tag;
      const int m = find(tag);
      if (m >= 0 && motion_of(m).moves() && !motion_of(m).sliding && (chosen < 0 || tag < chosen_tag)) {
        chosen = m;
        chosen_tag = tag;
      }
    }
    Constraint constraint = chosen >= 0 ? Constraint::Free : Constraint::Fixed;
    Point3 direction{0, 0, 0};
    int shape_index = -1;
    if (chosen < 0) {
      // Rule 2: every face carries a sliding moving tag.
      bool all_sliding = true;
      for (int k = first; k < last && all_sliding; ++k) {
        const int tag = mesh.boundary_face(vertex2face[static_cast<std::size_t>(k)]).tag;
        const int m = find(tag);
        if (m < 0 || !motion_of(m).moves() || !motion_of(m).sliding) {
          all_sliding = false;
        } else if (chosen < 0 || tag < chosen_tag) {
          chosen = m;
          chosen_tag = tag;
        }
      }
      if (!all_sliding) chosen = -1;
    }
    if (chosen >= 0 && constraint == Constraint::Fixed) {
      walls.clear();
      for (int k = first; k < last; ++k) {
        const int f = vertex2face[static_cast<std::size_t>(k)];
        const BoundaryFace& face = mesh.boundary_face(f);
        const SurfaceShape shape = mesh.surface(face.tag);
        Wall* wall = nullptr;
        if (curved(shape)) {  // one wall per shape (tags sharing a sphere or cylinder are one wall)
          for (Wall& w : walls)
            if (w.curved && same_shape(mesh.surface(w.tag), shape)) wall = &w;
          if (wall == nullptr) {
            walls.emplace_back();
            wall = &walls.back();
            wall->curved = true;
            wall->tag = face.tag;
            wall->reference_face = f;
          }
          continue;
        }
        const Point3& a = mesh.point(face.v[0]);
        const Point3 area_normal = cross(sub(mesh.point(face.v[1]), a), sub(mesh.point(face.v[2]), a));
        const Point3 normal = unit(area_normal);
        for (Wall& w : walls) {  // exactly coplanar with a wall's reference face
          if (w.curved) continue;
          const BoundaryFace& r = mesh.boundary_face(w.reference_face);
          bool coplanar = true;
          for (int p : face.v)
            coplanar = coplanar && orient3d(mesh.point(r.v[0]).data(), mesh.point(r.v[1]).data(),
                                            mesh.point(r.v[2]).data(), mesh.point(p).data()) == Orientation::Zero;
          if (coplanar) {
            wall = &w;
            break;
          }
        }
        // Within the feature angle of a wall: a faceted smooth wall (not on a Faceted tag, whose
        // folds are kept: a vertex sliding off its facets would leave the input's polyhedron).
        if (wall == nullptr && shape.kind != SurfaceKind::Faceted) {
          for (Wall& w : walls) {
            const bool kept = mesh.surface(mesh.boundary_face(w.reference_face).tag).kind == SurfaceKind::Faceted;
            if (w.curved || kept || dot(w.reference_normal, normal) < cos_feature) continue;
            wall = &w;
            wall->exact = false;
            break;
          }
        }
        if (wall == nullptr) {
          walls.emplace_back();
          wall = &walls.back();
          wall->tag = face.tag;
          wall->reference_face = f;
          wall->reference_normal = normal;
        }
        if (wall->tag != face.tag) wall->tag = -1;
        wall->normal_sum = add(wall->normal_sum, area_normal);
      }
      // The unit normal of each wall at the vertex.
      const Point3& x0 = mesh.point(v);
      const auto wall_normal = [&](const Wall& w) -> Point3 {
        if (w.curved) return shape_normal(mesh.surface(w.tag), x0);
        if (w.exact && w.tag >= 0 && mesh.surface(w.tag).kind == SurfaceKind::Plane) return unit(mesh.surface(w.tag).axis);
        return w.exact ? w.reference_normal : unit(w.normal_sum);
      };
      if (walls.size() == 1 && walls[0].curved) {
        constraint = Constraint::Surface;
        shape_index = static_cast<int>(shapes_.size());
        shapes_.push_back(mesh.surface(walls[0].tag));
      } else if (walls.size() == 1) {
        constraint = Constraint::Plane;
        direction = wall_normal(walls[0]);
      } else if (walls.size() == 2) {
        direction = unit(cross(wall_normal(walls[0]), wall_normal(walls[1])));
        constraint = norm(direction) > 0.0 ? Constraint::Line : Constraint::Fixed;
      }
      if (constraint == Constraint::Fixed) chosen = -1;  // a corner (rule 2, three walls or more)
    }
    vertex_.push_back(v);
    vertex_motion_.push_back(chosen);
    vertex_constraint_.push_back(chosen < 0 ? Constraint::Fixed : constraint);
    vertex_direction_.push_back(direction);
    vertex_shape_.push_back(shape_index);
  }
}

void ResolvedBoundaryMotion::displacement(const TetMesh& mesh, double s, const std::vector<Point3>& base,
                                          std::vector<Point3>& out) const {
  EVOMESH_ASSERT(s >= 0.0 && s <= 1.0);
  EVOMESH_ASSERT(base.size() == mesh.n_vertices() && out.size() == mesh.n_vertices());
  for (std::size_t k = 0; k < vertex_.size(); ++k) {
    const int v = vertex_[k];
    const std::size_t vi = static_cast<std::size_t>(v);
    const int m = vertex_motion_[k];
    if (m < 0) {
      out[vi] = {0, 0, 0};
      continue;
    }
    const Point3& p = base[vi];
    const Point3 d = motion_displacement(mesh, motions_[m], motions_.field[static_cast<std::size_t>(m)], v, p, s);
    const Point3& n = vertex_direction_[k];
    switch (vertex_constraint_[k]) {
      case Constraint::Fixed: out[vi] = {0, 0, 0}; break;
      case Constraint::Free: out[vi] = d; break;
      case Constraint::Plane: out[vi] = sub(d, times(dot(d, n), n)); break;
      case Constraint::Line: out[vi] = times(dot(d, n), n); break;
      case Constraint::Surface:
        out[vi] = sub(project_to_surface(shapes_[static_cast<std::size_t>(vertex_shape_[k])], add(p, d)), p);
        break;
    }
  }
}

SurfaceShape moved_surface(const SurfaceShape& shape, const TagMotion* motion, double s) {
  if (motion == nullptr || !motion->moves() || motion->sliding || shape.kind == SurfaceKind::None || shape.kind == SurfaceKind::Faceted)
    return shape;
  if (motion->kind != TagMotionKind::Rigid) return SurfaceShape{};
  // x -> R (x - c) + c + s t = R x + (c - R c + s t).
  const std::array<double, 9> R = rotation_matrix(*motion, s);
  const Point3& c = motion->center;
  const Point3 rc = {R[0] * c[0] + R[1] * c[1] + R[2] * c[2], R[3] * c[0] + R[4] * c[1] + R[5] * c[2],
                     R[6] * c[0] + R[7] * c[1] + R[8] * c[2]};
  const Point3 translation = add(sub(c, rc), times(s, motion->translation));
  if (s * motion->angle == 0.0) {  // exact for translations
    SurfaceShape moved = shape;
    moved.point = add(shape.point, times(s, motion->translation));
    return moved;
  }
  return moved_surface(shape, R, translation);
}

void move_surfaces(TetMesh& mesh, const BoundaryMotion& motion, double s) {
  const std::map<int, SurfaceShape> shapes = mesh.surfaces();
  for (const auto& [tag, shape] : shapes) mesh.set_surface(tag, moved_surface(shape, motion.find(tag), s));
}

}  // namespace evomesh::core3d

namespace evomesh {

void MeshTraits<core3d::TetMesh>::move_shapes(core3d::TetMesh& mesh, const Shapes& start, const BoundaryMotion& motion, double s) {
  for (const auto& [tag, shape] : start) mesh.set_surface(tag, core3d::moved_surface(shape, motion.find(tag), s));
}

}  // namespace evomesh
