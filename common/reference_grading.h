// The input's grading transported with the boundary: how the dynamic cycle carries rho from
// DensitySource::Input over thousands of cycles without drift (common/length_density.h, issue 24).
//
// Why. Carried as a value of each vertex, rho travels wherever the vertices go, and over thousands
// of cycles they wander: a move forth and its move back are not inverse maps once coarsening and
// enrichment have changed the mesh in between, so every vertex takes a small random step per
// cycle, and with it its rho. A random walk of values is a diffusion: the grading near a body,
// finest on it and growing away from it (a convex minimum), is smoothed and its minimum rises. A
// NACA 0012 pitched back and forth 10,000 times lost 13.5% of its triangles with the Jacobi scheme
// and 19% in 6,000 cycles with Laplace's, although every mesh was at its rho. (Carrying each
// vertex's reference position instead, interpolated at new vertices, walks just the same: 10.8%.)
//
// What. The cycle keeps the mesh it started with (the reference: its positions, elements and the
// Input rho) and, at every rho stage, the map from the current domain back to it:
//   - on the constrained vertices (boundary, interfaces) the map is known: each carries its
//     reference position X, kept through every move (a wall stays, a body's vertex moves with the
//     body) and, where a split adds a vertex, the similarity of the split edge's two ends applied
//     to the new point (FieldInfo::boundary_map; exact for a rigid body wherever the point lies
//     off the chord: the linear extension of the triangle beside the edge, a field of space's
//     rule, took the harmonic X of its third vertex and left the body's new vertices 8e-4 off
//     once coarsening beside it brought splits). It is the internal vertex field
//     kReferencePositionField (FieldInfo::internal: never written, listed or shown);
//   - inside, X is the harmonic extension of the boundary's (a P1 Laplace solve per coordinate,
//     the solver of the Boundary source): it depends only on where the boundary is, not on the
//     vertices' history, so a body brought back to where it started gets back the identity map
//     and the input's rho to rounding;
//   - rho(v) = rho_ref(X(v)), the reference grading's linear interpolant at X(v), by a walk in the
//     reference mesh (common/moved_fields.h's IncidenceWalker) from the element a vertex's previous
//     walk ended in (kReferenceElementField; a new vertex starts from its nearest old vertex's).
// The map is one-to-one while the boundary's displacement is small against the clearance around
// it (a body pitched or bobbing). A body moved farther than that (a sphere translated by its radius
// in a box whose walls are a radius away) stretches or folds the harmonic map, and the grading
// pushed through it is no longer the input's (its fine shell stretched behind the body: a quarter
// more tetrahedra after five such cycles). So while any element's measure in the reference is
// outside [1/kFoldRatio, kFoldRatio] times its own, the rho stage keeps the carried rho at every
// vertex (the former rule, and the drift with it) until the body is back within reach. Tried and
// left: that fallback per element's vertices only (the carried and transported values side by side
// drifted upwards: the NACA 0012 gained 10% in 10,000 cycles). The Boundary source is the one for a
// body that travels (common/dynamic_cycle.h).
//
// Cost: the reference mesh (a copy of the input, once); per rho stage one assembly and set-up of
// the P1 Laplacian and a solve per coordinate (LaplaceMotion with tau = 1), and one short walk per
// vertex.
#pragma once

#include "common/error.h"
#include "common/field_set.h"
#include "common/laplace_motion.h"
#include "common/length_density.h"
#include "common/moved_fields.h"
#include "common/point.h"
#include "common/simplex.h"
#include "common/simplex_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace evomesh {

/// The internal vertex field of each vertex's reference position (FieldInfo::internal).
inline constexpr const char* kReferencePositionField = "evomesh.reference_position";
/// ... and the one that holds the reference element its last walk ended in.
inline constexpr const char* kReferenceElementField = "evomesh.reference_element";

template <class Mesh>
class ReferenceGrading {
public:
  static constexpr int kNodes = Mesh::dim + 1;
  static constexpr double kFoldRatio = 2.0;  // the map is used while every element's reference
                                             // measure is within [1/2, 2] times its own

  /// The reference: `mesh` as it is (rho set at every vertex of a live element), copied.
  explicit ReferenceGrading(const Mesh& mesh) : mesh_(mesh), positions_(positions(mesh_)), walker_(mesh_, positions_) {}
  ReferenceGrading(const ReferenceGrading&) = delete;  // the walker refers to mesh_ and positions_
  ReferenceGrading& operator=(const ReferenceGrading&) = delete;

  /// Gives every vertex of `mesh` (the reference mesh itself, before any operator) its reference
  /// position (= its position) and its own reference element as the first walk's start.
  void attach(Mesh& mesh) const {
    EVOMESH_ASSERT(mesh.n_vertex_slots() == mesh_.n_vertex_slots());
    const int f = internal_field(mesh, kReferencePositionField, 3, TransferRule::Interpolate, /*boundary_map=*/true);
    const int g = internal_field(mesh, kReferenceElementField, 1, TransferRule::KeepSurvivor);
    for (int v = 0; v < static_cast<int>(mesh.n_vertex_slots()); ++v) {
      const Point3 p = mesh.position(v);
      for (int c = 0; c < 3; ++c) mesh.field(v, f, c) = p[static_cast<std::size_t>(c)];
      mesh.field(v, g, 0) = static_cast<double>(walker_.element_of(v));
    }
  }

  /// The rho stage: X inside from the boundary's (harmonic extension), then rho = rho_ref(X) at
  /// every live vertex. Where the map folds or distorts an element beyond kFoldRatio, every vertex
  /// keeps its carried rho instead (see the header) and the result is false.
  bool evaluate(Mesh& mesh, const LaplaceOptions& laplace) const {
    const int f = mesh.find_field(kReferencePositionField), g = mesh.find_field(kReferenceElementField);
    EVOMESH_ASSERT_MSG(f >= 0 && g >= 0, "ReferenceGrading::evaluate: the mesh has no reference positions");
    int e = walker_.any_element();
    if (e < 0) return false;  // an empty reference: nothing to take rho from
    const std::size_t n = mesh.n_vertex_slots();
    extend_inside(mesh, f, laplace);
    if (folded(mesh, f)) return false;  // every vertex keeps its carried rho
    const int n_reference = static_cast<int>(mesh_.n_element_slots());
    std::array<double, kNodes> lambda{};
    for (int v = 0; v < static_cast<int>(n); ++v) {
      if (!mesh.is_vertex_live(v)) continue;
      const Point3 x{mesh.field(v, f, 0), mesh.field(v, f, 1), mesh.field(v, f, 2)};
      const double hint = mesh.field(v, g, 0);
      if (hint >= 0 && hint < n_reference && mesh_.is_element_live(static_cast<int>(hint))) e = static_cast<int>(hint);
      e = walker_.locate(x, e, lambda);
      // A straight walk stops at the boundary: across a hole or round a concave corner it can end
      // outside although x is inside. Then a scan finds the element that holds x (or the nearest):
      // rare, since the starts are near.
      if (walker_.outside() && *std::min_element(lambda.begin(), lambda.end()) < -kOutsideTolerance) e = scan(x, lambda);
      mesh.field(v, g, 0) = static_cast<double>(e);
      const auto& ev = mesh_.element_vertices(e);
      double value = 0, low = mesh_.rho(ev[0]), high = low;
      for (int i = 0; i < kNodes; ++i) {
        const double r = mesh_.rho(ev[static_cast<std::size_t>(i)]);
        value += lambda[static_cast<std::size_t>(i)] * r;
        low = std::min(low, r);
        high = std::max(high, r);
      }
      mesh.set_rho(v, std::clamp(value, low, high));  // off the reference's chords: its nearest element's range
    }
    return true;
  }

  /// The reference positions of every vertex slot, kept across a move stage (the mover resamples
  /// Interpolate fields as fields of space; a constrained vertex's X must stay its own).
  static std::vector<Point3> save(const Mesh& mesh) {
    const int f = mesh.find_field(kReferencePositionField);
    std::vector<Point3> out;
    if (f < 0) return out;
    out.resize(mesh.n_vertex_slots());
    for (std::size_t v = 0; v < out.size(); ++v)
      for (int c = 0; c < 3; ++c) out[v][static_cast<std::size_t>(c)] = mesh.field(static_cast<int>(v), f, c);
    return out;
  }
  static void restore(Mesh& mesh, const std::vector<Point3>& saved) {
    const int f = mesh.find_field(kReferencePositionField);
    if (f < 0 || saved.empty()) return;
    EVOMESH_ASSERT(saved.size() == mesh.n_vertex_slots());
    for (std::size_t v = 0; v < saved.size(); ++v)
      for (int c = 0; c < 3; ++c) mesh.field(static_cast<int>(v), f, c) = saved[v][static_cast<std::size_t>(c)];
  }

private:
  static constexpr double kOutsideTolerance = 0.25;  // a point of a curved boundary off the chord

  // Whether the map is folded or distorted somewhere: an element whose measure in the reference
  // (its corners at their X) is not within [1/kFoldRatio, kFoldRatio] times its own.
  static bool folded(const Mesh& mesh, int f) {
    for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e) {
      if (!mesh.is_element_live(e)) continue;
      const auto ev = mesh.element_vertices(e);
      std::array<Point3, kNodes> x, r;
      const Point3* px[kNodes];
      const Point3* pr[kNodes];
      for (int i = 0; i < kNodes; ++i) {
        const int v = ev[static_cast<std::size_t>(i)];
        x[static_cast<std::size_t>(i)] = mesh.position(v);
        r[static_cast<std::size_t>(i)] = {mesh.field(v, f, 0), mesh.field(v, f, 1), mesh.field(v, f, 2)};
        px[i] = &x[static_cast<std::size_t>(i)];
        pr[i] = &r[static_cast<std::size_t>(i)];
      }
      const double now = Simplex<Mesh::dim>::signed_measure(px), then = Simplex<Mesh::dim>::signed_measure(pr);
      if (!(then > now / kFoldRatio && then < now * kFoldRatio)) return true;
    }
    return false;
  }

  // X at the interior vertices: per coordinate, the P1 Laplace solution with the constrained
  // vertices' X as Dirichlet data, solved by the density solver with rho as its scratch (shifted to
  // be positive; the caller saves rho and sets it afterwards).
  // X inside: the harmonic extension of the constrained vertices' X, all Dim coordinates on one
  // matrix: the P1 Laplacian (tau = 1; in 2D the cotangent weights of the Boundary source's solve),
  // assembled and set up once, by LaplaceMotion, whose Dirichlet vertices are these constrained ones.
  static void extend_inside(Mesh& mesh, int f, const LaplaceOptions& laplace) {
    LaplaceMotionOptions options;
    options.variable_diffusivity = false;
    options.tolerance = laplace.tolerance;
    options.max_iterations = laplace.max_iterations;
    LaplaceMotion<Mesh::dim> extension(mesh, options);
    std::vector<Point3> x(mesh.n_vertex_slots(), Point3{0, 0, 0});
    for (std::size_t v = 0; v < x.size(); ++v)
      if (mesh.is_vertex_live(static_cast<int>(v)))
        for (int c = 0; c < 3; ++c) x[v][static_cast<std::size_t>(c)] = mesh.field(static_cast<int>(v), f, c);
    extension.solve(x);
    for (int v : extension.topology().unknown2vertex)
      for (int c = 0; c < Mesh::dim; ++c) mesh.field(v, f, c) = x[static_cast<std::size_t>(v)][static_cast<std::size_t>(c)];
  }

  int scan(const Point3& x, std::array<double, kNodes>& lambda) const {
    int best = -1;
    double best_low = -std::numeric_limits<double>::infinity();
    for (int e = 0; e < static_cast<int>(mesh_.n_element_slots()); ++e) {
      if (!mesh_.is_element_live(e)) continue;
      const auto& ev = mesh_.element_vertices(e);
      std::array<Point3, kNodes> corners;
      for (int i = 0; i < kNodes; ++i) corners[static_cast<std::size_t>(i)] = positions_[static_cast<std::size_t>(ev[static_cast<std::size_t>(i)])];
      const std::array<double, kNodes> l = detail::barycentric<Mesh::dim>(corners, x);
      const double low = *std::min_element(l.begin(), l.end());
      if (low > best_low) {
        best_low = low;
        best = e;
        lambda = l;
      }
    }
    return best;
  }

  static int internal_field(Mesh& mesh, const char* name, int components, TransferRule rule, bool boundary_map = false) {
    const int f = mesh.find_field(name);
    if (f >= 0) return f;
    FieldInfo info{name, components, rule};
    info.internal = true;
    info.boundary_map = boundary_map;
    return mesh.add_field(info);
  }

  Mesh mesh_;
  std::vector<Point3> positions_;
  mutable IncidenceWalker<Mesh> walker_;
};

}  // namespace evomesh
