// The static commands (refine, coarsen, swap) on tetrahedral meshes: core3d's operators behind the
// same options and the same report as in 2D, with dihedral angles.
#pragma once

#include "apps/args.h"
#include "apps/mesh_file.h"
#include "apps/report.h"
#include "core3d/static_adaptation.h"

namespace evomesh::app {

/// rho on a tetrahedral mesh from --size H, --size-field NAME, or the boundary (Laplace inside).
/// Returns "uniform", "field" or "boundary".
std::string set_rho_3d(core3d::TetMesh& mesh, const Args& args);

/// The dihedral summary of a mesh for the report's before-sliver-removal record.
Json dihedral_summary(const core3d::TetMesh& mesh);

/// Sliver removal (swaps; point insertion when insert_points; smoothing) with its counts and the
/// dihedral summary before it (before_sliver_removal) in the report.
void remove_slivers_3d(core3d::TetMesh& mesh, Report& report, bool insert_points);

int coarsen_3d(const Args& args, AnyMesh& mesh, Report& report);
int adapt_3d(const Args& args, AnyMesh& mesh, const StaticAdaptationOptions<core3d::TetMesh>& options);
int refine_3d(const Args& args, AnyMesh& mesh, Report& report);
int swap_3d(const Args& args, AnyMesh& mesh, Report& report);

}  // namespace evomesh::app
