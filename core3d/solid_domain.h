// A solid (3D) domain given by its tagged boundary surfaces, and the built-in 3D domains of evomesh:
// the counterpart of core2d/planar_domain.h.
//
// A SolidDomain is a description, not a mesh: its name, its boundary tags and their names, the exact
// surface of every piece of its boundary, and which construction the mesher (core3d/tet_mesher.h)
// builds the coarse initial mesh with.
//
//   patches    every piece of the boundary: a tag and the exact shape it lies on (a plane per box
//              face, the sphere). A tag may span several patches: the walls (tag 3) are four planes.
//   surfaces   the one exact shape of each tag whose patches all lie on it. This is what a TetMesh
//              carries (TetMesh::set_surface, one shape per tag; core3d/boundary_surface.h), so that
//              boundary enrichment can place new points on the true surface. A tag spread over
//              several planes (the walls) has no entry: a TetMesh cannot hold four planes for one tag,
//              and its new points follow the enrichment's rule for a tag without a shape.
//
// Built-in domains (tags numbered and named; default size = target edge length):
//   box            the unit cube [0,1]^3: 1 x = 0, 2 x = 1, 3 the other four faces           (0.1)
//   sphere-in-box  the box [0,4] x [0,1] x [0,1] with a spherical hole of radius 0.25 centred at
//                  (0.75, 0.5, 0.5): 1 x = 0, 2 x = 4, 3 walls (y = 0, y = 1, z = 0, z = 1),
//                  4 body (the sphere)                                                       (0.1)
#pragma once

#include "core3d/tet_mesh.h"

#include <map>
#include <string>
#include <vector>

namespace evomesh::core3d {

/// How the mesher builds the coarse initial mesh of a domain (core3d/tet_mesher.h).
enum class SolidKind {
  Box,          // the box [lo, hi], Kuhn cells (core3d/box_mesh.h)
  SphereInBox,  // the box [lo, hi] with the ball (sphere_center, sphere_radius) removed: a multiblock
                // hexahedral grid with an O-grid around the ball, split into tetrahedra
};

/// One piece of the boundary on one exact shape.
struct SolidPatch {
  int tag = 0;
  SurfaceShape shape;
};

struct SolidDomain {
  std::string name;
  SolidKind kind = SolidKind::Box;
  Point3 lo{0, 0, 0}, hi{1, 1, 1};  // the box
  Point3 sphere_center{0, 0, 0};    // SphereInBox: the hole
  double sphere_radius = 0.0;
  std::map<int, std::string> tag_names;
  std::vector<SolidPatch> patches;       // every piece of the boundary (see the header essay)
  std::map<int, SurfaceShape> surfaces;  // the shape of each tag that lies on one
  std::map<int, double> tag_area;        // exact area of each tag
  double volume = 0.0;                   // exact volume of the domain
  double default_size = 0.1;
};

/// The names of the built-in 3D domains, in a stable order.
std::vector<std::string> builtin_domain_names();
/// The built-in 3D domain of that name; throws RequestError for an unknown name (listing the known ones).
SolidDomain builtin_domain(const std::string& name);

/// The distance of p from the nearest patch tagged `tag` (|surface_distance|; +infinity when the
/// domain has no patch of that tag). A plane patch is taken as its whole plane.
double distance_to_tag(const SolidDomain& domain, int tag, const Point3& p);

}  // namespace evomesh::core3d
