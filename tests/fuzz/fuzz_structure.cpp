// libFuzzer target: valid meshes, structurally mutated, through what `info`, `refine` and `move` do
// with them (issue 24).
//
// The byte-level targets (fuzz_gmsh.cpp...) rarely get past the readers: a mutated byte breaks the
// syntax long before it breaks the geometry. This target mutates the mesh instead. Its custom
// mutator reads the input as a Gmsh file and, when it parses, applies 1 to 3 of
//   move a node      by 1e-12, 1e-3, 0.3, 1 or 3 times the length of an edge of an element that uses
//                    it, in a random direction (z = 0 in 2D): from a rounding-level nudge to an
//                    inversion or a fold over a neighbour;
//   flip an element  swap two of its vertices (an inverted element);
//   duplicate an element (a doubly covered element, non-manifold facets);
//   duplicate a node a new point at the coordinates of one, used by one element in its place (two
//                    coincident vertices, a slit);
//   delete an element (a hole, a dangling node, a pinched boundary);
//   retag a facet    another existing tag, 0 or a new one;
//   scale            every coordinate by 10^k, the mesh staying within [1e-30, 1e30];
// and writes it back as Gmsh 2.2 or 4.1 ASCII; input that does not parse gets LLVMFuzzerMutate.
//
// Each input is then run as the commands run a file, with an oracle at each step:
//   1. read_gmsh and the mesh builder of its dimension (from_data) refuse with an InputError, or the
//      command's input check (CheckOptions::input()) refuses the mesh: the command stops there;
//   2. info: mesh_info does not throw and says the mesh is valid (it passed the input check);
//   3. refine: the refine pipeline at a uniform rho of 0.7 times the mean edge length, with the size
//      guard at 20000 elements (its RequestError is a refusal), leaves a mesh the full checker passes;
//   4. move: on the mesh as built, one dynamic cycle (Jacobi) translating the first boundary tag by
//      5% of the bounding box diagonal, with the same guard; a failed move (cycle.run() false, the
//      command's exit 3) is a refusal, but the mesh must pass the full checker whatever happened.
// RequestError and InputError are refusals; an InternalError (EVOMESH_ASSERT), any other exception
// or a failed check is a bug and aborts through evomesh_fuzz::oracle_failed. No floating-point trap:
// ASan and UBSan come from the build flags.
#include "core2d/dynamic_cycle.h"
#include "core2d/mesh_info.h"
#include "core2d/pipeline.h"
#include "core3d/dynamic_cycle.h"
#include "core3d/mesh_info.h"
#include "core3d/pipeline.h"
#include "io/gmsh.h"
#include "tests/fuzz/fuzz_mesh_input.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

using evomesh::MeshData;

constexpr double kMaxElements = 20000.0;  // the size guard of refine and move: each input well under a second

// --- the mutator ---------------------------------------------------------------------------------

using Random = std::mt19937;

std::size_t pick(Random& random, std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(random); }

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

double max_abs_coordinate(const MeshData& mesh) {
  double m = 0.0;
  for (const auto& p : mesh.points)
    for (double x : p) m = std::max(m, std::fabs(x));
  return m;
}

// Two distinct corners of a random element, as their slots in mesh.elements; false for no element.
bool pick_corner_pair(const MeshData& mesh, Random& random, std::size_t& a, std::size_t& b) {
  const std::size_t n = mesh.n_elements();
  if (n == 0) return false;
  const std::size_t corners = static_cast<std::size_t>(mesh.dim + 1);
  const std::size_t e = pick(random, n);
  const std::size_t i = pick(random, corners), j = (i + 1 + pick(random, corners - 1)) % corners;
  a = e * corners + i;
  b = e * corners + j;
  return true;
}

bool move_node(MeshData& mesh, Random& random) {
  std::size_t a = 0, b = 0;
  if (!pick_corner_pair(mesh, random, a, b)) return false;
  const auto v = static_cast<std::size_t>(mesh.elements[a]);
  const auto w = static_cast<std::size_t>(mesh.elements[b]);
  static const double kFactors[] = {1e-12, 1e-3, 0.3, 1.0, 3.0};
  const double length = distance(mesh.points[v], mesh.points[w]) * kFactors[pick(random, 5)];
  std::normal_distribution<double> normal;
  std::array<double, 3> d{normal(random), normal(random), mesh.dim == 3 ? normal(random) : 0.0};
  const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(norm > 0.0) || !std::isfinite(length)) return false;
  for (int k = 0; k < 3; ++k) mesh.points[v][static_cast<std::size_t>(k)] += length * d[static_cast<std::size_t>(k)] / norm;
  return true;
}

bool flip_element(MeshData& mesh, Random& random) {
  std::size_t a = 0, b = 0;
  if (!pick_corner_pair(mesh, random, a, b)) return false;
  std::swap(mesh.elements[a], mesh.elements[b]);
  return true;
}

bool duplicate_element(MeshData& mesh, Random& random) {
  const std::size_t n = mesh.n_elements();
  if (n == 0) return false;
  const std::size_t corners = static_cast<std::size_t>(mesh.dim + 1);
  const std::size_t e = pick(random, n);
  for (std::size_t k = 0; k < corners; ++k) mesh.elements.push_back(mesh.elements[e * corners + k]);
  mesh.element_tags.push_back(mesh.element_tags[e]);
  for (evomesh::CellField& f : mesh.cell_fields)
    for (int c = 0; c < f.components; ++c) f.values.push_back(f.values[e * static_cast<std::size_t>(f.components) + static_cast<std::size_t>(c)]);
  return true;
}

bool delete_element(MeshData& mesh, Random& random) {
  const std::size_t n = mesh.n_elements();
  if (n <= 1) return false;
  const std::size_t corners = static_cast<std::size_t>(mesh.dim + 1);
  const std::size_t e = pick(random, n);
  const auto first = mesh.elements.begin() + static_cast<std::ptrdiff_t>(e * corners);
  mesh.elements.erase(first, first + static_cast<std::ptrdiff_t>(corners));
  mesh.element_tags.erase(mesh.element_tags.begin() + static_cast<std::ptrdiff_t>(e));
  for (evomesh::CellField& f : mesh.cell_fields) {
    const auto begin = f.values.begin() + static_cast<std::ptrdiff_t>(e * static_cast<std::size_t>(f.components));
    f.values.erase(begin, begin + f.components);
  }
  return true;
}

bool duplicate_node(MeshData& mesh, Random& random) {
  const std::size_t n = mesh.n_elements();
  if (n == 0) return false;
  const std::size_t corners = static_cast<std::size_t>(mesh.dim + 1);
  const std::size_t slot = pick(random, n) * corners + pick(random, corners);
  const auto v = static_cast<std::size_t>(mesh.elements[slot]);
  mesh.points.push_back(mesh.points[v]);
  if (!mesh.point_tags.empty()) mesh.point_tags.push_back(mesh.point_tags[v]);
  for (evomesh::PointField& f : mesh.point_fields)
    for (int c = 0; c < f.components; ++c) f.values.push_back(f.values[v * static_cast<std::size_t>(f.components) + static_cast<std::size_t>(c)]);
  mesh.elements[slot] = static_cast<std::int32_t>(mesh.points.size() - 1);
  return true;
}

bool retag_facet(MeshData& mesh, Random& random) {
  if (mesh.facet_tags.empty()) return false;
  int highest = 0;
  for (int t : mesh.facet_tags) highest = std::max(highest, t);
  const std::size_t f = pick(random, mesh.facet_tags.size());
  switch (pick(random, 3)) {
    case 0: mesh.facet_tags[f] = 0; break;
    case 1: mesh.facet_tags[f] = mesh.facet_tags[pick(random, mesh.facet_tags.size())]; break;
    default: mesh.facet_tags[f] = highest + 1; break;
  }
  return true;
}

bool scale_coordinates(MeshData& mesh, Random& random) {
  const double size = max_abs_coordinate(mesh);
  if (!(size > 0.0)) return false;
  const int k = std::uniform_int_distribution<int>(-30, 30)(random);
  const double factor = std::pow(10.0, k);
  if (!(size * factor <= 1e30) || !(size * factor >= 1e-30)) return false;
  for (auto& p : mesh.points)
    for (double& x : p) x *= factor;
  return true;
}

bool mutate_mesh(MeshData& mesh, Random& random) {
  bool changed = false;
  const std::size_t n = 1 + pick(random, 3);
  for (std::size_t m = 0; m < n; ++m) {
    switch (pick(random, 7)) {
      case 0: changed |= move_node(mesh, random); break;
      case 1: changed |= flip_element(mesh, random); break;
      case 2: changed |= duplicate_element(mesh, random); break;
      case 3: changed |= duplicate_node(mesh, random); break;
      case 4: changed |= delete_element(mesh, random); break;
      case 5: changed |= retag_facet(mesh, random); break;
      default: changed |= scale_coordinates(mesh, random); break;
    }
  }
  return changed;
}

// --- the run -------------------------------------------------------------------------------------

double mean_edge_length(const MeshData& mesh) {
  const std::size_t corners = static_cast<std::size_t>(mesh.dim + 1);
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t e = 0; e < mesh.n_elements(); ++e)
    for (std::size_t i = 0; i < corners; ++i)
      for (std::size_t j = i + 1; j < corners; ++j) {
        sum += distance(mesh.points[static_cast<std::size_t>(mesh.elements[e * corners + i])],
                        mesh.points[static_cast<std::size_t>(mesh.elements[e * corners + j])]);
        ++count;
      }
  return count == 0 ? 0.0 : sum / static_cast<double>(count);
}

double bounding_box_diagonal(const MeshData& mesh) {
  if (mesh.points.empty()) return 0.0;
  std::array<double, 3> low = mesh.points.front(), high = low;
  for (const auto& p : mesh.points)
    for (std::size_t k = 0; k < 3; ++k) {
      low[k] = std::min(low[k], p[k]);
      high[k] = std::max(high[k], p[k]);
    }
  return distance(low, high);
}

std::string check_after(const evomesh::core2d::TriMesh& mesh) { return evomesh::core2d::check_mesh(mesh).to_string(); }
std::string check_after(const evomesh::core3d::TetMesh& mesh) { return evomesh::core3d::check_mesh(mesh).to_string(); }
bool input_ok(const evomesh::core2d::TriMesh& mesh) { return evomesh::core2d::check_mesh(mesh, evomesh::core2d::CheckOptions::input()).ok(); }
bool input_ok(const evomesh::core3d::TetMesh& mesh) { return evomesh::core3d::check_mesh(mesh, evomesh::core3d::CheckOptions::input()).ok(); }

// Runs `step`; a refusal (RequestError, InputError) is false, a bug aborts naming `what`.
template <class Step>
bool run_step(const char* what, Step&& step) {
  try {
    step();
    return true;
  } catch (const evomesh::RequestError&) {
    return false;
  } catch (const evomesh::InputError&) {
    return false;
  } catch (const evomesh::InternalError& e) {
    evomesh_fuzz::oracle_failed(std::string(what) + ": internal error: " + e.what());
  } catch (const std::exception& e) {
    evomesh_fuzz::oracle_failed(std::string(what) + ": unexpected exception: " + e.what());
  }
}

template <class Mesh>
void run_commands(const Mesh& built, const MeshData& data) {
  if (!input_ok(built)) return;  // the command refuses it (apps/mesh_file.cpp, require_valid_input)

  evomesh::MeshInfo info;
  run_step("info", [&] { info = mesh_info(built); });
  if (!info.valid) evomesh_fuzz::oracle_failed("info says a mesh that passed the input check is invalid");

  const double rho = 0.7 * mean_edge_length(data);
  if (rho > 0.0 && std::isfinite(rho)) {
    Mesh mesh = built;
    const bool refined = run_step("refine", [&] {
      evomesh::PipelineOptions<Mesh> options = evomesh::refine_pipeline<Mesh>();
      options.rho.source = evomesh::DensitySource::Uniform;
      options.rho.uniform_length = rho;
      options.max_elements = kMaxElements;
      evomesh::Pipeline<Mesh>(mesh, options).run();
    });
    if (refined) {
      const std::string problems = check_after(mesh);
      if (!problems.empty()) evomesh_fuzz::oracle_failed("the refined mesh fails the checker:\n" + problems);
    }
  }

  if (info.tags.empty()) return;
  const double shift = 0.05 * bounding_box_diagonal(data);
  if (!(shift > 0.0) || !std::isfinite(shift)) return;
  Mesh mesh = built;
  run_step("move", [&] {
    evomesh::BoundaryMotion motion;
    motion.set(info.tags.begin()->first, evomesh::TagMotion::translation_by(shift, 0.0, 0.0));
    evomesh::DynamicCycleOptions<Mesh> options;
    options.motion.scheme = evomesh::MotionScheme::Jacobi;
    options.max_elements = kMaxElements;
    evomesh::DynamicCycle<Mesh> cycle(mesh, motion, 1, options);
    cycle.run();  // false: the move failed (exit 3), the mesh valid as before that sub-step
  });
  // Refused or failed, the mesh must still be a valid one.
  const std::string problems = check_after(mesh);
  if (!problems.empty()) evomesh_fuzz::oracle_failed("the mesh after move fails the checker:\n" + problems);
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size, unsigned int seed) {
  std::vector<std::string> warnings;
  MeshData mesh;
  try {
    mesh = evomesh::read_gmsh(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz-input", warnings);
  } catch (const evomesh::InputError&) {
    return LLVMFuzzerMutate(data, size, max_size);
  }
  if (mesh.dim != 2 && mesh.dim != 3) return LLVMFuzzerMutate(data, size, max_size);
  // The writer checks only what it writes: drop the reader's line numbers and file ids.
  mesh.point_lines.clear();
  mesh.element_lines.clear();
  mesh.facet_lines.clear();
  mesh.point_file_ids.clear();
  Random random(seed);
  if (!mutate_mesh(mesh, random)) return LLVMFuzzerMutate(data, size, max_size);
  std::string text;
  try {
    text = evomesh::gmsh_text(mesh, random() % 2 == 0 ? evomesh::GmshVersion::V22 : evomesh::GmshVersion::V41);
  } catch (const std::exception&) {
    return LLVMFuzzerMutate(data, size, max_size);
  }
  if (text.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, text.data(), text.size());
  return text.size();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  std::vector<std::string> warnings;
  MeshData data;
  try {
    data = evomesh::read_gmsh(std::string_view(reinterpret_cast<const char*>(bytes), size), "fuzz-input", warnings);
  } catch (const evomesh::InputError&) {
    return 0;
  }
  try {
    if (data.dim == 2) {
      const evomesh::core2d::TriMesh mesh = evomesh::core2d::TriMesh::from_data(data, warnings);
      run_commands(mesh, mesh.to_data());
    } else if (data.dim == 3) {
      const evomesh::core3d::TetMesh mesh = evomesh::core3d::TetMesh::from_data(data, warnings);
      run_commands(mesh, mesh.to_data());
    }
  } catch (const evomesh::InputError&) {
    return 0;
  }
  return 0;
}
