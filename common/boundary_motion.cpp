#include "common/boundary_motion.h"

#include "common/error.h"

#include <cmath>
#include <utility>

namespace evomesh {

TagMotion TagMotion::translation_by(double dx, double dy, double dz) {
  return rigid(0.0, Point3{0, 0, 0}, Point3{0, 0, 1}, Point3{dx, dy, dz});
}

TagMotion TagMotion::rotation_by(double angle, const Point3& center, const Point3& axis) {
  return rigid(angle, center, axis, Point3{0, 0, 0});
}

TagMotion TagMotion::rigid(double angle, const Point3& center, const Point3& axis, const Point3& translation) {
  const double length = norm(axis);
  EVOMESH_ASSERT_MSG(length > 0.0 && std::isfinite(length), "a rotation axis must be a non-zero finite vector");
  TagMotion m;
  m.kind = TagMotionKind::Rigid;
  m.angle = angle;
  m.center = center;
  // a / |a|: a vector along a coordinate axis becomes that unit axis exactly.
  m.axis = {axis[0] / length, axis[1] / length, axis[2] / length};
  m.translation = translation;
  return m;
}

TagMotion TagMotion::rigid(double angle, const Point3& center, double dx, double dy) {
  return rigid(angle, Point3{center[0], center[1], 0.0}, Point3{0, 0, 1}, Point3{dx, dy, 0.0});
}

TagMotion TagMotion::from_field(const std::string& name) {
  TagMotion m;
  m.kind = TagMotionKind::Field;
  m.field_name = name;
  return m;
}

TagMotion TagMotion::from_callback(DisplacementCallback callback) {
  TagMotion m;
  m.kind = TagMotionKind::Callback;
  m.callback = std::move(callback);
  return m;
}

std::vector<int> BoundaryMotion::rigid_tags() const {
  std::vector<int> rigid;
  for (const auto& [tag, m] : tags)
    if (m.kind == TagMotionKind::Rigid && tag >= 0) rigid.push_back(tag);
  return rigid;
}

const TagMotion* BoundaryMotion::find(int tag) const {
  const auto it = tags.find(tag);
  return it == tags.end() ? nullptr : &it->second;
}

BoundaryMotion remaining_motion(const BoundaryMotion& motion, double s) {
  EVOMESH_ASSERT(s >= 0.0 && s <= 1.0);
  BoundaryMotion rest = motion;
  for (auto& [tag, m] : rest.tags) {
    if (m.kind == TagMotionKind::Rigid) {
      // x1 = R(a)(x - c) + c + t and x_s = R(s a)(x - c) + c + s t give
      // x1 = R((1 - s) a)(x_s - c') + c' + (1 - s) t with c' = c + s t (same axis).
      m.center = add(m.center, times(s, m.translation));
      m.angle *= 1.0 - s;
      m.translation = times(1.0 - s, m.translation);
    } else if (m.kind == TagMotionKind::Field || m.kind == TagMotionKind::Callback) {
      m.scale *= 1.0 - s;
    }
  }
  return rest;
}

}  // namespace evomesh
