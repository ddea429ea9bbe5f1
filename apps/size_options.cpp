#include "apps/size_options.h"

#include <charconv>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <sys/resource.h>
#include <unistd.h>

namespace evomesh::app {

OptionSpec field_option_spec() {
  return {"field", true, "NAME=RULE,...  how a field travels; vertex fields: interpolate (a field of space: the default), move-with-vertex (a material quantity), keep-survivor, recompute; element fields: conserve (the default: the integral is kept), conserve-linear (second order, bounded), inject, recompute"};
}

std::vector<OptionSpec> size_option_specs() {
  return {{"size", true, "H  a uniform target edge length (with --tag-size: the walls' spacing, Laplace between)"},
          {"size-field", true, "NAME  target edge lengths from the scalar vertex field NAME"},
          {"size-file", true, "F.sol  target edge lengths from an MMG .sol file (one size per vertex; IN.mesh reads IN.sol beside it by itself)"},
          {"size-from", true, "input|edges|boundary  the input's grading (default: the file's rho, else its edge lengths), its edge lengths, or the paper's from the boundary"},
          {"tag-size", true, "T=H,...  spacing H on the boundary or interface tagged T (number or name)"},
          {"hmin", true, "H  no target edge length below H"},
          {"hmax", true, "H  no target edge length above H"},
          {"hgrad", true, "G  gradation: neighbouring target lengths differ by at most the factor G (> 1)"},
          field_option_spec(),
          {"max-elements", true, "N  refuse (exit 2, before any insertion) when the sizes ask for more elements (default: half the memory, see the README)"}};
}

double usable_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  double memory = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8.0 * (1ull << 30);
  struct rlimit limit {};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) memory = std::min(memory, static_cast<double>(limit.rlim_cur));
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");  // cgroup v2; "max" when unlimited
  double bytes = 0;
  if (cgroup >> bytes && bytes > 0) memory = std::min(memory, bytes);
  return memory;
}

namespace {
double bytes_per(int dim, double bytes_per_element) {
  return bytes_per_element > 0 ? bytes_per_element : dim == 3 ? kBytesPerTetrahedron : kBytesPerTriangle;
}
}  // namespace

double default_max_elements(int dim, double bytes_per_element) {
  // Half the machine's memory at the peak bytes per element measured (README, "Memory").
  return 0.5 * usable_memory_bytes() / bytes_per(dim, bytes_per_element);
}

double memory_max_elements(int dim, double bytes_per_element) { return usable_memory_bytes() / bytes_per(dim, bytes_per_element); }

void throw_size_refusal(const RequestError& e) {
  throw RequestError(std::string(e.what()) + " (--max-elements N raises the limit, up to what this machine's memory holds)");
}

double max_elements(const Args& args, int dim, double bytes_per_element) {
  if (!args.has("max-elements")) return default_max_elements(dim, bytes_per_element);
  const std::string text = args.get("max-elements");
  double n = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (ec != std::errc() || end != text.data() + text.size() || !(n >= 1) || !std::isfinite(n))
    throw UsageError("--max-elements must be a positive count, not '" + text + "'");
  return std::min(n, memory_max_elements(dim, bytes_per_element));  // beyond the memory, the run would only end out of memory
}

void require_usable_size(double h, const std::string& what, std::int64_t vertex) {
  if (usable_size(h)) return;
  const std::string at = vertex >= 0 ? " at vertex " + std::to_string(vertex) : std::string();
  char value[40];
  std::snprintf(value, sizeof value, "%.17g", h);
  const char* why = !std::isfinite(h) ? "not finite" : !(h > 0) ? "not positive" : "subnormal (below 2.2e-308)";
  throw UsageError(what + ": the size" + at + " is " + value + ", " + why + ": a size must be positive, finite and normal");
}

std::vector<OptionSpec> hausdorff_option_specs() {
  return {{"hausdorff", true, "D  a collapse moves the boundary or an interface by at most D (default 1e-3 of the domain's diagonal)"},
          {"hausdorff-ratio", true, "R  ... and by at most R times the new boundary edge's length (default 0.1; 0: straight runs only)"}};
}

int resolve_tag(const std::map<int, std::string>& tags, const std::string& text, const std::string& option) {
  int tag = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), tag);
  const bool number = ec == std::errc() && end == text.data() + text.size();
  if (number && tags.count(tag)) return tag;
  if (!number)
    for (const auto& [t, name] : tags)
      if (name == text) return t;
  std::string known;
  for (const auto& [t, name] : tags) known += (known.empty() ? "" : ", ") + std::to_string(t) + (name.empty() ? "" : " " + name);
  throw UsageError(option + ": the mesh has no boundary or interface tag " + (number ? text : "named '" + text + "'") + " (" +
                   (known.empty() ? std::string("it has no tagged facets") : "its tags: " + known) + ")");
}

namespace {

std::map<int, double> parse_tag_sizes(const std::string& list, const std::map<int, std::string>& tag_names) {
  std::map<int, double> sizes;
  for (const auto& [key, value] : key_value_list(list, "tag-size", "TAG=SIZE")) {
    const int tag = resolve_tag(tag_names, key, "--tag-size");
    double h = 0;
    auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), h);
    if (ec != std::errc() || end != value.data() + value.size() || !(h > 0) || !std::isfinite(h))
      throw UsageError("--tag-size: the size of tag " + key + " is '" + value + "', not a positive number");
    require_usable_size(h, "--tag-size " + key);
    sizes[tag] = h;
  }
  return sizes;
}

}  // namespace

int size_sources(const Args& args) {
  return args.has("size") + args.has("size-field") + args.has("size-from") + args.has("size-file");
}

LengthDensityOptions size_options(const Args& args, const std::map<int, std::string>& tag_names, bool mesh_has_rho) {
  if (size_sources(args) > 1) throw UsageError("--size, --size-field, --size-file and --size-from exclude each other");
  // --size-file: load_mesh put the file's sizes in the mesh as its rho (Carried, below).
  if (args.has("size-file") && !mesh_has_rho) throw UsageError("--size-file: the sizes were not loaded");
  LengthDensityOptions rho;
  const DensitySource input = mesh_has_rho ? DensitySource::Carried : DensitySource::Input;
  rho.source = input;
  if (args.has("size")) {
    rho.source = DensitySource::Uniform;
    rho.uniform_length = args.get_double("size", 0);
    if (!(rho.uniform_length > 0)) throw UsageError("--size must be positive");
    require_usable_size(rho.uniform_length, "--size");
  } else if (args.has("size-field")) {
    rho.source = DensitySource::Field;
    rho.field_name = args.get("size-field");
    // A file's "rho" point array is the mesh's own rho (from_data takes it), not one of its fields:
    // --size-field rho means that rho.
    if (rho.field_name == "rho" && mesh_has_rho) rho.source = DensitySource::Carried;
  } else if (args.has("size-from")) {
    const std::string from = args.get("size-from");
    if (from == "input")
      rho.source = input;
    else if (from == "edges")
      rho.source = DensitySource::Input;
    else if (from == "boundary")
      rho.source = DensitySource::Boundary;
    else
      throw UsageError("unknown --size-from '" + from + "' (available: input, edges, boundary)");
  }
  if (args.has("tag-size")) rho.tag_size = parse_tag_sizes(args.get("tag-size"), tag_names);
  rho.hmin = args.get_double("hmin", 0.0);
  rho.hmax = args.has("hmax") ? args.get_double("hmax", 0.0) : rho.hmax;
  rho.hgrad = args.get_double("hgrad", 0.0);
  if (args.has("hmin") && !(rho.hmin > 0)) throw UsageError("--hmin must be positive");
  if (args.has("hmax") && !(rho.hmax > 0)) throw UsageError("--hmax must be positive");
  if (args.has("hmin")) require_usable_size(rho.hmin, "--hmin");
  if (args.has("hmax")) require_usable_size(rho.hmax, "--hmax");
  if (args.has("hgrad") && !(rho.hgrad > 1)) throw UsageError("--hgrad must be above 1");
  try {
    validate_density_options(rho);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return rho;
}

}  // namespace evomesh::app
