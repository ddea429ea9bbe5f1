#include "apps/distributed_run.h"

#include "apps/commands.h"
#include "apps/demo_output.h"
#include "apps/mesh_file.h"
#include "io/format_support.h"
#include "io/pvtu.h"
#include "common/error.h"
#include "core2d/pipeline.h"
#include "core3d/pipeline.h"
#include "core2d/static_adaptation.h"
#include "core3d/static_adaptation.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <iostream>
#include <type_traits>

#ifdef EVOMESH_WITH_MPI
#include "distributed/bytes.h"
#include "distributed/communicator.h"
#include "distributed/distributed_adaptation.h"
#include "distributed/distributed_cycle.h"
#include "distributed/distributed_move.h"
#include "core2d/dynamic_cycle.h"
#include "core3d/dynamic_cycle.h"

#include <mpi.h>
#endif

namespace evomesh::app {

namespace {

// A distributed entry point in a build without MPI: a bug (partitions_in_run() is 1 there).
template <class... Unused>
[[noreturn]] void no_mpi(const Unused&...) {
  throw InternalError("a distributed run in a build without MPI");
}

}  // namespace

namespace {

int launcher_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    const char* value = std::getenv(name);
    if (value && *value) return std::atoi(value);
  }
  return 1;
}

enum Task : std::int32_t { kStop = 0, kPipeline2D = 1, kPipeline3D = 2, kAdapt2D = 3, kAdapt3D = 4, kCycle2D = 5, kCycle3D = 6, kWritePieces = 7 };
bool g_running = false;      // MPI started by start_mpi
bool g_dispatched = false;   // rank 0 sent a task (or the stop)
bool g_in_task = false;      // a distributed task is under way on this rank

#ifdef EVOMESH_WITH_MPI
// This rank's part after the last task: its piece of a .pvtu (write_distributed_pieces).
std::unique_ptr<distributed::Part> g_part;

void keep_part(distributed::Part part) { g_part = std::make_unique<distributed::Part>(std::move(part)); }

// Writing the pieces: the staged folder, the index's path, the encoding.
std::vector<char> pack_pieces_task(const std::string& folder, const std::string& pvtu_path, const VtuWriteOptions& options) {
  static_assert(std::is_trivially_copyable_v<VtuWriteOptions>);
  std::vector<char> bytes;
  distributed::ByteWriter w(bytes);
  w.put<std::int32_t>(kWritePieces);
  w.put_string(folder);
  w.put_string(pvtu_path);
  w.put(options);
  return bytes;
}

// This rank's part as piece `rank` of the .pvtu `pvtu_path` (the user's name, for the messages), in
// `folder` (the staged folder of the pieces): the quality measures as cell data, its global vertex
// ids. A rank that cannot write is an InputError at the root naming its piece. Returns the piece.
// Collective.
MeshData write_part_piece(const distributed::Part* part, const std::string& folder, const std::string& pvtu_path, const VtuWriteOptions& options,
                          const distributed::Communicator& comm) {
  MeshData piece;
  std::string error;
  try {
    if (!part) throw InternalError("no part to write");
    piece = part->data;
    add_quality_measures(piece);
    set_global_node_ids(piece, part->global_ids);
    write_vtu(folder + "/" + pvtu_piece_file_name(pvtu_path, comm.rank()), piece, options);
  } catch (const std::exception& e) {
    error = e.what();
    if (error.empty()) error = "cannot write";
  }
  const std::vector<std::vector<char>> errors = comm.gather(std::vector<char>(error.begin(), error.end()), 0);
  for (std::size_t k = 0; k < errors.size(); ++k)
    if (!errors[k].empty())
      throw InputError(pvtu_piece_folder(pvtu_path) + "/" + pvtu_piece_file_name(pvtu_path, static_cast<int>(k)), 0,
                       "rank " + std::to_string(k) + " could not write its piece: " + std::string(errors[k].begin(), errors[k].end()));
  return piece;
}

MeshData write_piece(const std::vector<char>& task, const distributed::Communicator& comm) {
  distributed::ByteReader r(task);
  r.get<std::int32_t>();
  const std::string folder = r.get_string();
  const std::string pvtu_path = r.get_string();
  const VtuWriteOptions options = r.get<VtuWriteOptions>();
  return write_part_piece(g_part.get(), folder, pvtu_path, options, comm);
}

// --out under mpirun: frame k (0 before the first cycle, then one per cycle) as frame_k.pvtu in the
// frames folder, one piece per rank in frame_k/, the index written by rank 0. Collective.
void write_frame(const distributed::Part& part, const DistributedFrames& frames, int k, const distributed::Communicator& comm) {
  const std::string name = DistributedFrames::file_name(k);
  const std::string index = frames.staged + "/" + name, shown = frames.shown + "/" + name;
  std::error_code ec;
  std::filesystem::create_directories(pvtu_piece_folder(index), ec);  // (every rank: the first to come makes it)
  const MeshData layout = write_part_piece(&part, pvtu_piece_folder(index), shown, VtuWriteOptions{}, comm);
  if (comm.rank() != 0) return;
  std::vector<std::string> sources;
  for (int r = 0; r < comm.size(); ++r) sources.push_back(pvtu_piece_source(index, r));
  io_detail::write_file_atomically(index, pvtu_text(layout, sources));
}

// The options every rank runs the parts with (rho stays on the mesh, and the parts keep it).
template <class Mesh>
std::vector<char> pack_task(const PipelineOptions<Mesh>& options, const distributed::DistributedOptions& d) {
  static_assert(std::is_trivially_copyable_v<decltype(options.coarsening)>);
  static_assert(std::is_trivially_copyable_v<decltype(options.swaps)>);
  static_assert(std::is_trivially_copyable_v<decltype(options.enrichment)>);
  std::vector<char> bytes;
  distributed::ByteWriter w(bytes);
  w.put<std::int32_t>(Mesh::dim == 2 ? kPipeline2D : kPipeline3D);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(options.stages.size()));
  for (PipelineStage s : options.stages) w.put<std::int32_t>(static_cast<std::int32_t>(s));
  w.put(options.coarsening);
  w.put(options.swaps);
  w.put(options.enrichment);
  w.put(d);
  return bytes;
}

template <class Mesh>
void unpack_task(const std::vector<char>& bytes, PipelineOptions<Mesh>* options, distributed::DistributedOptions* d) {
  distributed::ByteReader r(bytes);
  r.get<std::int32_t>();
  options->stages.resize(r.get<std::uint32_t>());
  for (PipelineStage& s : options->stages) s = static_cast<PipelineStage>(r.get<std::int32_t>());
  options->coarsening = r.get<decltype(options->coarsening)>();
  options->swaps = r.get<decltype(options->swaps)>();
  options->enrichment = r.get<decltype(options->enrichment)>();
  *d = r.get<distributed::DistributedOptions>();
}

// Static adaptation's task: its options (the serial driver's), the error field's name.
template <class Mesh>
std::vector<char> pack_adapt_task(const StaticAdaptationOptions<Mesh>& options, const std::string& error, const distributed::DistributedOptions& d) {
  static_assert(std::is_trivially_copyable_v<AdaptationParameters>);
  std::vector<char> bytes;
  distributed::ByteWriter w(bytes);
  w.put<std::int32_t>(Mesh::dim == 2 ? kAdapt2D : kAdapt3D);
  w.put(options.parameters);
  w.put<std::int32_t>(options.passes);
  w.put(options.coarsening);
  w.put(options.swaps);
  w.put(options.enrichment);
  w.put_string(error);
  w.put(d);
  return bytes;
}

template <class Mesh>
void serve_adapt(const std::vector<char>& task, const distributed::Communicator& comm) {
  distributed::ByteReader r(task);
  r.get<std::int32_t>();
  StaticAdaptationOptions<Mesh> options;
  options.parameters = r.get<AdaptationParameters>();
  options.passes = r.get<std::int32_t>();
  options.coarsening = r.get<decltype(options.coarsening)>();
  options.swaps = r.get<decltype(options.swaps)>();
  options.enrichment = r.get<decltype(options.enrichment)>();
  const std::string error = r.get_string();
  const distributed::DistributedOptions d = r.get<distributed::DistributedOptions>();
  MeshData none;
  none.dim = Mesh::dim;
  distributed::Part part = distributed::distribute(none, d, comm);
  part = distributed::adapt_to_error_distributed<Mesh>(std::move(part), error, options, d, comm, nullptr);
  distributed::gather(part, comm, 0);
  keep_part(std::move(part));
}

// A worker's share of a distributed pipeline: its part, adapted, given back.
template <class Mesh>
void serve_pipeline(const std::vector<char>& task, const distributed::Communicator& comm) {
  PipelineOptions<Mesh> options;
  distributed::DistributedOptions d;
  unpack_task(task, &options, &d);
  MeshData none;
  none.dim = Mesh::dim;
  distributed::Part part = distributed::distribute(none, d, comm);
  part = distributed::adapt_distributed<Mesh>(std::move(part), options, d, comm, nullptr);
  distributed::gather(part, comm, 0);
  keep_part(std::move(part));
}
// The dynamic cycle's task: the motion of one cycle (rigid or by a field: callbacks do not travel),
// the cycle count, the options every part runs its cycle with (rho carried: the root computed it).
template <class Mesh>
std::vector<char> pack_cycle_task(const BoundaryMotion& motion, int cycles, long reverse_every, const DynamicCycleOptions<Mesh>& o,
                                  const distributed::DistributedOptions& d, const DistributedFrames& frames, bool move_only) {
  static_assert(std::is_trivially_copyable_v<MeshMotionOptions>);
  static_assert(std::is_trivially_copyable_v<decltype(o.coarsening)>);
  static_assert(std::is_trivially_copyable_v<decltype(o.swaps)>);
  static_assert(std::is_trivially_copyable_v<decltype(o.boundary)>);
  static_assert(std::is_trivially_copyable_v<decltype(o.enrichment)>);
  std::vector<char> bytes;
  distributed::ByteWriter w(bytes);
  w.put<std::int32_t>(Mesh::dim == 2 ? kCycle2D : kCycle3D);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(motion.tags.size()));
  for (const auto& [tag, m] : motion.tags) {
    if (m.kind == TagMotionKind::Callback) throw InternalError("a callback motion cannot be sent to the ranks");
    w.put<std::int32_t>(tag);
    w.put<std::int32_t>(static_cast<std::int32_t>(m.kind));
    w.put(m.translation);
    w.put(m.angle);
    w.put(m.center);
    w.put(m.axis);
    w.put(m.scale);
    w.put<std::int32_t>(m.sliding ? 1 : 0);
    w.put_string(m.field_name);
  }
  w.put(motion.feature_angle);
  w.put<std::int32_t>(cycles);
  w.put<std::int64_t>(reverse_every);
  w.put_string(o.velocity_field);
  w.put(o.time_step);
  w.put(o.motion);
  w.put(o.coarsen_sigma);
  w.put(o.coarsen_angle_deg);
  w.put(o.coarsening);
  w.put(o.swaps);
  w.put(o.boundary);
  w.put(o.enrichment);
  w.put(o.rho.hmin);
  w.put(o.rho.hmax);
  w.put<std::int32_t>(o.max_rounds);
  w.put<std::int32_t>(o.settle_rounds);
  w.put<std::int32_t>(o.first_settle_rounds);
  w.put<std::int32_t>(o.keep_rigid_surfaces ? 1 : 0);
  w.put(o.max_elements);
  w.put(d);
  w.put_string(frames.staged);
  w.put_string(frames.shown);
  w.put<std::int32_t>(move_only ? 1 : 0);
  return bytes;
}

template <class Mesh>
void unpack_cycle_task(const std::vector<char>& bytes, BoundaryMotion* motion, int* cycles, long* reverse_every, DynamicCycleOptions<Mesh>* o,
                       distributed::DistributedOptions* d, DistributedFrames* frames, bool* move_only) {
  distributed::ByteReader r(bytes);
  r.get<std::int32_t>();
  const std::uint32_t n = r.get<std::uint32_t>();
  for (std::uint32_t i = 0; i < n; ++i) {
    const int tag = r.get<std::int32_t>();
    TagMotion m;
    m.kind = static_cast<TagMotionKind>(r.get<std::int32_t>());
    m.translation = r.get<Point3>();
    m.angle = r.get<double>();
    m.center = r.get<Point3>();
    m.axis = r.get<Point3>();
    m.scale = r.get<double>();
    m.sliding = r.get<std::int32_t>() != 0;
    m.field_name = r.get_string();
    motion->set(tag, m);
  }
  motion->feature_angle = r.get<double>();
  *cycles = r.get<std::int32_t>();
  *reverse_every = static_cast<long>(r.get<std::int64_t>());
  o->velocity_field = r.get_string();
  o->time_step = r.get<double>();
  o->motion = r.get<MeshMotionOptions>();
  o->coarsen_sigma = r.get<double>();
  o->coarsen_angle_deg = r.get<double>();
  o->coarsening = r.get<decltype(o->coarsening)>();
  o->swaps = r.get<decltype(o->swaps)>();
  o->boundary = r.get<decltype(o->boundary)>();
  o->enrichment = r.get<decltype(o->enrichment)>();
  o->rho = LengthDensityOptions{};
  o->rho.source = DensitySource::Carried;
  o->rho.hmin = r.get<double>();
  o->rho.hmax = r.get<double>();
  o->max_rounds = r.get<std::int32_t>();
  o->settle_rounds = r.get<std::int32_t>();
  o->first_settle_rounds = r.get<std::int32_t>();
  o->keep_rigid_surfaces = r.get<std::int32_t>() != 0;
  o->max_elements = r.get<double>();
  *d = r.get<distributed::DistributedOptions>();
  frames->staged = r.get_string();
  frames->shown = r.get_string();
  *move_only = r.get<std::int32_t>() != 0;
}

// `cycles` cycles of `motion` reversed every `reverse_every` cycles (0: never), one leg at a time
// (the same on every rank); the records of every cycle, numbered from 1, in `records`, or with
// `moves` (--move-only) the movement stages alone and their records there; with a frames folder,
// frame 0 before the first cycle and one after each. Collective.
template <class Mesh>
distributed::Part cycle_legs(distributed::Part part, const BoundaryMotion& motion, int cycles, long reverse_every,
                             const DynamicCycleOptions<Mesh>& options, const distributed::DistributedOptions& d,
                             const distributed::Communicator& comm, std::vector<distributed::DistributedCycleRecord>* records,
                             const DistributedFrames& frames, std::vector<distributed::DistributedMoveRecord>* moves = nullptr) {
  records->clear();
  if (moves) moves->clear();
  const BoundaryMotion back = reversed(motion);
  if (!frames.staged.empty()) write_frame(part, frames, 0, comm);
  for (int done = 0; done < cycles;) {
    const int leg = reverse_every > 0 ? static_cast<int>(std::min<long>(reverse_every, cycles - done)) : cycles - done;
    std::vector<distributed::DistributedCycleRecord> these;
    if (done > 0) distributed::refresh_interface(part, comm);  // the last leg's adaptation cleared the masks
    std::function<void(const distributed::Part&, int)> after_cycle;
    if (!frames.staged.empty()) after_cycle = [&, done](const distributed::Part& p, int c) { write_frame(p, frames, done + c, comm); };
    const BoundaryMotion& legs_motion = cycle_direction(done + 1, reverse_every) > 0 ? motion : back;
    if (moves) {
      std::vector<distributed::DistributedMoveRecord> moved;
      part = distributed::move_distributed<Mesh>(std::move(part), legs_motion, leg, options.motion, comm, &moved, after_cycle);
      for (distributed::DistributedMoveRecord& m : moved) {
        m.cycle = ++done;
        moves->push_back(m);
      }
      if (static_cast<int>(moved.size()) < leg || moves->back().failed) break;
      continue;
    }
    DynamicCycleOptions<Mesh> leg_options = options;
    if (done > 0) leg_options.first_settle_rounds = 0;  // (the run's first cycle settles more, once)
    part = distributed::cycle_distributed<Mesh>(std::move(part), legs_motion, leg, leg_options, d, comm, &these, after_cycle);
    for (distributed::DistributedCycleRecord& r : these) {
      r.serial.cycle = ++done;
      records->push_back(std::move(r));
    }
    if (static_cast<int>(these.size()) < leg || records->back().serial.move_failed) break;  // a failed move ends the run
  }
  return part;
}

template <class Mesh>
void serve_cycle(const std::vector<char>& task, const distributed::Communicator& comm) {
  BoundaryMotion motion;
  int cycles = 1;
  long reverse_every = 0;
  DynamicCycleOptions<Mesh> options;
  distributed::DistributedOptions d;
  DistributedFrames frames;
  bool move_only = false;
  unpack_cycle_task(task, &motion, &cycles, &reverse_every, &options, &d, &frames, &move_only);
  MeshData none;
  none.dim = Mesh::dim;
  distributed::Part part = distributed::distribute(none, d, comm);
  std::vector<distributed::DistributedCycleRecord> records;
  std::vector<distributed::DistributedMoveRecord> moves;
  part = cycle_legs<Mesh>(std::move(part), motion, cycles, reverse_every, options, d, comm, &records, frames, move_only ? &moves : nullptr);
  distributed::gather(part, comm, 0);
  keep_part(std::move(part));
}

static_assert(std::is_trivially_copyable_v<distributed::DistributedOptions>);

Json round_json(const distributed::DistributedRound& r) {
  Json j = Json::object();
  j["elements_before"] = Json::array();
  for (std::int64_t n : r.elements_before) j["elements_before"].push_back(n);
  j["elements_after"] = Json::array();
  for (std::int64_t n : r.elements_after) j["elements_after"].push_back(n);
  j["migrated_elements"] = r.migrated_elements;
  j["unfinished"] = r.unfinished;
  j["interface_vertex_copies"] = r.interface_vertex_copies;
  j["vertex_copies"] = r.vertex_copies;
  j["interface_fraction"] = r.vertex_copies > 0 ? static_cast<double>(r.interface_vertex_copies) / static_cast<double>(r.vertex_copies) : 0.0;
  j["collapses"] = r.collapses;
  j["swaps"] = r.swaps;
  j["insertions"] = r.insertions;
  j["boundary_splits"] = r.boundary_splits;
  j["seconds"] = r.seconds;
  j["adapt_seconds_max"] = r.adapt_seconds_max;
  j["partition_seconds"] = r.partition_seconds;
  j["bytes_sent"] = r.bytes_sent;
  return j;
}
#endif

}  // namespace

std::string DistributedFrames::file_name(int k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.pvtu", k);
  return name;
}

OptionSpec experimental_3d_option_spec() {
  return {"experimental-distributed-3d", false,
          "under mpirun, adapt a tetrahedral mesh across the ranks although the result is not yet at the serial figures (README)"};
}

void require_distributed_dimension(const Args& args, int dim) {
  if (dim == 3 && !args.has("experimental-distributed-3d"))
    throw UsageError("distributed adaptation of tetrahedral meshes is experimental: more tetrahedra than a serial run, slivers may stay at the "
                     "parts' interfaces, and large meshes can take far longer (README, distributed adaptation); run without mpirun, or "
                     "add --experimental-distributed-3d");
}

bool start_mpi(int* argc, char*** argv) {
#ifdef EVOMESH_WITH_MPI
  if (launcher_size() <= 1) return false;
  MPI_Init(argc, argv);
  g_running = true;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank != 0;
#else
  (void)argc;
  (void)argv;
  if (launcher_size() > 1)
    std::cerr << "evomesh: started by an MPI launcher with " << launcher_size()
              << " ranks, but this build has no MPI (install libopenmpi-dev and libmetis-dev, then rebuild): every rank runs the serial command\n";
  return false;
#endif
}

int partitions_in_run() {
#ifdef EVOMESH_WITH_MPI
  if (g_running) {
    int size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size;
  }
#endif
  return 1;
}

int run_worker() {
#ifdef EVOMESH_WITH_MPI
  try {
    const distributed::Communicator comm;
    for (;;) {  // rank 0's tasks, until it says stop (a command may send several: adapt's passes)
      std::vector<char> task;
      comm.broadcast(task, 0);
      distributed::ByteReader r(task);
      const std::int32_t kind = task.empty() ? kStop : r.get<std::int32_t>();
      if (kind == kStop) {
        g_dispatched = true;
        return 0;
      }
      g_in_task = true;
      switch (kind) {
        case kPipeline2D: serve_pipeline<core2d::TriMesh>(task, comm); break;
        case kPipeline3D: serve_pipeline<core3d::TetMesh>(task, comm); break;
        case kAdapt2D: serve_adapt<core2d::TriMesh>(task, comm); break;
        case kAdapt3D: serve_adapt<core3d::TetMesh>(task, comm); break;
        case kCycle2D: serve_cycle<core2d::TriMesh>(task, comm); break;
        case kWritePieces:
          try {
            write_piece(task, comm);
          } catch (const InputError&) {  // (the root reports it)
          }
          break;
        default: serve_cycle<core3d::TetMesh>(task, comm); break;
      }
      g_in_task = false;
    }
  } catch (const std::exception& e) {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    std::cerr << "evomesh (rank " << rank << "): " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, 4);
    return 4;
  }
#else
  return 0;
#endif
}

void finish_mpi(int status) {
#ifdef EVOMESH_WITH_MPI
  if (!g_running) return;
  if (g_in_task && status != 0) MPI_Abort(MPI_COMM_WORLD, status);
  if (!g_dispatched) {  // rank 0: the workers are told to stop (they wait for another task)
    std::vector<char> stop;
    distributed::ByteWriter(stop).put<std::int32_t>(kStop);
    distributed::Communicator().broadcast(stop, 0);
    g_dispatched = true;
  }
  MPI_Finalize();
  g_running = false;
#else
  (void)status;
#endif
}

#ifdef EVOMESH_WITH_MPI
// One distributed task from rank 0: the options sent, the mesh distributed, adapted, gathered back
// into `mesh`; the figures added to `report` (rounds appended to "distributed"'s list, counts
// summed).
template <class Mesh, class Adapt>
void run_task(Mesh& mesh, std::vector<char> task, const Adapt& adapt, Report& report, bool positions_only = false) {
  const distributed::Communicator comm;
  const distributed::DistributedOptions d;
  comm.broadcast(task, 0);
  g_in_task = true;
  distributed::DistributedReport dist;
  auto clock = std::chrono::steady_clock::now();
  const std::int64_t bytes0 = comm.bytes_sent();
  distributed::Part part = distributed::distribute(mesh.to_data(), d, comm);
  const double distribute_seconds = seconds_since(clock);
  const std::int64_t distribute_bytes = comm.bytes_sent() - bytes0;
  part = adapt(std::move(part), d, comm, &dist);
  clock = std::chrono::steady_clock::now();
  distributed::Part whole = distributed::gather(part, comm, 0);
  const double gather_seconds = seconds_since(clock);
  keep_part(std::move(part));
  g_in_task = false;
  for (const distributed::DistributedRound& r : dist.rounds)
    if (r.exhausted)
      throw Incomplete("a part's enrichment reached its work bound with elements still to refine: features far below the size make the mesh grow without end; nothing was written");
  whole.data.source = "the gathered parts";
  std::vector<std::string> warnings;
  if (positions_only) {  // the mesh keeps its vertices and elements (a global id is a vertex's index)
    EVOMESH_ASSERT(whole.global_ids.size() == mesh.n_vertex_slots() && whole.data.n_elements() == mesh.n_element_slots());
    for (std::size_t i = 0; i < whole.global_ids.size(); ++i) mesh.set_position(static_cast<int>(whole.global_ids[i]), whole.data.points[i]);
  } else {
    mesh = Mesh::from_data(whole.data, warnings);
  }
  Json& root = report.root();
  root["partitions"] = dist.partitions;
  Json& pe = root["partition_elements"] = Json::array();
  for (std::int64_t n : dist.partition_elements) pe.push_back(n);
  Json& summary = root["distributed"];
  const auto add = [&](const char* key, double x) {
    const Json* was = summary.find(key);
    summary[key] = (was ? was->as_number() : 0.0) + x;
  };
  add("distribute_seconds", distribute_seconds);
  add("distribute_bytes", static_cast<double>(distribute_bytes));  // (the root's sends)
  add("gather_seconds", gather_seconds);
  Json& rounds = summary["rounds"];
  if (rounds.type() != Json::Type::Array) rounds = Json::array();
  for (const distributed::DistributedRound& r : dist.rounds) rounds.push_back(round_json(r));
  const auto count = [&](const char* key, std::size_t n) {
    const Json* was = root.find("counts") ? root.find("counts")->find(key) : nullptr;
    report.count(key, (was ? static_cast<std::size_t>(was->as_integer()) : 0) + n);
  };
  for (const distributed::DistributedRound& r : dist.rounds) {
    count("collapses", r.collapses);
    count("swaps", r.swaps);
    count("insertions", r.insertions);
    count("boundary_splits", r.boundary_splits);
  }
}

template <class Mesh>
void warn_3d() {
  if (Mesh::dim == 3)
    std::cerr << "evomesh: warning: distributed adaptation of tetrahedral meshes is not yet at the serial figures (more tetrahedra, "
                 "slivers may stay near the parts' interfaces: README, distributed adaptation)\n";
}
#endif

#ifdef EVOMESH_WITH_MPI
bool distributed_parts_held() { return g_running && g_part != nullptr; }

int write_distributed_pieces(const std::string& folder, const std::string& pvtu_path, const VtuWriteOptions& options, MeshData& layout) {
  EVOMESH_ASSERT(distributed_parts_held());
  const distributed::Communicator comm;
  std::vector<char> task = pack_pieces_task(folder, pvtu_path, options);
  comm.broadcast(task, 0);
  layout = write_piece(task, comm);
  for (int k = 0; k < comm.size(); ++k) {
    const std::string piece = folder + "/" + pvtu_piece_file_name(pvtu_path, k);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(piece, ec))
      throw InputError(pvtu_piece_folder(pvtu_path) + "/" + pvtu_piece_file_name(pvtu_path, k), 0,
                       "rank " + std::to_string(k) + " wrote its piece, but rank 0 does not see it: a .pvtu needs a folder that every rank shares");
  }
  return comm.size();
}
#else
bool distributed_parts_held() { return false; }
int write_distributed_pieces(const std::string&, const std::string&, const VtuWriteOptions&, MeshData&) {
  throw InternalError("distributed pieces in a build without MPI");
}
#endif

template <class Mesh>
void run_pipeline_distributed(Mesh& mesh, PipelineOptions<Mesh> options, Report& report) {
#ifdef EVOMESH_WITH_MPI
  EVOMESH_ASSERT(g_running && !g_dispatched);
  warn_3d<Mesh>();
  // rho on the whole mesh (the parts keep it), with the size guard; the Hausdorff bound from the
  // whole domain.
  {
    PipelineOptions<Mesh> rho_only = options;
    rho_only.stages = {PipelineStage::Rho};
    Pipeline<Mesh>(mesh, rho_only).run();
  }
  options.coarsening = resolve_coarsening_options(mesh, options.coarsening);
  options.stages.erase(std::remove(options.stages.begin(), options.stages.end(), PipelineStage::Rho), options.stages.end());
  run_task(mesh, pack_task(options, distributed::DistributedOptions{}), [&](distributed::Part part, const auto& d, const auto& comm, auto* dist) {
    return distributed::adapt_distributed<Mesh>(std::move(part), options, d, comm, dist);
  }, report);
#else
  no_mpi(mesh, options, report);
#endif
}

template <class Mesh>
AdaptationCounts adapt_distributed_passes(Mesh& mesh, const std::string& error_field, const StaticAdaptationOptions<Mesh>& options, Report& report) {
#ifdef EVOMESH_WITH_MPI
  EVOMESH_ASSERT(g_running && !g_dispatched);
  warn_3d<Mesh>();
  StaticAdaptationOptions<Mesh> resolved = options;
  resolved.coarsening = resolve_coarsening_options(mesh, options.coarsening);  // (the whole domain's bound)
  mesh.set_has_rho(true);
  run_task(mesh, pack_adapt_task(resolved, error_field, distributed::DistributedOptions{}), [&](distributed::Part part, const auto& d, const auto& comm, auto* dist) {
    return distributed::adapt_to_error_distributed<Mesh>(std::move(part), error_field, resolved, d, comm, dist);
  }, report);
  AdaptationCounts counts;
  if (const Json* c = report.root().find("counts")) {
    const auto get = [&](const char* key) { const Json* x = c->find(key); return x ? static_cast<std::size_t>(x->as_integer()) : std::size_t{0}; };
    counts.collapses = get("collapses");
    counts.swaps = get("swaps");
    counts.insertions = get("insertions");
    counts.boundary_splits = get("boundary_splits");
  }
  return counts;
#else
  no_mpi(mesh, error_field, options, report);
#endif
}

template <class Mesh>
void run_cycles_distributed(Mesh& mesh, const BoundaryMotion& motion, int cycles, long reverse_every, long report_every,
                            DynamicCycleOptions<Mesh> options, Report& report, const DistributedFrames& frames) {
#ifdef EVOMESH_WITH_MPI
  EVOMESH_ASSERT(g_running && !g_dispatched);
  warn_3d<Mesh>();
  // rho on the whole mesh, once, then carried with the vertices; the size guard on it; the
  // Hausdorff bound from the whole domain.
  validate_density_options(options.rho);
  compute_density(mesh, options.rho);
  mesh.set_has_rho(true);
  if (options.max_elements > 0.0) require_size_within(mesh, options.max_elements);
  options.coarsening = resolve_coarsening_options(mesh, options.coarsening);
  options.motion.jacobi.solver = JacobiSolver::Sweeps;
  report.root()["rho"] = std::string(to_string(options.rho.source)) + ", then carried with the vertices";
  std::vector<distributed::DistributedCycleRecord> records;
  run_task(mesh, pack_cycle_task(motion, cycles, reverse_every, options, distributed::DistributedOptions{}, frames, false), [&](distributed::Part part, const auto& d, const auto& comm, auto* dist) {
    DynamicCycleOptions<Mesh> o = options;
    o.rho = LengthDensityOptions{};
    o.rho.source = DensitySource::Carried;
    o.rho.hmin = options.rho.hmin;
    o.rho.hmax = options.rho.hmax;
    part = cycle_legs<Mesh>(std::move(part), motion, cycles, reverse_every, o, d, comm, &records, frames);
    dist->partitions = comm.size();
    for (const distributed::DistributedCycleRecord& r : records) {
      dist->rounds.insert(dist->rounds.end(), r.adaptation.rounds.begin(), r.adaptation.rounds.end());
      dist->partition_elements = r.adaptation.partition_elements;
    }
    return part;
  }, report);
  Json per_cycle = Json::array();
  bool failed = false;
  for (const distributed::DistributedCycleRecord& r : records) {
    failed = failed || r.serial.move_failed;
    if (!reported_cycle(r.serial.cycle, report_every, cycles) && !r.serial.move_failed) continue;
    Json j = Json::object();
    j["cycle"] = r.serial.cycle;
    std::int64_t elements = 0;
    for (std::int64_t n : r.adaptation.partition_elements) elements += n;
    j["elements"] = elements;
    j["substeps"] = r.serial.substeps;
    j["rounds"] = r.serial.rounds;
    j["sigma_min"] = r.serial.sigma_min;
    j["move_failed"] = r.serial.move_failed;
    j["shared_vertices"] = r.shared_vertices;
    j["halo_bytes"] = r.halo_bytes;
    j["adaptation_rounds"] = static_cast<std::int64_t>(r.adaptation.rounds.size());
    j["seconds"] = r.seconds;
    per_cycle.push_back(j);
  }
  report.root()["cycles"] = per_cycle;
  if (failed)
    throw Incomplete("the movement stage failed in cycle " + std::to_string(records.size()) +
                     " (sigma_min below its limit or an inversion after every halving); nothing was written");
#else
  no_mpi(mesh, motion, cycles, reverse_every, report_every, options, report, frames);
#endif
}

template <class Mesh>
void run_move_only_distributed(Mesh& mesh, const BoundaryMotion& motion, int cycles, long reverse_every, long report_every,
                               MeshMotionOptions options, Report& report, const DistributedFrames& frames) {
#ifdef EVOMESH_WITH_MPI
  EVOMESH_ASSERT(g_running && !g_dispatched);
  options.jacobi.solver = JacobiSolver::Sweeps;
  DynamicCycleOptions<Mesh> sent;  // the task's options: the motion's alone are read
  sent.motion = options;
  sent.rho.source = DensitySource::Carried;
  std::vector<distributed::DistributedCycleRecord> records;
  std::vector<distributed::DistributedMoveRecord> moves;
  run_task(mesh, pack_cycle_task(motion, cycles, reverse_every, sent, distributed::DistributedOptions{}, frames, true),
           [&](distributed::Part part, const auto& d, const auto& comm, auto* dist) {
             part = cycle_legs<Mesh>(std::move(part), motion, cycles, reverse_every, sent, d, comm, &records, frames, &moves);
             dist->partitions = comm.size();
             if (!moves.empty()) dist->partition_elements = moves.back().partition_elements;
             return part;
           },
           report, /*positions_only=*/true);
  Json per_cycle = Json::array();
  bool failed = false;
  double reached = 0.0;
  for (const distributed::DistributedMoveRecord& r : moves) {
    failed = failed || r.failed;
    reached = r.reached;
    if (!reported_cycle(r.cycle, report_every, cycles) && !r.failed) continue;
    Json j = Json::object();
    j["cycle"] = r.cycle;
    j["elements"] = static_cast<std::int64_t>(mesh.n_element_slots());
    j[Mesh::dim == 3 ? "min_dihedral_deg" : "min_angle_deg"] = r.min_angle_deg;
    j[Mesh::dim == 3 ? "max_dihedral_deg" : "max_angle_deg"] = r.max_angle_deg;
    Json counts = Json::object();
    counts["substeps"] = static_cast<std::int64_t>(r.substeps);
    counts["refused"] = static_cast<std::int64_t>(r.attempts - r.substeps);
    j["counts"] = counts;
    j["sigma_min"] = r.sigma_min;
    j["reached"] = r.reached;
    per_cycle.push_back(j);
  }
  report.root()["cycles"] = per_cycle;
  report.root()["ok"] = !failed;
  if (failed) {
    char fraction[32];
    std::snprintf(fraction, sizeof fraction, "%.4g", reached);
    throw Incomplete("the movement stage failed in cycle " + std::to_string(moves.size()) + ", having reached " + fraction +
                     " of its motion (sigma_min below its limit or an inversion after every halving); nothing was written");
  }
#else
  no_mpi(mesh, motion, cycles, reverse_every, report_every, options, report, frames);
#endif
}

template void run_cycles_distributed(core2d::TriMesh&, const BoundaryMotion&, int, long, long, DynamicCycleOptions<core2d::TriMesh>, Report&,
                                     const DistributedFrames&);
template void run_cycles_distributed(core3d::TetMesh&, const BoundaryMotion&, int, long, long, DynamicCycleOptions<core3d::TetMesh>, Report&,
                                     const DistributedFrames&);
template void run_move_only_distributed(core2d::TriMesh&, const BoundaryMotion&, int, long, long, MeshMotionOptions, Report&,
                                        const DistributedFrames&);
template void run_move_only_distributed(core3d::TetMesh&, const BoundaryMotion&, int, long, long, MeshMotionOptions, Report&,
                                        const DistributedFrames&);
template void run_pipeline_distributed(core2d::TriMesh&, PipelineOptions<core2d::TriMesh>, Report&);
template void run_pipeline_distributed(core3d::TetMesh&, PipelineOptions<core3d::TetMesh>, Report&);
template AdaptationCounts adapt_distributed_passes(core2d::TriMesh&, const std::string&, const StaticAdaptationOptions<core2d::TriMesh>&, Report&);
template AdaptationCounts adapt_distributed_passes(core3d::TetMesh&, const std::string&, const StaticAdaptationOptions<core3d::TetMesh>&, Report&);

}  // namespace evomesh::app
