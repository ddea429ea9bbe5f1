// Errors and assertions shared by every evomesh library.
//
// Conventions (STYLE rule 3):
//  - A refusal that an algorithm can meet in normal use is a value (a status enum), never an exception.
//  - Bad user input (a malformed file, NaN, an inverted element, an impossible option) is an
//    `InputError`: it names the file, the line (0 when none applies) and the problem. Readers throw it;
//    the command's single top-level handler prints `what()` and exits 1.
//  - A broken invariant inside the library is a bug: `EVOMESH_ASSERT` throws `InternalError` with the
//    source file and line. Library code never calls exit() or abort() and never prints.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace evomesh {

/// Bad input: `what()` is "FILE:LINE: problem" (or "FILE: problem" when line is 0).
class InputError : public std::runtime_error {
public:
  InputError(std::string file, std::int64_t line, const std::string& problem)
      : std::runtime_error(format(file, line, problem)),
        file_(std::move(file)), line_(line), problem_(problem) {}
  const std::string& file() const { return file_; }
  std::int64_t line() const { return line_; }
  const std::string& problem() const { return problem_; }

private:
  static std::string format(const std::string& file, std::int64_t line, const std::string& problem) {
    std::string s = file.empty() ? std::string("<input>") : file;
    if (line > 0) s += ":" + std::to_string(line);
    return s + ": " + problem;
  }
  std::string file_;
  std::int64_t line_;
  std::string problem_;
};

/// An option or argument that makes no sense (exit status 2 in the command).
class UsageError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A broken internal invariant: a bug in evomesh, never the user's fault.
class InternalError : public std::logic_error {
public:
  using std::logic_error::logic_error;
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
