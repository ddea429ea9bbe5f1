// Writes a copy of a mesh file with three element fields, for the viewer's headless screenshots of
// the Field colouring by an element field:
//   viewer_write_element_fields IN OUT.vtu
//   region     the element's tag (two_squares.msh: 1 on the left square, 2 on the right)
//   x          the x of the element's centroid
//   centroid   the centroid (2 components in 2D, 3 in 3D; shown by its magnitude)
// Only the neutral MeshData of io/ is used: the viewer reads the file as any user's.
#include "io/mesh_io.h"

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: viewer_write_element_fields IN OUT.vtu\n");
    return 2;
  }
  try {
    std::vector<std::string> warnings;
    evomesh::MeshData data = evomesh::read_mesh(argv[1], warnings);
    const std::size_t n = data.n_elements(), corners = static_cast<std::size_t>(data.vertices_per_element());
    const int dim = data.dim;
    evomesh::CellField region{"region", 1, {}}, x{"x", 1, {}}, centroid{"centroid", dim, {}};
    for (std::size_t e = 0; e < n; ++e) {
      double c[3] = {0, 0, 0};
      for (std::size_t k = 0; k < corners; ++k)
        for (int d = 0; d < 3; ++d) c[d] += data.points[static_cast<std::size_t>(data.elements[corners * e + k])][static_cast<std::size_t>(d)] / corners;
      region.values.push_back(e < data.element_tags.size() ? data.element_tags[e] : 0);
      x.values.push_back(c[0]);
      for (int d = 0; d < dim; ++d) centroid.values.push_back(c[d]);
    }
    data.cell_fields.push_back(region);
    data.cell_fields.push_back(x);
    data.cell_fields.push_back(centroid);
    evomesh::write_mesh(argv[2], data);
    std::printf("wrote %s: %zu elements, element fields region, x, centroid\n", argv[2], n);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "viewer_write_element_fields: %s\n", e.what());
    return 1;
  }
  return 0;
}
