// The distributed dynamic cycle (paper sections 5-8 across MPI ranks): move, then coarsen and
// enrich, on a mesh distributed by distributed_adaptation.h, in either dimension.
//
// One cycle
//  1. Every rank runs the serial cycle (common/dynamic_cycle.h, one cycle: move, coarsen, swap,
//     boundary, rho, enrich, with its further rounds when a move stops short and its settling
//     rounds) on its part, the interface to the other parts frozen for the adaptation stages, as
//     the first round of distributed adaptation. The move is the Jacobi edge scheme (eqs 10-11) over
//     the whole mesh at once: the interface vertices are unknowns like any interior vertex, their
//     element sums added over the parts that hold them (interface_exchange.h), and the deformation
//     monitor's verdict (section 8) reduced over the ranks, so every part takes the same sub-steps
//     and the copies of an interface vertex move alike, bit for bit.
//  2. Later rounds of distributed adaptation (distributed_adaptation.h: repartition with the frozen
//     band weighted, migrate, adapt the region around the old interface with coarsening, swaps and
//     enrichment) until no element the enrichment would refine touches a frozen vertex. Each
//     repartition is the rebalance: the parts are within METIS's tolerance after every cycle.
//  The mesh velocity (options.velocity_field) is the sum of the cycle's rounds, as in the serial
//  cycle: a vertex field that travels with its vertices through the migrations.
//  rho is carried with the vertices (DensitySource::Carried: the point field "rho" of the parts,
//  set on the whole mesh before it was distributed, as for distributed refinement); the cycle's
//  controls (hmin, hmax, hgrad) apply.
//
// Laplace (eq 5) and elasticity (eqs 6-9) move the same way: their systems are the whole mesh's,
// solved by CG across the ranks (common/shared_cg.h), preconditioned by the diagonal (Laplace) or
// the vertices' diagonal blocks (elasticity). Not distributed yet: the cycle's Input and Boundary
// densities (a reference mesh, a Laplace solve of rho).
#pragma once

#include "common/dynamic_cycle.h"
#include "distributed/distributed_adaptation.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace evomesh::distributed {

class Communicator;

/// One distributed cycle, the same on every rank.
struct DistributedCycleRecord {
  CycleRecord serial;            // the first round's cycle (rank 0's; the move's figures are global:
                                 // substeps, rounds, sigma_min, move_failed)
  std::int64_t shared_vertices = 0;  // interface vertex copies (a vertex held by k ranks counts k times)
  std::int64_t halo_bytes = 0;   // the move's communication, all ranks' sends summed
  DistributedReport adaptation;  // the rounds (the first is the serial cycle's)
  double seconds = 0.0;
};

/// `n_cycles` cycles of `motion` (one cycle's boundary displacement) on the distributed mesh; the
/// options as the serial cycle's (options.rho.source must be Carried, options.motion.scheme Jacobi or
/// Laplace: RequestError otherwise). Stops after a cycle whose move failed (records().back().serial.move_failed;
/// the mesh valid, as the serial cycle leaves it). part.masks must describe the current interface
/// (distribute gives them). `after_cycle`, when given, is called on every rank after each cycle
/// whose move did not fail, with the part and the cycle's number from 1 (the command writes its
/// frames there). Collective.
template <class Mesh>
Part cycle_distributed(Part part, const BoundaryMotion& motion, int n_cycles, const DynamicCycleOptions<Mesh>& options,
                       const DistributedOptions& distributed, const Communicator& comm, std::vector<DistributedCycleRecord>* records,
                       const std::function<void(const Part&, int cycle)>& after_cycle = {});

}  // namespace evomesh::distributed
