// Reading and writing meshes of either dimension for the command: a file is parsed into the neutral
// MeshData, and the core of its dimension builds the mesh (and so validates it).
#pragma once

#include "apps/args.h"
#include "apps/output_files.h"
#include "io/mesh_info.h"
#include "io/mesh_io.h"
#include "core2d/tri_mesh.h"
#include "core3d/tet_mesh.h"

#include <string>
#include <vector>

namespace evomesh::app {

struct AnyMesh {
  int dim = 0;
  core2d::TriMesh tri;   // when dim == 2
  core3d::TetMesh tet;   // when dim == 3
  /// The file's element fields of more than three components (a stress tensor): the meshes carry
  /// element fields of 1 to 3 components (the others are in tri / tet), so only a command that keeps
  /// the elements as read (convert) writes these back; the others drop them with a warning
  /// (drop_element_fields).
  std::vector<CellField> element_fields;
};

/// For a command that changes the elements: the file's element fields of more than three components
/// (AnyMesh::element_fields) are dropped, with a warning
/// naming them (unless quiet).
void drop_element_fields(AnyMesh& mesh, const std::string& path, bool quiet);

/// --field NAME=RULE,...: the rule of each named vertex field (interpolate, move-with-vertex,
/// keep-survivor, recompute) or element field (conserve, conserve-linear, inject, recompute). UsageError for an unknown rule, InputError (naming `path` and the
/// fields there are) for an unknown field.
void set_field_rules(AnyMesh& mesh, const std::string& list, const std::string& path);

/// Builds the mesh of either dimension from the neutral data (the core's from_data: InputError for
/// anything invalid), the element fields of 1 to 3 components into it, the quality measures evomesh
/// writes dropped, wider element fields kept aside (AnyMesh::element_fields). Warnings are appended.
AnyMesh build_mesh(MeshData data, bool reorient, std::vector<std::string>& warnings);

/// Reads and builds the mesh; warnings go to stderr unless quiet. Throws InputError; for a consistently
/// reversed mesh its problem ends by naming --reorient.
/// With `size_file` (an MMG .sol), its sizes become the mesh's rho; a .mesh without one takes the
/// .sol of the same name beside it when there is one (MMG's convention), saying so unless quiet.
AnyMesh load_mesh(const std::string& path, bool reorient, bool quiet, const std::string& size_file = "");

/// The neutral data of the mesh with the quality measures as cell data (for .vtu and .pvtu).
MeshData mesh_data_with_quality(const AnyMesh& mesh);
/// The quality measures of the elements of `data` appended as cell data (min and max angle, or
/// dihedral in 3D, shape, radius ratio).
void add_quality_measures(MeshData& data);

/// The neutral data of a mesh file as load_mesh reads it (with `size_file`'s sizes, or IN.sol
/// beside a .mesh), before any core builds it; warnings are appended.
MeshData read_mesh_file(const std::string& path, bool quiet, const std::string& size_file, std::vector<std::string>& warnings);

/// The file options of a command: --msh22, --binary, --ascii (UsageError for both of the last two).
WriteOptions write_options(const Args& args);
/// Writes by extension into the run's `outputs` (apps/output_files.h: staged beside PATH, renamed at
/// its commit), with the file options; a .mesh gets its rho in the .sol of the same name beside it.
void save_mesh(OutputFiles& outputs, const std::string& path, const AnyMesh& mesh, const WriteOptions& options);
/// The same as a transaction of its own (written when it returns): for a single file.
void save_mesh(const std::string& path, const AnyMesh& mesh, const Args& args);
void save_mesh(const std::string& path, const AnyMesh& mesh, const WriteOptions& options);

/// The files of a run of `command`, declared before it runs (OutputFiles: an output that is an input,
/// or two outputs on one path, are refused with exit 2): the inputs (the first `positional_inputs`
/// positional arguments), --size-file and IN.sol beside a .mesh; the outputs OUT (the positional
/// argument at `out_position`, none when -1; an unknown type refused) and its .sol, --report, and
/// --out (a frames folder when `out_folder`, else a file).
void declare_files(OutputFiles& outputs, const Args& args, std::size_t positional_inputs, int out_position, bool out_folder);

/// InputError(path, 0, "not a valid mesh: ...") unless the mesh passes the checker's input rules
/// (check_mesh with CheckOptions::input(), both dimensions): what every command but info asks of its input.
void require_valid_input(const AnyMesh& mesh, const std::string& path);
MeshInfo info_of(const AnyMesh& mesh);

/// Prints warnings to stderr ("evomesh: warning: ...") unless quiet.
void print_warnings(const std::vector<std::string>& warnings, bool quiet);

}  // namespace evomesh::app
