#include "core2d/field_transfer.h"

#include "common/error.h"
#include "core2d/point_location.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh::core2d {

namespace {

struct Weights {
  VertexHandle v[3];
  double w[3] = {0, 0, 0};
};

Weights barycentric(const TriMesh& m, FaceHandle f, const Vec3& p) {
  Weights r;
  int k = 0;
  for (VertexHandle v : m.fv_range(f)) r.v[k++] = v;
  const Vec3 &a = m.point(r.v[0]), &b = m.point(r.v[1]), &c = m.point(r.v[2]);
  const double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  r.w[0] = ((b[0] - p[0]) * (c[1] - p[1]) - (b[1] - p[1]) * (c[0] - p[0])) / area;
  r.w[1] = ((c[0] - p[0]) * (a[1] - p[1]) - (c[1] - p[1]) * (a[0] - p[0])) / area;
  r.w[2] = 1.0 - r.w[0] - r.w[1];
  return r;
}

// The nearest point of the old boundary: weights along the nearest boundary edge.
Weights nearest_boundary(const TriMesh& m, const Vec3& p) {
  Weights best;
  double best_d = std::numeric_limits<double>::infinity();
  for (HalfedgeHandle h : m.halfedges()) {
    if (!m.is_boundary(h)) continue;
    const VertexHandle a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
    const Vec3 d = m.point(b) - m.point(a);
    const double t = std::clamp(((p - m.point(a)) | d) / (d | d), 0.0, 1.0);
    const double dist = (p - (m.point(a) + t * d)).norm();
    if (dist < best_d) {
      best_d = dist;
      best.v[0] = a;
      best.v[1] = b;
      best.v[2] = a;
      best.w[0] = 1 - t;
      best.w[1] = t;
      best.w[2] = 0;
    }
  }
  return best;
}

// A coarse grid of the old mesh's faces (one face per cell, by centroid): a start for walks that a
// hole or a concave boundary blocks from the previous vertex's triangle.
class FaceGrid {
public:
  explicit FaceGrid(const TriMesh& m) {
    lo_[0] = lo_[1] = std::numeric_limits<double>::infinity();
    hi_[0] = hi_[1] = -std::numeric_limits<double>::infinity();
    for (VertexHandle v : m.vertices())
      for (int c = 0; c < 2; ++c) {
        lo_[c] = std::min(lo_[c], m.point(v)[c]);
        hi_[c] = std::max(hi_[c], m.point(v)[c]);
      }
    n_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(m.n_faces())) / 2));
    cells_.assign(static_cast<std::size_t>(n_ * n_), FaceHandle());
    for (FaceHandle f : m.faces()) {
      Vec3 c(0, 0, 0);
      for (VertexHandle v : m.fv_range(f)) c += m.point(v) / 3.0;
      cells_[cell(c)] = f;
    }
  }
  FaceHandle near(const Vec3& p) const {
    const std::size_t i = cell(p);
    if (cells_[i].is_valid()) return cells_[i];
    for (const FaceHandle& f : cells_)
      if (f.is_valid()) return f;
    return FaceHandle();
  }

private:
  std::size_t cell(const Vec3& p) const {
    int k[2];
    for (int c = 0; c < 2; ++c) {
      const double span = hi_[c] - lo_[c];
      k[c] = span > 0 ? std::clamp(static_cast<int>((p[c] - lo_[c]) / span * n_), 0, n_ - 1) : 0;
    }
    return static_cast<std::size_t>(k[1] * n_ + k[0]);
  }
  double lo_[2], hi_[2];
  int n_ = 1;
  std::vector<FaceHandle> cells_;
};

}  // namespace

TransferReport transfer_fields(const TriMesh& from, TriMesh& to, const std::vector<std::string>& names) {
  std::vector<int> source, target;
  for (int i = 0; i < from.n_fields(); ++i) {
    const FieldInfo& info = from.field_info(i);
    if (!names.empty() && std::find(names.begin(), names.end(), info.name) == names.end()) continue;
    source.push_back(i);
    int j = to.find_field(info.name);
    if (j < 0) j = to.add_field(info);
    target.push_back(j);
  }
  for (const std::string& n : names)
    if (from.find_field(n) < 0) throw InputError("", 0, "no field '" + n + "' to transfer");
  TransferReport report;
  const FaceGrid grid(from);
  FaceHandle start = *from.faces_begin();
  std::uint32_t seed = 0;
  for (VertexHandle v : to.vertices()) {
    const Vec3& p = to.point(v);
    Location loc = locate_point(from, p, start, seed++);
    if (loc.kind == LocationKind::Outside) loc = locate_point(from, p, grid.near(p), seed++);
    if (loc.kind == LocationKind::Outside) {
      // Both walks blocked by holes or concave boundaries: scan (exact, rare).
      for (FaceHandle f : from.faces()) {
        const Weights t = barycentric(from, f, p);
        if (t.w[0] >= 0 && t.w[1] >= 0 && t.w[2] >= 0) {
          loc.kind = LocationKind::InFace;
          loc.face = f;
          break;
        }
      }
    }
    Weights w;
    if (loc.kind == LocationKind::Outside) {
      w = nearest_boundary(from, p);
      ++report.outside;
    } else {
      w = barycentric(from, loc.face, p);
      for (double& x : w.w) x = std::max(0.0, x);
      const double sum = w.w[0] + w.w[1] + w.w[2];
      for (double& x : w.w) x /= sum;
      start = loc.face;
      ++report.located;
    }
    double rho = 0;
    for (int k = 0; k < 3; ++k) rho += w.w[k] * from.rho(w.v[k]);
    if (from.has_rho()) to.set_rho(v, rho);
    for (std::size_t i = 0; i < source.size(); ++i) {
      Vec3 x(0, 0, 0);
      for (int k = 0; k < 3; ++k) x += w.w[k] * from.field(w.v[k], source[i]);
      to.field(v, target[i]) = x;
    }
  }
  if (from.has_rho()) to.set_has_rho(true);
  return report;
}

}  // namespace evomesh::core2d
