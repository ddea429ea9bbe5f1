// Seed points that say what a closed boundary encloses, for meshing a user's boundary
// (`evomesh mesh FILE`; core2d/boundary_triangulation.h, core3d/surface_tetrahedralization.h).
//
// A boundary (segments in 2D, triangles in 3D) cuts the plane or space into components. A seed
// lies strictly inside one component and decides it: a hole seed removes it, a region seed keeps
// it with its tag (the elements' region). Triangle's and TetGen's .poly files carry them as their
// hole and regional-attribute lists; the command has options for them (apps/cmd_mesh_file.cpp).
// A component no seed decides follows the nesting rule (even-odd): kept when an odd number of
// boundaries separate it from the outside, removed when an even number do (so a square inside a
// square is a hole unless a region seed keeps it).
#pragma once

#include "common/error.h"
#include "common/point.h"

#include <string>
#include <vector>

namespace evomesh {

struct RegionSeed {
  Point3 p{0, 0, 0};
  bool hole = false;   // true: the component is removed; false: kept with `tag` as its region
  int tag = 0;         // the region's tag (ignored for a hole)
  std::string origin;  // where the seed came from, for messages: "FILE:LINE", or the command's option and value
  bool option = false; // given by the caller (a command's --hole or --region), not read from the file
};

using RegionSeeds = std::vector<RegionSeed>;

/// A seed that cannot be used: the file's fault (InputError, exit 1) when every seed involved came
/// from it, the caller's (RequestError, exit 2: an impossible option) when one was given as an option.
[[noreturn]] inline void refuse_seeds(const std::string& file, const std::string& problem, const RegionSeed& seed,
                                      const RegionSeed* other = nullptr) {
  if (seed.option || (other && other->option)) throw RequestError((file.empty() ? std::string("<input>") : file) + ": " + problem);
  throw InputError(file, 0, problem);
}

}  // namespace evomesh
