// The commands that change a mesh, run on a mesh in memory: what the Python module calls, so that
// mesh.refine(size=0.05) means exactly `evomesh refine IN OUT --size 0.05` (the same options, defaults,
// checks and messages), without the files.
#pragma once

#include "apps/commands.h"
#include "apps/mesh_file.h"

#include <string>
#include <vector>

namespace evomesh::app {

/// The commands apply_command runs: refine, coarsen, swap, adapt, move.
std::vector<std::string> in_place_commands();

/// Runs command `name` on `mesh` in place with `options` as on its command line (e.g. {"--size",
/// "0.05", "--report", "r.json"}); `source` stands for IN in messages. Throws UsageError for another
/// command or a bad option, and whatever the command throws (InputError, RequestError, Incomplete).
void apply_command(const std::string& name, AnyMesh& mesh, const std::vector<std::string>& options, const std::string& source = "mesh");

/// The help text of command `name` (`evomesh help NAME`); UsageError for an unknown command.
std::string command_help(const std::string& name);

/// Runs `evomesh WORDS...` in this process (words[0] the command: info, convert, mesh, demo, refine,
/// ...), as main would but for the message and exit status: the error types are thrown. Returns the
/// command's exit status (0, or 3 where a command reports an incomplete run by status).
int run_command(const std::vector<std::string>& words);

/// The dynamic cycle `evomesh move OPTIONS` would run on `mesh` (its motion, options and number of
/// cycles), for a caller that steps it itself (the Python module's Cycle). The options are move's;
/// --move-only, --out and --report belong to the command and are refused (UsageError).
CycleRequest<core2d::TriMesh> cycle_request(core2d::TriMesh& mesh, const std::vector<std::string>& options);
CycleRequest<core3d::TetMesh> cycle_request(core3d::TetMesh& mesh, const std::vector<std::string>& options);

}  // namespace evomesh::app
