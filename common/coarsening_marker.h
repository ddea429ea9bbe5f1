// The coarsening marker of the dynamic cycle (paper section 8), for both dimensions: which elements
// the coarsening stage removes after a move. "It is possible to classify elements according to a
// deformation measure that assesses the relative change in element shape as a result of mesh
// movement. On the other hand, one can exploit a quality measure to assess the instantaneous element
// shape or aspect ratio. It turns out that the most effective strategy is to coarsen the mesh based
// on a combined assessment of both element deformation and element quality."
//
// An element is marked when any of three ratios exceeds 1; its priority is the largest:
//   deformation  coarsen_sigma / sigma_min, sigma_min the smallest singular value of its deformation
//                matrix A = T~ T^-1 against the start of the move (eq 17; common/mesh_motion.h):
//                the move compressed it. Judged only while the element is as the move left it
//                (MeshTraits<Mesh>::unchanged_since_move: in 2D its area, in 3D its four vertices);
//                one that coarsening has changed since has no deformation of its own any more.
//   quality      coarsen_angle_deg / its smallest angle (2D: the smallest angle of the triangle;
//                3D: the smallest dihedral angle of the tetrahedron).
//   size         the size marker of coarsening to rho (the element is smaller than rho: the region
//                a moving body compresses ahead of it), with the cycle's short-edge rule
//                (CoarseningOptions::short_edge_factor; core2d/coarsening.h, core3d/coarsening.h).
#pragma once

#include "common/coarsening.h"
#include "common/simplex_mesh.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace evomesh {

/// An element as the move left it (what each dimension compares to decide "unchanged").
template <int Dim>
struct ElementSnapshot {
  std::array<int, Dim + 1> vertices{};
  double measure = 0.0;
};

template <class Mesh>
class CycleCoarseningMarker {
public:
  using Traits = MeshTraits<Mesh>;
  using Snapshot = ElementSnapshot<Mesh::dim>;

  /// `coarsening`: the size rules (size_factor, short_edge_factor); the quality rule at
  /// coarsen_angle_deg.
  CycleCoarseningMarker(double coarsen_sigma, double coarsen_angle_deg, const CoarseningOptions<Mesh>& coarsening)
      : coarsen_sigma_(coarsen_sigma), element_(element_marker(with_quality(coarsening, coarsen_angle_deg))) {}

  /// Records the move's deformation (sigma_min by element slot, MeshMover::sigma_min()) and every
  /// element slot as the move left it.
  void record_move(const Mesh& mesh, const std::vector<double>& sigma_min) {
    sigma_min_ = sigma_min;
    moved_.assign(mesh.n_element_slots(), Snapshot{});
    for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e) moved_[static_cast<std::size_t>(e)] = Traits::snapshot(mesh, e);
  }

  /// The priority of removing element e (> 0: marked).
  double operator()(const Mesh& mesh, int e) const {
    double q = 0.0;
    const std::size_t i = static_cast<std::size_t>(e);
    if (i < sigma_min_.size() && i < moved_.size() && Traits::unchanged_since_move(moved_[i], mesh, e)) {
      const double s = sigma_min_[i];
      if (s < coarsen_sigma_) q = std::max(q, coarsen_sigma_ / std::max(s, 1e-12));
    }
    q = std::max(q, element_(mesh, e));  // quality and size
    return q > 1.0 ? q : 0.0;
  }

private:
  static CoarseningOptions<Mesh> with_quality(CoarseningOptions<Mesh> options, double angle_deg) {
    options.quality_angle_deg = angle_deg;
    return options;
  }

  double coarsen_sigma_;
  CoarseningMarker<Mesh> element_;
  std::vector<double> sigma_min_;
  std::vector<Snapshot> moved_;
};

}  // namespace evomesh
