// The size options of the commands that adapt a mesh (refine, coarsen, adapt, move), in one place so
// that they read and behave alike: where rho comes from and what a user puts on top of it
// (common/length_density.h), and the Hausdorff bounds of the collapses (core2d/edge_collapse.h,
// core3d/edge_collapse.h).
//
//   --size H               a uniform rho (with --tag-size: the boundary's spacings, Laplace between)
//   --size-field NAME      rho from a scalar vertex field of the file
//   --size-from input|edges|boundary
//                          input (the default for a user's file): the mesh's own grading, carried
//                          with the vertices: the rho the file carries when it has one (a previous
//                          evomesh run wrote it, so chained runs do not re-derive it and drift),
//                          else as `edges`; edges: the mean length of the edges at each vertex,
//                          taken again from the mesh as it is; boundary: the paper's (the means of
//                          the boundary edges, carried with the boundary, Laplace inside)
//   --tag-size T=H,...     the vertices of the boundary (or interface) facets of tag T, a number or
//                          a name, get spacing H
//   --hmin H, --hmax H     rho clamped to [hmin, hmax]
//   --hgrad G              the gradation bound: rho(b) <= rho(a) + (G - 1) |ab| along every edge
//   --hausdorff D          a collapse moves the boundary or an interface by at most D (a distance;
//                          default 1e-3 of the domain's diagonal)
//   --hausdorff-ratio R    ... and by at most R times the new boundary edge's length (default 0.1)
//   --max-elements N       the size guard: refuse (exit 2) before any insertion when the sizes ask
//                          for more elements (estimated_elements, common/length_density.h)
#pragma once

#include "apps/args.h"
#include "common/length_density.h"

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace evomesh::app {

/// The OptionSpecs of the size options above (without --hausdorff*), and of the two Hausdorff bounds.
/// --field NAME=RULE,...: the rules of the fields (part of size_option_specs; swap has it alone).
OptionSpec field_option_spec();
std::vector<OptionSpec> size_option_specs();
std::vector<OptionSpec> hausdorff_option_specs();

/// The size options of `args` (UsageError for an impossible one, naming it: a size that is not
/// finite, not positive or subnormal): the source from --size, --size-field, --size-from (input when
/// none is given: Carried when `mesh_has_rho`, else Input), then the controls. `tags`: the tags the
/// mesh has (facet_tags), for --tag-size.
LengthDensityOptions size_options(const Args& args, const std::map<int, std::string>& tags, bool mesh_has_rho);
/// How many of the options that choose rho's source (--size, --size-field, --size-from, --size-file)
/// `args` has (size_options refuses more than one; 0: the command's default source).
int size_sources(const Args& args);

/// The tags of the mesh's boundary and interface facets (the constrained facets: what --tag,
/// --sliding and --tag-size name), each with its name ("" when it has none).
template <class Mesh>
std::map<int, std::string> facet_tags(const Mesh& mesh) {
  std::map<int, std::string> tags;
  mesh.for_each_constrained_facet([&](const auto&, int tag) { tags.emplace(tag, std::string()); });
  for (auto& [tag, name] : tags) {
    const auto it = mesh.tag_names().find(tag);
    if (it != mesh.tag_names().end()) name = it->second;
  }
  return tags;
}

/// A size of the mesh's vertices as a length density must be: positive, finite and normal (a
/// subnormal size, below 2.2e-308, would ask for more elements than any estimate can count).
inline bool usable_size(double h) { return h >= std::numeric_limits<double>::min() && h <= std::numeric_limits<double>::max(); }
/// UsageError naming `what` (an option or a field) and the vertex (its stable id) unless `h` is usable.
void require_usable_size(double h, const std::string& what, std::int64_t vertex = -1);

/// size_options for `mesh`, with the sizes the mesh carries checked first: the field of
/// --size-field, or the rho read with the mesh (the file's rho, --size-file), each value usable
/// (UsageError naming the field and the vertex otherwise).
template <class Mesh>
LengthDensityOptions size_options(const Args& args, const Mesh& mesh) {
  const LengthDensityOptions rho = size_options(args, facet_tags(mesh), mesh.has_rho());
  const bool field = rho.source == DensitySource::Field, carried = rho.source == DensitySource::Carried;
  const int f = field ? mesh.find_field(rho.field_name) : -1;
  if (field && (f < 0 || mesh.field_info(f).components != 1)) return rho;  // the density stage names the fields there are
  if (!field && !carried) return rho;
  const std::string what = field ? "--size-field " + rho.field_name
                                 : args.has("size-file") ? "--size-file " + args.get("size-file") : std::string("the input's rho (its vertex field 'rho')");
  for (int v = 0; v < static_cast<int>(mesh.n_vertex_slots()); ++v)
    if (mesh.is_vertex_live(v)) require_usable_size(field ? mesh.field(v, f, 0) : mesh.rho(v), what, mesh.id(v));
  return rho;
}

/// The size guard's limit: --max-elements N, else half the machine's memory at the peak bytes per
/// element of the command (bench/memory_budget.py, `./run bench` workload `memory`: each command on
/// ~1e6 elements, file reading and writing included; README, "Memory"); and never more than the
/// whole memory holds (memory_max_elements), whatever --max-elements says. Measured 2026-12-24:
/// mesh, refine, coarsen, swap, adapt at most 354 bytes per triangle and 290 per tetrahedron; move
/// (two meshes and the motion's solver) 699 and 497.
constexpr double kBytesPerTriangle = 360.0, kBytesPerTetrahedron = 300.0;
constexpr double kMoveBytesPerTriangle = 750.0, kMoveBytesPerTetrahedron = 550.0;
/// The memory the process may use: the least of the physical memory, the address-space limit
/// (ulimit -v) and the cgroup's memory.max.
double usable_memory_bytes();
/// `bytes_per_element` 0: the dimension's kBytesPer* above.
double default_max_elements(int dim, double bytes_per_element = 0);
/// The elements of `dim` the whole usable memory holds.
double memory_max_elements(int dim, double bytes_per_element = 0);
double max_elements(const Args& args, int dim, double bytes_per_element = 0);
/// The guard's RequestError again, naming the option that raises the limit.
[[noreturn]] void throw_size_refusal(const RequestError& e);

/// The size guard on a mesh whose rho is set (common/length_density.h, require_size_within).
template <class Mesh>
void guard_size(const Args& args, const Mesh& mesh) {
  try {
    require_size_within(mesh, max_elements(args, Mesh::dim));
  } catch (const RequestError& e) {
    throw_size_refusal(e);
  }
}

/// A tag given by number or by name among `tags` (facet_tags: the tags the mesh has); UsageError
/// naming `option` and listing the mesh's tags when it has no such tag.
int resolve_tag(const std::map<int, std::string>& tags, const std::string& text, const std::string& option = "--tag");

/// --hausdorff and --hausdorff-ratio into a collapse's options (either dimension's).
template <class CollapseOptions>
void set_hausdorff_options(const Args& args, CollapseOptions& collapse) {
  if (args.has("hausdorff")) {
    collapse.hausdorff = args.get_double("hausdorff", 0);
    if (!(collapse.hausdorff >= 0)) throw UsageError("--hausdorff must be a distance >= 0");
  }
  if (args.has("hausdorff-ratio")) {
    collapse.hausdorff_ratio = args.get_double("hausdorff-ratio", 0);
    if (!(collapse.hausdorff_ratio >= 0)) throw UsageError("--hausdorff-ratio must be >= 0");
  }
}

}  // namespace evomesh::app
