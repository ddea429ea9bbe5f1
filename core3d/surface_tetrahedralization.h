// A tetrahedral mesh of the volume a closed triangulated surface bounds (`evomesh mesh FILE` in 3D):
// a conforming Delaunay tetrahedralization of the surface's points, with Steiner points where the
// surface is not already made of Delaunay faces. Ideas, not code, from Shewchuk, "Constrained
// Delaunay tetrahedralizations and provably good boundary recovery" (IMR 2002: protecting segments
// and subfacets, concentric-shell splits at a vertex) and Si, "TetGen, a Delaunay-based quality
// tetrahedral mesh generator" (ACM TOMS 2015: recovery by Steiner points on missing segments and
// subfacets).
//
// Terms
//  - Input facet: a triangle of the surface (MeshData::facets). Segment: an edge of one or more input
//    facets (an edge of three or more facets is where an interface meets the surface). Steiner point:
//    a point the recovery adds, on a segment or inside a facet; input facets may be split by them,
//    never lost.
//  - Subsegment: a piece of a segment between consecutive points on it. Subfacet: a triangle of the
//    facet's own triangulation (below), whose vertices are the facet's corners and the Steiner points
//    on its edges and inside it.
//  - Present: a subsegment is present when it is an edge of the tetrahedralization, a subfacet when
//    it is a face (decided on vertex indices, combinatorially).
//
// The algorithm
//   1. Validation (InputError naming the facet and its line): every facet has three distinct nodes
//      that are not collinear (exact orient2d of the three coordinate projections); no two facets
//      have the same nodes; every edge is in at least two facets (else "the surface is not closed");
//      no two facets meet beyond their shared nodes (common/facet_intersection.h,
//      improper_triangle_pairs: crossing, touching, coplanar overlap; two nodes at the same
//      coordinates count as touching). Edges in more than two facets are allowed (interfaces). Nodes
//      that no facet names are not meshed (a warning).
//   2. Delaunay tetrahedralization of the facets' nodes inside an enclosing box (the surface's
//      bounding box grown by its diagonal on every side: 8 corners in 6 tetrahedra, cospherical, so
//      Delaunay): incremental Bowyer-Watson through core3d's CavityInserter (exact insphere, a cavity
//      grown from the tetrahedron a walk (locate_point) finds, exact orient3d), in a biased
//      randomized order (BRIO, Amenta-Choi-Rote: geometric rounds, Morton order inside a round), each
//      walk starting at the last insertion.
//   3. Recovery, in rounds until nothing is missing:
//      - every missing subsegment is split: at its midpoint, or, when exactly one end is a node of
//        the surface, at the power of two distance from that node in [L/3, 2L/3) (concentric shells:
//        segments meeting at a small angle are split at the same radii, so they stop encroaching on
//        each other);
//      - every facet keeps a 2D Delaunay triangulation of its points in an orthonormal frame of its
//        plane (Lawson flips, exact incircle and orient2d on the frame's coordinates; its boundary
//        edges, the subsegments, are never flipped). For each missing subfacet: its 2D circumcenter,
//        when it lies in no subsegment's closed diametral circle (Ruppert's encroachment), is added
//        inside the facet; else the encroached subsegment is split (in every facet that holds it).
//      Steiner points are constructions in plain doubles: a point of a segment is p + t (q - p), of a
//      facet a + beta (b - a) + gamma (c - a) from its 2D position, so the coordinates the segment's or
//      the facet's corners share are kept exactly (an axis-parallel face stays exactly flat), and a
//      point inside a tilted facet lies on its plane to rounding only: presence is decided on vertex
//      indices, and the output facets are those faces. Only the subsegments and subfacets with a
//      vertex in a cavity since their last check are checked again. More Steiner points than
//      max_steiner_points: InputError naming up to five facets still missing ("small angles between
//      facets?").
//      Last, every tetrahedron flat to rounding (6V / l_max^3 below 1e-8 in doubles: four points of a
//      tilted facet's plane, or four cocircular points of a sphere, positive by the exact orient3d
//      only through the rounding of their coordinates) loses one of its edges by edge removal
//      (core3d/edge_swap.h), an edge that is no subsegment and on no subfacet, so every subsegment and
//      subfacet stays, else by the 2-3 swap (core3d/face_swap.h) of a face that is no subfacet, when
//      its three tetrahedra are less flat (up to 4 passes), else, when one of its edges is a
//      subsegment, by splitting that subsegment, then recovering again and starting over (the four
//      cocircular corners of a tilted square side, the flat tetrahedron lying on its two subfacets
//      with nothing to swap it with: the new point on its edge puts it in the cavity). One still
//      left (no subsegment edge, or the Steiner bound reached) is reported (n_flat_left); if it is
//      one of the kept tetrahedra and flatter than the checker's floor (core3d/check.h,
//      kMinNormalizedVolume), the surface is refused with an InputError naming its corners (facets
//      that nearly touch or meet at a tiny angle there): the result always passes the commands'
//      input check. The tetrahedralization is then no longer Delaunay (nothing after needs it).
//   4. Classification: the tetrahedra are flooded across every face that is not a subfacet; the
//      component holding the box's corners is outside. A seed (common/region_seeds.h) is located
//      exactly (every tetrahedron whose closed set holds it); one on the surface or outside the
//      surface's bounding box is an InputError naming its origin. A hole seed removes its component,
//      a region seed keeps it with its tag; components no seed decides follow the nesting rule: the
//      fewest facets crossed from the outside (breadth first over the components), odd kept, even
//      removed. A kept component without a seed gets tag 0 when it is the only kept component (no
//      region seed), else the next of 1, 2, ... not used by a region seed, in the order of the
//      smallest input node each touches.
//   5. Output: the kept tetrahedra (positive by orient3d, as the tetrahedralization keeps them), the
//      points they use (input nodes first, in input order, then the Steiner points in the order they
//      were added), and every subfacet with a kept tetrahedron on at least one side, tagged as its
//      input facet, oriented outward from a kept side: the boundary, and, between two kept components
//      of different tags, the interfaces (TetMesh::from_data cuts the mesh there). A subfacet inside
//      one region (kept components of the same tag on both sides) is dropped with a warning:
//      from_data would ignore it.
//
// What it does not do: quality. The result has the surface's own points and slivers wherever the
// Delaunay tetrahedralization of those points has them; the refine pipeline (common/pipeline.h) makes
// it a mesh at a size, on the input's facets when the tags are given their shapes first
// (set_faceted_surfaces, below), on the smooth surface they approximate otherwise. It does not recover a facet whose Steiner points would be needed without end
// (two facets at a very small dihedral angle); the bound makes that an error.
#pragma once

#include "common/region_seeds.h"
#include "core3d/tet_mesh.h"
#include "io/mesh_data.h"

#include <cstddef>
#include <string>
#include <vector>

namespace evomesh::core3d {

struct SurfaceTetrahedralizationOptions {
  std::size_t max_steiner_points = 0;  // recovery stops with an InputError beyond this many Steiner
                                       // points (0: 50 per input facet plus 1000)
};

struct SurfaceTetrahedralizationReport {
  std::size_t n_input_points = 0;    // surface nodes meshed (named by a facet)
  std::size_t n_steiner_points = 0;  // points added by the recovery that the output keeps
  std::size_t n_tets = 0;            // tetrahedra written
  std::size_t n_regions = 0;         // distinct region tags written
  std::size_t n_facets = 0;          // facets written (boundary and interface subfacets)
  int recovery_rounds = 0;           // rounds of step 3
  std::size_t n_flat_removed = 0;    // tetrahedra flat to rounding taken out (step 3)
  std::size_t n_flat_split = 0;      // ... of those, by a subsegment split (its point counted in
                                     // n_steiner_points when kept)
  std::size_t n_flat_left = 0;       // those left (anywhere, kept or not: nothing could remove them)
};

/// The tetrahedral mesh of the volume `surface` (dim 3, points, facets with facet_tags, facet_lines
/// and source; no elements) bounds, as described above. Throws InputError(surface.source, line,
/// problem) for an invalid surface or seed, and when recovery needs more than the Steiner bound.
/// Returns a MeshData with dim 3, elements = tetrahedra (positive by orient3d), element_tags = region
/// tags, facets = every boundary and interface subfacet, facet_tags = its input facet's tag,
/// facet_lines = its input facet's line, tag_names copied. Warnings (unused nodes, nodes only on
/// removed parts, facets inside a region, a hole seed outside the surface) are appended to `warnings`.
MeshData tetrahedralize_surface(const MeshData& surface, const RegionSeeds& seeds, std::vector<std::string>& warnings,
                                const SurfaceTetrahedralizationOptions& options = {}, SurfaceTetrahedralizationReport* report = nullptr);

/// Gives every boundary tag whose faces all lie in one plane (exactly by orient3d, or within 1e-12 of
/// the tag's extent: the Steiner points of a tilted facet are on its plane to rounding) a Plane shape
/// (TetMesh::set_surface), so that later boundary splits stay on it. A tag that has a shape keeps it.
/// Returns the number of tags given one.
int set_flat_surfaces(TetMesh& mesh);

/// Keeps the surface the user gave: set_flat_surfaces, then every other boundary tag without a shape
/// (a sphere given as triangles, a polyhedron) becomes Faceted (core3d/boundary_surface.h), so the
/// refine pipeline puts every new boundary point at the chord midpoint of its edge, on the input's
/// facets, and no operator moves a boundary vertex off them: the volume stays the polyhedron's. Without
/// it those tags have no shape, and their new points are placed on the Hermite surface through the
/// input's vertices (paper eqs 12-13, core3d/boundary_enrichment.h): the surface bends toward the
/// smooth one the facets approximate. Returns the number of tags given a shape (Plane or Faceted).
int set_faceted_surfaces(TetMesh& mesh);

}  // namespace evomesh::core3d
