#include "distributed/interface_split.h"

#include "common/error.h"
#include "core3d/edge_collapse.h"
#include "core3d/edge_split.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <unordered_map>

namespace evomesh::distributed {

namespace {

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// An interface edge longer than this times rho is split (interface_split.h).
constexpr double kTooLong = 2.0;

struct Candidate {
  double length;
  Point3 midpoint;
  int a, b;
};

}  // namespace

std::vector<int> split_interface_edges(core3d::TetMesh& mesh, std::vector<std::array<int, 3>> faces) {
  std::vector<int> made;
  std::vector<int> star;
  core3d::CollapseScratch scratch;  // (the star walks reuse it: no allocation per split)
  std::unordered_map<std::uint64_t, std::vector<int>> edge_faces;  // edge -> the faces holding it
  std::vector<Candidate> candidates;
  for (;;) {
    edge_faces.clear();
    for (int f = 0; f < static_cast<int>(faces.size()); ++f)
      for (int i = 0; i < 3; ++i) edge_faces[edge_key(faces[f][i], faces[f][(i + 1) % 3])].push_back(f);
    candidates.clear();
    for (const auto& [key, list] : edge_faces) {
      const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
      const Point3 &pa = mesh.point(a), &pb = mesh.point(b);
      const double length = std::sqrt((pb[0] - pa[0]) * (pb[0] - pa[0]) + (pb[1] - pa[1]) * (pb[1] - pa[1]) + (pb[2] - pa[2]) * (pb[2] - pa[2]));
      const double rho = 0.5 * (mesh.rho(a) + mesh.rho(b));
      if (rho > 0.0 && length > kTooLong * rho)  // (a mesh without rho: nothing to split to)
        candidates.push_back({length, {0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1]), 0.5 * (pa[2] + pb[2])}, a, b});
    }
    if (candidates.empty()) return made;
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
      return std::tie(y.length, x.midpoint) < std::tie(x.length, y.midpoint);  // longest first, then by midpoint
    });
    for (const Candidate& c : candidates) {
      // A tetrahedron holding the edge, from the star of a.
      int t = -1, k = -1;
      core3d::vertex_star(mesh, c.a, star, nullptr, &scratch);
      for (int s : star)
        if ((k = core3d::local_edge(mesh, s, c.a, c.b)) >= 0) {
          t = s;
          break;
        }
      if (t < 0) throw InternalError("an interface edge of a part is in none of its tetrahedra");
      EVOMESH_ASSERT(core3d::can_split_edge(mesh, t, k) == Refusal::None);  // (the chord midpoint)
      const int m = core3d::split_edge(mesh, t, k);
      mesh.set_rho(m, 0.5 * (mesh.rho(c.a) + mesh.rho(c.b)));  // (the same from either end)
      made.push_back(m);
      // The faces on the edge, each in two; the second half's edge (b, w) now lies in the new face.
      const std::vector<int> on_edge = edge_faces[edge_key(c.a, c.b)];
      for (int f : on_edge) {
        const std::array<int, 3> face = faces[static_cast<std::size_t>(f)];
        const int w = face[0] != c.a && face[0] != c.b ? face[0] : face[1] != c.a && face[1] != c.b ? face[1] : face[2];
        const int g = static_cast<int>(faces.size());
        faces[static_cast<std::size_t>(f)] = {c.a, m, w};
        faces.push_back({m, c.b, w});
        std::vector<int>& bw = edge_faces[edge_key(c.b, w)];
        std::replace(bw.begin(), bw.end(), f, g);
      }
    }
  }
}

}  // namespace evomesh::distributed
