#include "apps/in_place.h"

#include "apps/commands.h"

namespace evomesh::app {

namespace {
Command command_named(const std::string& name) {
  for (Command c : {refine_command(), coarsen_command(), swap_command(), adapt_command(), move_command()})
    if (c.spec.name == name) return c;
  throw UsageError("'" + name + "' is not a command that changes a mesh in place (refine, coarsen, swap, adapt, move)");
}
}  // namespace

std::vector<std::string> in_place_commands() { return {"refine", "coarsen", "swap", "adapt", "move"}; }

void apply_command(const std::string& name, AnyMesh& mesh, const std::vector<std::string>& options, const std::string& source) {
  const Command command = command_named(name);
  // argv as the command would see it: evomesh NAME IN OUT OPTIONS...; OUT is never written.
  std::vector<std::string> words = {"evomesh", name, source, "(memory)"};
  words.insert(words.end(), options.begin(), options.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  const Args args = Args::parse(command.spec, static_cast<int>(argv.size()), argv.data(), 2);
  if (args.help()) throw UsageError(name + ": --help is the command's; in memory, see its documentation");
  command.apply(args, mesh);
}

}  // namespace evomesh::app
