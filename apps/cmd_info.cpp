#include "apps/commands.h"
#include "apps/mesh_file.h"
#include "common/element_quality.h"
#include "common/error.h"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace evomesh::app {

namespace {

// The summary of a file that parses but is not a valid mesh (no core builds it): what the file holds
// (counts, tags, regions and their measures, the elements' angles) with valid = false and
// `problem`, so that `info --json` reports it as the README says.
MeshInfo unbuilt_mesh_info(const MeshData& data, const std::string& problem) {
  MeshInfo info;
  info.dim = data.dim;
  info.vertices = data.n_points();
  info.elements = data.n_elements();
  info.boundary_facets = data.n_facets();
  for (std::size_t f = 0; f < data.n_facets(); ++f) ++info.tags[data.facet_tags.empty() ? 0 : data.facet_tags[f]];
  info.tag_names = data.tag_names;
  double lo = 180.0, hi = 0.0, shape = 1.0, ratio = 0.0;
  const auto p = [&](std::size_t e, int k) { return data.points[static_cast<std::size_t>(data.elements[static_cast<std::size_t>(data.dim + 1) * e + static_cast<std::size_t>(k)])]; };
  for (std::size_t e = 0; e < data.n_elements(); ++e) {
    const int region = data.element_tags.empty() ? 0 : data.element_tags[e];
    ++info.regions[region];
    if (data.dim == 2) {
      const TriangleQuality q = triangle_quality(p(e, 0), p(e, 1), p(e, 2));
      info.region_measures[region] += q.area;
      for (double a : q.angle_deg)
        if (std::isfinite(a)) info.histogram.add(a);
      if (std::isfinite(q.min_angle_deg)) lo = std::min(lo, q.min_angle_deg);
      if (std::isfinite(q.max_angle_deg)) hi = std::max(hi, q.max_angle_deg);
      if (std::isfinite(q.shape)) shape = std::min(shape, q.shape);
      if (std::isfinite(q.radius_ratio)) ratio = std::max(ratio, q.radius_ratio);
    } else {
      const TetrahedronQuality q = tetrahedron_quality(p(e, 0), p(e, 1), p(e, 2), p(e, 3));
      info.region_measures[region] += std::fabs(q.signed_volume);
      for (double a : q.dihedral_deg)
        if (std::isfinite(a)) info.histogram.add(a);
      if (std::isfinite(q.min_dihedral_deg)) lo = std::min(lo, q.min_dihedral_deg);
      if (std::isfinite(q.max_dihedral_deg)) hi = std::max(hi, q.max_dihedral_deg);
      if (std::isfinite(q.shape)) shape = std::min(shape, q.shape);
      if (std::isfinite(q.radius_ratio)) ratio = std::max(ratio, q.radius_ratio);
      info.tets_below_10_deg += q.min_dihedral_deg < 10.0 ? 1 : 0;
      info.tets_above_170_deg += q.max_dihedral_deg > 170.0 ? 1 : 0;
    }
  }
  if (info.elements == 0) lo = hi = shape = 0.0;
  (data.dim == 3 ? info.min_dihedral_deg : info.min_angle_deg) = lo;
  (data.dim == 3 ? info.max_dihedral_deg : info.max_angle_deg) = hi;
  info.min_shape = shape;
  info.max_radius_ratio = ratio;
  info.valid = false;
  info.problems = {problem};
  return info;
}

}  // namespace

const char* version() { return "0.1.0"; }

// `info --json` prints MeshInfo::to_json() as it is: its keys are the stable ones io/mesh_info.h lists,
// which scripts and notebooks read; every --report embeds the same object ("initial", "final", "cycles").
Command info_command() {
  CommandSpec spec;
  spec.name = "info";
  spec.usage = "evomesh info MESH [--json] [--reorient]";
  spec.summary =
      "Reads a 2D or 3D mesh (.msh 2.2/4.1, .vtu, .pvtu, .mesh) and reports its dimension, counts (per boundary tag),\n"
      "quality (2D: triangle angles; 3D: dihedral angles; histograms) and validity. A file that parses but is\n"
      "not a valid mesh gives the report with valid = false and exit status 1.";
  spec.options = {{"json", false, "print one JSON object (keys: dim, vertices, elements, boundary_facets, tags, valid, problems, min/max angles)"},
                  {"reorient", false, "reverse a consistently inverted mesh instead of refusing it"}};
  spec.min_positional = spec.max_positional = 1;
  return {spec, [](const Args& args) {
            const std::string& path = args.positional()[0];
            MeshInfo info;
            try {
              info = info_of(load_mesh(path, args.has("reorient"), args.quiet()));
            } catch (const InputError& e) {
              // A file that parses but does not build (an inverted or overlapping mesh): the report
              // of what it holds, valid = false, exit 1; a file that does not parse stays an error.
              std::vector<std::string> warnings;
              MeshData data;
              try {
                data = read_mesh_file(path, true, "", warnings);
              } catch (const Error&) {
                throw e;
              }
              const std::string problem = e.what();  // load_mesh names --reorient for a reversed mesh
              info = unbuilt_mesh_info(data, problem);
              std::cerr << problem << "\n";
            }
            if (args.json()) std::cout << info.to_json().dump() << "\n";
            else if (!args.quiet()) std::cout << path << "\n" << info.to_text();
            return info.valid ? 0 : 1;
          },
          {}};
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
            OutputFiles outputs;
            declare_files(outputs, args, 1, 1, false);
            const AnyMesh mesh = load_mesh(args.positional()[0], args.has("reorient"), args.quiet());
            const MeshInfo info = info_of(mesh);
            if (!info.valid) {
              std::cerr << args.positional()[0] << ": not a valid mesh:\n";
              for (const std::string& p : info.problems) std::cerr << "  " << p << "\n";
              return 1;
            }
            save_mesh(outputs, args.positional()[1], mesh, write_options(args));
            outputs.commit();
            if (args.verbose()) std::cerr << "wrote " << args.positional()[1] << "\n";
            return 0;
          },
          {}};
}

}  // namespace evomesh::app
