#include "apps/in_place.h"

#include "apps/commands.h"

namespace evomesh::app {

std::vector<Command> all_commands() {
  return {info_command(), convert_command(), deformation_command(), mesh_command(), refine_command(), coarsen_command(),
          swap_command(), adapt_command(), move_command(), demo_command(), validate_command()};
}

namespace {

Command command_named(const std::string& name) {
  for (Command c : {refine_command(), coarsen_command(), swap_command(), adapt_command(), move_command()})
    if (c.spec.name == name) return c;
  throw UsageError("'" + name + "' is not a command that changes a mesh in place (refine, coarsen, swap, adapt, move)");
}
// Args for command `name` from options as on its command line (IN and OUT stand-ins).
Args parse_options(const Command& command, const std::string& source, const std::vector<std::string>& options) {
  std::vector<std::string> words = {"evomesh", command.spec.name, source, "(memory)"};
  words.insert(words.end(), options.begin(), options.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  const Args args = Args::parse(command.spec, static_cast<int>(argv.size()), argv.data(), 2);
  if (args.help()) throw UsageError(command.spec.name + ": --help is the command's; in memory, see its documentation");
  return args;
}

template <class Mesh>
CycleRequest<Mesh> request_of(Mesh& mesh, const std::vector<std::string>& options) {
  const Args args = parse_options(move_command(), "mesh", options);
  for (const char* own : {"move-only", "out", "report"})
    if (args.has(own)) throw UsageError(std::string("a cycle object takes move's options but --") + own + ", which is the command's");
  return move_request(args, mesh, move_cycles(args));
}

}  // namespace

CycleRequest<core2d::TriMesh> cycle_request(core2d::TriMesh& mesh, const std::vector<std::string>& options) { return request_of(mesh, options); }
CycleRequest<core3d::TetMesh> cycle_request(core3d::TetMesh& mesh, const std::vector<std::string>& options) { return request_of(mesh, options); }

std::string command_help(const std::string& name) {
  for (const Command& c : all_commands())
    if (c.spec.name == name) return help_text(c.spec);
  throw UsageError("unknown command '" + name + "'");
}

int run_command(const std::vector<std::string>& words) {
  if (words.empty()) throw UsageError("no command");
  for (Command c : all_commands()) {
    if (c.spec.name != words[0]) continue;
    std::vector<std::string> all = {"evomesh"};
    all.insert(all.end(), words.begin(), words.end());
    std::vector<char*> argv;
    for (std::string& w : all) argv.push_back(w.data());
    const Args args = Args::parse(c.spec, static_cast<int>(argv.size()), argv.data(), 2);
    if (args.help()) throw UsageError(words[0] + ": see `evomesh help " + words[0] + "`");
    return c.run(args);
  }
  throw UsageError("unknown command '" + words[0] + "'");
}

std::vector<std::string> in_place_commands() { return {"refine", "coarsen", "swap", "adapt", "move"}; }

void apply_command(const std::string& name, AnyMesh& mesh, const std::vector<std::string>& options, const std::string& source) {
  const Command command = command_named(name);
  const Args args = parse_options(command, source, options);
  OutputFiles outputs;  // the report and frames: written when the command succeeded, else none
  outputs.output(args.get("report"), "--report");
  if (args.has("out")) outputs.folder(args.get("out"), "--out");
  command.apply(args, mesh, outputs);  // OUT is never written
  outputs.commit();
}

}  // namespace evomesh::app
