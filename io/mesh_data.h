// The neutral element list: what every file reader produces and every writer consumes.
//
// Readers (io/gmsh.h, io/vtu.h, io/medit.h) know nothing of TriMesh or TetMesh: they parse a file into a
// MeshData, and each core builds its own mesh from it (core2d::TriMesh::from_data,
// core3d::TetMesh::from_data), so core2d never depends on core3d.
//
// Conventions:
//  - `dim` is 2 for a triangle mesh (elements are triangles, facets are boundary edges) and 3 for a
//    tetrahedral mesh (elements are tetrahedra, facets are boundary triangles).
//  - Points are stored with three coordinates; a 2D mesh has z == 0 (readers refuse a triangle mesh
//    whose nodes leave the plane z = 0 rather than drop z).
//  - Connectivity is 0-based indices into `points`, flat: element e is
//    elements[(dim+1)*e .. (dim+1)*e+dim], facet f is facets[dim*f .. dim*f+dim-1].
//  - Tags are the file's physical tags; 0 means untagged.
//  - `*_lines` hold the source line of each item (0 when unknown), so that a later check can say
//    "FILE:LINE: triangle 17 is clockwise".
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace evomesh {

/// A named per-point field: `components` values per point (1 = scalar, 2 or 3 = vector).
struct PointField {
  std::string name;
  int components = 1;
  std::vector<double> values;  // size n_points * components, point-major
  int rule = -1;  // a mesh's transfer rule for it (common/field_set.h, TransferRule as int), so that
                  // a mesh taken apart and built again (distributed parts) keeps it; -1: the
                  // default, interpolate (readers set none; writers ignore it)
};

/// A named per-element field (quality measures written as VTK cell data).
struct CellField {
  std::string name;
  int components = 1;
  std::vector<double> values;  // size n_elements * components
  int rule = -1;  // as PointField::rule (ElementRule as int); -1: the default, conserve
};

struct MeshData {
  int dim = 0;  // 2 or 3; 0 until a reader decides
  std::vector<std::array<double, 3>> points;
  std::vector<std::int32_t> elements;  // (dim+1) per element
  std::vector<int> element_tags;       // one per element (0 = none)
  std::vector<std::int32_t> facets;    // dim per boundary facet
  std::vector<int> facet_tags;         // one per facet (0 = untagged)
  std::vector<int> point_tags;         // one per point, or empty (Medit vertex references)
  std::map<int, std::string> tag_names;  // $PhysicalNames: tag -> name
  std::vector<PointField> point_fields;
  std::vector<CellField> cell_fields;

  std::string source;                     // file name, for messages
  std::vector<std::int64_t> point_lines;  // source line per point (may be empty)
  std::vector<std::int64_t> element_lines;
  std::vector<std::int64_t> facet_lines;
  std::vector<std::int64_t> point_file_ids;  // the file's own node ids (may be empty)

  std::size_t n_points() const { return points.size(); }
  std::size_t n_elements() const { return dim > 0 ? elements.size() / static_cast<std::size_t>(dim + 1) : 0; }
  std::size_t n_facets() const { return dim > 0 ? facets.size() / static_cast<std::size_t>(dim) : 0; }
  int vertices_per_element() const { return dim + 1; }
  int vertices_per_facet() const { return dim; }
};

}  // namespace evomesh
