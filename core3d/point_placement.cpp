#include "core3d/point_placement.h"

#include "common/predicates.h"

#include <cmath>

namespace evomesh::core3d {

Point3 tetrahedron_centroid(const std::array<Point3, 4>& x) {
  return {(x[0][0] + x[1][0] + x[2][0] + x[3][0]) / 4, (x[0][1] + x[1][1] + x[2][1] + x[3][1]) / 4,
          (x[0][2] + x[1][2] + x[2][2] + x[3][2]) / 4};
}

Point3 snap_tiny(Point3 p) {
  for (double& c : p)
    if (std::abs(c) < kMinCoordinate) c = 0.0;
  return p;
}

}  // namespace evomesh::core3d
