// The subcommands of `evomesh`. Each returns the exit status: 0 success, 1 bad input, 2 bad usage,
// 3 the algorithm could not complete what was asked. Errors are thrown (the library's InputError and
// RequestError, the command's UsageError and Incomplete) and turned into messages and statuses by
// main's single handler.
#pragma once

#include "apps/args.h"
#include "apps/output_files.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/enrichment.h"
#include "core3d/dynamic_cycle.h"
#include "io/json.h"

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace evomesh::app {

/// The algorithm could not complete what was asked (exit status 3). The library reports that as a value
/// (a failed cycle, a refused stage); the command throws this when the run cannot go on without it.
class Incomplete : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct AnyMesh;  // apps/mesh_file.h

struct Command {
  CommandSpec spec;
  std::function<int(const Args&)> run;
  /// For the commands that change a mesh (refine, coarsen, swap, adapt, move): the work on a mesh in
  /// memory, everything but reading IN and writing OUT (the field rules, the run, the report to
  /// --report). `run` is then file_command(apply): read, apply, write. The Python module calls it
  /// (apps/in_place.h). What it writes (the report, frames) it stages in `outputs`
  /// (apps/output_files.h), which the caller commits when everything succeeded.
  std::function<void(const Args&, AnyMesh&, OutputFiles&)> apply;
};

/// The `run` of a command that changes a mesh: declares its files (declare_files: an unknown OUT
/// type, an output that is an input, refused before any work), reads IN, applies, stages OUT, prints
/// a line about it unless --quiet, and commits: a failure anywhere leaves no file.
std::function<int(const Args&)> file_command(std::function<void(const Args&, AnyMesh&, OutputFiles&)> apply, bool summary = true);

/// Every command, in the order of `evomesh`'s overview.
std::vector<Command> all_commands();

Command info_command();
Command convert_command();
Command deformation_command();
Command demo_command();
Command mesh_command();
/// `evomesh mesh FILE OUT`: a user's boundary meshed (apps/cmd_mesh_file.cpp).
int run_mesh_file(const Args& args);
Command refine_command();
Command coarsen_command();
Command swap_command();
Command adapt_command();

const char* version();

int run_cylinder_channel_demo(const Args& args);
int run_disk_in_duct_demo(const Args& args);
/// demo crack-nucleation (apps/demo_crack_nucleation.cpp, physics/crack_nucleation.h).
int run_crack_nucleation_demo(const Args& args);
/// demo vortex-shedding (apps/demo_vortex_shedding.cpp, physics/vortex_shedding.h).
int run_vortex_shedding_demo(const Args& args);
/// `evomesh validate NAME`: the physics measured against its theory (apps/cmd_validate.cpp).
Command validate_command();
Command move_command();

/// What `evomesh move` would run on a mesh: the boundary motion of one cycle, the cycle's options,
/// the number of cycles (from --tag, --translate / --rotate / --displacement, --cycles and the rest;
/// UsageError as the command's). For the Python module's cycle object (apps/in_place.h).
template <class Mesh>
struct CycleRequest {
  BoundaryMotion motion;
  DynamicCycleOptions<Mesh> options;
  int cycles = 1;
};
/// move's checks of --tag, the kind of motion and --cycles; the number of cycles.
int move_cycles(const Args& args);
CycleRequest<core2d::TriMesh> move_request(const Args& args, core2d::TriMesh& mesh, int cycles);
CycleRequest<core3d::TetMesh> move_request(const Args& args, core3d::TetMesh& mesh, int cycles);

/// The dynamic cycle's options: `options` (a demo's, or the library's defaults) with --scheme,
/// --method and --settle applied.
DynamicCycleOptions<core2d::TriMesh> cycle_options(const Args& args, DynamicCycleOptions<core2d::TriMesh> options = {});
/// Runs `cycles` dynamic cycles, printing a row per cycle; with `out`, frames, .pvd and SVGs there;
/// the report to `report_path` (default OUT/report.json); all staged in `outputs` (the caller
/// commits). Throws Incomplete when a move fails.
void run_cycles(core2d::TriMesh& mesh, const BoundaryMotion& motion, int cycles, const DynamicCycleOptions<core2d::TriMesh>& options,
                const std::string& name, const std::string& out, std::string report_path, const Args& args, OutputFiles& outputs);
int run_rotating_ellipse_demo(const Args& args);
int run_sphere_in_box_demo(const Args& args);
/// The 3D run_cycles (apps/demo_sphere_in_box.cpp): `extra` members go into the report's root.
void run_cycles_3d(core3d::TetMesh& mesh, const BoundaryMotion& motion, int cycles, const DynamicCycleOptions<core3d::TetMesh>& options,
                   const std::string& name, const std::string& out, std::string report_path, const Args& args, Json extra, OutputFiles& outputs);

/// --method cpi|voronoi (UsageError otherwise).
core2d::PlacementMethod placement_method(const Args& args);

}  // namespace evomesh::app
