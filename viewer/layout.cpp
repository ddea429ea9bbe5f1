#include "viewer/layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace evomesh::viewer {

Camera2D frame_2d(double x0, double y0, double x1, double y1, double width, double height, const Margins& m, double fill) {
  Camera2D cam;
  cam.width = width;
  cam.height = height;
  const double free_w = std::max(16.0, width - m.left - m.right), free_h = std::max(16.0, height - m.top - m.bottom);
  const double w = std::max(x1 - x0, 1e-12), h = std::max(y1 - y0, 1e-12);
  cam.zoom = fill * std::min(free_w / w, free_h / h);
  // the box's centre at the free area's centre: screen x = m.left + free_w / 2, y = m.top + free_h / 2
  const double sx = m.left + 0.5 * free_w, sy = m.top + 0.5 * free_h;
  cam.cx = 0.5 * (x0 + x1) - (sx - 0.5 * width) / cam.zoom;
  cam.cy = 0.5 * (y0 + y1) + (sy - 0.5 * height) / cam.zoom;
  return cam;
}

void frame_3d(Camera3D& cam, const Vec3d& lo, const Vec3d& hi, const Margins& m, double fill) {
  const double width = cam.width, height = cam.height;
  const double free_w = std::max(16.0, width - m.left - m.right), free_h = std::max(16.0, height - m.top - m.bottom);
  cam.target = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  Vec3d right, up, forward;
  cam.basis(right, up, forward);
  const double tan_y = std::tan(0.5 * cam.fov_y_deg * M_PI / 180.0);
  // the projection's horizontal extent is that of the whole viewport; the free area is a part of it
  const double tan_x = tan_y * width / height;
  const double limit_x = fill * tan_x * free_w / width, limit_y = fill * tan_y * free_h / height;
  double distance = 1e-9;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3d p{(corner & 1) ? hi[0] : lo[0], (corner & 2) ? hi[1] : lo[1], (corner & 4) ? hi[2] : lo[2]};
    const Vec3d r{p[0] - cam.target[0], p[1] - cam.target[1], p[2] - cam.target[2]};
    const double x = r[0] * right[0] + r[1] * right[1] + r[2] * right[2];
    const double y = r[0] * up[0] + r[1] * up[1] + r[2] * up[2];
    const double z = r[0] * forward[0] + r[1] * forward[1] + r[2] * forward[2];  // further from the eye when positive
    // |x| <= limit_x (d + z), and the corner in front of the near plane
    distance = std::max({distance, std::abs(x) / limit_x - z, std::abs(y) / limit_y - z, 1.05 * std::max(0.0, -z)});
  }
  cam.distance = distance;
  cam.pan_pixels(0.5 * (m.left - m.right), 0.5 * (m.top - m.bottom));
}

std::array<double, 2> default_orbit(const View3D& view) {
  if (!view.clip) return {35.0, 25.0};
  switch (std::clamp(view.clip_axis, 0, 2)) {
    case 0: return {0.0, 15.0};
    case 1: return {90.0, 15.0};
    default: return {35.0, 70.0};
  }
}

std::vector<double> nice_ticks(double lo, double hi, int max_ticks) {
  std::vector<double> ticks;
  if (!(std::isfinite(lo) && std::isfinite(hi))) return ticks;
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) return {lo};
  max_ticks = std::max(2, max_ticks);
  // the smallest step of 1, 2 or 5 times a power of ten that gives at most max_ticks ticks; a tick
  // is k * step, computed as k / (1 / step) below 1 so that 0.3 is 0.3
  const double bottom = std::pow(10.0, std::floor(std::log10((hi - lo) / max_ticks)));
  for (double power = bottom;; power *= 10.0)
    for (double f : {1.0, 2.0, 5.0}) {
      const double step = f * power;
      const double inverse = step < 1 ? std::round(1.0 / step) : 0.0;
      const long first = static_cast<long>(std::ceil(lo / step - 1e-9)), last = static_cast<long>(std::floor(hi / step + 1e-9));
      if (last - first + 1 > max_ticks) continue;
      for (long k = first; k <= last; ++k) ticks.push_back(inverse > 0 ? static_cast<double>(k) / inverse : static_cast<double>(k) * step);
      return ticks;
    }
}

std::string tick_label(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", value);
  return buf;
}

}  // namespace evomesh::viewer
