// evomesh: the command line. Parses the subcommand, runs it, and is the one place where errors
// become messages and exit statuses: 0 ok; 1 bad input (the library's InputError; a file or standard
// output that cannot be written); 2 bad usage (the library's RequestError, of which the command's own
// UsageError is one kind; out of memory); 3 incomplete (the command's Incomplete, thrown when a
// driver reports that it could not complete); 4 internal error (the library's InternalError, a bug).
// A command stages its files (apps/output_files.h) and commits them last: whatever the status but 0,
// the run leaves no file.
#include "apps/commands.h"
#include "apps/distributed_run.h"
#include "apps/output_files.h"
#include "apps/report.h"
#include "common/error.h"

#include <iostream>

using namespace evomesh;
using namespace evomesh::app;

namespace {

void print_overview(std::ostream& out) {
  out << "evomesh " << version() << ": adaptive modification of time-evolving triangle and tetrahedral meshes\n"
      << "(T. J. Baker, Adaptive modification for time evolving meshes, 2003)\n\nusage: evomesh COMMAND [ARGS] [OPTIONS]\n\ncommands:\n";
  for (const Command& c : all_commands()) {
    std::string name = "  " + c.spec.name;
    name.resize(16, ' ');
    out << name << c.spec.usage << "\n";
  }
  out << "\n`evomesh help COMMAND` (or `evomesh COMMAND --help`) tells more. Exit status: 0 ok, 1 bad input, 2 bad usage, 3 incomplete, 4 internal error; a failed run leaves no file.\n";
}

}  // namespace

namespace {

int run_command(int argc, char** argv);

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun with more than one rank (apps/distributed_run.h): rank 0 runs the command, the
  // others serve it.
  if (start_mpi(&argc, &argv)) {
    const int status = run_worker();
    finish_mpi(status);
    return status;
  }
  const int status = run_command(argc, argv);
  finish_mpi(status);
  return status;
}

namespace {

int run_command(int argc, char** argv) {
  try {
    if (argc < 2) {
      print_overview(std::cerr);
      return 2;
    }
    const std::string name = argv[1];
    if (name == "--help" || name == "-h" || name == "help") {
      // `evomesh help COMMAND`: the same text as `evomesh COMMAND --help` (one source: the spec).
      if (name == "help" && argc >= 3) {
        for (const Command& c : all_commands())
          if (c.spec.name == argv[2]) {
            std::cout << help_text(c.spec);
            check_standard_output();
            return 0;
          }
        throw UsageError(std::string("help: unknown command '") + argv[2] + "' (evomesh help lists them)");
      }
      print_overview(std::cout);
      check_standard_output();
      return 0;
    }
    if (name == "--version") {
      std::cout << "evomesh " << version() << "\n";
      check_standard_output();
      return 0;
    }
    for (const Command& c : all_commands()) {
      if (c.spec.name != name) continue;
      const Args args = Args::parse(c.spec, argc, argv, 2);
      if (args.help()) {
        std::cout << help_text(c.spec);
        check_standard_output();
        return 0;
      }
      if (args.has("version")) {
        std::cout << "evomesh " << version() << "\n";
        check_standard_output();
        return 0;
      }
      if (args.has("report") && args.get("report") == "-") reserve_stdout_for_report();
      try {
        const int status = c.run(args);
        check_standard_output();  // what it printed is part of its result: a write error is exit 1
        return status;
      } catch (const InputError& e) {
        // The library names no file for what it finds in a mesh (a missing field, a bad value):
        // the command's input is the file it came from.
        if (!e.file().empty() || args.positional().empty()) throw;
        throw InputError(args.positional()[0], e.line(), e.problem(), e.reason());
      }
    }
    throw UsageError("unknown command '" + name + "' (evomesh --help lists them)");
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const RequestError& e) {
    std::cerr << "evomesh: " << e.what() << "\n";
    return 2;
  } catch (const Incomplete& e) {
    std::cerr << "evomesh: could not complete: " << e.what() << "\n";
    return 3;
  } catch (const InternalError& e) {
    std::cerr << "evomesh: internal error (a bug, please report it): " << e.what() << "\n";
    return 4;
  } catch (const std::bad_alloc&) {
    // The size guard's estimate fell short of what this machine holds: a request it cannot honour.
    std::cerr << "evomesh: out of memory: the run needs more memory than this machine gives it (smaller sizes, fewer elements: see --max-elements); nothing was written\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "evomesh: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace
