// A planar domain given by tagged boundary curves, and the built-in domains of evomesh.
//
// A domain is a list of closed loops; each loop is a chain of pieces (a straight segment, or an arc
// of a circle), each piece one boundary curve with one tag. The first loop is the outer boundary,
// counter-clockwise; the others are holes, clockwise: the domain always lies on the left of a piece's
// direction. Pieces meet at corners (a full circle is one piece and has none).
//
// Built-in domains (tags numbered and named; default size = target edge length):
//   square            the unit square: 1 left, 2 right, 3 bottom and top walls               (0.05)
//   disk-in-duct      the duct [0,8] x [0,2] with a disk of diameter 0.5 centred at (1,1)
//                     (paper figure 7): 1 inflow, 2 outflow, 3 walls, 4 body                (0.1)
//   cylinder-channel  the channel [0,2.2] x [0,0.41] with a cylinder of radius 0.05 centred at
//                     (0.2,0.2) (Schäfer-Turek): the same tags                               (0.02)
//   notched-bar       the rectangle [0,4] x [0,1] with a V-shaped notch of depth 0.1 and width 0.2
//                     in the middle of the upper edge (paper figure 14): 1 left, 2 right,
//                     3 bottom, 4 top with the notch                                         (0.05)
//   rotating-ellipse  the box [-2,2] x [-2,2] with an elliptic hole of semi-axes 0.6 and 0.2:
//                     1 left, 2 right, 3 walls, 4 body (the ellipse is a polyline curve)     (0.1)
#pragma once

#include "core2d/boundary_curve.h"

#include <map>
#include <string>
#include <vector>

namespace evomesh::core2d {

struct DomainPiece {
  int tag = 0;
  CurveKind kind = CurveKind::Segment;  // Segment, Circle (an arc) or Polyline (sampled points)
  Vec3 a{0, 0, 0}, b{0, 0, 0};          // Segment: from a to b
  Vec3 center{0, 0, 0};                 // Circle: centre, radius, start angle and signed sweep (rad)
  double radius = 0, angle0 = 0, sweep = 0;
  std::vector<Vec3> samples;            // Polyline: the curve densely sampled, closed when front == back
  /// Length of the piece (for discretization).
  double length() const;
  /// The point at parameter t in [0, 1].
  Vec3 at(double t) const;
};

struct PlanarDomain {
  std::string name;
  std::vector<std::vector<DomainPiece>> loops;  // loops[0] outer (CCW), then holes (CW)
  std::map<int, std::string> tag_names;
  double default_size = 0.1;
};

/// The names of the built-in domains, in a stable order.
std::vector<std::string> builtin_domain_names();
/// The built-in domain of that name; throws RequestError for an unknown name (listing the known ones).
PlanarDomain builtin_domain(const std::string& name);

}  // namespace evomesh::core2d
