// bench_cgal: the CGAL peers of the 2D workloads, one per process, one JSON object on stdout.
// Linked to CGAL only (never to evomesh): the library does not depend on its peers.
//
//   bench_cgal refine-square   --size H [--target N]   W1: Delaunay_mesher_2 on the unit square
//   bench_cgal refine-duct     --size H [--target N]   W2: the same on disk-in-duct (disk as a hole)
//   bench_cgal delaunay-points --points N              W3: Delaunay_triangulation_2, range insert
//   bench_cgal mesh-boundary   --size H [--target N]   W7: the mesher on a user's boundary of 1e4
//                                                      segments (bench/hilbert_sort.h: gear_boundary)
//
// Meshing criteria: Delaunay_mesh_size_criteria_2(0.125, S): B = 0.125 is CGAL's default shape bound
// (sin^2 of the smallest angle, about 20.6 degrees); S bounds the edge length. S starts at 1.25 H;
// with --target N (evomesh's triangle count) the first run (which is also the warm-up) calibrates
// S <- S sqrt(n / N) so that the timed runs produce about the same number of triangles; the count is
// reported. The disk of disk-in-duct is a polygon with edges of about H (evomesh meshes the exact
// circle). Angles are computed here for the faces in the domain.
#include "bench/bench_common.h"
#include "bench/boundaries.h"
#include "bench/hilbert_sort.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <iostream>
#include <list>

using namespace evomesh::bench;

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
using Mesher = CGAL::Delaunay_mesher_2<CDT, Criteria>;
using Point = K::Point_2;
using DT = CGAL::Delaunay_triangulation_2<K>;

namespace {

struct Angles {
  double min = 180, max = 0;
  void add(const Point& a, const Point& b, const Point& c) {
    const Point p[3] = {a, b, c};
    for (int i = 0; i < 3; ++i) {
      const Point& o = p[i]; const Point& u = p[(i + 1) % 3]; const Point& v = p[(i + 2) % 3];
      const double ux = u.x() - o.x(), uy = u.y() - o.y(), vx = v.x() - o.x(), vy = v.y() - o.y();
      const double ang = std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy) * 180.0 / M_PI;
      min = std::min(min, ang); max = std::max(max, ang);
    }
  }
};

void insert_polygon(CDT& cdt, const std::vector<Point>& poly) {
  std::vector<CDT::Vertex_handle> v;
  for (const Point& p : poly) v.push_back(cdt.insert(p));
  for (std::size_t i = 0; i < v.size(); ++i) cdt.insert_constraint(v[i], v[(i + 1) % v.size()]);
}

Record refine(const std::string& workload, const Args& a, long rss0) {
  const double h = a.num("size", 0.05);
  const double target = a.num("target", 0);
  const int runs = static_cast<int>(a.num("runs", 3));
  const bool duct = workload == "refine-duct", gear = workload == "mesh-boundary";
  double s = 1.25 * h;
  double elements = 0;
  Angles angles;
  auto run = [&](bool measure) {
    CDT cdt;
    std::list<Point> seeds;
    const Timed t0 = Timed::now();
    if (gear) {
      for (const auto& loop : gear_boundary(static_cast<int>(a.num("outer", 8000)), static_cast<int>(a.num("hole", 2000)))) {
        std::vector<Point> poly;
        for (const auto& p : loop) poly.emplace_back(p.first, p.second);
        insert_polygon(cdt, poly);
      }
      seeds.push_back(Point(0, 0));  // the hole
    } else if (!duct) {
      insert_polygon(cdt, {Point(0, 0), Point(1, 0), Point(1, 1), Point(0, 1)});
    } else {
      insert_polygon(cdt, {Point(0, 0), Point(8, 0), Point(8, 2), Point(0, 2)});
      const double r = 0.25;
      const int n = std::max(8, static_cast<int>(std::ceil(2 * M_PI * r / h)));
      std::vector<Point> disk;
      for (int i = 0; i < n; ++i) disk.emplace_back(1 + r * std::cos(2 * M_PI * i / n), 1 + r * std::sin(2 * M_PI * i / n));
      insert_polygon(cdt, disk);
      seeds.push_back(Point(1, 1));  // the hole
    }
    CGAL::refine_Delaunay_mesh_2(cdt, seeds.begin(), seeds.end(), Criteria(0.125, s), false);
    const Timed t = Timed::now() - t0;
    if (measure) {
      std::size_t n = 0;
      angles = Angles();
      for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
        if (f->is_in_domain()) { ++n; angles.add(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()); }
      elements = static_cast<double>(n);
    }
    return t;
  };
  std::vector<Timed> seconds;
  double s0 = s, n0 = 0;
  if (target > 0) {  // calibration run = the warm-up
    run(true);
    n0 = elements;
    if (n0 > 0) s = s0 * std::sqrt(n0 / target);
  } else if (!a.has("no-warmup")) {
    run(false);
  }
  for (int i = 0; i < runs; ++i) seconds.push_back(run(i == runs - 1));
  Record r;
  r.str("workload", workload).str("tool", "cgal").num("size", h);
  r.timing(elements, seconds, rss0).num("min_angle_deg", angles.min).num("max_angle_deg", angles.max);
  r.str("method", "CGAL::refine_Delaunay_mesh_2, Delaunay_mesh_size_criteria_2(0.125, S), Epick");
  r.num("criteria_S", s).num("criteria_S_over_H", s / h).num("calibration_S", s0).num("calibration_elements", n0).num("target_elements", target);
  return r;
}

Record delaunay_points(const Args& a, long rss0) {
  const auto n = static_cast<std::size_t>(a.num("points", 1e6));
  const int runs = static_cast<int>(a.num("runs", 3));
  const auto xy = uniform_points(n, 1);  // the same points as bench_evomesh
  std::vector<Point> pts;
  pts.reserve(n);
  for (const auto& p : xy) pts.emplace_back(p.first, p.second);
  double elements = 0;
  Angles angles;
  int left = runs + (a.has("no-warmup") ? 0 : 1);
  const auto seconds = repeat(runs, !a.has("no-warmup"), [&]() {
    DT dt;
    const Timed t0 = Timed::now();
    dt.insert(pts.begin(), pts.end());  // spatial_sort (Hilbert, BRIO) inside
    const Timed t = Timed::now() - t0;
    if (--left == 0) {
      elements = static_cast<double>(dt.number_of_faces());
      for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) angles.add(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
    }
    return t;
  });
  Record r;
  r.str("workload", "delaunay-points").str("tool", "cgal").num("points", static_cast<double>(n)).num("size", static_cast<double>(n));
  r.timing(elements, seconds, rss0).num("min_angle_deg", angles.min).num("max_angle_deg", angles.max);
  r.str("method", "CGAL::Delaunay_triangulation_2<Epick>::insert(range) (spatial sort inside)");
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const long rss0 = status_kb("VmRSS");
  const Args a(argc, argv);
  Record r;
  if (a.workload == "refine-square" || a.workload == "refine-duct" || a.workload == "mesh-boundary") r = refine(a.workload, a, rss0);
  else if (a.workload == "delaunay-points") r = delaunay_points(a, rss0);
  else {
    std::fprintf(stderr, "usage: bench_cgal refine-square|refine-duct|delaunay-points|mesh-boundary [--size H] [--target N] [--points N] [--runs N] [--no-warmup]\n");
    return 2;
  }
  std::cout << r.json() << std::endl;
  return 0;
}
