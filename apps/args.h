// Command-line arguments of the `evomesh` command: options may stand before or after the
// positional arguments; `--name value` or `--name=value`; flags take no value.
#pragma once

#include "common/error.h"

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace evomesh::app {

/// The command was called wrongly: an unknown command or option, a missing or malformed value, options
/// that exclude each other. The command's own kind of the library's RequestError (a request that
/// cannot be honoured), so main reports both alike (exit status 2).
class UsageError : public RequestError {
public:
  using RequestError::RequestError;
};

struct OptionSpec {
  std::string name;   // without the leading dashes
  bool takes_value = false;
  std::string help;   // one line, "VALUE  what it does"
};

struct CommandSpec {
  std::string name;
  std::string usage;     // "evomesh info MESH [--json]"
  std::string summary;   // one paragraph
  std::vector<OptionSpec> options;
  std::size_t min_positional = 0;
  std::size_t max_positional = 0;
};

/// Options every command accepts.
std::vector<OptionSpec> common_options();

class Args {
public:
  /// Parses argv[first..argc) against `spec` (plus the common options). Throws UsageError for an
  /// unknown option, a missing value, or a wrong number of positional arguments (unless --help).
  static Args parse(const CommandSpec& spec, int argc, char** argv, int first);

  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const;
  /// Every value given to a repeatable option, in order (get() is the last).
  std::vector<std::string> get_all(const std::string& name) const;
  /// A finite number; UsageError naming the option otherwise.
  double get_double(const std::string& name, double fallback) const;
  long get_int(const std::string& name, long fallback) const;
  bool help() const { return has("help"); }
  bool quiet() const { return has("quiet"); }
  bool verbose() const { return has("verbose"); }
  bool json() const { return has("json"); }

private:
  std::vector<std::string> positional_;
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> all_values_;
};

/// The help text of a command: usage, summary, options.
std::string help_text(const CommandSpec& spec);

/// An option's "KEY=VALUE,KEY=VALUE" list (--tag-size, --field), in order; UsageError naming
/// `option` and `what` ("TAG=SIZE") for an item without a key or a value.
std::vector<std::pair<std::string, std::string>> key_value_list(const std::string& list, const std::string& option, const std::string& what);

}  // namespace evomesh::app
