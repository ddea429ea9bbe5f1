#include "core3d/tet_mesher.h"

#include "common/error.h"
#include "common/predicates.h"
#include "core3d/box_mesh.h"
#include "core3d/pipeline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace evomesh::core3d {

namespace {


int cells_for(double length, double cell) { return std::max(1, static_cast<int>(std::ceil(length / cell - 1e-9))); }

// The six faces of a hexahedron with corners indexed alpha + 2 beta + 4 gamma in a right-handed
// frame (u, v, w), each ordered with its right-hand normal pointing out of the hexahedron:
// alpha = 0, alpha = 1, beta = 0, beta = 1, gamma = 0, gamma = 1.
constexpr int kHexFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};

// Splits hexahedra into tetrahedra (a centre vertex, each face by the diagonal through its smallest
// global index) into a MeshData.
class HexSplitter {
public:
  explicit HexSplitter(MeshData& data) : data_(data) {}

  // corners: the eight global vertex indices in the frame order; face_tags: per face (kHexFaces
  // order) the boundary tag, or 0 for an interior face.
  void add_hex(const std::array<int, 8>& corners, const std::array<int, 6>& face_tags) {
    Point3 centre = {0, 0, 0};
    for (int c : corners)
      for (int k = 0; k < 3; ++k) centre[at(k)] += data_.points[at(c)][at(k)] / 8;
    const int centre_index = static_cast<int>(data_.points.size());
    data_.points.push_back(centre);
    for (int f = 0; f < 6; ++f) {
      int q[4];
      for (int i = 0; i < 4; ++i) q[i] = corners[at(kHexFaces[f][i])];
      const int smallest = static_cast<int>(std::min_element(q, q + 4) - q);
      const int s = smallest % 2;  // the diagonal q[s] - q[s + 2]
      const int triangles[2][3] = {{q[s], q[s + 1], q[s + 2]}, {q[s], q[s + 2], q[(s + 3) % 4]}};
      for (const auto& tri : triangles) {
        // tri is outward for the hexahedron: (tri0, tri2, tri1, centre) is positive when the centre
        // lies inside (kFaceVertices: face 3 of a tetrahedron is (0 2 1), outward).
        const std::int32_t tet[4] = {tri[0], tri[2], tri[1], centre_index};
        EVOMESH_ASSERT_MSG(orient3d(data_.points[at(tet[0])].data(), data_.points[at(tet[1])].data(), data_.points[at(tet[2])].data(),
                                    data_.points[at(tet[3])].data()) == Orientation::Positive,
                           "a hexahedron of the initial grid is not star-shaped from its centre");
        data_.elements.insert(data_.elements.end(), tet, tet + 4);
        data_.element_tags.push_back(0);
        if (face_tags[at(f)] != 0) {
          data_.facets.insert(data_.facets.end(), {tri[0], tri[1], tri[2]});
          data_.facet_tags.push_back(face_tags[at(f)]);
        }
      }
    }
  }

private:
  MeshData& data_;
};

// The gnomonic offsets of an N-cell axis of a cube of half-side a: a tan(-pi/4 + i pi / (2N)), exact
// at the ends (+-a) and antisymmetric (0 in the middle for even N).
std::vector<double> gnomonic_offsets(int n, double a) {
  std::vector<double> g(at(n + 1));
  for (int i = 0; 2 * i <= n; ++i) {
    g[at(i)] = i == 0 ? -a : a * std::tan(-0.25 * M_PI + 0.5 * M_PI * i / n);
    g[at(n - i)] = -g[at(i)];
  }
  if (n % 2 == 0) g[at(n / 2)] = 0.0;
  return g;
}

// The longest side or diagonal of the quadrilaterals of the N x N equiangular grid of a sphere of
// radius r (one cube face; the six are congruent).
double longest_sphere_grid_edge(int n, double r) {
  const std::vector<double> g = gnomonic_offsets(n, 1.0);
  auto point = [&](int i, int j) {
    const double length = std::sqrt(1.0 + g[at(i)] * g[at(i)] + g[at(j)] * g[at(j)]);
    return Point3{r / length, r * g[at(i)] / length, r * g[at(j)] / length};
  };
  auto distance = [](const Point3& p, const Point3& q) {
    return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
  };
  double longest = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Point3 p00 = point(i, j), p10 = point(i + 1, j), p01 = point(i, j + 1), p11 = point(i + 1, j + 1);
      longest = std::max({longest, distance(p00, p10), distance(p00, p01), distance(p00, p11), distance(p10, p01)});
    }
  return longest;
}

// The smallest N >= 2 whose sphere grid has every quadrilateral side and diagonal at most `edge`.
int sphere_grid_size(double r, double edge) {
  int n = 2;
  while (longest_sphere_grid_edge(n, r) > edge) ++n;
  return n;
}

// The sphere-in-box multiblock grid (header essay).
MeshData sphere_in_box_data(const SolidDomain& d, double size, const std::map<int, double>& spacing, const MesherOptions& options) {
  const Point3 &lo = d.lo, &hi = d.hi, &c = d.sphere_center;
  const double r = d.sphere_radius;
  const double a = 0.5 * (hi[1] - lo[1]);
  if (!(hi[2] - lo[2] == 2 * a && c[1] == lo[1] + a && c[2] == lo[2] + a && r > 0 && r < a && c[0] - a > lo[0] && c[0] + a < hi[0]))
    throw RequestError("domain '" + d.name + "': the sphere-in-box grid needs equal y and z extents, the ball centred in them, "
                     "and the cube around the ball strictly inside the box");
  auto spacing_of = [&](int tag) {
    const auto it = spacing.find(tag);
    return it == spacing.end() ? size : it->second;
  };
  const double sphere_spacing = spacing_of(4);
  const int n = sphere_grid_size(r, options.sphere_edge_factor * sphere_spacing);
  const int layers = options.sphere_layers > 0 ? options.sphere_layers : std::max(1, static_cast<int>(std::lround((a - r) / sphere_spacing)));
  const double box_cell = std::max(options.initial_cell_factor * size, 2 * a / n);
  const int n_left = cells_for(c[0] - a - lo[0], box_cell);
  const int n_right = cells_for(hi[0] - c[0] - a, box_cell);

  const std::vector<double> g = gnomonic_offsets(n, a);
  // Global x nodes: left block [0, n_left], cube [n_left, n_left + n], right block after.
  std::vector<double> xs;
  for (int i = 0; i < n_left; ++i) xs.push_back(i == 0 ? lo[0] : lo[0] + (c[0] - a - lo[0]) * i / n_left);
  for (int i = 0; i <= n; ++i) xs.push_back(i == 0 ? c[0] - a : i == n ? c[0] + a : c[0] + g[at(i)]);
  for (int i = 1; i <= n_right; ++i) xs.push_back(i == n_right ? hi[0] : c[0] + a + (hi[0] - c[0] - a) * i / n_right);
  std::vector<double> ys(at(n + 1)), zs(at(n + 1));
  for (int i = 0; i <= n; ++i) {
    ys[at(i)] = i == 0 ? lo[1] : i == n ? hi[1] : c[1] + g[at(i)];
    zs[at(i)] = i == 0 ? lo[2] : i == n ? hi[2] : c[2] + g[at(i)];
  }
  const int nx = static_cast<int>(xs.size()) - 1;

  MeshData data;
  data.dim = 3;
  data.source = d.name;
  // Node (X, j, l, k): lattice node (xs[X], ys[j], zs[l]) at k == layers; for k < layers an O-grid
  // node on the ray from c through that cube-surface node. Dense index table, -1 until created.
  const std::size_t stride_k = at(layers + 1), stride_l = stride_k * at(n + 1), stride_j = stride_l * at(n + 1);
  std::vector<int> node_index(stride_j * at(nx + 1), -1);
  auto node = [&](int X, int j, int l, int k) {
    int& index = node_index[at(X) * stride_j + at(j) * stride_l + at(l) * stride_k + at(k)];
    if (index >= 0) return index;
    const Point3 p = {xs[at(X)], ys[at(j)], zs[at(l)]};
    Point3 q = p;
    if (k < layers) {
      const Point3 offset = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
      const double length = std::sqrt(offset[0] * offset[0] + offset[1] * offset[1] + offset[2] * offset[2]);
      const double radius = k == 0 ? r : r + (length - r) * k / layers;
      for (int i = 0; i < 3; ++i) q[at(i)] = c[at(i)] + radius * (offset[at(i)] / length);
    }
    index = static_cast<int>(data.points.size());
    data.points.push_back(q);
    return index;
  };
  // Create the lattice and O-grid nodes first, in a fixed order, so that the hexahedron centres
  // come after them (any order would do; this one keeps the surface vertices first).
  HexSplitter splitter(data);
  std::vector<std::array<int, 8>> hexes;
  std::vector<std::array<int, 6>> hex_tags;

  // Left and right blocks: frame (x, y, z).
  for (int X = 0; X < nx; ++X) {
    if (X >= n_left && X < n_left + n) continue;  // the cube
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < n; ++l) {
        std::array<int, 8> corners;
        for (int i = 0; i < 8; ++i) corners[at(i)] = node(X + (i & 1), j + ((i >> 1) & 1), l + ((i >> 2) & 1), layers);
        const std::array<int, 6> tags = {X == 0 ? 1 : 0, X + 1 == nx ? 2 : 0, j == 0 ? 3 : 0, j + 1 == n ? 3 : 0, l == 0 ? 3 : 0, l + 1 == n ? 3 : 0};
        hexes.push_back(corners);
        hex_tags.push_back(tags);
      }
  }
  // O-grid: face (axis, side) of the cube; frame (u, v, w) with w outward from the ball:
  // (e_first, e_second, +e_axis) on the + side, (e_second, e_first, -e_axis) on the - side.
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int first = side == 1 ? (axis + 1) % 3 : (axis + 2) % 3;
      const int second = side == 1 ? (axis + 2) % 3 : (axis + 1) % 3;
      for (int u = 0; u < n; ++u)
        for (int v = 0; v < n; ++v)
          for (int k = 0; k < layers; ++k) {
            std::array<int, 8> corners;
            for (int i = 0; i < 8; ++i) {
              int index[3];
              index[axis] = side * n;
              index[first] = u + (i & 1);
              index[second] = v + ((i >> 1) & 1);
              corners[at(i)] = node(n_left + index[0], index[1], index[2], k + ((i >> 2) & 1));
            }
            const std::array<int, 6> tags = {0, 0, 0, 0, k == 0 ? 4 : 0, k + 1 == layers && axis != 0 ? 3 : 0};
            hexes.push_back(corners);
            hex_tags.push_back(tags);
          }
    }
  for (std::size_t h = 0; h < hexes.size(); ++h) splitter.add_hex(hexes[h], hex_tags[h]);
  return data;
}

}  // namespace

double target_size(const SolidDomain& domain, const MesherOptions& options) {
  if (!(options.size >= 0 && std::isfinite(options.size))) throw RequestError("the target size must be positive and finite (0: the domain's default)");
  return options.size > 0 ? options.size : domain.default_size;
}

std::map<int, double> tag_spacings(const SolidDomain& domain, const MesherOptions& options) {
  const double size = target_size(domain, options);
  if (!(options.boundary_size >= 0 && std::isfinite(options.boundary_size)))
    throw RequestError("the boundary size must be positive and finite (0: the target size)");
  const double boundary = options.boundary_size > 0 ? options.boundary_size : size;
  std::map<int, double> spacing;
  for (const auto& [tag, name] : domain.tag_names) spacing[tag] = boundary;
  for (const auto& [tag, h] : options.tag_size) {
    if (!(h > 0 && std::isfinite(h))) throw RequestError("the size of tag " + std::to_string(tag) + " must be positive and finite");
    if (!domain.tag_names.count(tag)) throw RequestError("domain '" + domain.name + "' has no tag " + std::to_string(tag));
    spacing[tag] = h;
  }
  return spacing;
}

TetMesh build_initial_mesh(const SolidDomain& domain, double size, const std::map<int, double>& spacing, const MesherOptions& options) {
  if (!(size > 0 && std::isfinite(size))) throw RequestError("the target size must be positive and finite");
  for (const auto& [tag, h] : spacing)
    if (!(h > 0 && std::isfinite(h))) throw RequestError("the spacing of tag " + std::to_string(tag) + " must be positive and finite");
  if (!(options.initial_cell_factor > 0 && options.sphere_edge_factor > 0 && options.sphere_layers >= 0))
    throw RequestError("initial_cell_factor and sphere_edge_factor must be positive, sphere_layers not negative");
  MeshData data;
  if (domain.kind == SolidKind::Box) {
    BoxOptions box;
    box.x0 = domain.lo[0];
    box.y0 = domain.lo[1];
    box.z0 = domain.lo[2];
    box.x1 = domain.hi[0];
    box.y1 = domain.hi[1];
    box.z1 = domain.hi[2];
    const double cell = options.initial_cell_factor * size;
    box.nx = cells_for(box.x1 - box.x0, cell);
    box.ny = cells_for(box.y1 - box.y0, cell);
    box.nz = cells_for(box.z1 - box.z0, cell);
    data = make_box_data(box);
  } else {
    data = sphere_in_box_data(domain, size, spacing, options);
  }
  data.tag_names = domain.tag_names;
  std::vector<std::string> warnings;
  TetMesh mesh = TetMesh::from_data(data, warnings);
  EVOMESH_ASSERT_MSG(warnings.empty(), warnings.front());
  for (const auto& [tag, shape] : domain.surfaces) mesh.set_surface(tag, shape);
  return mesh;
}

LaplaceReport set_mesher_density(TetMesh& mesh, double size, const std::map<int, double>& spacing, const MesherOptions& options) {
  return set_spacing_density(mesh, size, spacing, options.rho_from_boundary, options.laplace);
}

TetMesh mesh_domain(const SolidDomain& domain, const MesherOptions& options, OperationObserver* observer, MesherReport* report) {
  const double size = target_size(domain, options);
  const std::map<int, double> spacing = tag_spacings(domain, options);
  TetMesh mesh = build_initial_mesh(domain, size, spacing, options);
  MesherReport local;
  local.n_initial_vertices = mesh.n_vertices();
  local.n_initial_tets = mesh.n_tets();
  local.laplace = set_mesher_density(mesh, size, spacing, options);
  if (options.enrich) {
    Enricher enricher(mesh, options.enrichment, observer);
    enricher.run();
    local.n_insertions = enricher.n_insertions();
    local.n_boundary_splits = enricher.n_boundary_splits();
    local.n_refused = enricher.n_refused();
    if (const SliverRemover* slivers = enricher.sliver_remover()) {
      local.n_sliver_edge_removals = slivers->n_edge_removals();
      local.n_sliver_face_swaps = slivers->n_face_swaps();
      local.n_sliver_insertions = slivers->n_insertions();
    }
    mesh.compact();
    if (options.coarsen_to_rho) {  // step 5: the mesh at rho where the initial grid was finer
      PipelineOptions<TetMesh> again;
      again.stages = {PipelineStage::Coarsen, PipelineStage::Swap, PipelineStage::Enrich};
      again.enrichment = options.enrichment;
      for (int pass = 0; pass < std::max(1, options.coarsen_passes); ++pass) {
        const double before = static_cast<double>(mesh.n_tets());
        Pipeline<TetMesh> pipeline(mesh, again, observer);
        pipeline.run();
        const PipelineRecord totals = pipeline.totals();
        local.n_collapses += totals.collapses;
        local.n_insertions += totals.insertions;
        local.n_boundary_splits += totals.boundary_splits;
        local.n_refused += totals.refused;
        if (std::abs(static_cast<double>(mesh.n_tets()) - before) < 0.02 * before) break;
      }
    }
  }
  if (report) *report = local;
  return mesh;
}

}  // namespace evomesh::core3d
