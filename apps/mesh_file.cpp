#include "apps/mesh_file.h"

#include "apps/commands.h"
#include "apps/distributed_run.h"

#include "common/element_quality.h"
#include "common/error.h"
#include "common/field_set.h"
#include "core2d/check.h"
#include "core2d/mesh_info.h"
#include "core3d/check.h"
#include "core3d/mesh_info.h"
#include "io/format_support.h"
#include "io/medit.h"
#include "io/pvtu.h"
#include "io/vtu.h"

#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>

namespace evomesh::app {

void print_warnings(const std::vector<std::string>& warnings, bool quiet) {
  if (quiet) return;
  for (const std::string& w : warnings) std::cerr << "evomesh: warning: " << w << "\n";
}

namespace {

// PATH with its extension replaced by `ext` (".sol").
std::string with_extension(const std::string& path, const std::string& ext) {
  const std::size_t slash = path.find_last_of('/'), dot = path.find_last_of('.');
  return (dot == std::string::npos || (slash != std::string::npos && dot < slash) ? path : path.substr(0, dot)) + ext;
}

// The sizes of an MMG .sol as the mesh's rho (a "rho" point field, which from_data makes its rho).
void take_sizes(MeshData& data, const std::string& sol) {
  std::vector<double> sizes = read_medit_sol_file(sol);
  if (sizes.size() != data.n_points())
    throw InputError(sol, 0, std::to_string(sizes.size()) + " sizes for the " + std::to_string(data.n_points()) + " vertices of " + data.source);
  for (auto it = data.point_fields.begin(); it != data.point_fields.end();)
    it = it->name == "rho" ? data.point_fields.erase(it) : it + 1;
  data.point_fields.push_back(PointField{"rho", 1, std::move(sizes)});
}

}  // namespace

namespace {
// The cell data mesh_data_with_quality writes into .vtu (recomputed on every write, never a user's).
bool is_quality_measure(const std::string& name) {
  for (const char* q : {"min_angle_deg", "max_angle_deg", "min_dihedral_deg", "max_dihedral_deg", "shape", "radius_ratio"})
    if (name == q) return true;
  return false;
}
}  // namespace

AnyMesh build_mesh(MeshData data, bool reorient, std::vector<std::string>& warnings) {
  AnyMesh mesh;
  mesh.dim = data.dim;
  // The element fields go into the mesh (carried by every operator), but for the quality measures
  // (recomputed on every write) and those of more than three components, which only convert keeps.
  std::vector<CellField> carried;
  for (CellField& f : data.cell_fields) {
    if (is_quality_measure(f.name)) continue;
    if (f.components >= 1 && f.components <= 3) carried.push_back(std::move(f));
    else mesh.element_fields.push_back(std::move(f));
  }
  data.cell_fields = std::move(carried);
  // A .vtu piece's global ids (io/pvtu.h) number the vertices of that piece only: not a field to carry.
  data.point_fields.erase(std::remove_if(data.point_fields.begin(), data.point_fields.end(), [](const PointField& f) { return f.name == kGlobalNodeIds; }),
                          data.point_fields.end());
  if (data.dim == 2) {
    core2d::BuildOptions options;
    options.reorient = reorient;
    mesh.tri = core2d::TriMesh::from_data(data, warnings, options);
  } else {
    core3d::BuildOptions options;
    options.reorient = reorient;
    mesh.tet = core3d::TetMesh::from_data(data, warnings, options);
  }
  return mesh;
}

MeshData read_mesh_file(const std::string& path, bool quiet, const std::string& size_file, std::vector<std::string>& warnings) {
  MeshData data = read_mesh(path, warnings);
  data.source = path;
  if (!size_file.empty()) {
    take_sizes(data, size_file);
  } else if (format_from_path(path) == MeshFormat::Medit) {
    // MMG's convention: IN.sol beside IN.mesh is its size map.
    const std::string sol = with_extension(path, ".sol");
    if (std::ifstream(sol).good()) {
      take_sizes(data, sol);
      if (!quiet) std::cerr << "evomesh: the sizes of " << sol << " are the mesh's rho\n";
    }
  }
  return data;
}

AnyMesh load_mesh(const std::string& path, bool reorient, bool quiet, const std::string& size_file) {
  std::vector<std::string> warnings;
  MeshData data = read_mesh_file(path, quiet, size_file, warnings);
  AnyMesh mesh;
  try {
    mesh = build_mesh(std::move(data), reorient, warnings);
  } catch (const InputError& e) {
    // The library says the mesh could be reversed; the remedy it means is this command's flag.
    if (e.reason() != InputError::Reason::ConsistentlyReversed) throw;
    throw InputError(e.file(), e.line(), e.problem() + " (--reorient reverses it)", e.reason());
  }
  print_warnings(warnings, quiet);
  return mesh;
}

namespace {
template <class Mesh>
void set_rules(Mesh& mesh, const std::string& list, const std::string& path) {
  if (list.empty()) return;
  for (const auto& [name, rule] : key_value_list(list, "field", "NAME=RULE")) {
    const int f = mesh.find_field(name), g = mesh.find_element_field(name);
    if (f < 0 && g < 0)
      throw InputError(path, 0, "--field: no vertex or element field '" + name + "'" + field_list(mesh) + element_field_list(mesh));
    if (f >= 0) {
      TransferRule r;
      if (!parse_rule(rule, r)) throw UsageError("--field " + name + ": unknown rule '" + rule + "' for a vertex field (interpolate, move-with-vertex, keep-survivor, recompute)");
      mesh.set_field_rule(f, r);
    }
    if (g >= 0) {
      ElementRule r;
      if (!parse_rule(rule, r)) throw UsageError("--field " + name + ": unknown rule '" + rule + "' for an element field (conserve, conserve-linear, inject, recompute)");
      mesh.set_element_field_rule(g, r);
    }
  }
}
}  // namespace

void set_field_rules(AnyMesh& mesh, const std::string& list, const std::string& path) {
  if (mesh.dim == 2) set_rules(mesh.tri, list, path);
  else set_rules(mesh.tet, list, path);
}

void drop_element_fields(AnyMesh& mesh, const std::string& path, bool quiet) {
  if (mesh.element_fields.empty()) return;
  std::string names;
  for (const CellField& f : mesh.element_fields) names += (names.empty() ? "" : ", ") + f.name;
  if (!quiet)
    std::cerr << "evomesh: warning: " << path << ": element fields (" << names
              << ") have more than three components and are not carried through the operators: the output does not have them (convert keeps them)\n";
  mesh.element_fields.clear();
}

void add_quality_measures(MeshData& data) {
  const auto& p = data.points;
  const auto at = [&](std::size_t e, std::size_t k) -> const std::array<double, 3>& {
    return p[static_cast<std::size_t>(data.elements[static_cast<std::size_t>(data.dim + 1) * e + k])];
  };
  const bool planar = data.dim == 2;
  CellField min_a{planar ? "min_angle_deg" : "min_dihedral_deg", 1, {}}, max_a{planar ? "max_angle_deg" : "max_dihedral_deg", 1, {}};
  CellField shape{"shape", 1, {}}, ratio{"radius_ratio", 1, {}};
  for (CellField* f : {&min_a, &max_a, &shape, &ratio}) f->values.reserve(data.n_elements());
  for (std::size_t e = 0; e < data.n_elements(); ++e) {
    if (planar) {
      const TriangleQuality q = triangle_quality(at(e, 0), at(e, 1), at(e, 2));
      min_a.values.push_back(q.min_angle_deg);
      max_a.values.push_back(q.max_angle_deg);
      shape.values.push_back(q.shape);
      ratio.values.push_back(q.radius_ratio);
    } else {
      const TetrahedronQuality q = tetrahedron_quality(at(e, 0), at(e, 1), at(e, 2), at(e, 3));
      min_a.values.push_back(q.min_dihedral_deg);
      max_a.values.push_back(q.max_dihedral_deg);
      shape.values.push_back(q.shape);
      ratio.values.push_back(q.radius_ratio);
    }
  }
  for (CellField* f : {&min_a, &max_a, &shape, &ratio}) data.cell_fields.push_back(std::move(*f));
}

MeshData mesh_data_with_quality(const AnyMesh& mesh) {
  MeshData data = mesh.dim == 2 ? mesh.tri.to_data() : mesh.tet.to_data();
  add_quality_measures(data);
  return data;
}

WriteOptions write_options(const Args& args) {
  if (args.has("binary") && args.has("ascii")) throw UsageError("--binary and --ascii exclude each other");
  WriteOptions options;
  options.msh22 = args.has("msh22");
  options.encoding = args.has("binary") ? Encoding::Binary : args.has("ascii") ? Encoding::Ascii : Encoding::Auto;
  return options;
}

namespace {
void write_pvtu_pieces(const std::string& index, const std::string& folder, const std::string& path, const AnyMesh& mesh, const WriteOptions& options) {
  if (!distributed_parts_held()) {
    MeshData data = mesh_data_with_quality(mesh);
    for (const CellField& f : mesh.element_fields)  // kept only by a command that keeps the elements (convert)
      if (f.values.size() == data.n_elements() * static_cast<std::size_t>(f.components)) data.cell_fields.push_back(f);
    write_pvtu_staged(index, folder, path, data, vtu_write_options(options, data.n_elements() + data.n_facets()));
    return;
  }
  MeshData layout;
  const std::size_t cells = mesh.dim == 2 ? mesh.tri.n_elements() : mesh.tet.n_elements();
  const int pieces = write_distributed_pieces(folder, path, vtu_write_options(options, cells), layout);
  std::vector<std::string> sources;
  for (int k = 0; k < pieces; ++k) sources.push_back(pvtu_piece_source(path, k));
  io_detail::write_file_atomically(index, pvtu_text(layout, sources));
}

// A .pvtu: the index staged at PATH, its pieces in the staged folder NAME/ beside it: one piece per
// rank after a distributed run (each rank writes its own part), one piece otherwise.
void save_pvtu(OutputFiles& outputs, const std::string& path, const AnyMesh& mesh, const WriteOptions& options) {
  const std::string index = outputs.stage(path);
  const std::string folder = outputs.stage_folder(pvtu_piece_folder(path));
  const auto named = [&](std::string message) {  // the user's names for the temporaries
    for (const auto& [from, to] : {std::pair<std::string, std::string>{index, path}, {folder, pvtu_piece_folder(path)}})
      for (std::size_t at; (at = message.find(from)) != std::string::npos;) message.replace(at, from.size(), to);
    return message;
  };
  try {
    write_pvtu_pieces(index, folder, path, mesh, options);
  } catch (const InputError& e) {
    throw InputError(named(e.file()), e.line(), named(e.problem()));
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, named(e.what()));
  }
}

}  // namespace

void save_mesh(OutputFiles& outputs, const std::string& path, const AnyMesh& mesh, const WriteOptions& options) {
  if (format_from_path(path) == MeshFormat::Pvtu) {
    save_pvtu(outputs, path, mesh, options);
    return;
  }
  const bool vtu = format_from_path(path) == MeshFormat::Vtu;
  MeshData data = vtu ? mesh_data_with_quality(mesh) : (mesh.dim == 2 ? mesh.tri.to_data() : mesh.tet.to_data());
  for (const CellField& f : mesh.element_fields)  // kept only by a command that keeps the elements
    if (f.values.size() == data.n_elements() * static_cast<std::size_t>(f.components)) data.cell_fields.push_back(f);
  // The writers name the file they write, a temporary: the messages name the user's path.
  std::string temporary;
  const auto named = [&](std::string message) {
    for (std::size_t at; !temporary.empty() && (at = message.find(temporary)) != std::string::npos;) message.replace(at, temporary.size(), path);
    const std::string prefix = path + ": ";
    return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
  };
  try {
    temporary = outputs.stage(path);
    write_mesh(temporary, data, options);
    if (format_from_path(path) == MeshFormat::Medit)  // rho goes to OUT.sol beside it (MMG's convention)
      for (const PointField& f : data.point_fields)
        if (f.name == "rho" && f.components == 1) {
          temporary = outputs.stage(with_extension(path, ".sol"));
          write_medit_sol(temporary, data.dim, f.values);
        }
  } catch (const InputError& e) {
    throw InputError(path, 0, named(e.problem()));
  } catch (const std::invalid_argument& e) {  // check_writable: what the formats cannot hold (a name with a quote)
    throw InputError(path, 0, named(e.what()));
  }
}

void save_mesh(const std::string& path, const AnyMesh& mesh, const Args& args) { save_mesh(path, mesh, write_options(args)); }

void save_mesh(const std::string& path, const AnyMesh& mesh, const WriteOptions& options) {
  OutputFiles outputs;
  outputs.output(path, "the output");
  save_mesh(outputs, path, mesh, options);
  outputs.commit();
}

void declare_files(OutputFiles& outputs, const Args& args, std::size_t positional_inputs, int out_position, bool out_folder) {
  for (std::size_t i = 0; i < positional_inputs && i < args.positional().size(); ++i) {
    const std::string& in = args.positional()[i];
    outputs.input(in, positional_inputs == 1 ? "the input" : "input " + std::to_string(i + 1));
    if (!args.has("size-file") && format_from_path(in) == MeshFormat::Medit && std::ifstream(with_extension(in, ".sol")).good())
      outputs.input(with_extension(in, ".sol"), "the input's sizes");
  }
  outputs.input(args.get("size-file"), "--size-file");
  if (out_position >= 0 && args.positional().size() > static_cast<std::size_t>(out_position)) {
    const std::string& out = args.positional()[static_cast<std::size_t>(out_position)];
    format_from_path(out);  // refuse an unknown output type before any work
    outputs.output(out, "the output");
    if (format_from_path(out) == MeshFormat::Medit) outputs.output(with_extension(out, ".sol"), "the output's sizes");
    if (format_from_path(out) == MeshFormat::Pvtu) outputs.folder(pvtu_piece_folder(out), "the folder of the output's pieces");
  }
  outputs.output(args.get("report"), "--report");
  if (args.has("out")) {
    if (out_folder) outputs.folder(args.get("out"), "--out");
    else outputs.output(args.get("out"), "--out");
  }
}

void require_valid_input(const AnyMesh& mesh, const std::string& path) {
  // The checker on input (core2d/check.h, core3d/check.h: overlaps, boundaries that cross or touch,
  // slits, elements too flat for the operators' floating-point measures): an operator is never
  // handed a mesh it could fail on. `info` reports these problems instead (its "valid": false).
  const CheckReport report = mesh.dim == 2 ? core2d::check_mesh(mesh.tri, core2d::CheckOptions::input())
                                           : core3d::check_mesh(mesh.tet, core3d::CheckOptions::input());
  if (report.ok()) return;
  std::string problem = "not a valid mesh: " + report.problems.front();
  if (report.problems.size() > 1) problem += " (and " + std::to_string(report.problems.size() - 1) + " more problems; evomesh info lists them)";
  throw InputError(path, 0, problem);
}

MeshInfo info_of(const AnyMesh& mesh) { return mesh.dim == 2 ? core2d::mesh_info(mesh.tri) : core3d::mesh_info(mesh.tet); }

std::function<int(const Args&)> file_command(std::function<void(const Args&, AnyMesh&, OutputFiles&)> apply, bool summary) {
  return [apply, summary](const Args& args) {
    OutputFiles outputs;
    declare_files(outputs, args, 1, 1, args.has("out"));
    AnyMesh mesh = load_mesh(args.positional()[0], args.has("reorient"), args.quiet(), args.get("size-file"));
    require_valid_input(mesh, args.positional()[0]);
    apply(args, mesh, outputs);
    save_mesh(outputs, args.positional()[1], mesh, write_options(args));
    if (summary && !args.quiet()) {
      const MeshInfo info = info_of(mesh);
      std::cout << args.positional()[1] << ": " << info.elements << (mesh.dim == 3 ? " tetrahedra, " : " triangles, ") << info.vertices
                << (mesh.dim == 3 ? " vertices, dihedral angles " : " vertices, angles ") << info.smallest_angle_deg() << " to "
                << info.largest_angle_deg() << " degrees\n";
    }
    outputs.commit();
    return 0;
  };
}

}  // namespace evomesh::app
