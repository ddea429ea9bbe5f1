#include "distributed/distributed_move.h"

#include "common/error.h"
#include "core2d/mesh_info.h"
#include "core2d/mesh_motion.h"
#include "core3d/mesh_info.h"
#include "core3d/mesh_motion.h"
#include "distributed/communicator.h"
#include "distributed/distributed_adaptation.h"
#include "distributed/interface_exchange.h"
#include "distributed/partition.h"

#include <algorithm>

namespace evomesh::distributed {

namespace {

// The positions of the part's mesh back in its points (vertex v is point v: from_data numbers them
// so, and the movement changes no connectivity).
template <class Mesh>
void copy_positions(const Mesh& mesh, Part& part) {
  EVOMESH_ASSERT(mesh.n_vertex_slots() == part.data.n_points());
  for (std::size_t v = 0; v < part.data.n_points(); ++v) part.data.points[v] = mesh.position(static_cast<int>(v));
}

}  // namespace

template <class Mesh>
Part move_distributed(Part part, const BoundaryMotion& motion, int n_cycles, const MeshMotionOptions& options, const Communicator& comm,
                      std::vector<DistributedMoveRecord>* records, const std::function<void(const Part&, int cycle)>& after_cycle) {
  records->clear();
  // The part as a mesh whose cut to the other parts is tagged for the exchange; its shared vertices
  // by the masks' corners.
  const MeshData data = part_with_border(part);
  std::vector<std::string> warnings;
  Mesh mesh = Mesh::from_data(data, warnings);
  std::vector<char> on_interface(part.data.n_points(), 0);
  const std::size_t corners = static_cast<std::size_t>(part.data.dim + 1);
  for (std::size_t e = 0; e < part.n_elements(); ++e)
    for (std::size_t k = 0; k < corners; ++k)
      if (e < part.masks.size() && (part.masks[e] & (kSharedCorner << k)))
        on_interface[static_cast<std::size_t>(part.data.elements[corners * e + k])] = 1;
  InterfaceExchange exchange = InterfaceExchange::of_part(part.global_ids, on_interface, kPartInterfaceTag, comm);
  MeshMotionOptions o = options;
  o.exchange = &exchange;
  const std::vector<std::int64_t> partition_elements = comm.all_gather(static_cast<std::int64_t>(part.n_elements()));
  for (int cycle = 1; cycle <= n_cycles; ++cycle) {
    MeshMover<Mesh> mover(mesh, motion, o);
    mover.run();
    DistributedMoveRecord r;
    r.cycle = cycle;
    r.substeps = mover.n_substeps();
    r.attempts = mover.n_attempts();
    r.sigma_min = comm.min_real(mover.min_sigma());
    r.reached = mover.reached();
    r.failed = mover.failed();
    copy_positions(mesh, part);
    const MeshInfo info = mesh_info(mesh);
    r.min_angle_deg = comm.min_real(info.smallest_angle_deg());
    r.max_angle_deg = comm.max_real(info.largest_angle_deg());
    r.partition_elements = partition_elements;
    records->push_back(r);
    if (r.failed) break;
    if (after_cycle) after_cycle(part, cycle);
  }
  return part;
}

template Part move_distributed<core2d::TriMesh>(Part, const BoundaryMotion&, int, const MeshMotionOptions&, const Communicator&,
                                               std::vector<DistributedMoveRecord>*, const std::function<void(const Part&, int)>&);
template Part move_distributed<core3d::TetMesh>(Part, const BoundaryMotion&, int, const MeshMotionOptions&, const Communicator&,
                                               std::vector<DistributedMoveRecord>*, const std::function<void(const Part&, int)>&);

}  // namespace evomesh::distributed
