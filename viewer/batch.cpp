#include "viewer/batch.h"

#include <cmath>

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

}  // namespace evomesh::viewer
