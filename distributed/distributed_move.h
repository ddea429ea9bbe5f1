// The movement stage alone across the ranks (`mpirun -np P evomesh move --move-only`): each rank
// moves its part by the serial movement stage (common/mesh_motion.h: the scheme under the
// deformation monitor of section 8, its sub-steps) with the interface exchange
// (interface_exchange.h), so the scheme solves the whole mesh's system (the Jacobi sweeps of eqs
// 10-11, or CG for Laplace's eq 5 and elasticity's eqs 6-9), the monitor's verdict is reduced over
// the ranks and the copies of a shared vertex move alike, bit for bit. No element is added, removed
// or migrated: the parts keep their elements and every vertex its global id, so the gathered mesh
// is the input's, moved.
#pragma once

#include "common/boundary_motion.h"
#include "common/mesh_motion.h"
#include "distributed/distributed_mesh.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace evomesh::distributed {

class Communicator;

/// One cycle's movement, the same on every rank.
struct DistributedMoveRecord {
  int cycle = 0;                     // from 1
  std::size_t substeps = 0;          // accepted sub-steps
  std::size_t attempts = 0;          // all attempts (refused = attempts - substeps)
  double sigma_min = 1.0;            // the whole mesh's smallest, against the cycle's start
  double reached = 0.0;              // the fraction of the cycle's motion applied
  bool failed = false;               // the stage exhausted its halvings (the mesh the last valid state)
  double min_angle_deg = 0.0;        // the whole mesh's smallest angle (3D: dihedral) after the cycle
  double max_angle_deg = 0.0;        // ... and largest
  std::vector<std::int64_t> partition_elements;  // the elements of each rank (the parts keep them)
};

/// `n_cycles` movement stages of `motion` on the distributed mesh, each monitored against the
/// cycle's start; stops after a failed one. part.masks must describe the current interface
/// (distribute gives them). `after_cycle`, when given, is called on every rank after each cycle
/// that did not fail, with the part and the cycle's number from 1. Collective.
template <class Mesh>
Part move_distributed(Part part, const BoundaryMotion& motion, int n_cycles, const MeshMotionOptions& options, const Communicator& comm,
                      std::vector<DistributedMoveRecord>* records, const std::function<void(const Part&, int cycle)>& after_cycle = {});

}  // namespace evomesh::distributed
