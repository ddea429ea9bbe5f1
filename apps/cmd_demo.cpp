#include "apps/commands.h"
#include "apps/demo_output.h"
#include "common/error.h"
#include "core2d/mesh_info.h"
#include "core2d/rectangle_mesh.h"

#include <iostream>

namespace evomesh::app {

Command demo_command() {
  CommandSpec spec;
  spec.name = "demo";
  spec.usage = "evomesh demo [NAME] [--cycles N] [--scheme jacobi|laplace|elastic] [--steps N] [--time T] [--out DIR]";
  spec.summary =
      "Runs a built-in demonstration:\n"
      "  sample            the quality report of a small sample mesh built in code (the default)\n"
      "  cylinder-channel  static adaptation following two vortices past the cylinder (paper section 4, figs 2-6):\n"
      "                    DIR/frame_XXXX.vtu, cylinder-channel.pvd, step_XX.svg, report.json\n"
      "  disk-in-duct      the dynamic cycle (move, coarsen, swap, boundary, rho, enrich; sections 5-8, figs 7-11):\n"
      "                    the disk moved one diameter (0.5) to the right per cycle, 7 cycles by default\n"
      "  rotating-ellipse  an ellipse turned 15 degrees per cycle (--angle D) inside a box, 6 cycles by default\n"
      "  sphere-in-box     the 3D cycle: a sphere (radius 0.25) moved one diameter (--shift D) along x per cycle through the box\n"
      "                    [0,4] x [0,1] x [0,1], 5 cycles by default (x = 0.75 to 3.25); --size H the box's edge length\n"
      "                    (default 0.2; the sphere's 0.4 H)\n"
      "  crack-nucleation  section 9, figs 14-15, driven by its physics: a bar [0,32] x [0,8] under lateral tension\n"
      "                    (plane strain, E 1, nu 0.3, sigma 0.741: k_c = 1) with a Gaussian dip (depth 0.1, width 2) in\n"
      "                    its top; per time step the P2 elasticity, one Mullins surface diffusion step of the top moved by\n"
      "                    the dynamic cycle (the sides sliding), sizes from the strain energy (eqs 1-4); until --time T\n"
      "                    (default 60), --steps N (default 5000) or the tip's radius below 4 of its edges:\n"
      "                    DIR/frame_XXXX.vtu (every 0.5 in time or 5% of depth), crack-nucleation.pvd, step_XXXX.svg and\n"
      "                    tip_XXXX.svg (every 5 frames), report.json\n"
      "  vortex-shedding   section 4, figs 1-6, computed: Navier-Stokes past the cylinder at Re = 100 (Schafer-Turek\n"
      "                    2D-2, Taylor-Hood P2-P1, BDF2), the mesh adapted to |vorticity| (eqs 1-4) every --adapt-every\n"
      "                    steps (default 10); from rest at dt 0.01 to --spinup (default 5), then --dt (default 0.0025) to\n"
      "                    --time (default spin-up + 3), then to a lift maximum and half a period on: DIR/frame_XXXX.vtu\n"
      "                    (vorticity, velocity, pressure), vortex-shedding.pvd, fig1-fig5 SVGs, report.json\n"
      "The dynamic demos write DIR/frame_XXXX.vtu (frame 0 the initial mesh, then one per stage of every cycle),\n"
      "DIR/NAME.pvd, DIR/cycle_XX.svg and DIR/report.json, print one row per cycle, and exit 3 if a movement\n"
      "stage fails (the mesh is never left inverted). Above 20 cycles they write one frame and one SVG per cycle\n"
      "(--frames cycle), with --frames none only the report (to --report FILE, or DIR/report.json when --out is\n"
      "given). --back-and-forth K reverses the motion every K cycles (sphere-in-box: K at most 5, then any number\n"
      "of cycles). The report's cycles carry each cycle's whole INFO up to 100 cycles, compact figures above\n"
      "(elements, angles, validity, the body's area or volume and distance from its exact shape, edge length /\n"
      "rho, resident memory), every K-th with --report-every K; its \"drift\" summary covers every cycle.\n"
      "--frames, --angle, --back-and-forth, --report-every and --report belong to the dynamic demos: the others refuse them.";
  spec.options = {{"json", false, "sample: print the report as JSON"},
                  {"steps", true, "N  cylinder-channel: time steps (default 20); crack-nucleation: at most N time steps (default 5000)"},
                  {"time", true, "T  crack-nucleation: the end time (default 60, in 1 / (B gamma k_c^4)); vortex-shedding: the run's end (default spin-up + 3)"},
                  {"resolution", true, "R  crack-nucleation: every mesh size divided by R (default 1)"},
                  {"dt", true, "DT  crack-nucleation: the longest time step (default 0.1); vortex-shedding: the time step after the spin-up (default 0.0025)"},
                  {"spinup", true, "T  vortex-shedding: the spin-up from rest at dt 0.01 (default 5)"},
                  {"adapt-every", true, "N  vortex-shedding: time steps between adaptations (default 10)"},
                  {"estimator", true, "vorticity|total-pressure  vortex-shedding: the error estimator E (default vorticity)"},
                  {"frame-every", true, "N  vortex-shedding: a frame every N time steps (default 20)"},
                  {"step-ratio", true, "S  crack-nucleation: the largest surface move per step over its edge (default 0.1)"},
                  {"frame-time", true, "T  crack-nucleation: a frame whenever the time has advanced by T (default 0.5) or the depth by 5%"},
                  {"svg-every", true, "N  crack-nucleation: an SVG pair (the bar, the tip) every N frames (default 5)"},
                  {"cycles", true, "N  dynamic demos: cycles (disk-in-duct 7, rotating-ellipse 6, sphere-in-box 5; at most 100000)"},
                  {"size", true, "H  sphere-in-box: the target edge length away from the sphere (default 0.2); vortex-shedding: the base mesh's size (default 0.06)"},
                  {"scheme", true, "jacobi|laplace|elastic  dynamic demos: the movement scheme (default jacobi)"},
                  {"jacobi-solver", true, "auto|sweeps|multigrid  the Jacobi scheme's solver: eq (11)'s sweeps, or its fixed point by multigrid CG (default auto: sweeps up to 1e5 interior vertices)"},
                  {"method", true, "cpi|voronoi  point placement"},
                  {"settle", true, "K  dynamic demos: settling rounds per cycle (coarsen and enrich again, nothing moved; default 2; the first cycle of a 2D run at least 6)"},
                  {"out", true, "DIR  output directory (default out/NAME)"},
                  {"lambda", true, "L  eq (1) threshold (default 1; vortex-shedding 0)"},
                  {"mu", true, "M  eq (3) threshold (default 1; vortex-shedding 0)"},
                  {"alpha", true, "A  eqs (2), (4) strength (default 1)"}};
  for (OptionSpec& o : endurance_option_specs()) spec.options.push_back(std::move(o));  // --frames, --angle, ... (long runs)
  spec.min_positional = 0;
  spec.max_positional = 1;
  return {spec, [](const Args& args) {
            const std::string name = args.positional().empty() ? "sample" : args.positional()[0];
            const bool dynamic = name == "disk-in-duct" || name == "rotating-ellipse" || name == "sphere-in-box";
            for (const OptionSpec& o : endurance_option_specs())
              if (!dynamic && args.has(o.name))
                throw UsageError("demo " + name + ": --" + o.name + " is an option of the dynamic demos (disk-in-duct, rotating-ellipse, sphere-in-box)");
            if (name != "rotating-ellipse" && args.has("angle")) throw UsageError("demo " + name + ": --angle is rotating-ellipse's");
            if (name != "sphere-in-box" && args.has("shift")) throw UsageError("demo " + name + ": --shift is sphere-in-box's");
            if (name == "cylinder-channel") return run_cylinder_channel_demo(args);
            if (name == "disk-in-duct") return run_disk_in_duct_demo(args);
            if (name == "rotating-ellipse") return run_rotating_ellipse_demo(args);
            if (name == "sphere-in-box") return run_sphere_in_box_demo(args);
            if (name == "crack-nucleation") return run_crack_nucleation_demo(args);
            if (name == "vortex-shedding") return run_vortex_shedding_demo(args);
            if (name != "sample")
              throw UsageError("demo: unknown demo '" + name + "' (available: sample, cylinder-channel, disk-in-duct, rotating-ellipse, sphere-in-box, crack-nucleation, vortex-shedding)");
            const core2d::TriMesh mesh = core2d::make_rectangle_mesh();
            const MeshInfo info = core2d::mesh_info(mesh);
            if (args.json()) std::cout << info.to_json().dump() << "\n";
            else std::cout << "sample mesh: the unit square, 8 x 8 cells, union-jack diagonals\n" << info.to_text();
            return info.valid ? 0 : 1;
          },
          {}};
}

}  // namespace evomesh::app
