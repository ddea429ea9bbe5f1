// The one point type of evomesh and the small vector arithmetic on it.
//
// Every dimension-free API and every generic driver speaks Point3: three doubles x, y, z (z == 0 for
// a planar mesh). core3d stores its points as Point3; core2d stores OpenMesh::Vec3d (OpenMesh needs
// its own vector type) and converts at its interface (TriMesh::position / set_position), which is a
// copy of three doubles with no rounding. The helpers are written component by component in the
// order x, y, z, so that a computation gives the same bits whichever of them it is written with.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace evomesh {

using Point3 = std::array<double, 3>;

inline Point3 add(const Point3& a, const Point3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Point3 sub(const Point3& a, const Point3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Point3 times(double f, const Point3& a) { return {f * a[0], f * a[1], f * a[2]}; }
inline double dot(const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Point3 cross(const Point3& a, const Point3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm(const Point3& a) { return std::sqrt(dot(a, a)); }
inline double squared_distance(const Point3& a, const Point3& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
  return dx * dx + dy * dy + dz * dz;
}

/// The index of a container from a signed mesh index (vertex, element, field): the one conversion
/// every operator writes instead of static_cast<std::size_t>(i).
inline std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace evomesh
