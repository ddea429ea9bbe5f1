// The length density function rho of paper section 3, for both dimensions: at every vertex, the
// edge length the mesh should have there.
//
// What rho is
//  - Every size in evomesh is an edge length: rho(v) is the target length of the edges around v, in
//    the units of the coordinates. It is always positive and finite. Adaptation compares it with
//    the actual local length scale h of an element (section 3: the circumradius) and refines where
//    rho < h, coarsens where rho is larger; the error estimators of section 4 rescale it.
//  - It lives on vertices (TriMesh::rho, TetMesh::rho) and is linear on each element.
//
// Where it comes from (DensitySource)
//  - Boundary: the paper's default. At a boundary vertex rho is the mean length of the boundary
//    edges incident to it (ref [4]: in 3D the edges of the boundary faces, each counted once); every
//    other vertex solves Laplace's equation with these values as Dirichlet data, so the volume
//    grades smoothly between boundary sizes:
//
//          0.1   0.1   0.1          boundary vertex: mean of its boundary edges
//         +-----+-----+----+        interior vertex: solves  sum_j K_ij rho_j = 0
//         |  .     .    .  |
//     0.1 +    ~0.15       + 0.2
//         |  .     .    .  |
//         +-----+-----+----+
//
//    "The boundary" here is every constrained facet (common/simplex_mesh.h): an interface between
//    regions, or a tagged internal curve, gives rho like the boundary and is Dirichlet data too.
//  - Spacing (set_spacing_density): a boundary vertex takes the smallest spacing of the tags of its
//    boundary facets (a per-tag size, else a default), then the same Laplace solve inside: rho
//    follows a moving boundary without drifting, where the mean edge lengths shrink with every
//    boundary split.
//  - Input (set_input_density): the mesh's own grading, as its author made it: rho(v) is the mean
//    length of the edges at v (each edge once), divided by MeshTraits<Mesh>::kMeanEdgePerRho, the
//    mean edge a mesh refined to rho has (2D 1.0; 3D 0.75, see core3d/mesh_traits.h), so that a
//    mesh at rho reads back as rho. MMG derives its size map from the input the same way when none
//    is given. The static drivers take it once, from the mesh they start with, and carry it
//    with the vertices (interpolated where a vertex is inserted, kept by a collapse's survivor);
//    the dynamic cycle transports it with the boundary (common/reference_grading.h).
//  - Uniform: one length everywhere. Analytic: a callback of the position. Field: a scalar user field
//    of the mesh (read from a file). Carried: the rho the mesh already has (set by the caller).
//
// What a user puts on top of any source (LengthDensityOptions, applied by compute_density in this
// order; apply_size_controls does the last three alone)
//  - tag_size: the vertices of the constrained facets of tag T get spacing tag_size[T] (the smallest
//    where tags meet); with the Boundary and Uniform sources they are the Dirichlet data of the
//    Laplace solve, with the others they are set as they are;
//  - hmin, hmax: rho is clamped to [hmin, hmax];
//  - hgrad G > 1: the gradation bound. Along every edge ab, rho(b) <= rho(a) + (G - 1) |ab|, so
//    that where the edges are rho long, neighbouring edge lengths differ by at most the factor G
//    (MMG's -hgrad, in its additive form, which does not depend on the mesh's own spacing). Only
//    decreases: processed as a shortest-path front from the smallest rho (Dijkstra's order, each
//    vertex settled once), it gives the largest rho below the input that satisfies the bound.
//
// Drift (the dynamic cycle, common/dynamic_cycle.h). A rho taken from the current edge lengths at
// every cycle ratchets: a boundary split by a passing body lowers the mean of its edges, so rho
// there falls, and nothing ever raises it. So the cycle takes Input and Boundary ONCE, from the mesh
// it starts with, and then carries them: Boundary on the constrained vertices only (the reference
// spacing, moved with them and interpolated along a split facet), with the interior solved again by
// Laplace in every rho stage, where the boundary has moved; Input in the reference configuration
// (the mesh the cycle started with, reached through the harmonic extension of the boundary's
// reference positions: common/reference_grading.h), since a grading carried on the vertices
// diffuses as they wander over thousands of cycles.
//
// The discrete Laplace problem
//  - P1 finite elements on the current mesh: K is the stiffness matrix of linear elements (in 2D the
//    cotangent matrix, K_ij = -(cot a_ij + cot b_ij) / 2 for the two angles opposite edge ij; in 3D
//    K_ab += |T| grad lambda_a . grad lambda_b). Linear functions are exact solutions of the discrete
//    equations (the paper's section 6 argument): linear boundary data is reproduced exactly inside.
//    The assembly is each dimension's (core2d/length_density.cpp, core3d/length_density.cpp).
//  - Boundary rows are Dirichlet; they are eliminated, so the system solved is the symmetric positive
//    definite block K_II rho_I = -K_IB rho_B over the interior vertices.
//  - With obtuse angles (2D) or dihedral angles above 90 degrees (3D) some weights are negative and
//    the discrete maximum principle is lost: the solution can overshoot the boundary data. A density
//    outside the range of the boundary values is meaningless, so interior values are CLAMPED to
//    [min, max] of the Dirichlet values (LaplaceReport::n_clamped counts them).
//  - Deleted elements are skipped; a vertex of no live element is not touched (no equation holds
//    it). A mesh with no interior vertex only gets the boundary means.
#pragma once

#include "common/error.h"
#include "common/field_set.h"
#include "common/point.h"
#include "common/simplex_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace evomesh {

enum class DensitySource { Boundary, Input, Uniform, Analytic, Field, Carried };

const char* to_string(DensitySource source);

/// The linear solver of the interior Laplace problem (Eigen).
enum class LaplaceSolver {
  Auto,                                // 2D: SparseCholesky up to 1e5 unknowns, above it
                                       // ConjugateGradientMultigrid; 3D: ConjugateGradientDiagonal
                                       // (the fastest measured, see the .cpp)
  SparseCholesky,                      // SimplicialLDLT with AMD ordering: exact, memory grows fast in 3D
  ConjugateGradientIncompleteCholesky, // CG preconditioned by Eigen's IncompleteCholesky (IC(0))
  ConjugateGradientDiagonal,           // CG preconditioned by the diagonal (Jacobi)
  ConjugateGradientMultigrid,          // CG preconditioned by one V-cycle of smoothed aggregation
                                       // multigrid (iterations nearly independent of the size)
};

const char* to_string(LaplaceSolver solver);

struct LaplaceOptions {
  LaplaceSolver solver = LaplaceSolver::Auto;  // see LaplaceSolver
  double tolerance = 1e-10;  // CG: stop when |b - K x| <= tolerance |b| (a density needs no more)
  int max_iterations = 0;    // CG: iteration cap; 0 means Eigen's default, twice the unknowns
                             // (CG+multigrid: twice the unknowns, at most 1000)
};

/// What a Laplace solve did. A CG that stops before its tolerance is a value here, not an error:
/// rho is still written (clamped) and `converged` is false.
struct LaplaceReport {
  std::size_t n_unknowns = 0;    // interior vertices solved for (0: only boundary means were set)
  LaplaceSolver solver = LaplaceSolver::Auto;  // the solver used (Auto when there was nothing to solve)
  int iterations = 0;            // CG iterations; 0 for the direct solver
  double residual = 0.0;         // |b - K x| / |b| before clamping
  bool converged = true;         // false: CG hit max_iterations, or a factorization failed
  std::size_t n_clamped = 0;     // interior values that were outside [min, max] of the boundary
                                 // values by more than roundoff (1e-12 relative), now clamped
};

/// The eliminated system K_II x = rhs over the unknowns, symmetric, both triangles stored, in
/// compressed column storage: column c holds rows row_index[column_start[c] .. column_start[c+1]),
/// sorted, with the diagonal.
struct LaplaceSystem {
  std::size_t n = 0;
  std::vector<int> column_start;  // n + 1 entries
  std::vector<int> row_index;
  std::vector<double> value;
  std::vector<double> rhs;        // n entries
};

/// Solves `system` with the solver options ask for (`dimension` 2 or 3 decides Auto) and clamps the
/// solution to [low, high], the range of the Dirichlet values; `x` holds the initial guess (used by
/// CG) on entry and the clamped solution on exit.
LaplaceReport solve_laplace_system(const LaplaceSystem& system, std::vector<double>& x, double low, double high,
                                   const LaplaceOptions& options, int dimension);

/// Everything that selects and parameterizes a density source, for compute_density().
struct LengthDensityOptions {
  DensitySource source = DensitySource::Boundary;  // where rho comes from
  double uniform_length = 0.0;                     // Uniform: the edge length (> 0, finite)
  std::function<double(const Point3&)> analytic;   // Analytic: rho of a point (must be set)
  std::string field_name;                          // Field: the scalar user field holding rho
  LaplaceOptions laplace;                          // Boundary: the interior solve
  std::map<int, double> tag_size;                  // constrained facets of these tags: this spacing
  double hmin = 0.0;                               // rho >= hmin
  double hmax = std::numeric_limits<double>::infinity();  // rho <= hmax
  double hgrad = 0.0;                              // > 1: the gradation bound (above); 0: none
};

/// Throws std::invalid_argument naming the option when a size control is impossible (a negative or
/// non-finite hmin, hmax < hmin, hgrad in (0, 1], a tag size that is not positive and finite, a
/// uniform length that is not).
void validate_density_options(const LengthDensityOptions& options);

namespace detail {
std::string format_density_value(double value);
std::string format_density_point(const Point3& p, int dim);
/// Column c of `system` from its (row, value) entries (sorted here, the diagonal among them) and its
/// right-hand side.
void store_laplace_column(LaplaceSystem& system, std::size_t c, std::vector<std::pair<int, double>>& column, double rhs);
/// Solves the assembled `system` for the rho of its unknowns (unknown c is vertex unknown2vertex[c])
/// and writes it back: CG's first guess is their current rho clamped to [low, high] (`fallback`, the
/// boundary mean, where it is not finite); the result is clamped as solve_laplace_system says.
template <class Mesh>
LaplaceReport solve_density_unknowns(Mesh& mesh, const LaplaceSystem& system, const std::vector<int>& unknown2vertex, double low,
                                     double high, double fallback, const LaplaceOptions& options) {
  std::vector<double> x(system.n);
  for (std::size_t c = 0; c < system.n; ++c) {
    const double r = mesh.rho(unknown2vertex[c]);
    x[c] = std::isfinite(r) ? std::clamp(r, low, high) : fallback;
  }
  const LaplaceReport report = solve_laplace_system(system, x, low, high, options, Mesh::dim);
  for (std::size_t c = 0; c < system.n; ++c) mesh.set_rho(unknown2vertex[c], x[c]);
  return report;
}
/// Vertex -> 1 for a vertex of a live element.
template <class Mesh>
std::vector<std::uint8_t> element_vertices_mask(const Mesh& mesh) {
  std::vector<std::uint8_t> live(mesh.n_vertex_slots(), 0);
  for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e)
    if (mesh.is_element_live(e))
      for (int v : mesh.element_vertices(e)) live[static_cast<std::size_t>(v)] = 1;
  return live;
}
/// Every edge of a live element once, as (a, b) with a < b, sorted.
template <class Mesh>
std::vector<std::pair<int, int>> unique_edges(const Mesh& mesh) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(mesh.n_element_slots() * (Mesh::dim == 2 ? 3 : 6));
  for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e) {
    if (!mesh.is_element_live(e)) continue;
    const auto vs = mesh.element_vertices(e);
    for (std::size_t i = 0; i < vs.size(); ++i)
      for (std::size_t j = i + 1; j < vs.size(); ++j) edges.emplace_back(std::min(vs[i], vs[j]), std::max(vs[i], vs[j]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}
/// The gradation bound (hgrad) on the given edges; rho[v] for every vertex slot, changed in place.
void limit_gradation(std::vector<double>& rho, const std::vector<std::pair<int, int>>& edges, const std::vector<double>& length, double hgrad);
}  // namespace detail

/// The interior solve alone: the vertices of boundary facets keep the rho they have (the Dirichlet
/// data; any positive values, e.g. a linear function in tests) and every other vertex of a live
/// element gets the P1 Laplace solution, clamped to [min, max] of the boundary values. Sets has_rho.
/// When the mesh already has rho, it is the CG initial guess.
template <class Mesh>
LaplaceReport solve_laplace_interior(Mesh& mesh, const LaplaceOptions& options = {}) {
  std::vector<std::uint8_t> on_boundary(mesh.n_vertex_slots(), 0);
  mesh.for_each_constrained_facet([&](const auto& facet, int) {
    for (int v : facet) on_boundary[static_cast<std::size_t>(v)] = 1;
  });
  return MeshTraits<Mesh>::solve_density_interior(mesh, on_boundary, options);
}

/// The vertices of the constrained facets of the tags in `tag_size` take that spacing (the
/// smallest where several meet). Returns the mask of the vertices it set.
template <class Mesh>
std::vector<std::uint8_t> apply_tag_sizes(Mesh& mesh, const std::map<int, double>& tag_size) {
  std::vector<std::uint8_t> set(mesh.n_vertex_slots(), 0);
  if (tag_size.empty()) return set;
  std::vector<double> h(mesh.n_vertex_slots(), std::numeric_limits<double>::infinity());
  mesh.for_each_constrained_facet([&](const auto& facet, int tag) {
    const auto it = tag_size.find(tag);
    if (it == tag_size.end()) return;
    for (int v : facet) h[static_cast<std::size_t>(v)] = std::min(h[static_cast<std::size_t>(v)], it->second);
  });
  for (std::size_t v = 0; v < h.size(); ++v)
    if (std::isfinite(h[v])) {
      mesh.set_rho(static_cast<int>(v), h[v]);
      set[v] = 1;
    }
  return set;
}

/// rho from the boundary (section 3): boundary vertices get the mean length of their incident
/// boundary edges, interior vertices the P1 Laplace solution with those Dirichlet values, clamped to
/// the boundary range. Sets has_rho. When the mesh already has rho, it is the CG initial guess. The
/// vertices of the tags in `tag_size` take those spacings instead of the means (apply_tag_sizes).
template <class Mesh>
LaplaceReport compute_boundary_density(Mesh& mesh, const LaplaceOptions& options = {}, const std::map<int, double>& tag_size = {}) {
  const std::size_t n = mesh.n_vertex_slots();
  std::vector<double> length_sum(n, 0.0);
  std::vector<int> n_edges(n, 0);
  MeshTraits<Mesh>::for_each_constrained_edge(mesh, [&](int a, int b) {
    const double length = norm(sub(mesh.position(b), mesh.position(a)));
    for (int v : {a, b}) {
      length_sum[static_cast<std::size_t>(v)] += length;
      ++n_edges[static_cast<std::size_t>(v)];
    }
  });
  std::vector<std::uint8_t> on_boundary(n, 0);
  for (std::size_t v = 0; v < n; ++v) {
    if (n_edges[v] == 0) continue;
    on_boundary[v] = 1;
    mesh.set_rho(static_cast<int>(v), length_sum[v] / n_edges[v]);
  }
  apply_tag_sizes(mesh, tag_size);
  return MeshTraits<Mesh>::solve_density_interior(mesh, on_boundary, options);
}

/// rho = h at every vertex of a live element. Precondition (asserted): h > 0 and finite.
template <class Mesh>
void set_uniform_density(Mesh& mesh, double h) {
  EVOMESH_ASSERT_MSG(h > 0.0 && std::isfinite(h), "a uniform length density must be positive and finite");
  const std::vector<std::uint8_t> live = detail::element_vertices_mask(mesh);
  for (std::size_t v = 0; v < live.size(); ++v)
    if (live[v]) mesh.set_rho(static_cast<int>(v), h);
  mesh.set_has_rho(true);
}

/// rho = rho_of_point(p) at every vertex of a live element. Throws std::invalid_argument naming the
/// point when the callback returns a non-positive or non-finite value; the mesh is then unchanged.
template <class Mesh>
void set_density(Mesh& mesh, const std::function<double(const Point3&)>& rho_of_point) {
  EVOMESH_ASSERT(static_cast<bool>(rho_of_point));
  const std::vector<std::uint8_t> live = detail::element_vertices_mask(mesh);
  std::vector<double> values(live.size(), 0.0);
  for (std::size_t v = 0; v < live.size(); ++v) {
    if (!live[v]) continue;
    const Point3 p = mesh.position(static_cast<int>(v));
    const double r = rho_of_point(p);
    if (!(r > 0.0 && std::isfinite(r)))
      throw std::invalid_argument("length density at " + detail::format_density_point(p, Mesh::dim) + " is " +
                                  detail::format_density_value(r) + ": it must be positive and finite");
    values[v] = r;
  }
  for (std::size_t v = 0; v < live.size(); ++v)
    if (live[v]) mesh.set_rho(static_cast<int>(v), values[v]);
  mesh.set_has_rho(true);
}

/// About how many elements enrichment to the mesh's rho makes: the integral over the live elements
/// of MeshTraits<Mesh>::kElementsPerDensityUnit / rho^dim, the density 1 / rho^dim on each element
/// the mean of its vertices' (so that one vertex of a tiny rho, a --tag-size of 1e-12 on a wall,
/// weighs as the elements it will make there, where the mean of the rho would hide it), measured on
/// meshes refined to their rho (within a factor 1.5 of what refine makes at uniform sizes). +inf
/// when a rho is 0 or so small that its density overflows. The size guard of the commands and of
/// PipelineOptions::max_elements. Precondition: has_rho.
template <class Mesh>
double estimated_elements(const Mesh& mesh) {
  const double smallest = std::pow(std::numeric_limits<double>::max(), -1.0 / Mesh::dim);  // below: 1 / rho^dim overflows
  double n = 0.0;
  for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e) {
    if (!mesh.is_element_live(e)) continue;
    const double measure = std::fabs(mesh.element_measure(e));
    if (!(measure > 0.0)) continue;
    double density = 0.0;
    for (int v : mesh.element_vertices(e)) {
      const double rho = mesh.rho(v);
      if (!(rho >= smallest)) return std::numeric_limits<double>::infinity();  // 0, subnormal, NaN: no count holds it
      density += 1.0 / std::pow(rho, Mesh::dim);
    }
    n += measure * (density / (Mesh::dim + 1));
  }
  return MeshTraits<Mesh>::kElementsPerDensityUnit * n;
}

/// The size guard on an estimate of `dim`-simplices: RequestError ("the sizes ask for about N
/// triangles, more than the limit of M") when it exceeds max_elements.
inline void require_estimate_within(double n, double max_elements, int dim) {
  if (n <= max_elements) return;
  char text[160];
  std::snprintf(text, sizeof text, "the sizes ask for about %.3g %s, more than the limit of %.3g", n, dim == 3 ? "tetrahedra" : "triangles",
                max_elements);
  throw RequestError(text);
}

/// The size guard on the mesh's rho: require_estimate_within(estimated_elements(mesh), ...).
template <class Mesh>
void require_size_within(const Mesh& mesh, double max_elements) {
  require_estimate_within(estimated_elements(mesh), max_elements, Mesh::dim);
}

/// rho = the scalar user field `field_name` at every vertex of a live element. Throws InputError("",
/// 0, "no scalar field 'X'") when there is no such field or it has more than one component, and an
/// InputError naming the vertex (stable id) for a non-positive or non-finite value; the mesh is then
/// unchanged.
template <class Mesh>
void set_density_from_field(Mesh& mesh, const std::string& field_name) {
  const int field = mesh.find_field(field_name);
  if (field < 0 || mesh.field_info(field).components != 1) throw InputError("", 0, "no scalar field '" + field_name + "'" + field_list(mesh));
  const std::vector<std::uint8_t> live = detail::element_vertices_mask(mesh);
  for (std::size_t v = 0; v < live.size(); ++v) {
    if (!live[v]) continue;
    const double r = mesh.field(static_cast<int>(v), field, 0);
    if (!(r > 0.0 && std::isfinite(r)))
      throw InputError("", 0, "field '" + field_name + "' is " + detail::format_density_value(r) + " at vertex " +
                                  std::to_string(mesh.id(static_cast<int>(v))) + ": a length density must be positive and finite");
  }
  for (std::size_t v = 0; v < live.size(); ++v)
    if (live[v]) mesh.set_rho(static_cast<int>(v), mesh.field(static_cast<int>(v), field, 0));
  mesh.set_has_rho(true);
}

/// rho from per-tag boundary spacings: `size` everywhere, then every vertex of a boundary facet the
/// smallest spacing of its facets' tags (`spacing`, else `size`), and with `laplace_inside` the P1
/// Laplace solution inside (section 3 with prescribed boundary values). Without spacings that differ
/// from `size` and without laplace_inside, rho is `size` everywhere.
template <class Mesh>
LaplaceReport set_spacing_density(Mesh& mesh, double size, const std::map<int, double>& spacing, bool laplace_inside,
                                  const LaplaceOptions& options = {}) {
  bool uniform = !laplace_inside;
  for (const auto& [tag, h] : spacing) uniform = uniform && h == size;
  set_uniform_density(mesh, size);
  if (uniform) return LaplaceReport{};
  std::vector<double> boundary_rho(mesh.n_vertex_slots(), std::numeric_limits<double>::infinity());
  mesh.for_each_constrained_facet([&](const auto& facet, int tag) {
    const auto it = spacing.find(tag);
    const double h = it == spacing.end() ? size : it->second;
    for (int v : facet) boundary_rho[static_cast<std::size_t>(v)] = std::min(boundary_rho[static_cast<std::size_t>(v)], h);
  });
  for (std::size_t v = 0; v < boundary_rho.size(); ++v)
    if (std::isfinite(boundary_rho[v])) mesh.set_rho(static_cast<int>(v), boundary_rho[v]);
  if (!laplace_inside) return LaplaceReport{};
  return solve_laplace_interior(mesh, options);
}

/// rho = the mean length of the edges at each vertex of a live element (each edge once), divided by
/// MeshTraits<Mesh>::kMeanEdgePerRho: the mesh's own grading. Sets has_rho.
template <class Mesh>
void set_input_density(Mesh& mesh) {
  const std::size_t n = mesh.n_vertex_slots();
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  for (const auto& [a, b] : detail::unique_edges(mesh)) {
    const double length = norm(sub(mesh.position(b), mesh.position(a)));
    for (int v : {a, b}) {
      sum[static_cast<std::size_t>(v)] += length;
      ++count[static_cast<std::size_t>(v)];
    }
  }
  for (std::size_t v = 0; v < n; ++v)
    if (count[v] > 0) mesh.set_rho(static_cast<int>(v), sum[v] / count[v] / MeshTraits<Mesh>::kMeanEdgePerRho);
  mesh.set_has_rho(true);
}

/// hmin, hmax and hgrad of `options` on the mesh's rho (every vertex of a live element).
template <class Mesh>
void apply_size_bounds(Mesh& mesh, const LengthDensityOptions& options) {
  const bool clamp = options.hmin > 0.0 || std::isfinite(options.hmax);
  if (!clamp && !(options.hgrad > 1.0)) return;
  const std::vector<std::uint8_t> live = detail::element_vertices_mask(mesh);
  std::vector<double> rho(live.size(), std::numeric_limits<double>::infinity());
  for (std::size_t v = 0; v < live.size(); ++v)
    if (live[v]) rho[v] = std::clamp(mesh.rho(static_cast<int>(v)), options.hmin, options.hmax);
  if (options.hgrad > 1.0) {
    const std::vector<std::pair<int, int>> edges = detail::unique_edges(mesh);
    std::vector<double> length(edges.size());
    for (std::size_t i = 0; i < edges.size(); ++i)
      length[i] = norm(sub(mesh.position(edges[i].second), mesh.position(edges[i].first)));
    detail::limit_gradation(rho, edges, length, options.hgrad);
  }
  for (std::size_t v = 0; v < live.size(); ++v)
    if (live[v]) mesh.set_rho(static_cast<int>(v), rho[v]);
}

/// Dispatches on options.source, then applies tag_size, hmin, hmax and hgrad (the file comment).
/// The report is empty (no unknowns) for the sources that solve nothing.
template <class Mesh>
LaplaceReport compute_density(Mesh& mesh, const LengthDensityOptions& options) {
  LaplaceReport report;
  switch (options.source) {
    case DensitySource::Boundary: report = compute_boundary_density(mesh, options.laplace, options.tag_size); break;
    case DensitySource::Input:
      set_input_density(mesh);
      apply_tag_sizes(mesh, options.tag_size);
      break;
    case DensitySource::Uniform:
      report = set_spacing_density(mesh, options.uniform_length, options.tag_size, !options.tag_size.empty(), options.laplace);
      break;
    case DensitySource::Analytic:
      set_density(mesh, options.analytic);
      apply_tag_sizes(mesh, options.tag_size);
      break;
    case DensitySource::Field:
      set_density_from_field(mesh, options.field_name);
      apply_tag_sizes(mesh, options.tag_size);
      break;
    case DensitySource::Carried:
      EVOMESH_ASSERT_MSG(mesh.has_rho(), "DensitySource::Carried needs a mesh that has rho");
      apply_tag_sizes(mesh, options.tag_size);
      break;
  }
  apply_size_bounds(mesh, options);
  return report;
}

}  // namespace evomesh
