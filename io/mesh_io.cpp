// Format dispatch: see mesh_io.h.
#include "io/mesh_io.h"

#include <cctype>
#include <string_view>

#include "common/error.h"
#include "io/format_support.h"
#include "io/gmsh.h"
#include "io/medit.h"
#include "io/pvtu.h"
#include "io/vtu.h"
#include "io/text_reader.h"

namespace evomesh {

namespace {

std::string lower_extension(const std::string& path) {
  const std::size_t slash = path.find_last_of("/\\");
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return std::string();
  std::string ext = path.substr(dot);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// What the first bytes of a file look like: "msh", "vtu", "medit" or "" (unknown).
const char* sniff(std::string_view text) {
  std::size_t i = 0;
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;
  while (i < text.size()) {
    const char c = text[i];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      ++i;
    } else if (c == '#') {  // Medit comment
      while (i < text.size() && text[i] != '\n') ++i;
    } else {
      break;
    }
  }
  const std::string_view rest = text.substr(i);
  if (rest.compare(0, 11, "$MeshFormat") == 0) return "msh";
  if (rest.compare(0, 1, "<") == 0) {
    const std::string_view head = rest.substr(0, 4096);
    if (head.find("<VTKFile") != std::string_view::npos) return "vtu";
    return "xml";
  }
  std::string word;
  for (std::size_t k = 0; k < rest.size() && k < 20 && std::isalpha(static_cast<unsigned char>(rest[k])); ++k)
    word += static_cast<char>(std::tolower(static_cast<unsigned char>(rest[k])));
  if (word == "meshversionformatted") return "medit";
  return "";
}

const char* describe(const std::string& kind) {
  if (kind == "msh") return "a Gmsh .msh file";
  if (kind == "vtu") return "a VTK XML file";
  if (kind == "xml") return "an XML file";
  return "a Medit .mesh file";
}

}  // namespace

MeshFormat format_from_path(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".msh") return MeshFormat::Msh41;
  if (ext == ".vtu") return MeshFormat::Vtu;
  if (ext == ".pvtu") return MeshFormat::Pvtu;
  if (ext == ".mesh") return MeshFormat::Medit;
  throw InputError(path, 0,
                   "unknown mesh file type '" + ext + "' (evomesh reads and writes .msh, .vtu, .pvtu and .mesh)");
}

MeshData read_mesh(const std::string& path, std::vector<std::string>& warnings, const ReadOptions& options) {
  const MeshFormat format = format_from_path(path);
  if (options.boundary_only && (format == MeshFormat::Vtu || format == MeshFormat::Pvtu))
    throw InputError(path, 0, "a boundary is read from .msh or .mesh files, not .vtu or .pvtu");
  const FileText file = read_file_text(path);
  const std::string_view text = file.view();
  const std::string kind = sniff(text);
  const std::string expected = format == MeshFormat::Vtu || format == MeshFormat::Pvtu ? "vtu" : format == MeshFormat::Medit ? "medit" : "msh";
  // Empty files and unrecognised content go to the reader, whose first check says what it expected.
  if (!kind.empty() && kind != expected && !(expected == "vtu" && kind == "xml"))
    throw InputError(path, 1, std::string("the file content is ") + describe(kind) + ", not what its extension says");
  const io_detail::Assembly assembly = options.boundary_only ? io_detail::Assembly::Boundary : io_detail::Assembly::Mesh;
  switch (format) {
    case MeshFormat::Vtu: return read_vtu(text, path, warnings);
    case MeshFormat::Pvtu: return read_pvtu(text, path, warnings);
    case MeshFormat::Medit: return io_detail::read_medit_as(text, path, warnings, assembly);
    default: return io_detail::read_gmsh_as(text, path, warnings, assembly);
  }
}

VtuWriteOptions vtu_write_options(const WriteOptions& options, std::size_t cells) {
  VtuWriteOptions vtu;
  if (options.encoding == Encoding::Binary || (options.encoding == Encoding::Auto && cells >= kBinaryVtuCells)) {
    vtu.encoding = VtuEncoding::Appended;
    vtu.compress = true;
  }
  return vtu;
}

void write_mesh(const std::string& path, const MeshData& mesh, const WriteOptions& options) {
  switch (format_from_path(path)) {
    case MeshFormat::Vtu: write_vtu(path, mesh, vtu_write_options(options, mesh.n_elements() + mesh.n_facets())); break;
    case MeshFormat::Pvtu: write_pvtu(path, mesh, vtu_write_options(options, mesh.n_elements() + mesh.n_facets())); break;
    case MeshFormat::Medit:
      if (options.encoding == Encoding::Binary)
        throw RequestError(path + ": a Medit .mesh is written in ASCII only (the binary .meshb is not supported)");
      write_medit(path, mesh);
      break;
    default: {
      GmshWriteOptions gmsh;
      gmsh.version = options.msh22 ? GmshVersion::V22 : GmshVersion::V41;
      gmsh.binary = options.encoding == Encoding::Binary;
      write_gmsh(path, mesh, gmsh);
      break;
    }
  }
}

}  // namespace evomesh
