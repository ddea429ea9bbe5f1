// The errors evomesh throws, and its assertion.
//
// The library serves front ends it does not know (a command line, a viewer, a Python module, a solver
// that links it). Each catches these types and turns them into its own messages, exit statuses or
// exceptions; the library names no command-line flag and no exit status, and prints nothing (STYLE
// rule 3).
//
//   std::runtime_error
//    └─ Error            everything evomesh throws: catch it to catch them all (bugs too)
//        ├─ InputError     the user's data is bad: a malformed or unsupported file (or one that cannot
//        │                 be read or written), a value out of range, an inverted or non-manifold
//        │                 element, a missing or non-positive field. It names the file (empty when the
//        │                 data did not come from one), the line (0 when none applies) and the problem,
//        │                 which names the element ("triangle 3 (nodes 4 7 9)"); reason() says why in a
//        │                 form a program can test. Thrown by the readers and writers (io/), by the mesh
//        │                 builders that validate (TriMesh/TetMesh::from_data) and by the functions that
//        │                 take a field by name. A caller reports it to whoever supplied the data.
//        ├─ RequestError   the request cannot be honoured whatever the data: an unknown built-in
//        │                 domain, a negative or non-finite size, a tag the domain does not have.
//        │                 Thrown where names and sizes are taken (builtin_domain in 2D and 3D,
//        │                 the 3D mesher's sizes). A caller reports it to whoever chose them.
//        └─ InternalError  a bug in evomesh: a broken invariant, never the user's fault. Thrown by
//                          EVOMESH_ASSERT with the source file and line. A caller may report it and
//                          carry on with other work, but not trust the mesh it was working on.
//
// To treat bugs apart, catch InternalError before Error.
//
// An algorithm that cannot complete what was asked (a movement stage whose elements would invert, a
// collapse that would break the boundary) does not throw: the refusal is a value, a status enum or a
// report that says why (STYLE rules 2 and 3), and the caller decides whether that is a failure. So
// there is no error type for it here: a front end that needs the result turns the refusal into its
// own failure.
//
// Not yet in this hierarchy: std::invalid_argument is still thrown by the exact predicates for a
// coordinate outside their range, by the mesh writers for a MeshData whose sizes and indices
// disagree, and by the length densities for a density function that is not positive and finite.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace evomesh {

/// The base of every error evomesh throws; `what()` is the whole message.
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Bad input: `what()` is "FILE:LINE: problem" (or "FILE: problem" when line is 0, "<input>" for an
/// empty file name).
class InputError : public Error {
public:
  /// Why, for a program that offers a remedy; most problems have none and are Other.
  enum class Reason {
    Other,
    ConsistentlyReversed,  // every element is inverted: BuildOptions::reorient reverses the mesh
  };

  InputError(std::string file, std::int64_t line, const std::string& problem, Reason reason = Reason::Other)
      : Error(format(file, line, problem)), file_(std::move(file)), line_(line), problem_(problem), reason_(reason) {}
  const std::string& file() const { return file_; }
  std::int64_t line() const { return line_; }
  const std::string& problem() const { return problem_; }
  Reason reason() const { return reason_; }

private:
  static std::string format(const std::string& file, std::int64_t line, const std::string& problem) {
    std::string s = file.empty() ? std::string("<input>") : file;
    if (line > 0) s += ":" + std::to_string(line);
    return s + ": " + problem;
  }
  std::string file_;
  std::int64_t line_;
  std::string problem_;
  Reason reason_;
};

/// A request the library cannot honour (an unknown name, a size out of range); `what()` says which
/// and, for a name, lists the known ones.
class RequestError : public Error {
public:
  using Error::Error;
};

/// A broken internal invariant: a bug in evomesh, never the user's fault.
class InternalError : public Error {
public:
  using Error::Error;
};

[[noreturn]] inline void assertion_failed(const char* expr, const char* file, int line, const std::string& msg) {
  throw InternalError(std::string(file) + ":" + std::to_string(line) + ": internal check failed: " + expr +
                      (msg.empty() ? std::string() : " (" + msg + ")"));
}

}  // namespace evomesh

/// Always on (release builds too): a failed check throws InternalError naming this file and line.
#define EVOMESH_ASSERT(expr)                                                          \
  do {                                                                                \
    if (!(expr)) ::evomesh::assertion_failed(#expr, __FILE__, __LINE__, std::string()); \
  } while (0)
#define EVOMESH_ASSERT_MSG(expr, msg)                                   \
  do {                                                                  \
    if (!(expr)) ::evomesh::assertion_failed(#expr, __FILE__, __LINE__, (msg)); \
  } while (0)
