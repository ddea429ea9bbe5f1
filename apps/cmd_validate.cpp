// evomesh validate NAME: the physics of the paper's examples measured against its theory, for
// scripts and checks (`./run validate` runs it and checks the tolerances).
//   surface-diffusion  Mullins' decay of a stress-free cosine surface (rate -B gamma k^4) and the
//                      Asaro-Tiller-Grinfeld growth and decay of a stressed one coupled to the P2
//                      elasticity (omega = B k^3 (2 (1 - nu^2) sigma^2 / E - gamma k)), and the
//                      fitted critical wavenumber k_c (physics/surface_diffusion_validation.h).
//   schaefer-turek     the flow past a cylinder of the vortex shedding example (section 4) against the
//                      benchmark's reference intervals, on a mesh adapted to the vorticity
//                      (physics/vortex_shedding.h) or, with --uniform H, on the unadapted mesh of size H.
#include "apps/commands.h"
#include "apps/report.h"
#include "physics/surface_diffusion_validation.h"
#include "physics/vortex_shedding.h"

#include <algorithm>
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

// The reference intervals of Schäfer and Turek (1996).
struct Interval {
  double low, high;
  bool holds(double x) const { return x >= low && x <= high; }
};
constexpr Interval kDrag1{5.57, 5.59}, kLift1{0.0104, 0.0110}, kPressure1{0.1172, 0.1176};
constexpr Interval kDrag2{3.22, 3.24}, kLift2{0.99, 1.01}, kStrouhal2{0.295, 0.305}, kPressure2{2.46, 2.50};

Json interval_json(const Interval& i, double value) {
  Json j = Json::object();
  j["value"] = value;
  j["low"] = i.low;
  j["high"] = i.high;
  j["inside"] = i.holds(value);
  return j;
}

physics::FlowAdaptationOptions adaptation_options(const Args& args) {
  physics::FlowAdaptationOptions o;
  o.parameters.lambda = args.get_double("lambda", o.parameters.lambda);
  o.parameters.mu = args.get_double("mu", o.parameters.mu);
  o.parameters.alpha = args.get_double("alpha", o.parameters.alpha);
  if (!(o.parameters.alpha > 0.0)) throw UsageError("validate schaefer-turek: --alpha must be positive");
  const long passes = args.get_int("passes", o.passes);
  if (passes < 1 || passes > 10) throw UsageError("validate schaefer-turek: --passes must be between 1 and 10");
  o.passes = static_cast<int>(passes);
  const std::string estimator = args.get("estimator", "vorticity");
  if (estimator == "vorticity") o.estimator = physics::FlowEstimator::Vorticity;
  else if (estimator == "total-pressure") o.estimator = physics::FlowEstimator::TotalPressure;
  else throw UsageError("validate schaefer-turek: --estimator must be vorticity or total-pressure, not '" + estimator + "'");
  return o;
}

double positive_option(const Args& args, const std::string& name, double fallback, double low, double high) {
  const double x = args.get_double(name, fallback);
  if (!(x >= low && x <= high)) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "validate schaefer-turek: --%s must be between %g and %g", name.c_str(), low, high);
    throw UsageError(msg);
  }
  return x;
}

int run_schaefer_turek(const Args& args) {
  const auto start = std::chrono::steady_clock::now();
  const std::string which = args.get("case", "2D-1");
  if (which != "2D-1" && which != "2D-2") throw UsageError("validate schaefer-turek: --case must be 2D-1 or 2D-2, not '" + which + "'");
  const bool uniform = args.has("uniform");
  const double size = uniform ? positive_option(args, "uniform", 0.0, 0.005, 0.2) : positive_option(args, "size", which == "2D-1" ? 0.04 : 0.06, 0.005, 0.2);
  const physics::FlowAdaptationOptions adaptation = adaptation_options(args);
  OutputFiles outputs;
  outputs.output(args.get("report"), "--report");
  const bool progress = !args.quiet() && !args.json();
  Json j = Json::object();
  Json series;
  j["case"] = which;
  j["adapted"] = !uniform;
  j["size"] = size;
  if (which == "2D-1") {
    const long cycles = uniform ? 0 : args.get_int("cycles", 3);
    if (cycles < 0 || cycles > 10) throw UsageError("validate schaefer-turek: --cycles must be between 0 and 10");
    const physics::SteadyAdaptationResult r =
        physics::adapt_steady(physics::shedding_mesh_family(size), 0.3, static_cast<int>(cycles), adaptation, !uniform);
    if (progress)
      for (std::size_t k = 0; k < r.history.size(); ++k)
        std::fprintf(stderr, "2D-1 solve %zu: %zu vertices: c_D %.5f c_L %.6f Delta p %.5f\n", k, r.history_vertices[k],
                     r.history[k].drag_coefficient, r.history[k].lift_coefficient, r.history[k].pressure_difference);
    j["c_D"] = r.measures.drag_coefficient;
    j["c_L"] = r.measures.lift_coefficient;
    j["delta_p"] = r.measures.pressure_difference;
    j["vertices"] = r.vertices;
    j["unknowns"] = r.unknowns;
    j["converged"] = r.converged;
    j["adaptations"] = static_cast<int>(r.adaptations.size());
    Json within = Json::object();
    within["c_D"] = interval_json(kDrag1, r.measures.drag_coefficient);
    within["c_L"] = interval_json(kLift1, r.measures.lift_coefficient);
    within["delta_p"] = interval_json(kPressure1, r.measures.pressure_difference);
    j["intervals"] = within;
    j["inside"] = kDrag1.holds(r.measures.drag_coefficient) && kLift1.holds(r.measures.lift_coefficient) &&
                  kPressure1.holds(r.measures.pressure_difference);
  } else {
    physics::SheddingRunOptions run;
    run.flow.mesh = physics::shedding_mesh_family(size);
    run.flow.adapt = !uniform;
    run.flow.adaptation = adaptation;
    run.flow.dt = positive_option(args, "dt", 0.0025, 1e-4, 0.05);
    run.flow.adapt_every = static_cast<int>(args.get_int("adapt-every", 10));
    if (run.flow.adapt_every < 1) throw UsageError("validate schaefer-turek: --adapt-every must be at least 1");
    run.spinup_dt = positive_option(args, "spinup-dt", 0.01, 1e-4, 0.05);
    run.spinup_time = positive_option(args, "spinup", 5.0, 0.0, 100.0);
    run.end_time = positive_option(args, "end", run.spinup_time + 3.0, run.spinup_time + 0.5, 200.0);
    physics::VortexShedding driver(run.flow);
    auto every = std::chrono::steady_clock::now();
    const physics::SheddingRunResult r = physics::run_shedding(driver, run, [&](const physics::VortexShedding& d, const physics::SheddingStep& s) {
      if (!progress || seconds_since(every) < 10.0) return;
      every = std::chrono::steady_clock::now();
      const physics::SheddingMeasures m = physics::measure_shedding(d.samples(run.spinup_time), 1.5);
      std::fprintf(stderr, "2D-2 t %.3f: %zu vertices, c_D %.4f c_L %+.4f dp %.4f | St %.4f c_D,max %.4f c_L,max %.4f dp %.4f (%.0f s)\n", s.time,
                   s.vertices, s.measures.drag_coefficient, s.measures.lift_coefficient, s.measures.pressure_difference, m.strouhal,
                   m.max_drag_coefficient, m.max_lift_coefficient, m.pressure_difference, seconds_since(start));
    });
    const physics::SheddingMeasures& m = r.measures;
    j["periodic"] = m.periodic;
    j["lift_drift"] = m.drift;  // the relative change of the last two lift maxima: how settled the run is
    j["c_D_max"] = m.max_drag_coefficient;
    j["c_L_max"] = m.max_lift_coefficient;
    j["St"] = m.strouhal;
    j["delta_p"] = m.pressure_difference;
    j["vertices"] = r.mean_vertices;
    j["vertices_min"] = r.min_vertices;
    j["vertices_max"] = r.max_vertices;
    j["dt"] = run.flow.dt;
    j["steps"] = r.steps;
    j["adaptations"] = r.adaptations;
    j["adapt_every"] = run.flow.adapt_every;
    j["step_seconds"] = r.steps > 0 ? r.step_seconds / r.steps : 0.0;
    j["adapt_seconds"] = r.adaptations > 0 ? r.adapt_seconds / r.adaptations : 0.0;
    j["adaptation_share"] = r.adapt_seconds / std::max(1e-300, r.adapt_seconds + r.step_seconds);
    double mesh_seconds = 0.0;  // of the adaptations: the estimator and the mesh (the rest: the new solver, transfer, projection)
    for (const physics::FlowAdaptationRecord& a : driver.adaptations()) mesh_seconds += a.mesh_seconds;
    double transfer_seconds = 0.0, projection_seconds = 0.0, divergence = 0.0, projected = 0.0;
    for (const physics::FlowAdaptationRecord& a : driver.adaptations()) {
      transfer_seconds += a.transfer_seconds;
      projection_seconds += a.projection_seconds;
      divergence = std::max(divergence, a.divergence / std::max(1e-300, a.divergence_before));
      projected = std::max(projected, a.divergence_projected / std::max(1e-300, a.divergence_before));
    }
    const double n_adaptations = std::max<double>(1.0, static_cast<double>(driver.adaptations().size()));
    j["adapt_mesh_seconds"] = mesh_seconds / n_adaptations;
    j["adapt_transfer_seconds"] = transfer_seconds / n_adaptations;
    j["adapt_projection_seconds"] = projection_seconds / n_adaptations;
    // ||div u|| / ||grad u|| after the transfer and after the projection, over the old mesh's: the worst
    j["transfer_divergence_ratio"] = divergence;
    j["projected_divergence_ratio"] = projected;
    Json within = Json::object();
    within["c_D_max"] = interval_json(kDrag2, m.max_drag_coefficient);
    within["c_L_max"] = interval_json(kLift2, m.max_lift_coefficient);
    within["St"] = interval_json(kStrouhal2, m.strouhal);
    within["delta_p"] = interval_json(kPressure2, m.pressure_difference);
    j["intervals"] = within;
    // The whole series (in --report's file only): t, c_D, c_L, Delta p and the vertices per step.
    series = Json::array();
    for (const physics::SheddingStep& s : driver.history()) {
      Json row = Json::array();
      row.push_back(s.time);
      row.push_back(s.measures.drag_coefficient);
      row.push_back(s.measures.lift_coefficient);
      row.push_back(s.measures.pressure_difference);
      row.push_back(s.vertices);
      series.push_back(row);
    }
    j["inside"] = m.periodic && kDrag2.holds(m.max_drag_coefficient) && kLift2.holds(m.max_lift_coefficient) &&
                  kStrouhal2.holds(m.strouhal) && kPressure2.holds(m.pressure_difference);
  }
  if (!uniform) {
    Json a = Json::object();
    a["estimator"] = physics::to_string(adaptation.estimator);
    a["lambda"] = adaptation.parameters.lambda;
    a["mu"] = adaptation.parameters.mu;
    a["alpha"] = adaptation.parameters.alpha;
    a["passes"] = adaptation.passes;
    j["adaptation"] = a;
  }
  j["seconds"] = seconds_since(start);
  const std::string report = args.get("report", "");
  if (!report.empty()) {
    Json full = j;
    if (series.type() == Json::Type::Array) full["series"] = series;
    outputs.write_text(report, full.dump() + "\n");
  }
  if (args.json()) {
    std::cout << j.dump() << "\n";
  } else if (!args.quiet()) {
    std::printf("Schäfer-Turek %s, %s mesh (size %g): %s\n", which.c_str(), uniform ? "unadapted" : "adapted", size, j.dump().c_str());
  }
  outputs.commit();
  return 0;
}

}  // namespace

Command validate_command() {
  CommandSpec spec;
  spec.name = "validate";
  spec.usage = "evomesh validate surface-diffusion [--json] [--quick] [--report FILE]\n"
               "       evomesh validate schaefer-turek --case 2D-1|2D-2 [--uniform H] [--json] [--report FILE]";
  spec.summary =
      "Measures the physics of the paper's examples against its theory:\n"
      "  surface-diffusion  Mullins decay of a cosine surface without stress (rate -B gamma k^4, 4 wavenumbers) and the\n"
      "                     Asaro-Tiller-Grinfeld growth and decay under stress coupled to the P2 elasticity (omega =\n"
      "                     B k^3 (2 (1 - nu^2) sigma^2 / E - gamma k), 8 wavenumbers from k_c/4 to 2 k_c), and k_c fitted\n"
      "                     to them; about 10 s (--quick: 3 and 4 wavenumbers at a coarser size, under 1 s)\n"
      "  schaefer-turek     the flow past a cylinder of the vortex shedding example (section 4) against the benchmark's\n"
      "                     reference intervals (Schafer and Turek 1996): --case 2D-1 (Re = 20, steady: c_D, c_L, delta p)\n"
      "                     or 2D-2 (Re = 100, periodic: c_D,max, c_L,max, St, delta p at half a period) on the mesh adapted\n"
      "                     to |vorticity| (eqs 1-4) from a base of size --size, or with --uniform H on the unadapted mesh\n"
      "                     of size H (sides H, cylinder H/10, near wake H/2); 2D-1 seconds, 2D-2 minutes\n"
      "--json prints one object: surface-diffusion {\"params\": {\"B\", \"gamma\", \"E\", \"nu\", \"sigma\"}, \"mullins\":\n"
      "[{\"k\", \"measured\", \"analytic\"}, ...], \"atg\": [...], \"k_c\": {\"measured\", \"analytic\"}}; schaefer-turek {\"case\",\n"
      "\"c_D\" or \"c_D_max\", \"c_L\" or \"c_L_max\", \"St\" (2D-2), \"delta_p\", \"vertices\" (time-averaged for 2D-2),\n"
      "\"seconds\", \"intervals\", \"inside\", ...};\n"
      "--report FILE writes the same object to FILE (\"-\": standard output; schaefer-turek 2D-2 adds the force series).";
  spec.options = {{"json", false, "print the result as one JSON object"}, {"quick", false, "a short run at a coarser size"},
                  {"report", true, "write the JSON object to this file"},
                  {"case", true, "2D-1|2D-2  schaefer-turek: the benchmark case (default 2D-1)"},
                  {"uniform", true, "H  schaefer-turek: the unadapted mesh of size H instead of the adapted run"},
                  {"size", true, "H  schaefer-turek: the base mesh size of the adapted run (default 0.04 for 2D-1, 0.06 for 2D-2)"},
                  {"cycles", true, "K  schaefer-turek 2D-1: adaptations of the steady solution (default 3)"},
                  {"dt", true, "DT  schaefer-turek 2D-2: the time step after the spin-up (default 0.0025)"},
                  {"spinup", true, "T  schaefer-turek 2D-2: the spin-up's end (default 5)"},
                  {"spinup-dt", true, "DT  schaefer-turek 2D-2: the spin-up's time step (default 0.01)"},
                  {"end", true, "T  schaefer-turek 2D-2: the run's end (default spin-up + 3)"},
                  {"adapt-every", true, "N  schaefer-turek 2D-2: time steps between adaptations (default 10)"},
                  {"estimator", true, "vorticity|total-pressure  schaefer-turek: the error estimator E (default vorticity)"},
                  {"lambda", true, "L  eq (1): refine where E > mean + L sigma (default 0)"},
                  {"mu", true, "M  eq (3): coarsen where E < mean - M sigma (default 0)"},
                  {"alpha", true, "A  eqs (2), (4): rho changes by at most 1 + A (default 1)"},
                  {"passes", true, "P  adaptation passes per adaptation (default 2)"}};
  spec.min_positional = 1;
  spec.max_positional = 1;
  return {spec,
          [](const Args& args) {
            const std::string name = args.positional()[0];
            if (name == "surface-diffusion") return run_surface_diffusion(args);
            if (name == "schaefer-turek") return run_schaefer_turek(args);
            throw UsageError("validate: unknown validation '" + name + "' (available: surface-diffusion, schaefer-turek)");
          },
          {}};
}

}  // namespace evomesh::app
