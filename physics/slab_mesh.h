// A structured triangulation of a slab with a free upper surface: the bar of the crack nucleation
// example (paper section 9, figure 14) and the meshes of the physics tests.
//
//   (0,H+h(0)) +---+---+---+ (L,H+h(L))   tag 4 "top": y = H + h(x), the free surface
//              |  /|\  |  /|               tag 1 "left" (x = 0), tag 2 "right" (x = L),
//              +---+---+---+               tag 3 "bottom" (y = 0)
//              |  \|/  |  \|               nx columns by ny rows of cells, each split by a diagonal
//        (0,0) +---+---+---+ (L,0)         (alternating: no preferred direction)
//
// Vertex (i, j), column i from the left and row j from the bottom, is vertex j (nx + 1) + i of the
// mesh (slab_vertex). Column i runs straight from (i L / nx, 0) to its top point; row j sits at the
// fraction s_j of the way up each column, s(t) = (1 - e^(-beta t)) / (1 - e^(-beta)) at t = j / ny:
// grading beta = 0 gives equal rows, beta > 0 rows shrinking towards the surface by e^(-beta) from
// the bottom to the top (the surface is where the strain energy density varies; deep down the field is
// the uniform far field, which P2 represents exactly). The left, right and bottom sides are exact
// Segment curves; the top is a Polyline curve unless it is flat.
#pragma once

#include "common/point.h"
#include "core2d/tri_mesh.h"

#include <functional>
#include <vector>

namespace evomesh::physics {

/// The tags of a slab's sides.
enum SlabTag : int { SlabLeft = 1, SlabRight = 2, SlabBottom = 3, SlabTop = 4 };

struct SlabOptions {
  double length = 1.0;  // L: x from 0 to L
  double height = 1.0;  // H: the flat surface's level (the bottom is y = 0)
  int nx = 32;          // cells along x (>= 1)
  int ny = 16;          // cells along y (>= 1)
  double grading = 0.0; // beta (>= 0): 0 equal rows, larger is finer towards the surface
  bool alternate = true;  // alternate the diagonals (false: all from lower left to upper right)
  std::function<double(double x)> surface;  // h(x): the surface is y = H + h(x); empty = flat
};

/// The slab of the header essay, its top points at (i L / nx, H + h(i L / nx)).
core2d::TriMesh make_slab_mesh(const SlabOptions& options);
/// The same with the top row given: top[i] is column i's top point (nx + 1 points, left to right,
/// top[0] on x = 0 and top[nx] on x = L). Rebuilding with a moved top is how the tests follow a
/// surface that evolves by a small amplitude.
core2d::TriMesh make_slab_mesh(const SlabOptions& options, const std::vector<Point3>& top);

/// The mesh index of vertex (i, j) of a slab built with these options.
inline int slab_vertex(const SlabOptions& options, int i, int j) { return j * (options.nx + 1) + i; }

}  // namespace evomesh::physics
