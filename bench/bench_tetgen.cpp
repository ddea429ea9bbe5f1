// bench_tetgen: the TetGen peer of W6, one process, one JSON object on stdout. Linked to TetGen only
// (never to evomesh): the library does not depend on its peers.
//
//   bench_tetgen refine-cube --size H [--target N]   W6: the unit cube refined to about N tetrahedra
//   bench_tetgen mesh-surface --size H [--target N]  W8: the icosphere's surface (bench/boundaries.h) as
//                                                    a PLC of triangles, meshed the same way
//
// The input is the cube as a piecewise linear complex (8 points, 6 square facets, tetgenio), meshed
// by tetrahedralize("pqQa<V>"): p the PLC, q TetGen's quality refinement with its default bound
// (radius-edge ratio 2, the same as evomesh's max_radius_edge), a<V> a volume bound on every
// tetrahedron, Q quiet. V starts at the volume of the regular tetrahedron of edge H (H^3 / (6 sqrt 2));
// with --target N (evomesh's count) the first run (which is also the warm-up) calibrates
// V <- V n / N so that the timed runs produce about the same number of tetrahedra; the count is
// reported. Dihedral angles are computed here from the output.
#define TETLIBRARY
#include <tetgen.h>

#include "bench/bench_common.h"
#include "bench/boundaries.h"

#include <array>
#include <cmath>
#include <iostream>
#include <string>

using namespace evomesh::bench;

namespace {

using P3 = std::array<double, 3>;

P3 sub(const P3& a, const P3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
P3 cross(const P3& a, const P3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double dot(const P3& a, const P3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const P3& a) { return std::sqrt(dot(a, a)); }

struct Dihedrals {
  double min = 180, max = 0;
  // The interior angle at edge (a, b) between the faces (a, b, c) and (a, b, d).
  void add(const P3& a, const P3& b, const P3& c, const P3& d) {
    const P3 e = sub(b, a);
    const P3 n1 = cross(e, sub(c, a)), n2 = cross(e, sub(d, a));
    const double angle = std::atan2(norm(cross(n1, n2)), dot(n1, n2)) * 180.0 / M_PI;
    min = std::min(min, angle);
    max = std::max(max, angle);
  }
};

// The unit cube as a PLC: 8 corners, 6 square facets (marker 1 at x = 0, 2 at x = 1, 3 elsewhere).
void make_cube(tetgenio& in) {
  in.firstnumber = 0;
  in.numberofpoints = 8;
  in.pointlist = new REAL[24];
  for (int i = 0; i < 8; ++i) {
    in.pointlist[3 * i + 0] = (i & 1) ? 1.0 : 0.0;
    in.pointlist[3 * i + 1] = (i & 2) ? 1.0 : 0.0;
    in.pointlist[3 * i + 2] = (i & 4) ? 1.0 : 0.0;
  }
  const int quads[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  const int markers[6] = {1, 2, 3, 3, 3, 3};
  in.numberoffacets = 6;
  in.facetlist = new tetgenio::facet[6];
  in.facetmarkerlist = new int[6];
  for (int f = 0; f < 6; ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 4;
    facet.polygonlist[0].vertexlist = new int[4];
    for (int k = 0; k < 4; ++k) facet.polygonlist[0].vertexlist[k] = quads[f][k];
    in.facetmarkerlist[f] = markers[f];
  }
}

// W8's surface as a PLC: one triangular facet per triangle, marker 1.
void make_surface(tetgenio& in, const Surface& s) {
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(s.points.size());
  in.pointlist = new REAL[3 * s.points.size()];
  for (std::size_t i = 0; i < s.points.size(); ++i)
    for (int c = 0; c < 3; ++c) in.pointlist[3 * i + static_cast<std::size_t>(c)] = s.points[i][static_cast<std::size_t>(c)];
  in.numberoffacets = static_cast<int>(s.triangles.size());
  in.facetlist = new tetgenio::facet[s.triangles.size()];
  in.facetmarkerlist = new int[s.triangles.size()];
  for (std::size_t f = 0; f < s.triangles.size(); ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k) facet.polygonlist[0].vertexlist[k] = s.triangles[f][static_cast<std::size_t>(k)];
    in.facetmarkerlist[f] = 1;
  }
}

Record refine_cube(const Args& a, long rss0) {
  const bool surface = a.workload == "mesh-surface";
  const Surface sphere = surface ? icosphere(static_cast<int>(a.num("level", 6))) : Surface();
  const double h = a.num("size", surface ? 0.03 : 0.022);
  const double target = a.num("target", 0);
  const int runs = static_cast<int>(a.num("runs", 3));
  double volume = h * h * h / (6.0 * std::sqrt(2.0));
  double elements = 0, vertices = 0;
  Dihedrals dihedrals;
  std::string switches;
  auto run = [&](bool measure) {
    tetgenio in, out;
    if (surface) make_surface(in, sphere);
    else make_cube(in);
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "pqQa%.10g", volume);
    switches = buffer;
    const Timed t0 = Timed::now();
    tetrahedralize(buffer, &in, &out);
    const Timed t = Timed::now() - t0;
    if (measure) {
      elements = out.numberoftetrahedra;
      vertices = out.numberofpoints;
      dihedrals = Dihedrals();
      const int corners = out.numberofcorners;
      for (int e = 0; e < out.numberoftetrahedra; ++e) {
        P3 x[4];
        for (int k = 0; k < 4; ++k) {
          const int v = out.tetrahedronlist[corners * e + k] - out.firstnumber;
          x[k] = {out.pointlist[3 * v], out.pointlist[3 * v + 1], out.pointlist[3 * v + 2]};
        }
        const int edges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}, {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
        for (const auto& ed : edges) dihedrals.add(x[ed[0]], x[ed[1]], x[ed[2]], x[ed[3]]);
      }
    }
    return t;
  };
  std::vector<Timed> seconds;
  const double v0 = volume;
  double n0 = 0;
  if (target > 0) {  // calibration run = the warm-up
    run(true);
    n0 = elements;
    if (n0 > 0) volume = v0 * n0 / target;
  } else if (!a.has("no-warmup")) {
    run(false);
  }
  for (int i = 0; i < runs; ++i) seconds.push_back(run(i == runs - 1));
  Record r;
  r.str("workload", a.workload).str("tool", "tetgen").num("size", h);
  r.timing(elements, seconds, rss0).num("min_dihedral_deg", dihedrals.min).num("max_dihedral_deg", dihedrals.max);
  r.num("vertices", vertices).str("method", "TetGen 1.5 tetrahedralize(\\\"" + switches + "\\\") of the " +
                                              (surface ? "icosphere's PLC (" + std::to_string(sphere.triangles.size()) + " triangles)" : std::string("cube's PLC (8 points, 6 facets)")));
  r.num("volume_bound", volume).num("calibration_volume_bound", v0).num("calibration_elements", n0).num("target_elements", target);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const long rss0 = status_kb("VmRSS");
  const Args a(argc, argv);
  if (a.workload != "refine-cube" && a.workload != "mesh-surface") {
    std::fprintf(stderr, "usage: bench_tetgen refine-cube|mesh-surface [--size H] [--target N] [--level L] [--runs N] [--no-warmup]\n");
    return 2;
  }
  try {
    const Record r = refine_cube(a, rss0);
    std::cout << r.json() << std::endl;
  } catch (int code) {  // TetGen reports its failures by throwing the exit code
    std::fprintf(stderr, "bench_tetgen: TetGen failed with code %d\n", code);
    return 1;
  }
  return 0;
}
