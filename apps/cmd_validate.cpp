// evomesh validate NAME: the physics of the paper's examples measured against its theory, for
// scripts and checks (`./run validate` runs it and checks the tolerances).
//   surface-diffusion  Mullins' decay of a stress-free cosine surface (rate -B gamma k^4) and the
//                      Asaro-Tiller-Grinfeld growth and decay of a stressed one coupled to the P2
//                      elasticity (omega = B k^3 (2 (1 - nu^2) sigma^2 / E - gamma k)), and the
//                      fitted critical wavenumber k_c (physics/surface_diffusion_validation.h).
#include "apps/commands.h"
#include "apps/report.h"
#include "physics/surface_diffusion_validation.h"

#include <chrono>
#include <cstdio>
#include <iostream>

namespace evomesh::app {

namespace {

int run_surface_diffusion(const Args& args) {
  using physics::SurfaceDiffusionValidationOptions;
  const auto start = std::chrono::steady_clock::now();
  const SurfaceDiffusionValidationOptions options = args.has("quick") ? SurfaceDiffusionValidationOptions::quick() : SurfaceDiffusionValidationOptions::full();
  const physics::SurfaceDiffusionValidation v = physics::validate_surface_diffusion(options);
  OutputFiles outputs;
  outputs.output(args.get("report"), "--report");
  const std::string report = args.get("report", "");
  if (!report.empty()) outputs.write_text(report, physics::to_json(v).dump() + "\n");
  if (args.json()) {
    std::cout << physics::to_json(v).dump() << "\n";
    outputs.commit();
    return 0;
  }
  std::printf("surface diffusion, %s run: B = %g, gamma = %g, E = %g, nu = %g, sigma = %.6f\n", args.has("quick") ? "quick" : "full", v.mobility,
              v.surface_energy, v.young, v.poisson, v.stress);
  std::printf("Mullins decay (sigma = 0), chain of %d edges, %d steps:\n%10s %14s %14s %9s\n", options.mullins_vertices, options.mullins_steps, "k",
              "measured", "analytic", "ratio");
  for (const physics::RateRow& r : v.mullins) std::printf("%10.4f %14.6f %14.6f %9.5f\n", r.k, r.measured, r.analytic, r.measured / r.analytic);
  std::printf("Asaro-Tiller-Grinfeld, slab %d x %d, %d steps:\n%10s %14s %14s %9s\n", options.atg.nx, options.atg.ny, options.atg.steps, "k",
              "measured", "analytic", "ratio");
  for (const physics::RateRow& r : v.atg) std::printf("%10.4f %+14.6f %+14.6f %9.5f\n", r.k, r.measured, r.analytic, r.measured / r.analytic);
  std::printf("k_c: measured %.6f, analytic %.6f (ratio %.5f)\n%.1f s\n", v.k_c_measured, v.k_c_analytic, v.k_c_measured / v.k_c_analytic,
              seconds_since(start));
  outputs.commit();
  return 0;
}

}  // namespace

Command validate_command() {
  CommandSpec spec;
  spec.name = "validate";
  spec.usage = "evomesh validate surface-diffusion [--json] [--quick] [--report FILE]";
  spec.summary =
      "Measures the physics of the paper's examples against its theory:\n"
      "  surface-diffusion  Mullins decay of a cosine surface without stress (rate -B gamma k^4, 4 wavenumbers) and the\n"
      "                     Asaro-Tiller-Grinfeld growth and decay under stress coupled to the P2 elasticity (omega =\n"
      "                     B k^3 (2 (1 - nu^2) sigma^2 / E - gamma k), 8 wavenumbers from k_c/4 to 2 k_c), and k_c fitted\n"
      "                     to them; about 10 s (--quick: 3 and 4 wavenumbers at a coarser size, under 1 s)\n"
      "--json prints exactly {\"params\": {\"B\", \"gamma\", \"E\", \"nu\", \"sigma\"}, \"mullins\": [{\"k\", \"measured\", \"analytic\"}, ...],\n"
      "\"atg\": [...], \"k_c\": {\"measured\", \"analytic\"}} (rates are growth rates of the amplitude, negative for decay);\n"
      "--report FILE writes the same object to FILE (\"-\": standard output).";
  spec.options = {{"json", false, "print the result as one JSON object"}, {"quick", false, "a short run at a coarser size"},
                  {"report", true, "write the JSON object to this file"}};
  spec.min_positional = 1;
  spec.max_positional = 1;
  return {spec,
          [](const Args& args) {
            const std::string name = args.positional()[0];
            if (name == "surface-diffusion") return run_surface_diffusion(args);
            throw UsageError("validate: unknown validation '" + name + "' (available: surface-diffusion)");
          },
          {}};
}

}  // namespace evomesh::app
