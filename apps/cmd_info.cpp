#include "apps/commands.h"
#include "apps/mesh_file.h"

#include <iostream>

namespace evomesh::app {

const char* version() { return "0.1.0"; }

// `info --json` prints MeshInfo::to_json() as it is: its keys are the stable ones io/mesh_info.h lists,
// which scripts and notebooks read; every --report embeds the same object ("initial", "final", "cycles").
Command info_command() {
  CommandSpec spec;
  spec.name = "info";
  spec.usage = "evomesh info MESH [--json] [--reorient]";
  spec.summary =
      "Reads a 2D or 3D mesh (.msh 2.2/4.1, .vtu, .mesh) and reports its dimension, counts (per boundary tag),\n"
      "quality (2D: triangle angles; 3D: dihedral angles; histograms) and validity. A file that parses but is\n"
      "not a valid mesh gives the report with valid = false and exit status 1.";
  spec.options = {{"json", false, "print one JSON object (keys: dim, vertices, elements, boundary_facets, tags, valid, problems, min/max angles)"},
                  {"reorient", false, "reverse a consistently inverted mesh instead of refusing it"}};
  spec.min_positional = spec.max_positional = 1;
  return {spec, [](const Args& args) {
            const AnyMesh mesh = load_mesh(args.positional()[0], args.has("reorient"), args.quiet());
            const MeshInfo info = info_of(mesh);
            if (args.json()) std::cout << info.to_json().dump() << "\n";
            else if (!args.quiet()) std::cout << args.positional()[0] << "\n" << info.to_text();
            return info.valid ? 0 : 1;
          }};
}

Command convert_command() {
  CommandSpec spec;
  spec.name = "convert";
  spec.usage = "evomesh convert IN OUT [--msh22] [--binary | --ascii] [--reorient]";
  spec.summary =
      "Converts between .msh (Gmsh 4.1, or 2.2 with --msh22; ASCII or binary), .vtu (VTK XML: ASCII, base64 or\n"
      "appended, zlib-compressed; with quality measures as cell data) and .mesh (Medit, rho in the .sol beside\n"
      "it), by extension and content. Tags, tag names, rho and user fields travel. Output is ASCII unless\n"
      "--binary, or a .vtu of 100000 cells or more. An invalid mesh is refused (exit 1) unless --reorient\n"
      "makes it valid.";
  spec.options = {{"msh22", false, "write .msh files as Gmsh 2.2 instead of 4.1"}, {"binary", false, "write binary files: .msh binary, .vtu appended raw zlib-compressed data (the default above 100000 cells)"}, {"ascii", false, "write ASCII files whatever the size"},
                  {"reorient", false, "reverse a consistently inverted mesh instead of refusing it"}};
  spec.min_positional = spec.max_positional = 2;
  return {spec, [](const Args& args) {
            const AnyMesh mesh = load_mesh(args.positional()[0], args.has("reorient"), args.quiet());
            format_from_path(args.positional()[1]);  // refuse an unknown output type before any work
            const MeshInfo info = info_of(mesh);
            if (!info.valid) {
              std::cerr << args.positional()[0] << ": not a valid mesh:\n";
              for (const std::string& p : info.problems) std::cerr << "  " << p << "\n";
              return 1;
            }
            save_mesh(args.positional()[1], mesh, args);
            if (args.verbose()) std::cerr << "wrote " << args.positional()[1] << "\n";
            return 0;
          }};
}

}  // namespace evomesh::app
