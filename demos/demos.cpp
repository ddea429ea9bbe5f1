#include "demos/demos.h"

#include "common/error.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/planar_domain.h"
#include "core3d/solid_domain.h"
#include "core3d/tet_mesher.h"

#include <algorithm>
#include <cmath>

namespace evomesh::demos {

DynamicDemo<core2d::TriMesh> disk_in_duct() {
  // Paper figure 7: the disk finely resolved, the duct coarse, rho graded between them by Laplace.
  core2d::MesherOptions mesher(0.2, 0.2);
  mesher.tag_size = {{4, 0.05}};
  mesher.rho_from_boundary = true;
  DynamicDemo<core2d::TriMesh> demo{core2d::mesh_domain(core2d::builtin_domain("disk-in-duct"), mesher), {}, 7, {}};
  demo.motion.set(4, TagMotion::translation_by(0.5, 0.0));  // one diameter per cycle
  demo.options.rho.source = DensitySource::Boundary;         // the paper's rho, carried with the boundary
  return demo;
}

DynamicDemo<core2d::TriMesh> rotating_ellipse(int cycles, double degrees_per_cycle) {
  EVOMESH_ASSERT(cycles >= 1);
  core2d::MesherOptions mesher(0.2, 0.2);
  mesher.tag_size = {{4, 0.04}};
  mesher.rho_from_boundary = true;
  DynamicDemo<core2d::TriMesh> demo{core2d::mesh_domain(core2d::builtin_domain("rotating-ellipse"), mesher), {}, cycles, {}};
  const double angle = degrees_per_cycle != 0.0 ? degrees_per_cycle * M_PI / 180.0 : M_PI / 2.0 / static_cast<double>(cycles);
  demo.motion.set(4, TagMotion::rotation_by(angle, {0, 0, 0}));
  demo.options.rho.source = DensitySource::Boundary;  // the paper's rho, carried with the boundary
  return demo;
}

std::map<int, double> sphere_in_box_tag_size(double h) { return {{4, 0.4 * h}}; }

DynamicDemo<core3d::TetMesh> sphere_in_box(double h) {
  // As the paper's figure 7 in 3D: the sphere finely resolved, the box coarse, rho graded by Laplace.
  core3d::MesherOptions mesher(h, h);
  mesher.tag_size = sphere_in_box_tag_size(h);
  mesher.rho_from_boundary = true;
  mesher.coarsen_to_rho = true;  // the walls at H, not at the sphere's grid (core3d/tet_mesher.h)
  mesher.coarsen_passes = 4;
  DynamicDemo<core3d::TetMesh> demo{core3d::mesh_domain(core3d::builtin_domain("sphere-in-box"), mesher), {}, 5, {}};
  demo.motion.set(4, TagMotion::translation_by(0.5, 0.0, 0.0));  // one diameter per cycle
  demo.options.rho.source = DensitySource::Uniform;  // rho: the sphere's spacing on it, H on the walls,
  demo.options.rho.uniform_length = h;               // Laplace between (as meshed)
  demo.options.rho.tag_size = mesher.tag_size;
  demo.options.keep_rigid_surfaces = true;  // the sphere keeps its surface mesh (common/dynamic_cycle.h)
  return demo;
}

CylinderChannel::CylinderChannel(int steps) : steps_(steps), speed_(1.4 / static_cast<double>(std::max(1, steps - 1))) {
  EVOMESH_ASSERT(steps >= 1);
}

core2d::TriMesh CylinderChannel::initial_mesh() const {
  return core2d::mesh_domain(core2d::builtin_domain("cylinder-channel"), core2d::MesherOptions{kBaseSize, 0, true, {}});
}

Point3 CylinderChannel::vortex(int which, int step) const {
  // A vortex pair of the street: the upper one shed first, the lower one a little behind.
  const double x0 = which == 0 ? 0.40 : 0.25, y = which == 0 ? 0.25 : 0.15;
  return {x0 + speed_ * step, y, 0.0};
}

double CylinderChannel::vorticity(const Point3& p, int step) const {
  const Point3 a = vortex(0, step), b = vortex(1, step);
  return std::exp(-squared_distance(a, p) / (kCore * kCore)) + std::exp(-squared_distance(b, p) / (kCore * kCore));
}

StaticAdaptationOptions<core2d::TriMesh> CylinderChannel::adaptation_options(const AdaptationParameters& parameters) const {
  StaticAdaptationOptions<core2d::TriMesh> options;
  options.parameters = parameters;
  options.passes = 2;
  return options;
}

StaticAdaptation<core2d::TriMesh> CylinderChannel::adaptation(core2d::TriMesh& mesh, int step, const AdaptationParameters& parameters,
                                                              OperationObserver* observer) const {
  for (core2d::VertexHandle v : mesh.vertices()) mesh.set_rho(v, kBaseSize);
  ErrorSource source;
  source.function = [this, step](const Point3& p) { return vorticity(p, step); };
  return StaticAdaptation<core2d::TriMesh>(mesh, source, adaptation_options(parameters), observer);
}

void CylinderChannel::record_vorticity(core2d::TriMesh& mesh, int field, int step) const {
  for (core2d::VertexHandle v : mesh.vertices()) mesh.field(v, field)[0] = vorticity(mesh.position(v.idx()), step);
}

}  // namespace evomesh::demos
