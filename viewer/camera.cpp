#include "viewer/camera.h"

#include <algorithm>
#include <cmath>

namespace evomesh::viewer {

void Camera2D::fit(double x0, double y0, double x1, double y1, double fill) {
  cx = 0.5 * (x0 + x1);
  cy = 0.5 * (y0 + y1);
  const double w = std::max(x1 - x0, 1e-12), h = std::max(y1 - y0, 1e-12);
  zoom = fill * std::min(width / w, height / h);
}

std::array<double, 2> Camera2D::to_screen(double x, double y) const {
  return {0.5 * width + (x - cx) * zoom, 0.5 * height - (y - cy) * zoom};
}

std::array<double, 2> Camera2D::to_world(double sx, double sy) const {
  return {cx + (sx - 0.5 * width) / zoom, cy - (sy - 0.5 * height) / zoom};
}

void Camera2D::pan_pixels(double dx, double dy) {
  cx -= dx / zoom;
  cy += dy / zoom;
}

void Camera2D::zoom_at(double sx, double sy, double factor) {
  const auto before = to_world(sx, sy);
  zoom = std::clamp(zoom * factor, 1e-6, 1e12);
  const auto after = to_world(sx, sy);
  cx += before[0] - after[0];
  cy += before[1] - after[1];
}

std::array<float, 16> Camera2D::matrix() const {
  const double sx = 2.0 * zoom / width, sy = 2.0 * zoom / height;
  std::array<float, 16> m{};
  m[0] = static_cast<float>(sx);
  m[5] = static_cast<float>(sy);
  m[10] = 1.0f;
  m[12] = static_cast<float>(-cx * sx);
  m[13] = static_cast<float>(-cy * sy);
  m[15] = 1.0f;
  return m;
}

}  // namespace evomesh::viewer

namespace evomesh::viewer {

namespace {

constexpr double kDeg = M_PI / 180.0;

Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

void Camera3D::fit(const Vec3d& lo, const Vec3d& hi, double fill) {
  target = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  const Vec3d d = sub(hi, lo);
  const double radius = std::max(0.5 * std::sqrt(dot(d, d)), 1e-12);
  // the sphere of `radius` seen under the half angle asin(radius / distance) fills `fill` of the
  // half field of view of the shorter side
  const double half_fov_y = 0.5 * fov_y_deg * kDeg;
  const double half_fov_x = std::atan(std::tan(half_fov_y) * width / std::max(height, 1.0));
  const double half = fill * std::min(half_fov_x, half_fov_y);
  distance = radius / std::sin(half);
}

void Camera3D::reset(const Vec3d& lo, const Vec3d& hi) {
  yaw_deg = 35.0;
  pitch_deg = 25.0;
  fit(lo, hi);
}

Vec3d Camera3D::eye() const {
  const double y = yaw_deg * kDeg, p = pitch_deg * kDeg;
  return {target[0] + distance * std::cos(p) * std::cos(y), target[1] + distance * std::cos(p) * std::sin(y),
          target[2] + distance * std::sin(p)};
}

void Camera3D::basis(Vec3d& right, Vec3d& up, Vec3d& forward) const {
  const double y = yaw_deg * kDeg, p = pitch_deg * kDeg;
  forward = {-std::cos(p) * std::cos(y), -std::cos(p) * std::sin(y), -std::sin(p)};
  right = {-std::sin(y), std::cos(y), 0.0};  // forward x z, normalized (|pitch| < 90)
  up = {right[1] * forward[2] - right[2] * forward[1], right[2] * forward[0] - right[0] * forward[2],
        right[0] * forward[1] - right[1] * forward[0]};
}

void Camera3D::orbit_pixels(double dx, double dy) {
  yaw_deg = std::fmod(yaw_deg - 0.4 * dx, 360.0);
  pitch_deg = std::clamp(pitch_deg + 0.4 * dy, -89.0, 89.0);
}

double Camera3D::pixel_size() const { return 2.0 * distance * std::tan(0.5 * fov_y_deg * kDeg) / std::max(height, 1.0); }

void Camera3D::pan_pixels(double dx, double dy) {
  Vec3d r, u, f;
  basis(r, u, f);
  const double s = pixel_size();
  for (int i = 0; i < 3; ++i) target[static_cast<std::size_t>(i)] += s * (-dx * r[static_cast<std::size_t>(i)] + dy * u[static_cast<std::size_t>(i)]);
}

void Camera3D::zoom(double factor) { distance = std::clamp(distance / factor, 1e-9, 1e12); }

std::array<float, 16> Camera3D::view_matrix() const {
  Vec3d r, u, f;
  basis(r, u, f);
  const Vec3d e = eye();
  std::array<float, 16> m{};
  // rows: right, up, -forward (OpenGL eye space looks down -z)
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    m[4 * k + 0] = static_cast<float>(r[k]);
    m[4 * k + 1] = static_cast<float>(u[k]);
    m[4 * k + 2] = static_cast<float>(-f[k]);
  }
  m[12] = static_cast<float>(-dot(r, e));
  m[13] = static_cast<float>(-dot(u, e));
  m[14] = static_cast<float>(dot(f, e));
  m[15] = 1.0f;
  return m;
}

std::array<float, 16> Camera3D::projection_matrix() const {
  const double t = 1.0 / std::tan(0.5 * fov_y_deg * kDeg), aspect = width / std::max(height, 1.0);
  const double n = near_plane(), fa = far_plane();
  std::array<float, 16> m{};
  m[0] = static_cast<float>(t / aspect);
  m[5] = static_cast<float>(t);
  m[10] = static_cast<float>(-(fa + n) / (fa - n));
  m[11] = -1.0f;
  m[14] = static_cast<float>(-2.0 * fa * n / (fa - n));
  return m;
}

std::array<float, 16> Camera3D::matrix() const {
  const std::array<float, 16> p = projection_matrix(), v = view_matrix();
  std::array<float, 16> m{};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += static_cast<double>(p[static_cast<std::size_t>(4 * k + r)]) * v[static_cast<std::size_t>(4 * c + k)];
      m[static_cast<std::size_t>(4 * c + r)] = static_cast<float>(s);
    }
  return m;
}

double Camera3D::depth(const Vec3d& p) const {
  Vec3d r, u, f;
  basis(r, u, f);
  return dot(sub(p, eye()), f);
}

bool Camera3D::to_screen(const Vec3d& p, double& sx, double& sy) const {
  Vec3d r, u, f;
  basis(r, u, f);
  const Vec3d d = sub(p, eye());
  const double z = dot(d, f);
  if (!(z > near_plane())) return false;
  const double focal = 0.5 * height / std::tan(0.5 * fov_y_deg * kDeg);  // pixels
  sx = 0.5 * width + focal * dot(d, r) / z;
  sy = 0.5 * height - focal * dot(d, u) / z;
  return std::isfinite(sx) && std::isfinite(sy);
}

}  // namespace evomesh::viewer
