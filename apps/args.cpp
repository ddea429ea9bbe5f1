#include "apps/args.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace evomesh::app {

std::vector<OptionSpec> common_options() {
  return {{"help", false, "show this help and exit"},
          {"version", false, "print the version and exit"},
          {"quiet", false, "print nothing but errors (no progress line)"},
          {"verbose", false, "print more detail: each stage's seconds and counts on standard error"},
          {"progress", false, "print progress on standard error even when it is not a terminal (long runs: stage, counts, rate, elapsed)"}};
}

Args Args::parse(const CommandSpec& spec, int argc, char** argv, int first) {
  std::vector<OptionSpec> options = spec.options;
  for (const OptionSpec& o : common_options()) options.push_back(o);
  Args args;
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      std::string name = a.substr(2), value;
      bool inline_value = false;
      if (auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        inline_value = true;
      }
      const OptionSpec* found = nullptr;
      for (const OptionSpec& o : options)
        if (o.name == name) found = &o;
      if (!found) throw UsageError(spec.name + ": unknown option --" + name + " (see evomesh " + spec.name + " --help)");
      if (found->takes_value && !inline_value) {
        if (i + 1 >= argc) throw UsageError(spec.name + ": option --" + name + " needs a value");
        value = argv[++i];
      } else if (!found->takes_value && inline_value) {
        throw UsageError(spec.name + ": option --" + name + " takes no value");
      }
      args.values_[name] = value;
      args.all_values_[name].push_back(value);
    } else if (a == "-h") {
      args.values_["help"] = "";
    } else {
      args.positional_.push_back(a);
    }
  }
  if (args.help() || args.has("version")) return args;
  if (args.positional_.size() < spec.min_positional || args.positional_.size() > spec.max_positional)
    throw UsageError(spec.name + ": expected " +
                     (spec.min_positional == spec.max_positional ? std::to_string(spec.min_positional)
                                                                 : std::to_string(spec.min_positional) + " to " + std::to_string(spec.max_positional)) +
                     " arguments, got " + std::to_string(args.positional_.size()) + "\nusage: " + spec.usage);
  return args;
}

std::vector<std::string> Args::get_all(const std::string& name) const {
  const auto it = all_values_.find(name);
  return it == all_values_.end() ? std::vector<std::string>() : it->second;
}

std::string Args::get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

double Args::get_double(const std::string& name, double fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  const std::string& s = it->second;
  double x = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(x))
    throw UsageError("option --" + name + ": '" + s + "' is not a finite number");
  return x;
}

long Args::get_int(const std::string& name, long fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  const std::string& s = it->second;
  long x = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || end != s.data() + s.size()) throw UsageError("option --" + name + ": '" + s + "' is not an integer");
  return x;
}

std::string help_text(const CommandSpec& spec) {
  std::string s = "usage: " + spec.usage + "\n\n" + spec.summary + "\n\noptions:\n";
  std::vector<OptionSpec> options = spec.options;
  for (const OptionSpec& o : common_options()) options.push_back(o);
  for (const OptionSpec& o : options) {
    std::string left = "  --" + o.name;
    if (left.size() < 22) left.resize(22, ' ');
    s += left + " " + o.help + "\n";
  }
  return s;
}

std::vector<std::pair<std::string, std::string>> key_value_list(const std::string& list, const std::string& option, const std::string& what) {
  std::vector<std::pair<std::string, std::string>> items;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    const std::string item = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) throw UsageError("--" + option + ": '" + item + "' is not " + what);
    items.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return items;
}

}  // namespace evomesh::app
