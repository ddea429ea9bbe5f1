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
#include "distributed/bytes.h"
#include "distributed/communicator.h"
#include "distributed/distributed_adaptation.h"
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
  part.data.cell_fields.push_back(CellField{"q", 1, {1.5, 2.5}});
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
  CHECK(merged.masks == part.masks);
  CHECK(merged.band == part.band);
  // One vertex at two positions: the interface moved, a bug.
  Part moved = part;
  moved.data.points[2][0] = 1.0 + 1e-16 * 4;
  CHECK_THROWS_AS(unpack_parts(2, {first, pack_elements(moved, {1})}, {}), InternalError);
}

TEST_CASE("distributed refinement of a two-region channel: one conforming mesh, the serial guarantees, balanced, deterministic") {
  evomesh_test::FloatingPointTrap trap;
  const Communicator comm;
  const int P = comm.size();
  // Rank 0 reads the file and sets rho (uniform 0.03); the serial reference runs there too.
  MeshData whole;
  double serial_elements = 0.0, serial_upstream = 0.0;
  const double size = 0.03;
  PipelineOptions<core2d::TriMesh> options = refine_pipeline<core2d::TriMesh>();
  if (comm.rank() == 0) {
    std::vector<std::string> warnings;
    core2d::TriMesh mesh = core2d::TriMesh::from_data(read_gmsh_file(std::string(EVOMESH_TEST_DATA) + "/core2d/two_regions.msh", warnings), warnings);
    for (core2d::VertexHandle v : mesh.vertices()) mesh.set_rho(v, size);
    mesh.set_has_rho(true);
    // A linear user field: any interpolation keeps it exact, so it says whether fields travel.
    const int f = mesh.add_field(FieldInfo{"f", 1, TransferRule::Interpolate});
    for (core2d::VertexHandle v : mesh.vertices()) mesh.field(v, f) = core2d::Vec3(2 * mesh.point(v)[0] - mesh.point(v)[1], 0, 0);
    options.coarsening = resolve_coarsening_options(mesh, options.coarsening);
    whole = mesh.to_data();
    core2d::TriMesh serial = mesh;
    PipelineOptions<core2d::TriMesh> s = options;
    s.keep_rho = true;
    Pipeline<core2d::TriMesh>(serial, s).run();
    const MeshInfo info = core2d::mesh_info(serial);
    serial_elements = static_cast<double>(info.elements);
    serial_upstream = info.region_measures.at(10);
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
    part = adapt_distributed<core2d::TriMesh>(std::move(part), options, d, comm, report);
    return gather(part, comm, 0);
  };
  DistributedReport report;
  const Part gathered = run(&report);
  const Part again = run(nullptr);

  // The figures, computed at the root and sent to every rank.
  std::vector<double> figures(8, 0.0);
  if (comm.rank() == 0) {
    std::vector<std::string> warnings;
    MeshData data = gathered.data;
    data.source = "gathered";
    const core2d::TriMesh mesh = core2d::TriMesh::from_data(data, warnings);  // conforming, or it throws
    const CheckReport check = core2d::check_mesh(mesh);
    const MeshInfo info = core2d::mesh_info(mesh);
    double worst_field = 0.0;
    const int f = mesh.find_field("f");
    for (core2d::VertexHandle v : mesh.vertices())
      worst_field = std::max(worst_field, std::fabs(mesh.field(v, f)[0] - (2 * mesh.point(v)[0] - mesh.point(v)[1])));
    figures = {check.ok() ? 1.0 : 0.0,
               info.min_angle_deg,
               static_cast<double>(info.elements) / serial_elements,
               info.region_measures.at(10) / serial_upstream,
               worst_field,
               gathered.data.points == again.data.points && gathered.data.elements == again.data.elements ? 1.0 : 0.0,
               static_cast<double>(gathered.global_ids.size()),
               static_cast<double>(std::set<std::int64_t>(gathered.global_ids.begin(), gathered.global_ids.end()).size())};
  }
  {
    std::vector<char> b;
    ByteWriter(b).put_array(figures.data(), figures.size());
    comm.broadcast(b, 0);
    figures = to_vector(b);
  }
  INFO("ranks " << P << ", elements / serial " << figures[2] << ", min angle " << figures[1]);
  CHECK(figures[0] == 1.0);             // the validity checker passes
  CHECK(figures[1] >= 30.0 - 1e-9);     // the serial refinement's angle bound
  CHECK(std::fabs(figures[2] - 1.0) <= 0.03);  // the element count within 3% of the serial run
  CHECK(std::fabs(figures[3] - 1.0) <= 1e-3);  // the region's area (its boundary and interface kept)
  CHECK(figures[4] <= 1e-12);           // the linear field exact at every vertex
  CHECK(figures[5] == 1.0);             // the same mesh twice
  CHECK(figures[6] == figures[7]);      // global ids unique
  // Every rank between half and one and a half times the mean.
  const double total = std::accumulate(report.partition_elements.begin(), report.partition_elements.end(), 0.0);
  for (std::int64_t n : report.partition_elements) {
    CHECK(static_cast<double>(n) >= 0.5 * total / P);
    CHECK(static_cast<double>(n) <= 1.5 * total / P);
  }
  CHECK(report.partitions == P);
  CHECK(report.rounds.size() >= 1);
  if (P > 1) CHECK(report.rounds.back().unfinished == 0);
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
