// The tetrahedral mesher of the built-in solid domains (core3d/solid_domain.h): a domain becomes a
// TetMesh refined to a target size. The 3D counterpart of core2d/delaunay_mesher.h, with the same
// options; where 2D triangulates the discretized boundary, 3D builds a coarse conforming mesh in code
// and lets the enrichment of paper sections 3 and 7 do the rest.
//
//   1. The initial mesh (build_initial_mesh), conforming and positive by construction, every
//      tetrahedron's orientation decided by the exact orient3d:
//        Box          Kuhn cells (core3d/box_mesh.h), about initial_cell_factor * H on a side.
//        SphereInBox  a multiblock hexahedral grid (below), every hexahedron split into 12 tetrahedra.
//   2. Tags, tag names and the exact shape of every tag that has one (TetMesh::set_surface).
//   3. rho (paper section 3): H at every vertex when no boundary spacing differs from H; otherwise
//      every boundary vertex gets the smallest spacing among its faces' tags (tag_size, else
//      boundary_size, else H), and the interior either H or, with rho_from_boundary, the P1 Laplace
//      solution with those Dirichlet values (solve_laplace_interior: a graded mesh).
//      compute_boundary_density is not used: the coarse initial boundary's edge lengths are not the
//      requested spacing, so the requested spacing itself is the Dirichlet data.
//   4. Enrich to rho (core3d/enrichment.h: boundary edge splits, circumcenter insertion through the
//      constrained cavity, then sliver removal as its last stage), and compact.
//   5. With coarsen_to_rho: the refine pipeline's coarsen, swap and enrich stages at the same rho
//      (common/pipeline.h). The SphereInBox grid's N x N cube face grid is also the walls' y-z grid
//      (below): with a sphere spacing below H (tag_size) the walls start at the sphere's resolution,
//      which enrichment cannot undo. The dynamic demo's sphere at 0.4 H (H = 0.2): 67,902 tetrahedra
//      with edges at 0.45 of rho (median) after step 4, which its first cycle coarsened to 16,123;
//      20,835 at 0.69 of rho after step 5 (its first cycle: 17,688). Vertices of the initial mesh may
//      then be removed (MesherReport::n_initial_vertices holds only without it). One pass leaves
//      collapses that its own swaps made possible: with coarsen_passes the step is repeated until a
//      pass changes the count by less than 2% (the demo's figures above are of older versions of the
//      grid and enrichment; today one pass gives 11,869 and four 9,129, coarsen_passes below).
//
// The SphereInBox grid: the ball of radius r centred at c inside the box. It requires the box's y and
// z extents equal (2a), c at their middle, r < a, and the cube [cx - a, cx + a] strictly inside the
// box's x extent. A section at z = (z0 + z1) / 2 (the ball drawn as the cubed sphere it is meshed as):
//
//   y1 +--------+-------------+------------------------------------+
//      |        |\     O     /|                                    |
//      |        | +---------+ |                                    |
//      |  left  |O|  ball   |O|             right block            |
//      |  block | +---------+ |                                    |
//      |        |/     O     \|                                    |
//   y0 +--------+-------------+------------------------------------+
//      x0     cx-a     C     cx+a                                  x1
//
// C = [cx - a, cx + a] x [y0, y1] x [z0, z1] is the cube around the ball; six O-grid blocks (O) fill
// C minus the ball, block F joining the cube face F to the ball along the rays from c; C's y and z
// faces are walls, its x faces meet the left and right blocks.
//  - Cube face grid: N x N, gnomonic: node i of an axis at offset a tan(-pi/4 + i pi / (2N)) from c,
//    so the rays from c through the nodes meet the sphere on the equiangular cubed-sphere grid (its
//    cells nearly equal). N is the smallest (>= 2) for which every side and both diagonals of every
//    sphere quadrilateral are at most sphere_edge_factor times the sphere's spacing: the sphere's
//    resolution follows its spacing, and its chordal error (the largest gap between a triangle's
//    plane and the sphere) is at most about (longest edge)^2 / (6 r), the equilateral case. End
//    nodes are set exactly (a face of C at y0 is at y0 to the last bit); offsets are antisymmetric.
//  - O-grid: L layers (sphere_layers, else round((a - r) / the sphere's spacing), at least 1) along
//    each ray from the sphere point s = c + r u (u the ray's unit vector) to the cube point p: layer
//    k at c + (r + (|p - c| - r) k / L) u, so layer 0 is at distance r from c (to rounding) and
//    layer L is p itself. The side faces between neighbouring rays are planar (their four points lie
//    in the plane of the two rays).
//  - Left and right blocks: structured boxes on the same y-z grid, with x cells of about
//    max(initial_cell_factor * H, 2a / N).
//  - Every hexahedron has a right-handed local frame (u, v, w) (O-grid: u, v along the face, w
//    outward from the ball). It gets a centre vertex (the mean of its eight corners) and each of its
//    six quadrilateral faces is split by the diagonal through its smallest global vertex index, so two
//    hexahedra sharing a face split it alike, whatever their frames: conforming. Each triangle, ordered
//    outward from its hexahedron, makes a tetrahedron with the centre, asserted Positive by orient3d
//    (the hexahedron is star-shaped from its centre); TetMesh::from_data then checks the whole mesh.
//  - The cube's N x N face grid is also the y-z grid of the left and right blocks, so the walls start
//    with the sphere's resolution across them (a structured grid cannot coarsen away from it).
#pragma once

#include "common/operation_log.h"
#include "core3d/enrichment.h"
#include "core3d/length_density.h"
#include "core3d/solid_domain.h"
#include "core3d/tet_mesh.h"

#include <cstddef>
#include <map>

namespace evomesh::core3d {

struct MesherOptions {
  MesherOptions(double h = 0.0, double boundary_h = 0.0, bool run_enrichment = true, EnrichmentOptions how = {})
      : size(h), boundary_size(boundary_h), enrich(run_enrichment), enrichment(how) {}
  double size = 0.0;           // target edge length H (0: the domain's default size)
  double boundary_size = 0.0;  // boundary spacing (0: the target size)
  bool enrich = true;          // run enrichment (and sliver removal) after the initial mesh
  EnrichmentOptions enrichment;  // how; sliver removal is enrichment.remove_slivers
  std::map<int, double> tag_size;  // boundary spacing of these tags instead of boundary_size
  bool rho_from_boundary = false;  // interior rho from the boundary spacings by the Laplace solve
                                   // (section 3) instead of H: a graded mesh
  LaplaceOptions laplace;          // that solve
  double initial_cell_factor = 3.0;  // initial box cells about this many H on a side
  double sphere_edge_factor = 1.35;  // every side and diagonal of the initial sphere grid at most this
                                     // times the sphere's spacing (enrichment's boundary_factor: no
                                     // sphere edge needs a split for its length; at 1.15 the sides
                                     // were 0.70 of the spacing on the median, and the cycle's
                                     // coarsening, held by the sphere's Hausdorff bound, kept them:
                                     // 0.40 of the sphere's edges within [0.7, 1.4] rho, now 0.89)
  bool coarsen_to_rho = false;       // step 5: after enrichment, coarsen where the mesh is finer than
                                     // rho, swap, enrich again (the initial grid carries a small
                                     // tag_size across the walls; see the header essay)
  int coarsen_passes = 1;            // step 5 repeated up to this many times, until a pass changes
                                     // the tetrahedra's count by less than 2% (one pass leaves
                                     // collapses that its swaps made possible: the sphere in its box
                                     // at H 0.2 has 11,869 tetrahedra after one pass, 0.73 of its
                                     // edges within [0.7, 1.4] rho, and 9,129 after four, 0.84;
                                     // demos::sphere_in_box takes four)
  int sphere_layers = 0;             // O-grid layers between the sphere and the cube (0: the radial
                                     // gap at a face centre over the sphere's spacing, rounded, >= 1)
};

/// What mesh_domain did.
struct MesherReport {
  std::size_t n_initial_vertices = 0;  // vertices [0, n_initial_vertices) are the initial mesh's,
                                       // placed exactly on their surfaces (no operator deletes one
                                       // unless coarsen_to_rho)
  std::size_t n_initial_tets = 0;
  std::size_t n_insertions = 0;        // Enricher counts
  std::size_t n_boundary_splits = 0;
  std::size_t n_refused = 0;
  std::size_t n_sliver_edge_removals = 0;  // SliverRemover counts (0 without sliver removal)
  std::size_t n_sliver_face_swaps = 0;
  std::size_t n_sliver_insertions = 0;
  std::size_t n_collapses = 0;         // step 5 (coarsen_to_rho)
  LaplaceReport laplace;               // the interior solve (empty without rho_from_boundary)
};

/// H: options.size, or the domain's default size when it is 0. Throws RequestError for a negative or
/// non-finite size.
double target_size(const SolidDomain& domain, const MesherOptions& options);

/// The spacing of each tag of the domain under the options (tag_size, else boundary_size, else H).
/// Throws RequestError for a negative or non-finite size and for a tag_size that is not positive and
/// finite or names a tag the domain does not have.
std::map<int, double> tag_spacings(const SolidDomain& domain, const MesherOptions& options);

/// Steps 1-2: the coarse initial mesh of the domain, tagged, named, with its exact shapes; no rho.
/// `spacing` gives each tag's boundary spacing (tag_spacings), `size` is H.
TetMesh build_initial_mesh(const SolidDomain& domain, double size, const std::map<int, double>& spacing,
                           const MesherOptions& options = {});

/// Step 3: rho on the initial mesh (see the header essay).
LaplaceReport set_mesher_density(TetMesh& mesh, double size, const std::map<int, double>& spacing, const MesherOptions& options);

/// The whole mesher (steps 1-4). The observer receives every elementary attempt of the enrichment.
TetMesh mesh_domain(const SolidDomain& domain, const MesherOptions& options = {}, OperationObserver* observer = nullptr,
                    MesherReport* report = nullptr);

}  // namespace evomesh::core3d
