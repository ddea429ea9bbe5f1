// What each demo and mode of the viewer runs: the mesh, and the Driver (viewer/drivers.h) over the
// core's driver, built from the shared demo definitions (demos/demos.h) and the core's recipes
// (common/pipeline.h) with the parameter panel on top. No algorithm here (STYLE rule 17): each run
// is what the command runs.
//
//   disk-in-duct, rotating-ellipse   demos::disk_in_duct(), demos::rotating_ellipse(): the mesh, the
//                                    motion, the cycles and the options of `evomesh demo`; the panel's
//                                    scheme, Jacobi eps, Poisson's ratio and coarsening thresholds on
//                                    top (from the next cycle on), DynamicCycleDriver<TriMesh>
//   sphere-in-box                    demos::sphere_in_box(params.sphere_h), params.sphere_cycles
//                                    cycles, the same panel (the dihedral threshold), DynamicCycleDriver<TetMesh>
//   cylinder-channel                 demos::CylinderChannel: per time step its adaptation() (two
//                                    passes, the base rho restored first), then record_vorticity()
//                                    (the field "vorticity"), StaticAdaptationDriver<TriMesh>
//   a 2D or 3D mesh file             read and checked as the command reads its input
//                                    (apps/mesh_file.h load_mesh, require_valid_input), shown as it
//                                    is (ViewDriver); App::start_action then runs the file's action
//                                    (viewer/actions.h)
//   box3d                            the unit cube in Kuhn cells (core3d/box_mesh.h) with a uniform rho,
//                                    a Pipeline of the stages enrich and sliver (the 3D refine recipe
//                                    without its rho stage), PipelineDriver<TetMesh>
#pragma once

#include "core2d/pipeline.h"
#include "core3d/pipeline.h"
#include "core3d/tet_mesh.h"
#include "viewer/app.h"

namespace evomesh::viewer {

/// Builds app.mesh or app.mesh3d and app.driver for app.demo (or app.file when demo is empty) with
/// app.params, the events to app.history; a file gets the ViewDriver (its action is started by the
/// App). Throws std::exception (with the reason: InputError for a file) when it cannot.
void build_run(App& app);

/// box3d's pipeline: enrich (without its own sliver removal), then sliver, with the panel's bounds.
PipelineOptions<core3d::TetMesh> box3d_pipeline_options(const Parameters& params);

/// The box3d demo's mesh: the unit cube in params.box_cells^3 Kuhn cells (core3d/box_mesh.h; tags
/// 1 at x = 0, 2 at x = 1, 3 elsewhere), rho = params.box_rho everywhere.
core3d::TetMesh make_box3d(const Parameters& params);

}  // namespace evomesh::viewer
