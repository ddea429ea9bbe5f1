// The command under mpirun: `mpirun -np P evomesh refine|coarsen|swap IN OUT ...` (2D today). MPI is
// started only when the command was launched by mpirun (or another MPI launcher) with more than one
// rank, so serial use is unchanged. Rank 0 runs the command as usual (reads the file, computes rho
// on the whole mesh, writes the files and the report); the other ranks wait for its task, take their
// part (distributed/distributed_adaptation.h) and give it back, and leave no file.
#pragma once

#include "apps/report.h"
#include "common/pipeline.h"
#include "core2d/tri_mesh.h"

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

/// Rank 0 of a run with more than one rank: refines (the pipeline of `options`) the mesh across the
/// ranks and puts the gathered mesh back in `mesh`; the report gets "partitions",
/// "partition_elements" and "distributed" (the rounds). Throws UsageError in 3D (not yet
/// distributed).
void run_pipeline_distributed(core2d::TriMesh& mesh, PipelineOptions<core2d::TriMesh> options, Report& report);

}  // namespace evomesh::app
