// MeshInfo: the summary of a mesh in either dimension: counts, boundary tags, angles and shape
// measures, validity. core2d::mesh_info and core3d::mesh_info fill it; to_json() gives it as one
// JSON object, and a report that summarises a mesh before and after a run embeds that object.
//
// JSON keys (stable; scripts and notebooks read them):
//   dim, vertices, elements, boundary_facets, tags (tag -> boundary facet count), tag_names,
//   regions (region -> element count), region_names (the names of those regions that have one),
//   region_measures (region -> total area in 2D, volume in 3D),
//   interface_facets (constrained facets inside: between regions or on a tagged internal curve),
//   interface_tags (tag -> interface facet count), valid, problems, and for dim 2 min_angle_deg, max_angle_deg, angle_histogram (10-degree bins of
//   every triangle angle), for dim 3 min_dihedral_deg, max_dihedral_deg, dihedral_histogram, tets_below_10_deg,
//   tets_above_170_deg;
//   plus min_shape (the shape measure of section 8, 1 for equilateral) and max_radius_ratio (R/r);
//   fields: one object per vertex and element field, {name, on ("vertex" or "element"),
//   components, rule (the spelling of common/field_set.h), min, max, and for an element field
//   integral (the sum of value times measure), each a list of one number per component}.
#pragma once

#include "common/check_report.h"
#include "common/field_set.h"
#include "io/json.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace evomesh {

/// Counts of angles (degrees) in 18 bins of 10 degrees: bin k holds [10k, 10k+10).
struct AngleHistogram {
  std::array<std::size_t, 18> counts{};
  void add(double angle_deg);
  std::size_t total() const;
  /// Number of angles below `limit_deg` (bins entirely below it).
  std::size_t below(double limit_deg) const;
};

/// One field of the mesh, summarised (MeshInfo::fields).
struct FieldSummary {
  std::string name;
  bool on_elements = false;
  int components = 1;
  std::string rule;
  std::vector<double> min, max, integral;  // per component; integral for element fields only
};

struct MeshInfo {
  int dim = 0;
  std::size_t vertices = 0;
  std::size_t elements = 0;
  std::size_t boundary_facets = 0;
  std::map<int, std::size_t> tags;          // tag -> boundary facet count
  std::map<int, std::string> tag_names;     // every tag's name (boundary, interface and region tags)
  std::map<int, std::size_t> regions;       // region -> element count
  std::map<int, double> region_measures;    // region -> total area (2D) or volume (3D)
  std::size_t interface_facets = 0;         // constrained facets inside the domain
  std::map<int, std::size_t> interface_tags;  // tag -> interface facet count
  bool valid = true;
  std::vector<std::string> problems;
  double min_angle_deg = 0.0;               // 2D: the smallest triangle angle (0 in 3D)
  double max_angle_deg = 0.0;               // 2D: the largest triangle angle
  double min_dihedral_deg = 0.0;            // 3D: the smallest dihedral angle (0 in 2D)
  double max_dihedral_deg = 0.0;            // 3D: the largest dihedral angle
  AngleHistogram histogram;                 // 2D: every triangle angle; 3D: every dihedral angle
  double min_shape = 0.0;
  double max_radius_ratio = 0.0;
  // 3D only: tetrahedra with a dihedral angle below 10 degrees / above 170, the sliver counts
  // (JSON keys tets_below_10_deg, tets_above_170_deg).
  std::size_t tets_below_10_deg = 0;
  std::size_t tets_above_170_deg = 0;
  std::vector<FieldSummary> fields;         // the vertex fields, then the element fields

  /// Whatever the dimension: the smallest (largest) triangle angle in 2D, dihedral angle in 3D.
  double smallest_angle_deg() const { return dim == 3 ? min_dihedral_deg : min_angle_deg; }
  double largest_angle_deg() const { return dim == 3 ? max_dihedral_deg : max_angle_deg; }

  Json to_json() const;
  /// A few lines for people: counts, angles, the histogram as a bar chart, validity.
  std::string to_text() const;
};

/// Closes a summary the dimension has filled: an empty mesh has angles and shape 0; `report` (the
/// full validity check) gives valid and problems.
void finish_mesh_info(MeshInfo& info, const CheckReport& report);

/// The counts of a mesh of the simplex-mesh interface (common/simplex_mesh.h, whatever its dimension):
/// dim, live vertices and elements, boundary and interface facets per tag, elements per region, tag
/// names; the angles, shape and
/// validity are the dimension's to fill (core2d::mesh_info, core3d::mesh_info).
template <class Mesh>
MeshInfo mesh_counts(const Mesh& mesh) {
  MeshInfo info;
  info.dim = Mesh::dim;
  for (int v = 0; v < static_cast<int>(mesh.n_vertex_slots()); ++v) info.vertices += mesh.is_vertex_live(v) ? 1 : 0;
  info.elements = mesh.n_elements();
  info.tag_names = mesh.tag_names();
  mesh.for_each_boundary_facet([&](const auto&, int tag) {
    ++info.boundary_facets;
    ++info.tags[tag];
  });
  std::map<int, std::size_t> constrained;
  mesh.for_each_constrained_facet([&](const auto&, int tag) { ++constrained[tag]; });
  for (const auto& [tag, n] : constrained) {
    const auto b = info.tags.find(tag);
    const std::size_t inside = n - (b == info.tags.end() ? 0 : b->second);
    if (inside == 0) continue;
    info.interface_tags[tag] = inside;
    info.interface_facets += inside;
  }
  for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e)
    if (mesh.is_element_live(e)) {
      ++info.regions[mesh.element_region(e)];
      info.region_measures[mesh.element_region(e)] += mesh.element_measure(e);
    }
  auto summary = [](const std::string& name, bool on_elements, int components, const char* rule) {
    FieldSummary s{name, on_elements, components, rule, {}, {}, {}};
    s.min.assign(static_cast<std::size_t>(components), 1e300);
    s.max.assign(static_cast<std::size_t>(components), -1e300);
    if (on_elements) s.integral.assign(static_cast<std::size_t>(components), 0.0);
    return s;
  };
  for (int f = 0; f < mesh.n_fields(); ++f) {
    if (mesh.field_info(f).internal) continue;  // the library's own (common/field_set.h)
    FieldSummary s = summary(mesh.field_info(f).name, false, mesh.field_info(f).components, to_string(mesh.field_info(f).rule));
    for (int v = 0; v < static_cast<int>(mesh.n_vertex_slots()); ++v)
      if (mesh.is_vertex_live(v))
        for (int c = 0; c < s.components; ++c) {
          s.min[static_cast<std::size_t>(c)] = std::min(s.min[static_cast<std::size_t>(c)], mesh.field(v, f, c));
          s.max[static_cast<std::size_t>(c)] = std::max(s.max[static_cast<std::size_t>(c)], mesh.field(v, f, c));
        }
    info.fields.push_back(std::move(s));
  }
  for (int f = 0; f < mesh.n_element_fields(); ++f) {
    const auto& fi = mesh.element_field_info(f);
    FieldSummary s = summary(fi.name, true, fi.components, to_string(fi.rule));
    for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e)
      if (mesh.is_element_live(e))
        for (int c = 0; c < s.components; ++c) {
          const double u = mesh.element_field(e, f, c);
          s.min[static_cast<std::size_t>(c)] = std::min(s.min[static_cast<std::size_t>(c)], u);
          s.max[static_cast<std::size_t>(c)] = std::max(s.max[static_cast<std::size_t>(c)], u);
          s.integral[static_cast<std::size_t>(c)] += u * mesh.element_measure(e);
        }
    info.fields.push_back(std::move(s));
  }
  return info;
}

}  // namespace evomesh
