// The distributed layer (distributed/): partitioning without MPI's help, then the ParMmg-style
// distributed refinement of a two-region channel on however many ranks mpirun gave (CTest runs this
// executable with -np 1, 2 and 4). Every check is made on values every rank holds (broadcast or
// reduced), so all ranks pass or fail together and none waits alone in a collective.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "../support/floating_point_trap.h"
#include "common/pipeline.h"
#include "core2d/check.h"
#include "core2d/mesh_info.h"
#include "core2d/pipeline.h"
#include "core2d/rectangle_mesh.h"
#include "core2d/tri_mesh.h"
#include "core2d/static_adaptation.h"
#include "core3d/check.h"
#include "core3d/mesh_info.h"
#include "core3d/pipeline.h"
#include "core3d/tet_mesh.h"
#include "distributed/bytes.h"
#include "distributed/communicator.h"
#include "distributed/distributed_adaptation.h"
#include "distributed/distributed_cycle.h"
#include "distributed/interface_exchange.h"
#include "core2d/mesh_motion.h"
#include "core3d/mesh_motion.h"
#include "core2d/dynamic_cycle.h"
#include "core3d/dynamic_cycle.h"
#include "distributed/partition.h"
#include "io/gmsh.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

using namespace evomesh;
using namespace evomesh::distributed;

namespace {

// A structured grid of 2 n^2 triangles on the unit square, by global vertex ids.
std::vector<std::int64_t> grid_triangles(int n) {
  std::vector<std::int64_t> t;
  const auto id = [n](int i, int j) { return static_cast<std::int64_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      t.insert(t.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.insert(t.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

// Whether every part is manifold at every vertex: the elements of one part around a vertex form
// one group through the facets that contain the vertex.
bool parts_are_manifold(int dim, const std::vector<std::int64_t>& elements, const std::vector<std::int64_t>& neighbours, std::vector<int> part) {
  return repair_manifold_parts(dim, elements, neighbours, part) == 0;
}

std::vector<double> to_vector(const std::vector<char>& bytes) {
  std::vector<double> v(bytes.size() / sizeof(double));
  ByteReader r(bytes);
  r.get_array(v.data(), v.size());
  return v;
}

MeshInfo core2d_info(const core2d::TriMesh& m) { return core2d::mesh_info(m); }
MeshInfo core2d_info(const core3d::TetMesh&) { return {}; }
MeshInfo core3d_info(const core3d::TetMesh& m) { return core3d::mesh_info(m); }
MeshInfo core3d_info(const core2d::TriMesh&) { return {}; }
bool check(const core2d::TriMesh& m) { return core2d::check_mesh(m).ok(); }
bool check(const core3d::TetMesh& m) { return core3d::check_mesh(m).ok(); }

}  // namespace

TEST_CASE("facet neighbours of a grid: every interior edge shared by exactly two triangles") {
  const std::vector<std::int64_t> t = grid_triangles(4);
  const std::vector<std::int64_t> nb = facet_neighbours(2, t);
  REQUIRE(nb.size() == t.size());
  std::size_t boundary = 0;
  for (std::size_t s = 0; s < nb.size(); ++s) {
    if (nb[s] < 0) {
      ++boundary;
      continue;
    }
    // Symmetric: the neighbour names this triangle across one of its facets.
    const std::int64_t e = static_cast<std::int64_t>(s / 3);
    const auto* back = &nb[static_cast<std::size_t>(nb[s]) * 3];
    CHECK(std::count(back, back + 3, e) == 1);
  }
  CHECK(boundary == 16);  // 4 sides of 4 edges
}

TEST_CASE("METIS partitions a grid into balanced manifold parts, the same for the same input") {
  const std::vector<std::int64_t> t = grid_triangles(40);  // 3200 triangles
  const std::vector<std::int64_t> nb = facet_neighbours(2, t);
  for (int parts : {2, 3, 4, 7}) {
    PartitionOptions o;
    o.parts = parts;
    const std::vector<int> p = partition_elements(2, t, nb, o);
    std::vector<int> count(static_cast<std::size_t>(parts), 0);
    for (int x : p) ++count[static_cast<std::size_t>(x)];
    const double mean = 3200.0 / parts;
    for (int c : count) {
      CHECK(c >= 0.9 * mean);
      CHECK(c <= 1.1 * mean);
    }
    CHECK(parts_are_manifold(2, t, nb, p));
    CHECK(partition_elements(2, t, nb, o) == p);
    // The masks: a facet is an interface exactly when its neighbour is in another part; a corner is
    // shared exactly when some element of another part holds it.
    const std::vector<std::uint8_t> masks = interface_masks(2, t, nb, p);
    std::map<std::int64_t, std::set<int>> holders;
    for (std::size_t e = 0; e < p.size(); ++e)
      for (int k = 0; k < 3; ++k) holders[t[3 * e + static_cast<std::size_t>(k)]].insert(p[e]);
    for (std::size_t e = 0; e < p.size(); ++e)
      for (int k = 0; k < 3; ++k) {
        const std::int64_t f = nb[3 * e + static_cast<std::size_t>(k)];
        CHECK(((masks[e] & (kInterfaceFacet << k)) != 0) == (f >= 0 && p[static_cast<std::size_t>(f)] != p[e]));
        CHECK(((masks[e] & (kSharedCorner << k)) != 0) == (holders[t[3 * e + static_cast<std::size_t>(k)]].size() > 1));
      }
  }
}

TEST_CASE("the manifold repair separates two fans of one part that touch at a vertex") {
  // The 2x2 grid's centre vertex (id 4) has six triangles around it; give part 1 two opposite ones.
  const std::vector<std::int64_t> t = grid_triangles(2);
  const std::vector<std::int64_t> nb = facet_neighbours(2, t);
  std::vector<int> p(8, 0);
  p[0] = 1;  // (0,1,4): lower left
  p[7] = 1;  // (4,8,7): upper right
  CHECK_FALSE(parts_are_manifold(2, t, nb, p));
  CHECK(repair_manifold_parts(2, t, nb, p) > 0);  // (part 0 too is two fans there)
  CHECK(parts_are_manifold(2, t, nb, p));
  // grow_to_manifold fills the star instead.
  std::vector<char> in(8, 0);
  in[0] = in[7] = 1;
  CHECK(grow_to_manifold(2, t, nb, in) > 0);
  std::vector<int> label(in.begin(), in.end());
  CHECK(parts_are_manifold(2, t, nb, label));
}

TEST_CASE("packed elements unpack to the same part: vertices merged by global id, facets and fields kept") {
  Part part;
  part.data.dim = 2;
  part.data.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  part.data.elements = {0, 1, 2, 0, 2, 3};
  part.data.element_tags = {5, 6};
  part.data.facets = {0, 1, 1, 2};
  part.data.facet_tags = {7, 8};
  part.data.point_fields.push_back(PointField{"rho", 1, {0.1, 0.2, 0.3, 0.4}});
  part.data.point_fields.push_back(PointField{"v", 1, {1, 2, 3, 4}, static_cast<int>(TransferRule::MoveWithVertex)});
  part.data.cell_fields.push_back(CellField{"q", 1, {1.5, 2.5}, static_cast<int>(ElementRule::Inject)});
  part.global_ids = {10, 11, 12, 13};
  part.masks = {3, 0};
  part.band = {1, 0};
  const std::vector<char> first = pack_elements(part, {0}), second = pack_elements(part, {1});
  const Part merged = unpack_parts(2, {first, second}, {});
  CHECK(merged.data.n_points() == 4);
  CHECK(merged.global_ids == std::vector<std::int64_t>{10, 11, 12, 13});
  CHECK(merged.data.elements == part.data.elements);
  CHECK(merged.data.element_tags == part.data.element_tags);
  // The facets arrive with their elements: the same set.
  std::set<std::tuple<std::int64_t, std::int64_t, int>> facets, expected;
  for (std::size_t f = 0; f < 2; ++f) {
    facets.insert({merged.global_ids[static_cast<std::size_t>(merged.data.facets[2 * f])], merged.global_ids[static_cast<std::size_t>(merged.data.facets[2 * f + 1])], merged.data.facet_tags[f]});
    expected.insert({part.global_ids[static_cast<std::size_t>(part.data.facets[2 * f])], part.global_ids[static_cast<std::size_t>(part.data.facets[2 * f + 1])], part.data.facet_tags[f]});
  }
  CHECK(merged.data.n_facets() == 2);
  CHECK(facets == expected);
  CHECK(merged.data.point_fields[0].values == part.data.point_fields[0].values);
  CHECK(merged.data.cell_fields[0].values == part.data.cell_fields[0].values);
  // The fields' rules travel with them (a mesh velocity stays a material quantity on every rank).
  CHECK(merged.data.point_fields[0].rule == -1);
  CHECK(merged.data.point_fields[1].rule == static_cast<int>(TransferRule::MoveWithVertex));
  CHECK(merged.data.cell_fields[0].rule == static_cast<int>(ElementRule::Inject));
  CHECK(merged.masks == part.masks);
  CHECK(merged.band == part.band);
  // One vertex at two positions: the interface moved, a bug.
  Part moved = part;
  moved.data.points[2][0] = 1.0 + 1e-16 * 4;
  CHECK_THROWS_AS(unpack_parts(2, {first, pack_elements(moved, {1})}, {}), InternalError);
}

namespace {

// What a distributed refinement gave, computed at the root and sent to every rank.
struct Outcome {
  double valid = 0, min_angle = 0, max_angle = 0, count_ratio = 0, region_ratio = 0, field_error = 0, deterministic = 0, unique_ids = 0;
  DistributedReport report;
};

double field_value(const core2d::TriMesh& m, core2d::VertexHandle v) { return m.field(v, m.find_field("f"))[0]; }
double field_value(const core3d::TetMesh& m, int v) { return m.field(v, m.find_field("f"), 0); }
void set_field(core2d::TriMesh& m, core2d::VertexHandle v, int f, double x) { m.field(v, f) = core2d::Vec3(x, 0, 0); }
void set_field(core3d::TetMesh& m, int v, int f, double x) { m.field(v, f, 0) = x; }
Point3 position(const core2d::TriMesh& m, core2d::VertexHandle v) { return {m.point(v)[0], m.point(v)[1], m.point(v)[2]}; }
Point3 position(const core3d::TetMesh& m, int v) { return m.point(v); }
std::vector<core2d::VertexHandle> live_vertices(const core2d::TriMesh& m) {
  std::vector<core2d::VertexHandle> v;
  for (core2d::VertexHandle h : m.vertices()) v.push_back(h);
  return v;
}
std::vector<int> live_vertices(const core3d::TetMesh& m) {
  std::vector<int> v;
  for (int i = 0; i < static_cast<int>(m.n_vertices()); ++i)
    if (!m.is_vertex_deleted(i)) v.push_back(i);
  return v;
}
double linear(const Point3& p) { return 2 * p[0] - p[1] + 0.5 * p[2]; }
double field_of(const core2d::TriMesh& m, core2d::VertexHandle v, int f) { return m.field(v, f)[0]; }
double field_of(const core3d::TetMesh& m, int v, int f) { return m.field(v, f, 0); }

// The test file as a mesh with uniform rho = size and the linear field "f" (Interpolate).
template <class Mesh>
Mesh test_mesh(const std::string& file, double size) {
  std::vector<std::string> warnings;
  Mesh mesh = Mesh::from_data(read_gmsh_file(std::string(EVOMESH_TEST_DATA) + file, warnings), warnings);
  const int f = mesh.add_field(FieldInfo{"f", 1, TransferRule::Interpolate});
  for (const auto v : live_vertices(mesh)) {
    mesh.set_rho(v, size);
    set_field(mesh, v, f, linear(position(mesh, v)));
  }
  mesh.set_has_rho(true);
  return mesh;
}

// The figures of a gathered mesh (at the root, then broadcast): valid, smallest and largest angle
// (dihedral in 3D), elements and region measure over the serial run's, the worst error of the linear
// field "f", the same as `again`, global ids unique.
template <class Mesh>
std::vector<double> gathered_figures(const Part& gathered, const Part& again, double serial_elements, double serial_region, int region) {
  const Communicator comm;
  std::vector<double> figures(8, 0.0);
  if (comm.rank() == 0) {
    std::vector<std::string> warnings;
    MeshData data = gathered.data;
    data.source = "gathered";
    const Mesh mesh = Mesh::from_data(data, warnings);  // conforming, or it throws
    const MeshInfo info = Mesh::dim == 2 ? core2d_info(mesh) : core3d_info(mesh);
    double worst_field = 0.0;
    for (const auto v : live_vertices(mesh)) worst_field = std::max(worst_field, std::fabs(field_value(mesh, v) - linear(position(mesh, v))));
    figures = {check(mesh) ? 1.0 : 0.0,
               Mesh::dim == 2 ? info.min_angle_deg : info.min_dihedral_deg,
               Mesh::dim == 2 ? info.max_angle_deg : info.max_dihedral_deg,
               static_cast<double>(info.elements) / serial_elements,
               info.region_measures.at(region) / serial_region,
               worst_field,
               gathered.data.points == again.data.points && gathered.data.elements == again.data.elements ? 1.0 : 0.0,
               std::set<std::int64_t>(gathered.global_ids.begin(), gathered.global_ids.end()).size() == gathered.global_ids.size() ? 1.0 : 0.0};
  }
  std::vector<char> b;
  ByteWriter(b).put_array(figures.data(), figures.size());
  comm.broadcast(b, 0);
  return to_vector(b);
}

// Refines the file at uniform rho = size, serially at the root and across the ranks (twice, for
// determinism), with a linear user field "f" on it, and compares.
template <class Mesh>
Outcome refine_both_ways(const std::string& file, double size, int region) {
  const Communicator comm;
  MeshData whole;
  double serial_elements = 0.0, serial_region = 0.0;
  PipelineOptions<Mesh> options = refine_pipeline<Mesh>();
  if (comm.rank() == 0) {
    Mesh mesh = test_mesh<Mesh>(file, size);
    options.coarsening = resolve_coarsening_options(mesh, options.coarsening);
    whole = mesh.to_data();
    Mesh serial = mesh;
    PipelineOptions<Mesh> s = options;
    s.keep_rho = true;
    Pipeline<Mesh>(serial, s).run();
    const MeshInfo info = Mesh::dim == 2 ? core2d_info(serial) : core3d_info(serial);
    serial_elements = static_cast<double>(info.elements);
    serial_region = info.region_measures.at(region);
  }
  options.stages.erase(std::remove(options.stages.begin(), options.stages.end(), PipelineStage::Rho), options.stages.end());
  // (The options are the same on every rank: the Hausdorff bound is the root's, sent.)
  std::vector<char> bytes;
  ByteWriter(bytes).put(options.coarsening);
  comm.broadcast(bytes, 0);
  options.coarsening = ByteReader(bytes).get<decltype(options.coarsening)>();

  const DistributedOptions d;
  const auto run = [&](DistributedReport* report) {
    Part part = distribute(whole, d, comm);
    part = adapt_distributed<Mesh>(std::move(part), options, d, comm, report);
    return gather(part, comm, 0);
  };
  Outcome out;
  const Part gathered = run(&out.report);
  const Part again = run(nullptr);
  const std::vector<double> figures = gathered_figures<Mesh>(gathered, again, serial_elements, serial_region, region);
  out.valid = figures[0], out.min_angle = figures[1], out.max_angle = figures[2], out.count_ratio = figures[3];
  out.region_ratio = figures[4], out.field_error = figures[5], out.deterministic = figures[6], out.unique_ids = figures[7];
  return out;
}

void check_balance(const DistributedReport& report, int P) {
  const double total = std::accumulate(report.partition_elements.begin(), report.partition_elements.end(), 0.0);
  for (std::int64_t n : report.partition_elements) {
    CHECK(static_cast<double>(n) >= 0.5 * total / P);
    CHECK(static_cast<double>(n) <= 1.5 * total / P);
  }
  CHECK(report.partitions == P);
}

// What every distributed refinement must be: valid, its field exact, the same mesh twice, global ids
// unique, the ranks balanced.
void check_one_mesh(const Outcome& o, int P) {
  CHECK(o.valid == 1.0);          // the validity checker passes
  CHECK(o.field_error <= 1e-12);  // the linear field exact at every vertex
  CHECK(o.deterministic == 1.0);  // the same mesh twice
  CHECK(o.unique_ids == 1.0);     // global ids unique
  check_balance(o.report, P);
}

}  // namespace

TEST_CASE("distributed refinement of a two-region channel: one conforming mesh, the serial guarantees, balanced, deterministic") {
  evomesh_test::FloatingPointTrap trap;
  const int P = Communicator().size();
  const Outcome o = refine_both_ways<core2d::TriMesh>("/core2d/two_regions.msh", 0.03, 10);
  INFO("ranks " << P << ", elements / serial " << o.count_ratio << ", angles " << o.min_angle << "-" << o.max_angle);
  check_one_mesh(o, P);
  CHECK(o.min_angle >= 30.0 - 1e-9);              // the serial refinement's angle bound
  CHECK(std::fabs(o.count_ratio - 1.0) <= 0.03);  // the element count within 3% of the serial run
  CHECK(std::fabs(o.region_ratio - 1.0) <= 1e-3); // the region's area (its boundary and interface kept)
  if (P > 1) CHECK(o.report.rounds.back().unfinished == 0);
}

TEST_CASE("3D distributed refinement of two volumes: one conforming mesh, regions and fields kept, balanced, deterministic") {
  evomesh_test::FloatingPointTrap trap;
  const int P = Communicator().size();
  const Outcome o = refine_both_ways<core3d::TetMesh>("/core3d/two_volumes.msh", 0.15, 11);
  INFO("ranks " << P << ", elements / serial " << o.count_ratio << ", dihedrals " << o.min_angle << "-" << o.max_angle);
  check_one_mesh(o, P);
  CHECK(std::fabs(o.region_ratio - 1.0) <= 1e-9);  // the inner volume: its surface never left its facets
  // Not yet the serial figures (README, distributed adaptation): a few tetrahedra fewer (0.981 and
  // 0.966 on 2 and 4 ranks: the first round leaves the frozen interface's neighbours a little
  // coarse); the sliver bound of 10 degrees held.
  CHECK(o.count_ratio >= 0.95);
  CHECK(o.count_ratio <= 1.03);
  CHECK(o.min_angle >= 10.0 - 1e-6);
}

TEST_CASE("3D distributed refinement of the sphere in its box: the serial count within 5%, the sliver bound held") {
  evomesh_test::FloatingPointTrap trap;
  const int P = Communicator().size();
  const Outcome o = refine_both_ways<core3d::TetMesh>("/core3d/sphere_hole.msh", 0.12, 10);
  INFO("ranks " << P << ", elements / serial " << o.count_ratio << ", dihedrals " << o.min_angle << "-" << o.max_angle);
  check_one_mesh(o, P);
  // The later rounds refine with a slack (distributed_adaptation.cpp): without it 1.11 of the serial
  // count on 2 ranks, every round adding tetrahedra; with it 1.046, 0.992 and 1.023 on 2, 3 and 4
  // ranks (1.008 and 0.994 on 2 and 4 before the enrichment's long-edge test, when the serial
  // refinement made 34,046 tetrahedra from 11.8 degrees; now 27,342 from 14.5). The sliver bound:
  // on 4 ranks the first round left five tetrahedra of 5.9-9 degrees one ring off the frozen
  // interface where it meets the wall z = 0, and the next round kept their vertices; a sliver
  // anywhere now frees its corners for the next round (reassemble).
  CHECK(std::fabs(o.count_ratio - 1.0) <= 0.05);
  CHECK(o.min_angle >= 10.0 - 1e-6);
  CHECK(std::fabs(o.region_ratio - 1.0) <= 1e-4);  // (the sphere: the interface's chord midpoints)
}

namespace {

// Static adaptation to a Gaussian bump of E, serially at the root and across the ranks.
template <class Mesh>
Outcome adapt_both_ways(const std::string& file, double size) {
  const Communicator comm;
  MeshData whole;
  double serial_elements = 0.0, serial_min = 0.0;
  StaticAdaptationOptions<Mesh> options;
  if (comm.rank() == 0) {
    std::vector<std::string> warnings;
    Mesh mesh = Mesh::from_data(read_gmsh_file(std::string(EVOMESH_TEST_DATA) + file, warnings), warnings);
    const int f = mesh.add_field(FieldInfo{"E", 1, TransferRule::Interpolate});
    for (const auto v : live_vertices(mesh)) {
      mesh.set_rho(v, size);
      const Point3 p = position(mesh, v);
      set_field(mesh, v, f, std::exp(-((p[0] - 1.3) * (p[0] - 1.3) + (p[1] - 0.5) * (p[1] - 0.5) + p[2] * p[2]) / 0.05));
    }
    mesh.set_has_rho(true);
    options.coarsening = resolve_coarsening_options(mesh, options.coarsening);
    whole = mesh.to_data();
    Mesh serial = mesh;
    adapt_to_error(serial, ErrorSource{"E", {}}, options);
    const MeshInfo info = Mesh::dim == 2 ? core2d_info(serial) : core3d_info(serial);
    serial_elements = static_cast<double>(info.elements);
    serial_min = Mesh::dim == 2 ? info.min_angle_deg : info.min_dihedral_deg;
  }
  std::vector<char> bytes;
  ByteWriter(bytes).put(options.coarsening);
  comm.broadcast(bytes, 0);
  options.coarsening = ByteReader(bytes).get<decltype(options.coarsening)>();
  const DistributedOptions d;
  Outcome out;
  Part part = distribute(whole, d, comm);
  part = adapt_to_error_distributed<Mesh>(std::move(part), "E", options, d, comm, &out.report);
  const Part gathered = gather(part, comm, 0);
  std::vector<double> figures(4, 0.0);
  if (comm.rank() == 0) {
    std::vector<std::string> warnings;
    MeshData data = gathered.data;
    data.source = "gathered";
    const Mesh mesh = Mesh::from_data(data, warnings);
    const MeshInfo info = Mesh::dim == 2 ? core2d_info(mesh) : core3d_info(mesh);
    bool base_gone = true;
    for (const PointField& pf : gathered.data.point_fields) base_gone = base_gone && pf.name != "evomesh_base_rho";
    figures = {check(mesh) && base_gone ? 1.0 : 0.0, (Mesh::dim == 2 ? info.min_angle_deg : info.min_dihedral_deg) - serial_min,
               static_cast<double>(info.elements) / serial_elements, Mesh::dim == 2 ? info.min_angle_deg : info.min_dihedral_deg};
  }
  std::vector<char> b;
  ByteWriter(b).put_array(figures.data(), figures.size());
  comm.broadcast(b, 0);
  figures = to_vector(b);
  out.valid = figures[0], out.field_error = figures[1], out.count_ratio = figures[2], out.min_angle = figures[3];
  return out;
}

}  // namespace

TEST_CASE("distributed static adaptation (eqs 1-4) of the channel: the serial passes' mesh within 3%, its angle bound") {
  evomesh_test::FloatingPointTrap trap;
  const int P = Communicator().size();
  const Outcome o = adapt_both_ways<core2d::TriMesh>("/core2d/two_regions.msh", 0.05);
  INFO("ranks " << P << ", elements / serial " << o.count_ratio << ", min angle " << o.min_angle << " (serial + " << o.field_error << ")");
  CHECK(o.valid == 1.0);                           // valid, and the base rho's carrier field removed
  CHECK(std::fabs(o.count_ratio - 1.0) <= 0.03);
  CHECK(o.field_error >= -1e-9);                   // no smaller angle than the serial run's
  check_balance(o.report, P);
  CHECK(static_cast<int>(o.report.rounds.size()) >= StaticAdaptationOptions<core2d::TriMesh>().passes);
}

namespace {

// One movement stage of `file`'s body `tag` translated by dx: serially (full sweeps, so the serial
// scheme is the plain point Jacobi iteration) and across the ranks; the largest distance between a
// vertex's two positions, the sub-steps of both.
template <class Mesh>
std::vector<double> move_both_ways(const std::string& file, int tag, double dx, MotionScheme scheme = MotionScheme::Jacobi) {
  const Communicator comm;
  MeshData whole;
  MeshMotionOptions options = cycle_motion_options();
  options.scheme = scheme;
  options.jacobi.solver = JacobiSolver::Sweeps;
  options.jacobi.active_drop = 0.0;
  BoundaryMotion motion;
  motion.set(tag, TagMotion::translation_by(dx, 0.0));
  std::vector<Point3> serial_points;
  std::vector<double> serial_field;  // "g", a field of space that is not linear
  double serial_substeps = 0, serial_reached = 0;
  if (comm.rank() == 0) {
    std::vector<std::string> warnings;
    Mesh mesh = Mesh::from_data(read_gmsh_file(std::string(EVOMESH_TEST_DATA) + file, warnings), warnings);
    const int g = mesh.add_field(FieldInfo{"g", 1, TransferRule::Interpolate});
    for (const auto v : live_vertices(mesh)) {
      const Point3 p = position(mesh, v);
      set_field(mesh, v, g, p[0] * p[0] + 3 * p[1] * p[1] + p[2] * p[2]);
    }
    whole = mesh.to_data();
    MeshMover<Mesh> mover(mesh, motion, options);
    mover.run();
    serial_substeps = static_cast<double>(mover.n_substeps());
    serial_reached = mover.reached();
    serial_points = positions(mesh);
    for (const auto v : live_vertices(mesh)) serial_field.push_back(field_of(mesh, v, g));
  }
  DistributedOptions d;
  d.iterations = d.max_iterations = 1;
  double substeps = 0, reached = 0;
  const FirstRound<Mesh> first = [&](Mesh& mesh, const std::vector<std::int64_t>& global_ids, const std::vector<char>& on_interface,
                                     DistributedRound*) {
    InterfaceExchange exchange = InterfaceExchange::of_part(global_ids, on_interface, kPartInterfaceTag, comm);
    MeshMotionOptions o = options;
    o.exchange = &exchange;
    MeshMover<Mesh> mover(mesh, motion, o);
    mover.run();
    substeps = static_cast<double>(mover.n_substeps());
    reached = mover.reached();
  };
  PipelineOptions<Mesh> none;
  Part part = distribute(whole, d, comm);
  part = adapt_distributed<Mesh>(std::move(part), none, d, comm, nullptr, first);  // (migration would refuse parted copies)
  const Part gathered = gather(part, comm, 0);
  double worst = 0.0, worst_field = 0.0, n_off = 0.0, n_compared = 0.0;
  if (comm.rank() == 0) {
    const PointField* g = nullptr;
    for (const PointField& f : gathered.data.point_fields)
      if (f.name == "g") g = &f;
    if (!g) worst_field = std::numeric_limits<double>::infinity();
    // (a vertex of the moving body's boundary leaves the old mesh: its value is the linear extension
    // of whichever element its walk ended in, serially too; those are not compared)
    std::vector<char> on_body(gathered.data.n_points(), 0);
    for (std::size_t f = 0; f < gathered.data.n_facets(); ++f)
      if (gathered.data.facet_tags[f] == tag)
        for (int k = 0; k < Mesh::dim; ++k) on_body[static_cast<std::size_t>(gathered.data.facets[f * Mesh::dim + static_cast<std::size_t>(k)])] = 1;
    for (std::size_t v = 0; g && v < gathered.data.n_points(); ++v) {
      const Point3& a = gathered.data.points[v];
      const std::size_t id = static_cast<std::size_t>(gathered.global_ids[v]);
      const Point3& b = serial_points[id];
      worst = std::max(worst, std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
      const double dd = std::fabs(g->values[v * static_cast<std::size_t>(g->components)] - serial_field[id]);
      if (on_body[v]) continue;
      worst_field = std::max(worst_field, dd);
      n_compared += 1.0;
      n_off += dd > 1e-9 ? 1.0 : 0.0;
    }
  }
  std::vector<double> figures = {worst, substeps, serial_substeps, reached, serial_reached, worst_field, n_off / std::max(1.0, n_compared)};
  std::vector<char> b;
  ByteWriter(b).put_array(figures.data(), figures.size());
  comm.broadcast(b, 0);
  return to_vector(b);
}

}  // namespace

TEST_CASE("the distributed Jacobi movement is the serial scheme: the same sub-steps, the same points to rounding") {
  evomesh_test::FloatingPointTrap trap;
  const std::vector<double> f = move_both_ways<core2d::TriMesh>("/core2d/inclusion.msh", 5, 0.15);
  INFO("largest distance " << f[0] << ", substeps " << f[1] << " (serial " << f[2] << "), reached " << f[3] << " (serial " << f[4]
                            << "), field g off by " << f[5] << " at a share " << f[6] << " of the vertices");
  CHECK(f[0] <= 1e-12);
  CHECK(f[1] == f[2]);
  CHECK(f[3] == f[4]);
  // A field of space that is not linear: a vertex that moved across the cut takes the value of the
  // part whose old elements hold it (extrapolated from its own side: 2e-3 to 1.4e-2 off before). On
  // 4 ranks a few vertices cross a whole part (0.8% at most), and keep their own part's extension.
  if (Communicator().size() <= 2) CHECK(f[5] <= 1e-12);
  CHECK(f[6] <= 0.01);
}

namespace {

struct CycleOutcome {
  double valid = 0, min_angle = 0, serial_min_angle = 0, count_ratio = 0, region_ratio = 0, field_error = 0, deterministic = 0;
  double substeps = 0, serial_substeps = 0, serial_region = 0;
  std::vector<DistributedCycleRecord> records;
};

// `cycles` dynamic cycles of the body `tag` translated by `dx` each, rho carried (uniform `size`),
// a linear field "f" on the mesh: serially at the root, then across the ranks twice.
template <class Mesh>
CycleOutcome cycle_both_ways(const std::string& file, double size, int tag, double dx, int cycles, int region) {
  const Communicator comm;
  MeshData whole;
  DynamicCycleOptions<Mesh> options;
  options.rho.source = DensitySource::Carried;
  options.motion.jacobi.solver = JacobiSolver::Sweeps;
  BoundaryMotion motion;
  motion.set(tag, TagMotion::translation_by(dx, 0.0));
  std::vector<double> serial(4, 0.0);
  if (comm.rank() == 0) {
    Mesh mesh = test_mesh<Mesh>(file, size);
    whole = mesh.to_data();
    DynamicCycle<Mesh> cycle(mesh, motion, cycles, options);
    cycle.run();
    const MeshInfo info = Mesh::dim == 2 ? core2d_info(mesh) : core3d_info(mesh);
    std::size_t substeps = 0;
    for (const CycleRecord& r : cycle.records()) substeps += r.substeps;
    serial = {static_cast<double>(info.elements), Mesh::dim == 2 ? info.min_angle_deg : info.min_dihedral_deg, info.region_measures.at(region),
              static_cast<double>(substeps)};
  }
  std::vector<char> sb;
  ByteWriter(sb).put_array(serial.data(), serial.size());
  comm.broadcast(sb, 0);
  serial = to_vector(sb);
  const DistributedOptions d;
  CycleOutcome out;
  const auto run = [&](std::vector<DistributedCycleRecord>* records) {
    Part part = distribute(whole, d, comm);
    part = cycle_distributed<Mesh>(std::move(part), motion, cycles, options, d, comm, records);
    return gather(part, comm, 0);
  };
  const Part gathered = run(&out.records);
  const Part again = run(nullptr);
  const std::vector<double> figures = gathered_figures<Mesh>(gathered, again, serial[0], serial[2], region);
  out.valid = figures[0], out.min_angle = figures[1], out.count_ratio = figures[3], out.region_ratio = figures[4];
  out.field_error = figures[5], out.deterministic = figures[6], out.serial_min_angle = serial[1], out.serial_substeps = serial[3];
  out.serial_region = serial[2];
  for (const DistributedCycleRecord& r : out.records) out.substeps += static_cast<double>(r.serial.substeps);
  return out;
}

}  // namespace

TEST_CASE("the distributed dynamic cycle: an inclusion moved three cycles, one conforming mesh at the serial cycle's figures") {
  evomesh_test::FloatingPointTrap trap;
  const int P = Communicator().size();
  const CycleOutcome o = cycle_both_ways<core2d::TriMesh>("/core2d/inclusion.msh", 0.05, 5, 0.1, 3, 11);
  INFO("ranks " << P << ", elements / serial " << o.count_ratio << ", min angle " << o.min_angle << " (serial " << o.serial_min_angle
                << "), substeps " << o.substeps << " (serial " << o.serial_substeps << "), inclusion area / serial " << o.region_ratio
                << " (serial " << o.serial_region << ", the disk " << M_PI * 0.04 << ")"
                << ", field error " << o.field_error);
  REQUIRE(o.records.size() == 3u);
  CHECK(o.valid == 1.0);
  CHECK(std::fabs(o.count_ratio - 1.0) <= 0.03);
  CHECK(o.min_angle >= 30.0 - 1e-9);  // the serial cycle's enrichment bound
  // The inclusion's area: no further from the disk's than the serial cycle's (the circle is a
  // polyline from the file, refined at Hermite midpoints), to 1e-3 of it.
  const double disk = M_PI * 0.04;
  CHECK(std::fabs(o.region_ratio * o.serial_region - disk) <= std::fabs(o.serial_region - disk) + 1e-3 * disk);
  CHECK(o.field_error <= 1e-9);
  CHECK(o.deterministic == 1.0);
  for (const DistributedCycleRecord& r : o.records) {
    CHECK_FALSE(r.serial.move_failed);
    check_balance(r.adaptation, P);
  }
}

// The inclusion's matrix split at x = 1.5 into two regions by element centroid: their interface is
// named by no facet (the regions imply it, as a gmsh file of two surfaces without a physical curve
// between them does). The parts are cut along it: the elements right of it go to the last rank,
// the others are partitioned among the rest (one part on 1 rank: no cut).
TEST_CASE("the distributed dynamic cycle: an untagged interface between regions that runs along a part's cut stays where it is") {
  evomesh_test::FloatingPointTrap trap;
  using core2d::TriMesh;
  const Communicator comm;
  const int P = comm.size();
  constexpr int kRight = 12;
  DynamicCycleOptions<TriMesh> options;
  options.rho.source = DensitySource::Carried;
  options.motion.jacobi.solver = JacobiSolver::Sweeps;
  BoundaryMotion motion;
  motion.set(5, TagMotion::translation_by(0.1, 0.0));
  Part whole;
  std::vector<int> destination;
  std::vector<std::uint8_t> masks;
  std::vector<double> serial(3, 0.0);  // the right region's area before and after the serial cycle, elements
  if (comm.rank() == 0) {
    TriMesh mesh = test_mesh<TriMesh>("/core2d/inclusion.msh", 0.04);
    whole.data = mesh.to_data();
    MeshData& d = whole.data;
    for (std::size_t e = 0; e < d.n_elements(); ++e) {
      double x = 0.0;
      for (int k = 0; k < 3; ++k) x += d.points[static_cast<std::size_t>(d.elements[3 * e + static_cast<std::size_t>(k)])][0] / 3.0;
      if (d.element_tags[e] == 10 && x > 1.5) d.element_tags[e] = kRight;
    }
    std::vector<std::string> warnings;
    TriMesh relabelled = TriMesh::from_data(d, warnings);
    serial[0] = core2d_info(relabelled).region_measures.at(kRight);
    DynamicCycle<TriMesh> cycle(relabelled, motion, 3, options);
    cycle.run();
    serial[1] = core2d_info(relabelled).region_measures.at(kRight);
    serial[2] = static_cast<double>(relabelled.n_live_faces());
    whole.global_ids.resize(d.n_points());
    std::iota(whole.global_ids.begin(), whole.global_ids.end(), std::int64_t{0});
    whole.masks.assign(d.n_elements(), 0);
    const std::vector<std::int64_t> elements = whole.global_elements();
    const std::vector<std::int64_t> neighbours = facet_neighbours(2, elements);
    std::vector<std::int64_t> left_elements;
    std::vector<std::size_t> left;
    for (std::size_t e = 0; e < d.n_elements(); ++e)
      if (d.element_tags[e] != kRight) {
        left.push_back(e);
        left_elements.insert(left_elements.end(), &elements[3 * e], &elements[3 * e] + 3);
      }
    PartitionOptions popts;
    popts.parts = std::max(1, P - 1);
    const std::vector<int> left_part = partition_elements(2, left_elements, facet_neighbours(2, left_elements), popts);
    destination.assign(d.n_elements(), P - 1);
    for (std::size_t i = 0; i < left.size(); ++i) destination[left[i]] = left_part[i];
    repair_manifold_parts(2, elements, neighbours, destination);
    masks = interface_masks(2, elements, neighbours, destination);
  } else {
    whole.data.dim = 2;
  }
  std::vector<char> sb;
  ByteWriter(sb).put_array(serial.data(), serial.size());
  comm.broadcast(sb, 0);
  serial = to_vector(sb);
  Part part = migrate(whole, destination.empty() ? std::vector<int>(whole.n_elements(), 0) : destination, masks, comm);
  std::vector<DistributedCycleRecord> records;
  part = cycle_distributed<TriMesh>(std::move(part), motion, 3, options, DistributedOptions{}, comm, &records);
  const Part gathered = gather(part, comm, 0);
  std::vector<double> figures(4, 0.0);  // valid, min angle, the right region's area, elements
  if (comm.rank() == 0) {
    std::vector<std::string> warnings;
    MeshData data = gathered.data;
    data.source = "gathered";
    const TriMesh mesh = TriMesh::from_data(data, warnings);
    const MeshInfo info = core2d_info(mesh);
    figures = {check(mesh) ? 1.0 : 0.0, info.min_angle_deg, info.region_measures.at(kRight), static_cast<double>(info.elements)};
  }
  std::vector<char> fb;
  ByteWriter(fb).put_array(figures.data(), figures.size());
  comm.broadcast(fb, 0);
  figures = to_vector(fb);
  INFO("ranks " << P << ": the right region's area " << figures[2] << " (before " << serial[0] << ", serial after " << serial[1]
                << "), elements " << figures[3] << " (serial " << serial[2] << ")");
  REQUIRE(records.size() == 3u);
  for (const DistributedCycleRecord& r : records) CHECK_FALSE(r.serial.move_failed);
  CHECK(figures[0] == 1.0);
  CHECK(figures[1] >= 30.0 - 1e-9);
  // The interface stays where it is, up to its zigzag polyline's refinement at Hermite midpoints
  // (serially 3e-5 of the area; across 1-4 ranks, where other edges split, up to 1.2e-4). Moved as
  // the parts' interior, as it was before (the bug this test keeps fixed): 1.7e-2 less.
  CHECK(std::fabs(serial[1] - serial[0]) <= 1e-4 * serial[0]);
  CHECK(std::fabs(figures[2] - serial[0]) <= 2e-4 * serial[0]);
  CHECK(std::fabs(figures[3] / serial[2] - 1.0) <= 0.03);
}

TEST_CASE("the distributed Laplace (eq 5) and elastic (eqs 6-9) movements, CG across the ranks, are the serial solves to their tolerance, in 2D and 3D") {
  evomesh_test::FloatingPointTrap trap;
  for (const MotionScheme scheme : {MotionScheme::Laplace, MotionScheme::Elastic})
    for (const bool three : {false, true}) {
      const std::vector<double> f = three ? move_both_ways<core3d::TetMesh>("/core3d/sphere_hole.msh", 4, 0.1, scheme)
                                          : move_both_ways<core2d::TriMesh>("/core2d/inclusion.msh", 5, 0.15, scheme);
      INFO((scheme == MotionScheme::Laplace ? "Laplace " : "elasticity ") << (three ? "3D" : "2D") << ": largest distance " << f[0] << ", substeps "
                                                                           << f[1] << " (serial " << f[2] << "), reached " << f[3] << " (serial " << f[4] << "), field g off by " << f[5] << " at a share " << f[6] << " of the vertices");
      // (CG to a relative residual of 1e-10 against the serial direct solve in 2D, CG with
      // incomplete Cholesky to the same residual in 3D)
      CHECK(f[0] <= 1e-8);
      CHECK(f[1] == f[2]);
      CHECK(f[3] == f[4]);
      // The field g: at points 1e-8 apart on one rank; across the ranks a walk that the sphere's hole
      // stops (3D: the serial walk from another element goes round it) or that crosses a whole part
      // keeps its part's extension (0.2% of the vertices on 2 ranks, 0.8% on 4).
      if (Communicator().size() == 1) CHECK(f[5] <= 1e-7);
      CHECK(f[6] <= 0.01);
    }
}

TEST_CASE("the distributed Jacobi movement in 3D is the serial scheme: a sphere moved in its box") {
  evomesh_test::FloatingPointTrap trap;
  const std::vector<double> f = move_both_ways<core3d::TetMesh>("/core3d/sphere_hole.msh", 4, 0.1);
  INFO("largest distance " << f[0] << ", substeps " << f[1] << " (serial " << f[2] << "), reached " << f[3] << " (serial " << f[4]
                            << "), field g off by " << f[5] << " at a share " << f[6] << " of the vertices");
  CHECK(f[0] <= 1e-12);
  CHECK(f[1] == f[2]);
  CHECK(f[3] == f[4]);
  // The field g as in 2D; a walk the sphere's hole stops keeps its part's extension (the serial
  // walk, from another element, goes round it): one vertex on 2 ranks.
  if (Communicator().size() == 1) CHECK(f[5] <= 1e-12);
  CHECK(f[6] <= 0.01);
}
TEST_CASE("the distributed dynamic cycle in 3D: a sphere moved three cycles in its box, one conforming mesh") {
  evomesh_test::FloatingPointTrap trap;
  const int P = Communicator().size();
  const CycleOutcome o = cycle_both_ways<core3d::TetMesh>("/core3d/sphere_hole.msh", 0.12, 4, 0.1, 3, 10);
  INFO("ranks " << P << ", elements / serial " << o.count_ratio << ", min dihedral " << o.min_angle << " (serial " << o.serial_min_angle
                << "), substeps " << o.substeps << " (serial " << o.serial_substeps << "), volume / serial " << o.region_ratio
                << ", field error " << o.field_error);
  REQUIRE(o.records.size() == 3u);
  CHECK(o.valid == 1.0);
  // The box less the sphere, moved rigidly: within 1e-4 of the serial volume (where the interface
  // reaches the sphere its edges are split at chord midpoints, README).
  CHECK(std::fabs(o.region_ratio - 1.0) <= 1e-4);
  CHECK(o.field_error <= 1e-6);                    // (a moved vertex near the interface interpolates in its part)
  CHECK(o.deterministic == 1.0);
  for (const DistributedCycleRecord& r : o.records) {
    CHECK_FALSE(r.serial.move_failed);
    check_balance(r.adaptation, P);
  }
  // Not yet the serial figures (README, distributed adaptation): the count within 0.97-1.15 of the
  // serial cycle's (0.993 and 1.013 on 2 and 4 ranks); the sliver bound of 10 degrees held since a
  // sliver anywhere frees its corners for the next round (8.5 degrees on 4 ranks before).
  CHECK(o.count_ratio >= 0.97);
  CHECK(o.count_ratio <= 1.15);
  CHECK(o.min_angle >= 10.0 - 1e-6);
}

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  const int status = Catch::Session().run(argc, argv);
  // Every rank's status: a failure anywhere fails the run.
  int worst = 0;
  MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
