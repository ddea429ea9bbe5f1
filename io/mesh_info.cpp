#include "io/mesh_info.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace evomesh {

void AngleHistogram::add(double angle_deg) {
  if (!std::isfinite(angle_deg)) return;
  const int bin = std::clamp(static_cast<int>(angle_deg / 10.0), 0, 17);
  ++counts[static_cast<std::size_t>(bin)];
}

std::size_t AngleHistogram::total() const {
  std::size_t n = 0;
  for (std::size_t c : counts) n += c;
  return n;
}

std::size_t AngleHistogram::below(double limit_deg) const {
  std::size_t n = 0;
  for (std::size_t k = 0; k < counts.size() && 10.0 * static_cast<double>(k + 1) <= limit_deg; ++k) n += counts[k];
  return n;
}

Json MeshInfo::to_json() const {
  Json j = Json::object();
  j["dim"] = dim;
  j["vertices"] = vertices;
  j["elements"] = elements;
  j["boundary_facets"] = boundary_facets;
  Json t = Json::object();
  for (const auto& [tag, count] : tags) t[std::to_string(tag)] = count;
  j["tags"] = t;
  Json names = Json::object();
  for (const auto& [tag, name] : tag_names) names[std::to_string(tag)] = name;
  j["tag_names"] = names;
  Json r = Json::object(), rnames = Json::object();
  for (const auto& [region, count] : regions) {
    r[std::to_string(region)] = count;
    const auto it = tag_names.find(region);
    if (it != tag_names.end()) rnames[std::to_string(region)] = it->second;
  }
  j["regions"] = r;
  j["region_names"] = rnames;
  Json measures = Json::object();
  for (const auto& [region, measure] : region_measures) measures[std::to_string(region)] = measure;
  j["region_measures"] = measures;
  Json fs = Json::array();
  for (const FieldSummary& f : fields) {
    Json o = Json::object();
    o["name"] = f.name;
    o["on"] = f.on_elements ? "element" : "vertex";
    o["components"] = f.components;
    o["rule"] = f.rule;
    auto list = [](const std::vector<double>& x) {
      Json a = Json::array();
      for (double v : x) a.push_back(v);
      return a;
    };
    o["min"] = list(f.min);
    o["max"] = list(f.max);
    if (f.on_elements) o["integral"] = list(f.integral);
    fs.push_back(o);
  }
  j["fields"] = fs;
  j["interface_facets"] = interface_facets;
  Json it = Json::object();
  for (const auto& [tag, count] : interface_tags) it[std::to_string(tag)] = count;
  j["interface_tags"] = it;
  j["valid"] = valid;
  Json p = Json::array();
  for (const std::string& s : problems) p.push_back(s);
  j["problems"] = p;
  const std::string what = dim == 3 ? "dihedral" : "angle";
  j["min_" + what + "_deg"] = smallest_angle_deg();
  j["max_" + what + "_deg"] = largest_angle_deg();
  Json h = Json::object();
  h["bin_deg"] = 10;
  Json counts = Json::array();
  for (std::size_t c : histogram.counts) counts.push_back(c);
  h["counts"] = counts;
  j[what + "_histogram"] = h;
  j["min_shape"] = min_shape;
  j["max_radius_ratio"] = max_radius_ratio;
  if (dim == 3) {
    j["tets_below_10_deg"] = tets_below_10_deg;
    j["tets_above_170_deg"] = tets_above_170_deg;
  }
  return j;
}

std::string MeshInfo::to_text() const {
  char buf[256];
  std::string s;
  std::snprintf(buf, sizeof buf, "dimension        %d\nvertices         %zu\n%-16s %zu\nboundary facets  %zu\n", dim,
                vertices, dim == 3 ? "tetrahedra" : "triangles", elements, boundary_facets);
  s += buf;
  for (const auto& [tag, count] : tags) {
    auto name = tag_names.find(tag);
    std::snprintf(buf, sizeof buf, "  tag %-4d %-12s %zu\n", tag, name != tag_names.end() ? name->second.c_str() : "", count);
    s += buf;
  }
  if (interface_facets > 0) {
    std::snprintf(buf, sizeof buf, "interface facets %zu\n", interface_facets);
    s += buf;
    for (const auto& [tag, count] : interface_tags) {
      auto name = tag_names.find(tag);
      std::snprintf(buf, sizeof buf, "  tag %-4d %-12s %zu\n", tag, name != tag_names.end() ? name->second.c_str() : "", count);
      s += buf;
    }
  }
  std::snprintf(buf, sizeof buf, "regions          %zu\n", regions.size());
  s += buf;
  for (const auto& [region, count] : regions) {
    auto name = tag_names.find(region);
    const auto measure = region_measures.find(region);
    std::snprintf(buf, sizeof buf, "  region %-4d %-12s %zu  (%s %.10g)\n", region, name != tag_names.end() ? name->second.c_str() : "", count,
                  dim == 3 ? "volume" : "area", measure != region_measures.end() ? measure->second : 0.0);
    s += buf;
  }
  const char* what = dim == 3 ? "dihedral" : "angle";
  std::snprintf(buf, sizeof buf, "min %-12s %.4f deg\nmax %-12s %.4f deg\nmin shape        %.4f\nmax R/r          %.4f\n", what,
                smallest_angle_deg(), what, largest_angle_deg(), min_shape, max_radius_ratio);
  s += buf;
  if (dim == 3) {
    std::snprintf(buf, sizeof buf, "tets < 10 deg    %zu\ntets > 170 deg   %zu\n", tets_below_10_deg, tets_above_170_deg);
    s += buf;
  }
  const std::size_t peak = *std::max_element(histogram.counts.begin(), histogram.counts.end());
  s += std::string(what) + " histogram:\n";
  for (std::size_t k = 0; k < histogram.counts.size(); ++k) {
    if (histogram.counts[k] == 0) continue;
    const int bar = peak ? static_cast<int>(40.0 * static_cast<double>(histogram.counts[k]) / static_cast<double>(peak) + 0.5) : 0;
    std::snprintf(buf, sizeof buf, "  %3zu-%3zu %9zu %s\n", 10 * k, 10 * k + 10, histogram.counts[k], std::string(static_cast<std::size_t>(bar), '#').c_str());
    s += buf;
  }
  if (!fields.empty()) s += "fields\n";
  for (const FieldSummary& f : fields) {
    std::snprintf(buf, sizeof buf, "  %-18s %-7s %-16s", f.name.c_str(), f.on_elements ? "element" : "vertex", f.rule.c_str());
    s += buf;
    for (int c = 0; c < f.components; ++c) {
      std::snprintf(buf, sizeof buf, " [%.6g, %.6g]", f.min[static_cast<std::size_t>(c)], f.max[static_cast<std::size_t>(c)]);
      s += buf;
      if (f.on_elements) {
        std::snprintf(buf, sizeof buf, " total %.12g", f.integral[static_cast<std::size_t>(c)]);
        s += buf;
      }
    }
    s += "\n";
  }
  s += std::string("valid            ") + (valid ? "yes" : "NO") + "\n";
  for (const std::string& p : problems) s += "  problem: " + p + "\n";
  return s;
}

void finish_mesh_info(MeshInfo& info, const CheckReport& report) {
  if (info.elements == 0) info.min_angle_deg = info.min_dihedral_deg = info.min_shape = 0.0;
  info.valid = report.ok();
  info.problems = report.problems;
}

}  // namespace evomesh
