#include "core3d/box_mesh.h"

#include "common/error.h"
#include "common/predicates.h"

#include <algorithm>

namespace evomesh::core3d {

MeshData make_box_data(const BoxOptions& o) {
  EVOMESH_ASSERT(o.nx >= 1 && o.ny >= 1 && o.nz >= 1 && o.x1 > o.x0 && o.y1 > o.y0 && o.z1 > o.z0);
  MeshData data;
  data.dim = 3;
  data.source = "box";
  const int nx = o.nx, ny = o.ny, nz = o.nz;
  auto index = [&](int i, int j, int k) { return static_cast<std::int32_t>((k * (ny + 1) + j) * (nx + 1) + i); };
  auto coord = [](double a, double b, int i, int n) { return i == n ? b : a + (b - a) * i / n; };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) data.points.push_back({coord(o.x0, o.x1, i, nx), coord(o.y0, o.y1, j, ny), coord(o.z0, o.z1, k, nz)});
  // Kuhn: the six monotone lattice paths from corner (0,0,0) to (1,1,1) of a cell.
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& p : perms) {
          int c[3] = {i, j, k};
          std::int32_t v[4];
          v[0] = index(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[p[s]];
            v[s + 1] = index(c[0], c[1], c[2]);
          }
          if (orient3d(data.points[static_cast<std::size_t>(v[0])].data(), data.points[static_cast<std::size_t>(v[1])].data(),
                       data.points[static_cast<std::size_t>(v[2])].data(), data.points[static_cast<std::size_t>(v[3])].data()) == Orientation::Negative)
            std::swap(v[2], v[3]);
          data.elements.insert(data.elements.end(), v, v + 4);
          data.element_tags.push_back(0);
        }
  // Boundary triangles: the faces on the six sides, tagged by side.
  for (std::size_t e = 0; e < data.n_elements(); ++e) {
    const std::int32_t* v = &data.elements[4 * e];
    for (const auto& f : kFaceVertices) {
      const std::array<double, 3>* p[3] = {&data.points[static_cast<std::size_t>(v[f[0]])], &data.points[static_cast<std::size_t>(v[f[1]])],
                                           &data.points[static_cast<std::size_t>(v[f[2]])]};
      int tag = -1;
      const double lo[3] = {o.x0, o.y0, o.z0}, hi[3] = {o.x1, o.y1, o.z1};
      for (int axis = 0; axis < 3 && tag < 0; ++axis) {
        for (const double side : {lo[axis], hi[axis]}) {
          if ((*p[0])[static_cast<std::size_t>(axis)] == side && (*p[1])[static_cast<std::size_t>(axis)] == side && (*p[2])[static_cast<std::size_t>(axis)] == side) {
            tag = axis == 0 ? (side == o.x0 ? 1 : 2) : 3;
            break;
          }
        }
      }
      if (tag < 0) continue;
      data.facets.insert(data.facets.end(), {v[f[0]], v[f[1]], v[f[2]]});
      data.facet_tags.push_back(tag);
    }
  }
  data.tag_names = {{1, "x0"}, {2, "x1"}, {3, "walls"}};
  return data;
}

TetMesh make_box_mesh(const BoxOptions& options) {
  std::vector<std::string> warnings;
  return TetMesh::from_data(make_box_data(options), warnings);
}

}  // namespace evomesh::core3d
