#include "viewer/scene3d.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <unordered_set>

namespace evomesh::viewer {

namespace {

using core3d::kFaceVertices;
using core3d::Point3;
using core3d::TetMesh;

// The six edges of a tetrahedron as local vertex pairs.
constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

void tet_range(const TetMesh& m, int t, int axis, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (int v : m.tet(t)) {
    const double x = m.point(v)[static_cast<std::size_t>(axis)];
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
}

}  // namespace

void build_scene_3d(const App& app, Scene3D& scene) {
  scene.faces.clear();
  scene.edges.clear();
  scene.highlight.clear();
  scene.n_surface_faces = scene.n_cut_tets = scene.n_cut_faces = 0;
  if (!app.mesh3d) return;
  const TetMesh& m = *app.mesh3d;
  const View3D& view = app.view3d;
  const int axis = std::clamp(view.clip_axis, 0, 2);
  const double c = app.clip_value();
  double lo = 0, hi = 1;
  app.value_range(lo, hi);
  std::map<int, Rgb> region_color;
  const bool by_region = app.color_by == ColorBy::Region || app.color_by == ColorBy::Tag;
  if (by_region)
    for (const LegendEntry& entry : app.legend())
      if (entry.region) region_color[entry.number] = entry.color;
  auto measure_color = [&](int t) { return by_region ? region_color[m.region(t)] : colormap((app.tet_value(t) - lo) / (hi - lo)); };

  // Which tetrahedra the plane cuts (by slot), and which lie wholly behind it.
  std::vector<char> cut, behind;
  if (view.clip) {
    cut.assign(m.n_tet_slots(), 0);
    behind.assign(m.n_tet_slots(), 0);
    for (int t = 0; t < static_cast<int>(m.n_tet_slots()); ++t) {
      if (m.is_deleted(t)) continue;
      double a = 0, b = 0;
      tet_range(m, t, axis, a, b);
      if (a <= c && c < b) {
        cut[static_cast<std::size_t>(t)] = 1;
        ++scene.n_cut_tets;
      } else if (b <= c) {
        behind[static_cast<std::size_t>(t)] = 1;
      }
    }
  }
  std::unordered_set<std::uint64_t> edges_done;
  auto add_edges = [&](int a, int b, int d) {
    for (auto [u, v] : {std::pair<int, int>{a, b}, {b, d}, {d, a}})
      if (edges_done.insert(edge_key(u, v)).second) scene.edges.line(m.point(u), m.point(v), kEdgeColor);
  };

  for (const core3d::BoundaryFace& bf : m.boundary_faces()) {
    if (bf.tet < 0 || m.is_deleted(bf.tet)) continue;
    if (view.clip && !behind[static_cast<std::size_t>(bf.tet)]) continue;
    // by region the surface too shows the regions; by tag always the tags
    const bool by_tag = app.color_by == ColorBy::Tag || (view.surface_by_tag && app.color_by != ColorBy::Region);
    const Rgb col = by_tag ? tag_color(bf.tag) : measure_color(bf.tet);
    scene.faces.triangle(m.point(bf.v[0]), m.point(bf.v[1]), m.point(bf.v[2]), col);
    if (app.show_edges) add_edges(bf.v[0], bf.v[1], bf.v[2]);
    ++scene.n_surface_faces;
  }
  if (view.clip)
    for (int t = 0; t < static_cast<int>(m.n_tet_slots()); ++t) {
      if (!cut[static_cast<std::size_t>(t)]) continue;
      const Rgb col = measure_color(t);
      const std::array<int, 4>& tv = m.tet(t);
      for (int i = 0; i < 4; ++i) {
        const int n = m.neighbours(t)[static_cast<std::size_t>(i)];
        if (core3d::is_tet(n) && cut[static_cast<std::size_t>(n)]) continue;
        const int a = tv[static_cast<std::size_t>(kFaceVertices[i][0])], b = tv[static_cast<std::size_t>(kFaceVertices[i][1])],
                  d = tv[static_cast<std::size_t>(kFaceVertices[i][2])];
        scene.faces.triangle(m.point(a), m.point(b), m.point(d), col);
        if (app.show_edges) add_edges(a, b, d);
        ++scene.n_cut_faces;
      }
    }

  const RecordedEvent* e = app.last_event();
  if (!app.show_highlight || !e || !e->resolved) return;
  for (std::size_t k = 0; k + 3 < e->cavity_xyz.size(); k += 4)
    for (int i = 0; i < 4; ++i)
      scene.highlight.triangle(e->cavity_xyz[k + static_cast<std::size_t>(kFaceVertices[i][0])], e->cavity_xyz[k + static_cast<std::size_t>(kFaceVertices[i][1])],
                               e->cavity_xyz[k + static_cast<std::size_t>(kFaceVertices[i][2])], kHighlightFill);
}

Camera2D pixel_camera(double width, double height) {
  Camera2D cam;
  cam.width = width;
  cam.height = height;
  cam.cx = 0.5 * width;
  cam.cy = 0.5 * height;
  cam.zoom = 1.0;
  return cam;
}

void build_overlay_3d(const App& app, const Camera3D& cam, Batch& overlay) {
  overlay.data.clear();
  const RecordedEvent* e = app.last_event();
  if (!app.mesh3d || !app.show_highlight || !e || !e->resolved) return;
  const Camera2D px = pixel_camera(cam.width, cam.height);
  // world point -> overlay pixel (y up)
  auto to_px = [&](const std::array<double, 3>& p, std::array<double, 2>& out) {
    double sx = 0, sy = 0;
    if (!cam.to_screen(p, sx, sy)) return false;
    out = {sx, cam.height - sy};
    return std::abs(sx) < 1e6 && std::abs(sy) < 1e6;
  };
  auto segment = [&](const std::array<double, 3>& a, const std::array<double, 3>& b, double width, Rgb col) {
    std::array<double, 2> pa{}, pb{};
    if (to_px(a, pa) && to_px(b, pb)) overlay.thick_line(pa, pb, width, px, col);
  };
  auto tet_edges = [&](const std::array<double, 3>* x, double width, Rgb col) {
    for (const auto& ed : kEdges) segment(x[ed[0]], x[ed[1]], width, col);
  };
  for (std::size_t k = 0; k + 3 < e->cavity_xyz.size(); k += 4) tet_edges(&e->cavity_xyz[k], 1.5, kHighlightOther);

  const auto& V = e->vertex_xyz;
  const auto& F = e->vertex_found;
  const std::array<double, 3> point{e->point[0], e->point[1], e->point[2]};
  std::array<double, 3> at = point;  // the point of interest
  const bool point_ok = std::isfinite(point[0]) && std::isfinite(point[1]) && std::isfinite(point[2]);
  auto mark = [&](const std::array<double, 3>& p, double size) {
    std::array<double, 2> q{};
    if (to_px(p, q)) overlay.square(q, size, px, kHighlight);
  };
  switch (e->kind) {
    case OperationKind::Insertion:
      if (!e->applied() && F[0] && F[1] && F[2] && F[3]) tet_edges(V.data(), 2.5, kHighlight);
      if (point_ok) {
        mark(point, 9.0);
        // the outline of the circumsphere: a circle of its radius in pixels at the point's depth
        Vec3d r, u, f;
        cam.basis(r, u, f);
        std::array<double, 2> c{}, side{};
        const std::array<double, 3> rim{point[0] + e->radius * r[0], point[1] + e->radius * r[1], point[2] + e->radius * r[2]};
        if (e->radius > 0 && to_px(point, c) && to_px(rim, side)) {
          const double radius_px = std::hypot(side[0] - c[0], side[1] - c[1]);
          if (radius_px < 4.0 * std::max(cam.width, cam.height)) overlay.circle(c, radius_px, 2.0, px, kHighlight);
        }
      }
      break;
    case OperationKind::BoundarySplit:
      if (F[0] && F[1]) segment(V[0], V[1], 4.0, kHighlight);
      if (F[2]) at = V[2];
      mark(at, 9.0);
      break;
    case OperationKind::Swap:
      if (F[0] && F[1] && F[2]) {
        // a 2-3 face swap: the face (three ids) and the vertex opposite it
        segment(V[0], V[1], 3.0, kHighlight);
        segment(V[1], V[2], 3.0, kHighlight);
        segment(V[2], V[0], 3.0, kHighlight);
        if (F[3]) mark(V[3], 8.0);
        at = {(V[0][0] + V[1][0] + V[2][0]) / 3, (V[0][1] + V[1][1] + V[2][1]) / 3, (V[0][2] + V[1][2] + V[2][2]) / 3};
      } else if (F[0] && F[1]) {
        // an edge removal: the edge removed (or the one that could not be)
        segment(V[0], V[1], 4.0, kHighlight);
        at = {0.5 * (V[0][0] + V[1][0]), 0.5 * (V[0][1] + V[1][1]), 0.5 * (V[0][2] + V[1][2])};
      } else if (point_ok) {
        mark(point, 8.0);
      }
      break;
    case OperationKind::Collapse:
      if (F[0] && F[1]) segment(V[0], V[1], 4.0, kHighlight);
      if (point_ok) mark(point, 8.0);
      break;
    case OperationKind::MoveSubstep:
    case OperationKind::Smooth:
      if (F[0] && F[1] && F[2] && F[3]) tet_edges(V.data(), 3.0, kHighlight);
      break;
  }
  const bool has_point = e->kind != OperationKind::MoveSubstep && e->kind != OperationKind::Smooth;
  std::array<double, 2> q{};
  if (has_point && std::isfinite(at[0]) && to_px(at, q)) overlay.circle(q, 16.0, 2.0, px, kHighlight);
}

}  // namespace evomesh::viewer
