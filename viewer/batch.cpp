#include "viewer/batch.h"

#include <cmath>
#include <map>
#include <vector>

namespace evomesh::viewer {

void Batch::vertex(double x, double y, Rgb c) {
  data.insert(data.end(), {static_cast<float>(x), static_cast<float>(y), c.r, c.g, c.b});
}

void Batch::triangle(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c, Rgb col) {
  vertex(a[0], a[1], col);
  vertex(b[0], b[1], col);
  vertex(c[0], c[1], col);
}

void Batch::thick_line(const std::array<double, 2>& a, const std::array<double, 2>& b, double px, const Camera2D& cam, Rgb col) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], len = std::hypot(dx, dy);
  if (!(len > 0)) return;
  const double w = 0.5 * px / cam.zoom, nx = -dy / len * w, ny = dx / len * w;
  const std::array<double, 2> p0{a[0] + nx, a[1] + ny}, p1{a[0] - nx, a[1] - ny}, p2{b[0] - nx, b[1] - ny}, p3{b[0] + nx, b[1] + ny};
  triangle(p0, p1, p2, col);
  triangle(p0, p2, p3, col);
}

void Batch::square(const std::array<double, 2>& p, double px, const Camera2D& cam, Rgb col) {
  const double h = 0.5 * px / cam.zoom;
  triangle({p[0] - h, p[1] - h}, {p[0] + h, p[1] - h}, {p[0] + h, p[1] + h}, col);
  triangle({p[0] - h, p[1] - h}, {p[0] + h, p[1] + h}, {p[0] - h, p[1] + h}, col);
}

void Batch::circle(const std::array<double, 2>& c, double r, double px, const Camera2D& cam, Rgb col) {
  if (!(r > 0)) return;
  const int n = 96;
  for (int i = 0; i < n; ++i) {
    const double t0 = 2 * M_PI * i / n, t1 = 2 * M_PI * (i + 1) / n;
    thick_line({c[0] + r * std::cos(t0), c[1] + r * std::sin(t0)}, {c[0] + r * std::cos(t1), c[1] + r * std::sin(t1)}, px, cam, col);
  }
}

void Batch3D::vertex(const std::array<double, 3>& p, const std::array<double, 3>& n, Rgb c) {
  data.insert(data.end(), {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]), static_cast<float>(n[0]),
                           static_cast<float>(n[1]), static_cast<float>(n[2]), c.r, c.g, c.b});
}

void Batch3D::triangle(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c, Rgb col) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  std::array<double, 3> n{uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (len > 0) n = {n[0] / len, n[1] / len, n[2] / len};
  vertex(a, n, col);
  vertex(b, n, col);
  vertex(c, n, col);
}

void Batch3D::line(const std::array<double, 3>& a, const std::array<double, 3>& b, Rgb col) {
  vertex(a, {0, 0, 0}, col);
  vertex(b, {0, 0, 0}, col);
}

void build_batches(const App& app, const Camera2D& cam, Batch& faces, Batch& edges, Batch& highlight) {
  faces.data.clear();
  edges.data.clear();
  highlight.data.clear();
  if (!app.mesh) return;
  const core2d::TriMesh& m = *app.mesh;
  double lo = 0, hi = 1;
  const std::vector<double> values = app.face_values(lo, hi);
  // the categorical colourings: each region, each tag, its legend entry's colour
  std::map<int, Rgb> region_color, tag_color_2d;
  if (app.color_by == ColorBy::Region || app.color_by == ColorBy::Tag)
    for (const LegendEntry& entry : app.legend()) (entry.region ? region_color : tag_color_2d)[entry.number] = entry.color;
  for (core2d::FaceHandle f : m.faces()) {
    const double v = values[static_cast<std::size_t>(f.idx())];
    Rgb c = colormap((v - lo) / (hi - lo));
    if (app.color_by == ColorBy::Region) c = region_color[m.region(f)];
    if (app.color_by == ColorBy::Tag) c = kTagBackground;
    for (core2d::VertexHandle u : m.fv_range(f)) faces.vertex(m.point(u)[0], m.point(u)[1], c);
  }
  if (app.color_by == ColorBy::Tag)  // the boundary and interface edges in their tag's colour, over the edges
    m.for_each_constrained_facet([&](const std::array<int, 2>& v, int tag) {
      const auto& a = m.point(core2d::VertexHandle(v[0]));
      const auto& b = m.point(core2d::VertexHandle(v[1]));
      highlight.thick_line({a[0], a[1]}, {b[0], b[1]}, 4.0, cam, tag_color_2d[tag]);
    });
  if (app.show_edges)
    for (core2d::EdgeHandle e : m.edges()) {
      const core2d::HalfedgeHandle h = m.halfedge_handle(e, 0);
      const auto& a = m.point(m.from_vertex_handle(h));
      const auto& b = m.point(m.to_vertex_handle(h));
      edges.vertex(a[0], a[1], kEdgeColor);
      edges.vertex(b[0], b[1], kEdgeColor);
    }
  const RecordedEvent* e = app.last_event();
  if (!app.show_highlight || !e || !e->resolved) return;
  const Rgb fill{1.0f, 0.78f, 0.93f}, other{1.0f, 0.55f, 0.0f};
  const auto& V = e->vertex_xy;
  const auto& F = e->vertex_found;
  const std::array<double, 2> point{e->point[0], e->point[1]};
  for (std::size_t t = 0; t + 2 < e->cavity_xy.size(); t += 3) highlight.triangle(e->cavity_xy[t], e->cavity_xy[t + 1], e->cavity_xy[t + 2], fill);
  for (std::size_t t = 0; t + 2 < e->cavity_xy.size(); t += 3)
    for (int j = 0; j < 3; ++j) highlight.thick_line(e->cavity_xy[t + j], e->cavity_xy[t + (j + 1) % 3], 1.5, cam, other);
  // A locator ring around the point of interest, so that the operation is found in a large mesh.
  std::array<double, 2> at = point;
  if (e->kind == OperationKind::Swap && F[0] && F[1]) at = {0.5 * (V[0][0] + V[1][0]), 0.5 * (V[0][1] + V[1][1])};
  if (e->kind == OperationKind::BoundarySplit && F[2]) at = V[2];
  const bool has_point = e->kind != OperationKind::MoveSubstep && e->kind != OperationKind::Smooth;
  if (has_point) highlight.circle(at, 16.0 / cam.zoom, 2.0, cam, kHighlight);
  switch (e->kind) {
    case OperationKind::Insertion:
      highlight.circle(point, e->radius, 2.0, cam, kHighlight);
      highlight.square(point, 9.0, cam, kHighlight);
      break;
    case OperationKind::Collapse:
      if (F[0] && F[1]) highlight.thick_line(V[0], V[1], 4.0, cam, kHighlight);
      highlight.square(point, 8.0, cam, kHighlight);
      break;
    case OperationKind::Swap:
      if (F[0] && F[1] && F[2] && F[3]) {
        highlight.thick_line(V[0], V[2], 2.0, cam, other);
        highlight.thick_line(V[2], V[1], 2.0, cam, other);
        highlight.thick_line(V[1], V[3], 2.0, cam, other);
        highlight.thick_line(V[3], V[0], 2.0, cam, other);
        if (e->applied()) highlight.thick_line(V[2], V[3], 4.0, cam, kHighlight);
        else highlight.thick_line(V[0], V[1], 4.0, cam, kHighlight);
      } else if (F[0] && F[1]) {
        highlight.thick_line(V[0], V[1], 4.0, cam, kHighlight);
      }
      break;
    case OperationKind::BoundarySplit:
      if (F[0] && F[1]) highlight.thick_line(V[0], V[1], 4.0, cam, kHighlight);
      if (F[2]) highlight.square(V[2], 9.0, cam, kHighlight);
      else highlight.square(point, 9.0, cam, kHighlight);
      break;
    case OperationKind::MoveSubstep:
    case OperationKind::Smooth:
      if (F[0] && F[1] && F[2]) {
        highlight.triangle(V[0], V[1], V[2], fill);
        for (int j = 0; j < 3; ++j) highlight.thick_line(V[j], V[(j + 1) % 3], 3.0, cam, kHighlight);
      } else {
        // an applied sub-step: the boundary that moved
        for (core2d::EdgeHandle ed : m.edges()) {
          if (!m.is_boundary(ed)) continue;
          const core2d::HalfedgeHandle h = m.halfedge_handle(ed, 0);
          const auto& a = m.point(m.from_vertex_handle(h));
          const auto& b = m.point(m.to_vertex_handle(h));
          highlight.thick_line({a[0], a[1]}, {b[0], b[1]}, 3.0, cam, kHighlight);
        }
      }
      break;
  }
}

}  // namespace evomesh::viewer
