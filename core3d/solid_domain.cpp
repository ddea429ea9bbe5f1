#include "core3d/solid_domain.h"

#include "common/error.h"
#include "core3d/boundary_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh::core3d {

namespace {

// The six faces of the box [lo, hi] as planes with outward normals: x faces tagged x_low and x_high,
// the four others `walls`.
void add_box_patches(SolidDomain& d, int x_low, int x_high, int walls) {
  const Point3 &lo = d.lo, &hi = d.hi;
  d.patches.push_back({x_low, SurfaceShape::plane(lo, {-1, 0, 0})});
  d.patches.push_back({x_high, SurfaceShape::plane(hi, {1, 0, 0})});
  d.patches.push_back({walls, SurfaceShape::plane(lo, {0, -1, 0})});
  d.patches.push_back({walls, SurfaceShape::plane(hi, {0, 1, 0})});
  d.patches.push_back({walls, SurfaceShape::plane(lo, {0, 0, -1})});
  d.patches.push_back({walls, SurfaceShape::plane(hi, {0, 0, 1})});
  d.surfaces[x_low] = d.patches[0].shape;
  d.surfaces[x_high] = d.patches[1].shape;
  const double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
  d.tag_area[x_low] = dy * dz;
  d.tag_area[x_high] = dy * dz;
  d.tag_area[walls] = 2 * dx * (dy + dz);
  d.volume = dx * dy * dz;
}

}  // namespace

std::vector<std::string> builtin_domain_names() { return {"box", "sphere-in-box"}; }

SolidDomain builtin_domain(const std::string& name) {
  SolidDomain d;
  d.name = name;
  if (name == "box") {
    d.kind = SolidKind::Box;
    d.lo = {0, 0, 0};
    d.hi = {1, 1, 1};
    add_box_patches(d, 1, 2, 3);
    d.tag_names = {{1, "x0"}, {2, "x1"}, {3, "walls"}};
    d.default_size = 0.1;
  } else if (name == "sphere-in-box") {
    d.kind = SolidKind::SphereInBox;
    d.lo = {0, 0, 0};
    d.hi = {4, 1, 1};
    d.sphere_center = {0.75, 0.5, 0.5};
    d.sphere_radius = 0.25;
    add_box_patches(d, 1, 2, 3);
    d.patches.push_back({4, SurfaceShape::sphere(d.sphere_center, d.sphere_radius)});
    d.surfaces[4] = d.patches.back().shape;
    d.tag_area[4] = 4.0 * M_PI * d.sphere_radius * d.sphere_radius;
    d.volume -= 4.0 / 3.0 * M_PI * d.sphere_radius * d.sphere_radius * d.sphere_radius;
    d.tag_names = {{1, "inflow"}, {2, "outflow"}, {3, "walls"}, {4, "body"}};
    d.default_size = 0.1;
  } else {
    std::string known;
    for (const std::string& n : builtin_domain_names()) known += (known.empty() ? "" : ", ") + n;
    throw RequestError("unknown 3D domain '" + name + "' (built-in 3D domains: " + known + ")");
  }
  return d;
}

double distance_to_tag(const SolidDomain& domain, int tag, const Point3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const SolidPatch& patch : domain.patches)
    if (patch.tag == tag) best = std::min(best, std::abs(surface_distance(patch.shape, p)));
  return best;
}

}  // namespace evomesh::core3d
