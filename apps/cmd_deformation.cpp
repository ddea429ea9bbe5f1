#include "apps/commands.h"
#include "apps/mesh_file.h"
#include "common/deformation.h"
#include "common/error.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>

namespace evomesh::app {

// Paper section 8: per element the deformation matrix A = T~ T^-1 (eq 17) between the reference and
// the moved mesh, and its singular values sigma_min, sigma_max (the eigenvalues of the dilatation
// matrix P of A = P U).
Command deformation_command() {
  CommandSpec spec;
  spec.name = "deformation";
  spec.usage = "evomesh deformation REFERENCE MOVED [--out FILE.vtu] [--json] [--threshold S]";
  spec.summary =
      "Compares two meshes with the same connectivity (the moved one may contain inverted elements): per element\n"
      "the deformation matrix A = T~ T^-1 (paper eq 17) and its singular values sigma_min, sigma_max (section 8).\n"
      "Prints a summary; --out writes the moved mesh as .vtu with sigma_min, sigma_max and det_A as cell data.";
  spec.options = {{"out", true, "FILE.vtu  write the moved mesh with sigma_min, sigma_max, det_A per element"},
                  {"json", false, "print the summary as one JSON object"},
                  {"threshold", true, "S  count elements with sigma_min below S (default 0.1, the paper's retry bound)"}};
  spec.min_positional = spec.max_positional = 2;
  return {spec, [](const Args& args) {
            const std::string& ref_path = args.positional()[0];
            const std::string& moved_path = args.positional()[1];
            const double threshold = args.get_double("threshold", 0.1);
            std::string out_path = args.get("out");
            if (args.has("out") && format_from_path(out_path) != MeshFormat::Vtu)
              throw UsageError("deformation: --out must name a .vtu file");
            OutputFiles outputs;
            declare_files(outputs, args, 2, -1, false);
            // The reference must be a valid mesh (building it checks); the moved one only has to parse
            // and have the same connectivity: inverted elements are what this command measures.
            std::vector<std::string> warnings;
            MeshData ref_raw = read_mesh(ref_path, warnings);
            ref_raw.source = ref_path;
            if (ref_raw.dim == 2) core2d::TriMesh::from_data(ref_raw, warnings);
            else core3d::TetMesh::from_data(ref_raw, warnings);
            MeshData moved = read_mesh(moved_path, warnings);
            print_warnings(warnings, args.quiet());
            if (moved.dim != ref_raw.dim)
              throw InputError(moved_path, 0, "dimension " + std::to_string(moved.dim) + " differs from the reference's " + std::to_string(ref_raw.dim));
            if (moved.n_points() != ref_raw.n_points() || moved.elements != ref_raw.elements)
              throw InputError(moved_path, 0, "connectivity differs from " + ref_path + " (" + std::to_string(moved.n_elements()) + " elements on " +
                                                  std::to_string(moved.n_points()) + " nodes against " + std::to_string(ref_raw.n_elements()) + " on " +
                                                  std::to_string(ref_raw.n_points()) + ")");
            const int nv = ref_raw.dim + 1;
            CellField smin{"sigma_min", 1, {}}, smax{"sigma_max", 1, {}}, det{"det_A", 1, {}};
            double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
            std::size_t inverted = 0, below = 0;
            for (std::size_t e = 0; e < ref_raw.n_elements(); ++e) {
              SingularValues sv;
              if (nv == 3) {
                Point3 a[3], b[3];
                for (int k = 0; k < 3; ++k) {
                  a[k] = ref_raw.points[static_cast<std::size_t>(ref_raw.elements[3 * e + static_cast<std::size_t>(k)])];
                  b[k] = moved.points[static_cast<std::size_t>(moved.elements[3 * e + static_cast<std::size_t>(k)])];
                }
                sv = singular_values(deformation_matrix_2d(a, b));
              } else {
                Point3 a[4], b[4];
                for (int k = 0; k < 4; ++k) {
                  a[k] = ref_raw.points[static_cast<std::size_t>(ref_raw.elements[4 * e + static_cast<std::size_t>(k)])];
                  b[k] = moved.points[static_cast<std::size_t>(moved.elements[4 * e + static_cast<std::size_t>(k)])];
                }
                sv = singular_values(deformation_matrix_3d(a, b));
              }
              smin.values.push_back(sv.sigma_min);
              smax.values.push_back(sv.sigma_max);
              det.values.push_back(sv.det);
              lo = std::min(lo, sv.sigma_min);
              hi = std::max(hi, sv.sigma_max);
              if (sv.det <= 0) ++inverted;
              if (sv.sigma_min < threshold) ++below;
            }
            if (args.has("out")) {
              moved.cell_fields = {smin, smax, det};
              try {
                write_mesh(outputs.stage(out_path), moved);
              } catch (const InputError& e) {  // the writer names its temporary; the user named --out
                throw InputError(out_path, 0, e.problem());
              }
            }
            if (args.json()) {
              Json j = Json::object();
              j["dim"] = ref_raw.dim;
              j["elements"] = ref_raw.n_elements();
              j["sigma_min"] = lo;
              j["sigma_max"] = hi;
              j["inverted"] = inverted;
              j["threshold"] = threshold;
              j["below_threshold"] = below;
              std::cout << j.dump() << "\n";
            } else if (!args.quiet()) {
              std::printf("elements           %zu\nsigma_min          %.6g\nsigma_max          %.6g\ninverted           %zu\nsigma_min < %-6g %zu\n",
                          ref_raw.n_elements(), lo, hi, inverted, threshold, below);
            }
            outputs.commit();
            return 0;
          },
          {}};
}

}  // namespace evomesh::app
