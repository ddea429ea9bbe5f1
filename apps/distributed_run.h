// The command under mpirun: `mpirun -np P evomesh refine|coarsen|swap IN OUT ...` in 2D and 3D. MPI is
// started only when the command was launched by mpirun (or another MPI launcher) with more than one
// rank, so serial use is unchanged. Rank 0 runs the command as usual (reads the file, computes rho
// on the whole mesh, writes the files and the report); the other ranks wait for its task, take their
// part (distributed/distributed_adaptation.h) and give it back, and leave no file.
#pragma once

#include "apps/args.h"
#include "apps/report.h"
#include "common/dynamic_cycle.h"
#include "common/pipeline.h"
#include "common/static_adaptation.h"
#include "core2d/tri_mesh.h"
#include "core3d/tet_mesh.h"
#include "io/vtu.h"

#include <string>

namespace evomesh::app {

/// Starts MPI when the environment says a launcher started more than one rank (OpenMPI's
/// OMPI_COMM_WORLD_SIZE, PMI_SIZE). Returns true on a rank other than 0, which must then call
/// run_worker() instead of the command.
bool start_mpi(int* argc, char*** argv);
/// A worker rank's whole life: waits for rank 0's task, runs its share, returns the exit status.
int run_worker();
/// Ends MPI (rank 0 first tells idle workers to stop). `status` != 0 while a distributed task runs:
/// the others are waiting in a collective, so MPI_Abort.
void finish_mpi(int status);

/// The option that lets a tetrahedral mesh be adapted across ranks (`--experimental-distributed-3d`).
OptionSpec experimental_3d_option_spec();
/// Under mpirun: a tetrahedral mesh without that option is refused (UsageError, exit 2): the
/// distributed 3D refinement is not yet at the serial figures (README) and can be far slower.
void require_distributed_dimension(const Args& args, int dim);

/// Rank 0 after a distributed task: every rank still holds its part of the result (the pieces of a
/// .pvtu). False in a serial run.
bool distributed_parts_held();
/// Rank 0, when distributed_parts_held(): every rank writes its part as piece `rank` of the .pvtu
/// `pvtu_path` (io/pvtu.h: NAME_rank.vtu, its global vertex ids as GlobalNodeId, the quality
/// measures as cell data) into `folder` (the staged folder of the pieces, on a file system every rank
/// sees); `layout` gets rank 0's piece (the arrays the index declares). Returns the number of pieces.
/// A rank that cannot write is an InputError naming its piece; a piece rank 0 cannot see afterwards
/// too (the ranks do not share the folder). Collective.
int write_distributed_pieces(const std::string& folder, const std::string& pvtu_path, const VtuWriteOptions& options, MeshData& layout);

/// Rank 0 of a run with more than one rank: runs the pipeline of `options` on the mesh across the
/// ranks and puts the gathered mesh back in `mesh`; the report gets "partitions",
/// "partition_elements" and "distributed" (the rounds). core2d::TriMesh or core3d::TetMesh.
template <class Mesh>
void run_pipeline_distributed(Mesh& mesh, PipelineOptions<Mesh> options, Report& report);

/// Rank 0: static adaptation (paper section 4) across the ranks
/// (distributed::adapt_to_error_distributed: E from the vertex field `error_field`, its statistics
/// reduced over the ranks, eqs 1-4 on the base rho, the mesh's rho when called; coarsen, swap and
/// enrich distributed; `options.passes` times, distributed once and gathered once). The report as
/// run_pipeline_distributed's, the rounds of every pass in one list.
template <class Mesh>
AdaptationCounts adapt_distributed_passes(Mesh& mesh, const std::string& error_field, const StaticAdaptationOptions<Mesh>& options, Report& report);

/// --out under mpirun: the folder the frames are staged in (empty: no frames) and the name the
/// user gave it (for the messages). Frame k is frame_k.pvtu there, one piece per rank in frame_k/.
struct DistributedFrames {
  std::string staged, shown;
  /// Frame k's index file name, "frame_kkkk.pvtu".
  static std::string file_name(int k);
};

/// Rank 0: `cycles` dynamic cycles of `motion` across the ranks (distributed/distributed_cycle.h:
/// the Jacobi movement with its halo exchange, the adaptation as distributed adaptation's rounds):
/// rho computed once on the whole mesh from options.rho (and the size guard), then carried with the
/// vertices; the motion reversed every `reverse_every` cycles (0: never, as --back-and-forth); the
/// gathered mesh back in `mesh`; the report as run_pipeline_distributed's with a "cycles" list of
/// every `report_every`-th cycle (and the last); with `frames`, frame 0 before the first cycle and
/// one after each cycle whose move did not fail, every rank writing its piece. Incomplete (exit 3)
/// when a cycle's move failed.
template <class Mesh>
void run_cycles_distributed(Mesh& mesh, const BoundaryMotion& motion, int cycles, long reverse_every, long report_every,
                            DynamicCycleOptions<Mesh> options, Report& report, const DistributedFrames& frames = {});

/// Rank 0: `cycles` movement stages alone (--move-only) across the ranks
/// (distributed/distributed_move.h), the motion reversed every `reverse_every` cycles: the moved
/// positions put back into `mesh`, which keeps its vertices and elements in their order; the report
/// as run_cycles_distributed's, its "cycles" (every `report_every`-th and the last) with the
/// angles, sub-steps, refusals, sigma_min and the fraction reached; the frames as there.
/// Incomplete (exit 3) when a cycle's move failed.
template <class Mesh>
void run_move_only_distributed(Mesh& mesh, const BoundaryMotion& motion, int cycles, long reverse_every, long report_every,
                               MeshMotionOptions options, Report& report, const DistributedFrames& frames = {});

}  // namespace evomesh::app
