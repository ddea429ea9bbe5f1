// The built-in demonstrations of the paper, defined once for every front end: the command
// (`evomesh demo NAME`), the viewer (`evomesh-viewer --demo NAME`) and the notebooks build each demo
// from here (its mesh, its motion or error estimator, its options), then apply their own user's
// settings (the movement scheme, the point placement) on top. The algorithms are the core's
// drivers; nothing here adapts a mesh by itself.
//
//   disk-in-duct      figures 7-11: a disk of diameter 0.5 in the duct [0,8] x [0,2], resolved at 0.05
//                     in a duct meshed at 0.2 (rho graded by Laplace), moved one diameter to the
//                     right per cycle, 7 cycles (the dynamic cycle, common/dynamic_cycle.h)
//   rotating-ellipse  an ellipse (semi-axes 0.6, 0.2, resolved at 0.04) in the box [-2,2]^2 turned
//                     90 degrees in 6 cycles
//   cylinder-channel  figures 2-6: static adaptation (common/static_adaptation.h) to the vorticity of
//                     two Gaussian vortices shed from the cylinder and advected 1.4 downstream over
//                     the time steps; base edge length 0.02, two passes per step
//   sphere-in-box     the 3D cycle: a sphere of radius 0.25 in the box [0,4] x [0,1] x [0,1], resolved
//                     at 0.4 H in a box meshed at H (default 0.2), moved one diameter along x per
//                     cycle, 5 cycles (x = 0.75 to 3.25)
#pragma once

#include "common/boundary_motion.h"
#include "common/point.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/static_adaptation.h"
#include "core2d/tri_mesh.h"
#include "core3d/dynamic_cycle.h"
#include "core3d/tet_mesh.h"

#include <map>
#include <string>

namespace evomesh::demos {

/// A dynamic demo: the mesh at the start, the boundary motion of one cycle, the cycles, the options
/// of the cycle (the front end may change the scheme, the placement, the thresholds).
template <class Mesh>
struct DynamicDemo {
  Mesh mesh;
  BoundaryMotion motion;
  int cycles = 0;
  DynamicCycleOptions<Mesh> options;
};

/// Figures 7-11.
DynamicDemo<core2d::TriMesh> disk_in_duct();
/// The ellipse turned 90 degrees in `cycles` cycles, or `degrees_per_cycle` degrees per cycle when
/// it is not 0 (the command's --angle).
DynamicDemo<core2d::TriMesh> rotating_ellipse(int cycles = 6, double degrees_per_cycle = 0.0);
/// The 3D cycle with the box's edge length H (the sphere's: 0.4 H).
DynamicDemo<core3d::TetMesh> sphere_in_box(double h = 0.2);
/// The sphere-in-box spacings by tag for the box size H (the sphere, tag 4: 0.4 H).
std::map<int, double> sphere_in_box_tag_size(double h);

/// Figures 2-6: static adaptation following two vortices (the error estimator E is their analytic
/// vorticity magnitude, paper section 4's "estimator constructed from a specific physical property").
class CylinderChannel {
public:
  static constexpr double kBaseSize = 0.02;  // the channel's base edge length
  static constexpr double kCore = 0.03;      // the vortex core radius (Gaussian width)

  /// Over `steps` time steps the vortex pair travels 1.4 downstream.
  explicit CylinderChannel(int steps = 20);
  int steps() const { return steps_; }
  /// The channel meshed at the base size, with rho = the base size.
  core2d::TriMesh initial_mesh() const;
  /// The centre of vortex `which` (0: the upper one, shed first; 1: the lower) at time step `step`.
  Point3 vortex(int which, int step) const;
  /// E at p and time step `step`: the sum of the two Gaussians.
  double vorticity(const Point3& p, int step) const;
  /// The adaptation of one time step: eqs (1)-(4) with these parameters, two passes.
  StaticAdaptationOptions<core2d::TriMesh> adaptation_options(const AdaptationParameters& parameters = {}) const;
  /// Time step `step` on the mesh: the base rho back at every vertex, then the adaptation driver
  /// (StaticAdaptation<TriMesh>) to step or run; the source it holds reads this object.
  StaticAdaptation<core2d::TriMesh> adaptation(core2d::TriMesh& mesh, int step, const AdaptationParameters& parameters = {},
                                               OperationObserver* observer = nullptr) const;
  /// Writes the vorticity of step `step` into the mesh's scalar field `field` (for frames and views).
  void record_vorticity(core2d::TriMesh& mesh, int field, int step) const;

private:
  int steps_;
  double speed_;
};

}  // namespace evomesh::demos
