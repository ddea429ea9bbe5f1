// Support shared by the mesh file readers and writers (gmsh, vtu, medit); not a public API.
//
// Reading: a reader parses its format into a RawMesh (nodes in file order with their file ids,
// points/lines/triangles/tetrahedra already resolved to node indices, per-dimension physical names,
// node fields), then `assemble` applies the rules every format shares:
//  - dim is 3 when there are tetrahedra (triangles are then the boundary facets), else 2 when there are
//    triangles (lines are the facets); no triangle and no tetrahedron is an InputError.
//  - cells of lower dimension than the facets (points; lines in 3D) are ignored with a warning;
//  - facets whose nodes are not all used by elements are ignored with a warning;
//  - in 2D every used node must lie in z = 0 (InputError naming the first node that does not);
//  - nodes no element uses are dropped (renumbered) with a warning;
//  - facets with tag 0 give the warning "N boundary elements have no physical tag (tag 0)";
//  - a sparse node field (Gmsh $NodeData) gets 0 at the used nodes it does not list, with a warning;
//    one that lists fewer than half of the used nodes is ignored with a warning (so that a file of
//    many tiny $NodeData sections cannot make the reader allocate n_nodes values for each).
// Warnings are "FILE:LINE: text", appended to the caller's vector.
//
// Writing: the writers build the whole file in a std::string (numbers with std::to_chars: locale
// independent, doubles with 17 significant digits, the same bytes for the same mesh), then
// `write_file_atomically` writes a temporary of its own beside PATH and renames it over PATH,
// removing the temporary on failure.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "io/mesh_data.h"
#include "io/text_reader.h"

namespace evomesh::io_detail {

/// One list of cells of one dimension (1 = lines, 2 = triangles, 3 = tetrahedra).
struct RawCells {
  std::vector<std::int32_t> nodes;   // (dim+1) node indices per cell
  std::vector<int> tags;
  std::vector<std::int64_t> lines;
  std::vector<std::int64_t> order;   // rank of the cell among all cells of the file (VTU cell data)
};

/// A node field as read: dense (one tuple per raw node) or sparse (tuples for the listed raw nodes).
struct RawPointField {
  PointField field;                 // name, components, values (dense or in the order of `nodes`)
  bool sparse = false;
  std::vector<std::int32_t> nodes;  // sparse: the raw node of each tuple
  std::int64_t line = 0;
};

struct RawName {
  int dim = -1;  // -1: the format has no dimension for names
  int tag = 0;
  std::string name;
  std::int64_t line = 0;
};

struct RawMesh {
  std::string source;
  std::vector<std::array<double, 3>> coords;
  std::vector<std::int64_t> node_ids;
  std::vector<std::int64_t> node_lines;
  std::unordered_map<std::int64_t, std::int32_t> id_to_index;
  RawCells cells[4];  // [1] lines, [2] triangles, [3] tetrahedra ([0] unused)
  std::int64_t n_points = 0, first_point_line = 0;  // point cells (always ignored)
  std::int64_t n_cells = 0;                          // every cell read, in file order
  std::vector<RawName> names;
  std::vector<RawPointField> point_fields;
  std::unordered_map<std::string, std::size_t> point_field_index;  // name -> index in point_fields
  std::vector<CellField> cell_fields;    // values per raw cell, indexed by RawCells::order
  std::int64_t end_line = 0;             // line for "no elements"
  /// Dense node ids (a fast path for formats that number nodes implicitly, VTU's 0..n-1): while true,
  /// node i has id dense_first_id + i and id_to_index stays empty (find_node computes the index). A
  /// node added with another id turns it off (id_to_index is then filled), so every check holds.
  bool dense_ids = false;
  std::int64_t dense_first_id = 0;

  /// Adds a node; InputError (at `line`) for a duplicate id or a coordinate out of range.
  std::int32_t add_node(const TextReader& r, std::int64_t id, const std::array<double, 3>& xyz, std::int64_t line);
  /// Index of the node with file id `id`, or -1.
  std::int32_t find_node(std::int64_t id) const;
  /// Reserves room for `n` more nodes (coords, ids, lines; the id map unless ids are dense).
  void reserve_nodes(std::size_t n);
  /// Adds a cell of dimension `dim` (0..3); `nodes` holds dim+1 node indices.
  void add_cell(int dim, const std::int32_t* nodes, int tag, std::int64_t line);
  /// Adds a node field, replacing (with a warning) an earlier field of the same name.
  void add_point_field(RawPointField f, std::vector<std::string>& warnings);
};

/// The checks and renumbering described above.
MeshData assemble(RawMesh&& raw, std::vector<std::string>& warnings);

/// The boundary-only reading (io/boundary_input.h: a user's boundary for `evomesh mesh`): the cells of
/// the highest dimension ARE the boundary, and the result has facets and no elements.
///  - any tetrahedron: InputError "FILE: already a tetrahedral mesh (N tetrahedra): use `evomesh refine`";
///  - triangles: a 3D surface (dim 3, the triangles are the facets; lines and points ignored with a
///    warning) when some node of a triangle leaves the plane z = 0; when every one lies in it, the file
///    is already a triangle mesh: InputError "FILE: already a triangle mesh (N triangles): use `evomesh
///    refine`" (whether or not it has lines too);
///  - lines only: dim 2 (the lines are the facets; points ignored with a warning); every node must lie
///    in z = 0 (InputError naming the first that does not);
///  - no line and no triangle: InputError "no boundary elements".
/// Every node is kept, in file order (a node no facet uses becomes a mesh vertex: a warning says how
/// many); names are those of the facet dimension; node and cell fields are ignored with a warning.
MeshData assemble_boundary(RawMesh&& raw, std::vector<std::string>& warnings);

/// Which assembly a reader ends with: the mesh (`assemble`) or the boundary (`assemble_boundary`).
enum class Assembly { Mesh, Boundary };

/// The .msh and .mesh readers with the assembly chosen (read_gmsh and read_medit are these with
/// Assembly::Mesh); defined in gmsh.cpp and medit.cpp.
MeshData read_gmsh_as(std::string_view text, const std::string& source, std::vector<std::string>& warnings,
                      Assembly assembly);
MeshData read_medit_as(std::string_view text, const std::string& source, std::vector<std::string>& warnings,
                       Assembly assembly);

/// "FILE:LINE: text" (or "FILE: text" when line is 0), like InputError::what().
std::string warning_text(const std::string& file, std::int64_t line, const std::string& text);

/// The range check on coordinates: finite and (x == 0 or 1e-40 <= |x| <= 1e40).
bool coordinate_in_range(double x);
/// "coordinate 1e+41 outside the supported range [1e-40, 1e40]".
std::string coordinate_range_problem(double x);

/// Index of the first entry of ids[0..n) that repeats an earlier one, or -1.
int repeated_entry(const std::int64_t* ids, int n);

/// Name of a cell dimension: "point", "line", "triangle", "tetrahedron".
const char* cell_word(int dim);

/// `s` with ASCII upper-case letters made lower-case (case-insensitive keywords and extensions).
std::string lower_case(std::string_view s);

// ---- writing ----

/// Checks sizes and indices of a MeshData before writing; std::invalid_argument naming `path`.
void check_writable(const MeshData& mesh, const std::string& path);

void append_double(std::string& out, double v);  // 17 significant digits (%.17g)
void append_int(std::string& out, std::int64_t v);
/// Escapes & < > " ' for an XML attribute value.
std::string xml_escape(std::string_view s);

/// Writes `content` to a temporary of its own in PATH's folder (create_unique_file: a short random
/// name, never shared with another run, never a user's file), checks every write and the close, and
/// renames it over PATH; removes the temporary and throws InputError naming the path on any failure.
void write_file_atomically(const std::string& path, const std::string& content);

/// Creates a new file `folder` + ".evomesh-XXXXXXXX" + `suffix` (folder "" or ending in '/'; eight
/// random letters; O_CREAT | O_EXCL, mode 0666 less the umask, as mkstemp but for the mode) and
/// returns its name with `fd` open for writing; "" with errno set when it cannot.
std::string create_unique_file(const std::string& folder, const std::string& suffix, int& fd);

/// Components written for a field: 2 is padded to 3 (Gmsh views and ParaView want 3-vectors).
int padded_components(int components);

}  // namespace evomesh::io_detail
