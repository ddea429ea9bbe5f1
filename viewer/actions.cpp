#include "viewer/actions.h"

#include "apps/commands.h"
#include "apps/in_place.h"
#include "apps/size_options.h"
#include "common/error.h"
#include "common/length_density.h"
#include "viewer/drivers.h"

#include <cmath>
#include <set>

namespace evomesh::viewer {

namespace {

// The options of the command's files and reports: the viewer has its own saving (--save, Ctrl+S)
// and its --field colours; --move-only is a run without a driver.
const std::set<std::string>& command_only_options() {
  static const std::set<std::string> names = {"report", "out", "msh22", "binary", "ascii", "reorient", "size-file", "field",
                                              "move-only", "mesh-velocity", "time-step", "help", "version", "json", "progress"};
  return names;
}

app::Command command_of(const std::string& action) {
  if (action == "swap") return app::swap_command();
  if (action == "coarsen") return app::coarsen_command();
  if (action == "refine") return app::refine_command();
  if (action == "adapt") return app::adapt_command();
  if (action == "move") return app::move_command();
  std::string list;
  for (const std::string& a : action_names()) list += (list.empty() ? "" : ", ") + a;
  throw app::UsageError("unknown action '" + action + "' (available: " + list + ")");
}

// The command's Args from the options (IN and OUT stand-ins), with the command's own options refused.
app::Args parse_action(const app::Command& command, const std::string& source, const std::vector<std::string>& options) {
  for (const std::string& o : options) {
    if (o.rfind("--", 0) != 0) continue;
    const std::string name = o.substr(2, o.find('=') == std::string::npos ? std::string::npos : o.find('=') - 2);
    if (command_only_options().count(name))
      throw app::UsageError(command.spec.name + ": --" + name + " belongs to the command `evomesh " + command.spec.name +
                            "` (its files and reports), not to the viewer's action (save with --save or Ctrl+S)");
  }
  std::vector<std::string> words = {"evomesh-viewer", command.spec.name, source, "(viewer)"};
  words.insert(words.end(), options.begin(), options.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  return app::Args::parse(command.spec, static_cast<int>(argv.size()), argv.data(), 2);
}

// refine, coarsen, swap: the pipeline with the size options as `run_pipeline` of apps/cmd_refine.cpp.
template <class Mesh>
std::unique_ptr<Driver> pipeline_action(App& app, Mesh& mesh, const app::Args& args, PipelineOptions<Mesh> options, bool insertions) {
  app::set_hausdorff_options(args, options.coarsening.collapse);
  options.rho = app::size_options(args, mesh);
  if (insertions) options.max_elements = app::max_elements(args, Mesh::dim);
  return std::make_unique<PipelineDriver<Mesh>>(app, mesh, options, app.history.get());
}

template <class Mesh>
std::unique_ptr<Driver> pipeline_of(App& app, Mesh& mesh, const std::string& action, const app::Args& args) {
  if (action == "swap") return pipeline_action(app, mesh, args, swap_pipeline<Mesh>(), false);
  if (action == "coarsen") {
    if (!args.has("size") && !args.has("size-field")) throw app::UsageError("coarsen: --size H or --size-field NAME is required");
    PipelineOptions<Mesh> options = coarsen_pipeline<Mesh>();
    if (args.has("no-swap")) options.stages.pop_back();
    return pipeline_action(app, mesh, args, options, false);
  }
  PipelineOptions<Mesh> options = refine_pipeline<Mesh>();
  if constexpr (Mesh::dim == 2) {
    options.enrichment.method = app::placement_method(args);
  } else if (args.get("method", "cpi") != "cpi") {
    throw app::UsageError("refine: --method " + args.get("method") + " is planar only: tetrahedra are refined by circumcenter insertion (cpi)");
  }
  return pipeline_action(app, mesh, args, options, true);
}

// adapt: as apps/cmd_adapt.cpp, the base rho computed and the size guard checked before the first
// attempt, then the StaticAdaptation stepped.
template <class Mesh>
std::unique_ptr<Driver> adapt_of(App& app, Mesh& mesh, const app::Args& args, const std::string& source_name) {
  if (!args.has("error")) throw app::UsageError("adapt: --error NAME is required");
  StaticAdaptationOptions<Mesh> options;
  options.parameters.lambda = args.get_double("lambda", 1.0);
  options.parameters.mu = args.get_double("mu", 1.0);
  options.parameters.alpha = args.get_double("alpha", 1.0);
  const long passes = args.get_int("passes", 3);
  if (passes < 1 || passes > 100) throw app::UsageError("adapt: --passes must be between 1 and 100");
  if (!(options.parameters.alpha > 0)) throw app::UsageError("adapt: --alpha must be positive");
  options.passes = static_cast<int>(passes);
  if constexpr (Mesh::dim == 2) {
    options.enrichment.method = app::placement_method(args);
  } else if (args.get("method", "cpi") != "cpi") {
    throw app::UsageError("adapt: --method " + args.get("method") + " is planar only (3D: cpi)");
  }
  app::set_hausdorff_options(args, options.coarsening.collapse);
  const int field = mesh.find_field(args.get("error"));
  if (field < 0 || mesh.field_info(field).components != 1) {
    std::string list;
    for (int i = 0; i < mesh.n_fields(); ++i)
      if (!mesh.field_info(i).internal) list += (list.empty() ? "" : ", ") + mesh.field_info(i).name;
    throw InputError(source_name, 0, "no scalar vertex field '" + args.get("error") + "' for the error estimator (vertex fields: " +
                                         (list.empty() ? "none" : list) + ")");
  }
  const LengthDensityOptions rho = app::size_options(args, mesh);
  compute_density(mesh, rho);
  try {
    require_estimate_within(estimated_elements(mesh) * std::pow(1.0 + options.parameters.alpha, Mesh::dim), app::max_elements(args, Mesh::dim),
                            Mesh::dim);
  } catch (const RequestError& e) {
    app::throw_size_refusal(e);
  }
  ErrorSource source;
  source.field = args.get("error");
  OperationObserver* observer = app.history.get();
  return std::make_unique<StaticAdaptationDriver<Mesh>>(
      app, mesh, 1, [&mesh, source, options, observer](int) { return StaticAdaptation<Mesh>(mesh, source, options, observer); },
      std::function<void(int)>());
}

// move: the request of `evomesh move` (its motion, options and cycles), the panel set from it.
template <class Mesh>
std::unique_ptr<Driver> move_of(App& app, Mesh& mesh, const std::vector<std::string>& options) {
  const app::CycleRequest<Mesh> request = app::cycle_request(mesh, options);
  Parameters& p = app.params;
  p.scheme = request.options.motion.scheme;
  p.jacobi_eps = request.options.motion.jacobi.relaxation;
  p.elastic_nu = request.options.motion.elastic.poisson_ratio;
  p.coarsen_sigma = request.options.coarsen_sigma;
  (Mesh::dim == 3 ? p.coarsen_dihedral_deg : p.coarsen_angle_deg) = request.options.coarsen_angle_deg;
  return std::make_unique<DynamicCycleDriver<Mesh>>(app, mesh, request.motion, request.cycles, request.options, app.history.get());
}

template <class Mesh>
std::unique_ptr<Driver> action_driver(App& app, Mesh& mesh, const std::string& action, const std::vector<std::string>& options) {
  const app::Command command = command_of(action);
  const std::string source = app.file.empty() ? "the mesh" : app.file;
  const app::Args args = parse_action(command, source, options);
  if (action == "move") return move_of(app, mesh, options);
  if (action == "adapt") return adapt_of(app, mesh, args, source);
  return pipeline_of(app, mesh, action, args);
}

}  // namespace

std::unique_ptr<Driver> make_action_driver(App& app, const std::string& action, const std::vector<std::string>& options) {
  if (app.mesh3d) return action_driver(app, *app.mesh3d, action, options);
  if (app.mesh) return action_driver(app, *app.mesh, action, options);
  throw RequestError("no mesh is loaded");
}

bool is_action_option(const std::string& action, const std::string& name, bool& takes_value) {
  if (action == "view" || command_only_options().count(name)) return false;
  try {
    const app::Command command = command_of(action);
    for (const app::OptionSpec& o : command.spec.options)
      if (o.name == name) {
        takes_value = o.takes_value;
        return true;
      }
  } catch (const std::exception&) {
  }
  return false;
}

std::vector<std::string> split_options(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  char quote = 0;
  for (char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
      else word += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      in_word = true;
    } else if (c == ' ' || c == '\t' || c == '\n') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else {
      word += c;
      in_word = true;
    }
  }
  if (in_word) words.push_back(word);
  return words;
}

}  // namespace evomesh::viewer
