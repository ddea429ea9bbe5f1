// The actions on a mesh the viewer has open (a user's file): what `evomesh ACTION IN OUT OPTIONS`
// runs, built as the command builds it and handed to the App as a Driver to step one attempt at a
// time (STYLE rule 17: the core's drivers, the command's options; no algorithm here).
//
//   view      nothing: the mesh as it is, no driver steps it
//   swap      swap_pipeline<Mesh>() (common/pipeline.h), as `evomesh swap`: Delaunay swaps (3D:
//             sliver removal by swaps)
//   coarsen   coarsen_pipeline<Mesh>() with the size options (--size H or --size-field NAME, required;
//             --no-swap drops the swaps), as `evomesh coarsen`
//   refine    refine_pipeline<Mesh>() with the size options (by default the input's own grading:
//             its rho, else its edges), --method, the size guard, as `evomesh refine`
//   adapt     StaticAdaptation<Mesh> (common/static_adaptation.h) to the vertex field --error NAME with
//             --lambda, --mu, --alpha, --passes on the base rho of the size options, as `evomesh adapt`
//   move      the dynamic cycle (common/dynamic_cycle.h) of the request `evomesh move` makes
//             (apps/in_place.h cycle_request: --tag, --translate / --rotate --about [--axis] /
//             --displacement, --cycles, --scheme, --sliding, the size options), one DynamicCycle per
//             cycle (DynamicCycleDriver)
//
// The options are parsed by the command's own option table (apps/args.h), so their names, defaults,
// checks and messages are the command's. The options that belong to the command's files and reports
// (--report, --out, --msh22, --binary, --ascii, --reorient, --size-file, --field, --move-only,
// --mesh-velocity, --time-step) are refused: the viewer saves with --save / Ctrl+S.
#pragma once

#include "viewer/app.h"

#include <memory>
#include <string>
#include <vector>

namespace evomesh::viewer {

/// The driver of `action` (action_names()) on the App's mesh (2D or 3D) with `options` as on the
/// command line. For "move" the App's parameter panel takes the request's movement and coarsening
/// settings (they apply again from each cycle on, as the panel does for the demos). Throws what the
/// command throws: app::UsageError (a RequestError) for a bad option or an unknown action,
/// InputError for what the mesh lacks (a field).
std::unique_ptr<Driver> make_action_driver(App& app, const std::string& action, const std::vector<std::string>& options);

/// Whether `--name` is an option of `evomesh ACTION` the viewer takes, and whether it takes a value.
/// False for an unknown action, an option the command does not have, or one of the command's own
/// (its files and reports, above).
bool is_action_option(const std::string& action, const std::string& name, bool& takes_value);

/// Splits an options text (the panel's field) at whitespace; '...' and "..." keep their spaces.
std::vector<std::string> split_options(const std::string& text);

}  // namespace evomesh::viewer
