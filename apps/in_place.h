// The commands that change a mesh, run on a mesh in memory: what the Python module calls, so that
// mesh.refine(size=0.05) means exactly `evomesh refine IN OUT --size 0.05` (the same options, defaults,
// checks and messages), without the files.
#pragma once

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

}  // namespace evomesh::app
