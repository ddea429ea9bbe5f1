#include "distributed/distributed_cycle.h"

#include "common/error.h"
#include "core2d/dynamic_cycle.h"
#include "core3d/dynamic_cycle.h"
#include "distributed/communicator.h"
#include "distributed/interface_exchange.h"

#include <algorithm>
#include <chrono>

namespace evomesh::distributed {

template <class Mesh>
Part cycle_distributed(Part part, const BoundaryMotion& motion, int n_cycles, const DynamicCycleOptions<Mesh>& options,
                       const DistributedOptions& distributed, const Communicator& comm, std::vector<DistributedCycleRecord>* records,
                       const std::function<void(const Part&, int cycle)>& after_cycle) {
  if (options.rho.source != DensitySource::Carried)
    throw RequestError("the distributed cycle carries rho with the vertices (DensitySource::Carried): the input's grading and the boundary's are serial so far");
  // The later rounds: the cycle's adaptation stages as a pipeline.
  PipelineOptions<Mesh> later;
  later.stages = {PipelineStage::Coarsen, PipelineStage::Swap, PipelineStage::Enrich};
  later.coarsening = options.coarsening;
  later.coarsening.quality_angle_deg = options.coarsen_angle_deg;  // (the cycle's marker's quality rule)
  later.swaps = options.swaps;
  later.enrichment = options.enrichment;
  if (options.keep_rigid_surfaces) later.kept_tags = motion.rigid_tags();  // (the first round's cycle keeps them itself)
  std::vector<DistributedCycleRecord> local;
  std::vector<DistributedCycleRecord>& out = records ? *records : local;
  out.clear();
  bool masks_current = true;  // distribute gave them; adapt_distributed clears them
  for (int cycle = 0; cycle < n_cycles; ++cycle) {
    const auto start = std::chrono::steady_clock::now();
    DistributedCycleRecord record;
    record.serial.cycle = cycle + 1;
    BoundaryMotion left = motion;
    bool more = true;
    for (int round = 0; more && round < options.max_rounds; ++round) {
      if (!masks_current) refresh_interface(part, comm);
      const FirstRound<Mesh> first = [&](Mesh& mesh, const std::vector<std::int64_t>& global_ids, const std::vector<char>& on_interface,
                                         DistributedRound* adaptation) {
        const std::int64_t bytes_before = comm.bytes_sent();
        InterfaceExchange exchange = InterfaceExchange::of_part(global_ids, on_interface, kPartInterfaceTag, comm);
        record.shared_vertices = std::max(record.shared_vertices, comm.sum(static_cast<std::int64_t>(exchange.n_shared())));
        DynamicCycleOptions<Mesh> o = options;
        o.motion.exchange = &exchange;
        o.one_round = true;
        o.velocity_continues = options.velocity_continues || round > 0;  // the cycle's mesh velocity sums its rounds
        if (cycle > 0 || round > 0) o.first_settle_rounds = 0;  // (the run's first cycle settles more, once)
        DynamicCycle<Mesh> serial(mesh, left, 1, o);
        serial.run();
        record.halo_bytes += comm.sum(comm.bytes_sent() - bytes_before);
        // The move's figures are the same on every rank; the adaptation's are this rank's.
        CycleRecord r = serial.records().empty() ? CycleRecord{} : serial.records().back();
        CycleRecord& total = record.serial;
        total.substeps += r.substeps;
        total.rounds += 1;
        total.settle_rounds += r.settle_rounds;
        total.sigma_min = std::min(total.sigma_min, r.sigma_min);
        total.move_failed = serial.failed();
        for (std::size_t k = 0; k < r.stage_seconds.size(); ++k) total.stage_seconds[k] += r.stage_seconds[k];
        adaptation->collapses += r.collapses;
        adaptation->swaps += r.swaps;
        adaptation->insertions += r.insertions;
        adaptation->boundary_splits += r.boundary_splits;
        more = serial.motion_left();
        if (more) left = serial.unfinished_motion();
      };
      DistributedReport adaptation;
      part = adapt_distributed<Mesh>(std::move(part), later, distributed, comm, &adaptation, first);
      masks_current = false;
      record.adaptation.partitions = adaptation.partitions;
      record.adaptation.partition_elements = adaptation.partition_elements;
      for (DistributedRound& r : adaptation.rounds) {
        record.serial.collapses += r.collapses;
        record.serial.swaps += r.swaps;
        record.serial.insertions += r.insertions;
        record.serial.boundary_splits += r.boundary_splits;
        record.adaptation.rounds.push_back(std::move(r));
      }
      if (record.serial.move_failed) break;
    }
    // A motion still left after max_rounds rounds fails the cycle, as in the serial cycle.
    if (more && !record.serial.move_failed) record.serial.move_failed = true;
    record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const bool failed = record.serial.move_failed;
    out.push_back(std::move(record));
    if (failed) break;
    if (after_cycle) after_cycle(part, cycle + 1);
  }
  return part;
}

template Part cycle_distributed<core2d::TriMesh>(Part, const BoundaryMotion&, int, const DynamicCycleOptions<core2d::TriMesh>&,
                                                const DistributedOptions&, const Communicator&, std::vector<DistributedCycleRecord>*,
                                                const std::function<void(const Part&, int)>&);
template Part cycle_distributed<core3d::TetMesh>(Part, const BoundaryMotion&, int, const DynamicCycleOptions<core3d::TetMesh>&,
                                                const DistributedOptions&, const Communicator&, std::vector<DistributedCycleRecord>*,
                                                const std::function<void(const Part&, int)>&);

}  // namespace evomesh::distributed
