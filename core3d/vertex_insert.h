// Vertex insertion through the constrained Delaunay cavity in a tetrahedral mesh (paper section 3,
// the incremental step of enrichment; the 3D counterpart of core2d/vertex_insert.h).
//
// The cavity of a new point p, seeded at a tetrahedron that holds p:
//   1. Grow: starting from the seed, add each neighbour across an interior face whose circumsphere
//      holds p strictly (exact insphere, Positive for a positive tetrahedron). Boundary faces are
//      constraints and are never crossed.
//   2. Shrink until valid: p must see every face of the cavity's boundary. The new tetrahedron on the
//      boundary face i of a cavity tetrahedron t is t with its vertex i replaced by p, so the
//      face keeps t's outward orientation and "p sees the face" means that tetrahedron is Positive
//      (exact orient3d). No vertex of the cavity may lie strictly inside it (it would be lost), and
//      every edge of the cavity's boundary must be shared by exactly two of its faces (the boundary
//      is a closed manifold surface). A tetrahedron that breaks this is removed (never the seed),
//      keeping the part connected to the seed through faces. If the seed itself fails, there is no
//      cavity (Refusal::NoCavity) and nothing changes.
//   3. Retriangulate: the cavity's tetrahedra are deleted and p is joined to every boundary face.
//      Each new tetrahedron keeps the outside neighbour (or the boundary face) of its face; new
//      tetrahedra meet each other across the faces (p, u, w) of the boundary edges u-w, found with a
//      small open-addressing hash of those edges.
//
//        the cavity: tetrahedra (a b c d) and (a c b e)      the fan from p (here on face a b c)  
//        sharing face a b c, p inside their union             p joined to the six boundary faces:
//              d                                             (a b d p) (b c d p) (c a d p)
//             /|\  .                                          (b a e p) (c b e p) (a c e p)
//            / | \  .
//           a--+--c        the shared face a b c is deleted with the two tetrahedra; the six
//            \ | /         boundary faces of the cavity stay, each with its outside neighbour
//             \|/  .
//              e
//
// Attributes of p (STYLE rule 9): rho is interpolated with the barycentric coordinates of p in the
// seed; each user field follows its rule (Interpolate and MoveWithVertex interpolate, KeepSurvivor
// takes the seed corner nearest p, Recompute gets 0). The new tetrahedra take the seed's region.
//
// The inserter keeps its scratch arrays between calls, so an insertion allocates nothing once warm
// (beyond the amortized growth of the mesh's own arrays). Slots of deleted tetrahedra are reused by
// later insertions and removed by TetMesh::compact().
#pragma once

#include "common/operation_log.h"
#include "core3d/tet_mesh.h"

#include <cstdint>
#include <vector>

namespace evomesh::core3d {

/// Where a point lies relative to the tetrahedron a walk stopped in.
enum class Location {
  Inside,   // strictly inside `tet`
  OnFace,   // on the relative interior of one face of `tet`
  OnEdge,   // on the relative interior of one edge of `tet`
  OnVertex, // at a corner of `tet` (a duplicate point)
  Outside,  // beyond `boundary_face`, which bounds `tet` (the walk crossed no constraint)
};

struct PointLocation {
  Location where = Location::Outside;
  int tet = -1;            // the tetrahedron holding p, or the one the walk left through a boundary face
  int boundary_face = -1;  // Outside only: the boundary face p lies strictly beyond
  int steps = 0;           // tetrahedra visited (for statistics)
};

/// Visibility walk from `start_tet` (a live tetrahedron) towards p: from the current tetrahedron it
/// crosses the first face, in a pseudo-random cyclic order, whose plane separates p from the
/// tetrahedron strictly (exact orient3d of the outward face and p is Positive). The random start of
/// the order (a local generator seeded from `start_tet`, so the walk is deterministic) prevents the
/// cycles a fixed order can make in a non-Delaunay mesh. The walk stops at a tetrahedron none of
/// whose faces separates p (Inside, OnFace, OnEdge or OnVertex by the number of zero orientations),
/// or when the face to cross is a boundary face (Outside). In a non-convex domain, Outside means "not
/// reachable by a straight walk", not necessarily outside. After 4 n + 100 steps it falls back to a
/// scan of every tetrahedron.
PointLocation locate_point(const TetMesh& mesh, const Point3& p, int start_tet);

class CavityInserter {
public:
  explicit CavityInserter(TetMesh& mesh);

  /// The legality check (changes nothing in the mesh): finds the cavity of p seeded at `seed_tet`,
  /// which must hold p (locate_point: Inside, or OnFace of an interior face). Returns None when a
  /// cavity exists, NoCavity when the seed alone does not make one (p on a boundary face, at a
  /// vertex, or outside the seed).
  Refusal find_cavity(const Point3& p, int seed_tet);
  /// The tetrahedra of the last cavity found (valid until the next call).
  const std::vector<int>& cavity() const { return cavity_; }
  /// Whether the last find_cavity had to shrink the Delaunay cavity (the result may then be locally
  /// non-Delaunay; the caller swaps faces).
  bool shrunk() const { return shrunk_; }
  /// The cavity's tetrahedra as stable vertex ids, 4 per tetrahedron (for the operation log).
  const std::vector<std::int64_t>& cavity_ids();
  /// Inserts p into the cavity found by the last successful find_cavity(p, ...) (asserted) and
  /// returns the new vertex. `new_tets()` lists the fan, one tetrahedron per cavity boundary face.
  int insert(const Point3& p);
  const std::vector<int>& new_tets() const { return new_tets_; }

private:
  struct CavityFace {
    int tet;      // the cavity tetrahedron
    int local;    // its face on the cavity's boundary
    int outside;  // the value across it (a tetrahedron or an encoded boundary face)
    int back;     // the face of `outside` facing the cavity (when it is a tetrahedron)
  };
  struct EdgeSlot {
    std::uint64_t key;  // 0 when empty
    int tet;
    int local;
  };
  bool in_cavity(int t) const { return static_cast<std::size_t>(t) < mark_.size() && mark_[static_cast<std::size_t>(t)]; }
  void set_mark(int t, bool on);
  void clear_marks();
  void collect_boundary();
  bool find_violations();
  void reconnect_from_seed();

  TetMesh& mesh_;
  int seed_ = -1;
  bool found_ = false;
  bool shrunk_ = false;
  Point3 point_{0, 0, 0};
  std::vector<int> cavity_;
  std::vector<CavityFace> boundary_;
  std::vector<std::array<int, 4>> fan_;
  std::vector<char> mark_;
  std::vector<int> remove_;
  std::vector<int> scratch_;
  std::vector<int> vertex_mark_;
  std::vector<std::int64_t> cavity_ids_;
  std::vector<int> new_tets_;
  std::vector<EdgeSlot> edges_;
};

}  // namespace evomesh::core3d
