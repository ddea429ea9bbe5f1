#include "viewer/runs.h"

#include "core3d/box_mesh.h"
#include "core3d/length_density.h"
#include "demos/demos.h"
#include "apps/mesh_file.h"
#include "viewer/drivers.h"

#include <memory>
#include <stdexcept>

namespace evomesh::viewer {

namespace {

// The panel's 3D enrichment and sliver bounds on a 3D pipeline.
void apply_3d_bounds(PipelineOptions<core3d::TetMesh>& options, const Parameters& params) {
  options.enrichment.max_radius_edge = params.max_radius_edge;
  options.swaps.max_dihedral_deg = params.sliver_max_dihedral;
  options.swaps.min_dihedral_deg = params.sliver_min_dihedral;
}

template <class Mesh>
std::unique_ptr<Driver> dynamic_demo(App& app, demos::DynamicDemo<Mesh> demo, std::unique_ptr<Mesh>& mesh) {
  mesh = std::make_unique<Mesh>(std::move(demo.mesh));
  return std::make_unique<DynamicCycleDriver<Mesh>>(app, *mesh, demo.motion, demo.cycles, demo.options, app.history.get());
}

std::unique_ptr<Driver> cylinder_channel(App& app) {
  // The adaptation's error source reads the demo object: it lives as long as the driver.
  const auto channel = std::make_shared<const demos::CylinderChannel>();
  app.mesh = std::make_unique<core2d::TriMesh>(channel->initial_mesh());
  core2d::TriMesh& mesh = *app.mesh;
  const int field = mesh.add_field(FieldInfo{"vorticity", 1, TransferRule::Recompute});
  channel->record_vorticity(mesh, field, 0);  // for the view before the first step
  OperationObserver* observer = app.history.get();
  return std::make_unique<StaticAdaptationDriver<core2d::TriMesh>>(
      app, mesh, channel->steps(), [channel, &mesh, observer](int step) { return channel->adaptation(mesh, step, {}, observer); },
      [channel, &mesh, field](int step) { channel->record_vorticity(mesh, field, step); });
}

}  // namespace

PipelineOptions<core3d::TetMesh> box3d_pipeline_options(const Parameters& params) {
  PipelineOptions<core3d::TetMesh> options = refine_pipeline<core3d::TetMesh>();
  options.stages = {PipelineStage::Enrich, PipelineStage::Slivers};  // rho: the box's, uniform
  apply_3d_bounds(options, params);
  return options;
}

core3d::TetMesh make_box3d(const Parameters& params) {
  core3d::BoxOptions box;
  box.nx = box.ny = box.nz = params.box_cells;
  core3d::TetMesh mesh = core3d::make_box_mesh(box);
  set_uniform_density(mesh, params.box_rho);
  return mesh;
}

void build_run(App& app) {
  const Parameters& params = app.params;
  OperationObserver* observer = app.history.get();
  const std::string& demo = app.demo;
  if (demo == "disk-in-duct") {
    app.driver = dynamic_demo(app, demos::disk_in_duct(), app.mesh);
  } else if (demo == "rotating-ellipse") {
    app.driver = dynamic_demo(app, demos::rotating_ellipse(), app.mesh);
  } else if (demo == "sphere-in-box") {
    if (!(params.sphere_h >= 0.1 && params.sphere_h <= 1.0)) throw std::invalid_argument("sphere-in-box: H must be in [0.1, 1]");
    if (params.sphere_cycles < 1 || params.sphere_cycles > 5) throw std::invalid_argument("sphere-in-box: 1 to 5 cycles (the sphere reaches x = 3.25)");
    demos::DynamicDemo<core3d::TetMesh> d = demos::sphere_in_box(params.sphere_h);
    d.cycles = params.sphere_cycles;
    app.driver = dynamic_demo(app, std::move(d), app.mesh3d);
  } else if (demo == "cylinder-channel") {
    app.driver = cylinder_channel(app);
  } else if (demo == "box3d") {
    app.mesh3d = std::make_unique<core3d::TetMesh>(make_box3d(params));
    app.driver = std::make_unique<PipelineDriver<core3d::TetMesh>>(app, *app.mesh3d, box3d_pipeline_options(params), observer);
  } else if (!app.file.empty()) {
    // As the command reads its input (the warnings are the command's, on stderr).
    app::AnyMesh any = app::load_mesh(app.file, false, false);
    app::require_valid_input(any, app.file);
    if (any.dim == 3) app.mesh3d = std::make_unique<core3d::TetMesh>(std::move(any.tet));
    else app.mesh = std::make_unique<core2d::TriMesh>(std::move(any.tri));
    app.driver = std::make_unique<ViewDriver>();
  } else {
    throw std::invalid_argument("nothing to show: give a demo name or a mesh file");
  }
}

}  // namespace evomesh::viewer
