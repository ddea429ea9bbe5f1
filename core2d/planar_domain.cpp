#include "core2d/planar_domain.h"

#include "common/error.h"

#include <cmath>

namespace evomesh::core2d {

double DomainPiece::length() const {
  switch (kind) {
    case CurveKind::Segment: return (b - a).norm();
    case CurveKind::Circle: return std::fabs(sweep) * radius;
    case CurveKind::Polyline: {
      double l = 0;
      for (std::size_t i = 1; i < samples.size(); ++i) l += (samples[i] - samples[i - 1]).norm();
      return l;
    }
  }
  return 0;
}

Vec3 DomainPiece::at(double t) const {
  switch (kind) {
    case CurveKind::Segment:
      if (t == 1.0) return b;
      return a + t * (b - a);
    case CurveKind::Circle: {
      const double angle = angle0 + t * sweep;
      return Vec3(center[0] + radius * std::cos(angle), center[1] + radius * std::sin(angle), 0.0);
    }
    case CurveKind::Polyline: {
      // Arc-length parameter along the samples.
      const double target = t * length();
      double l = 0;
      for (std::size_t i = 1; i < samples.size(); ++i) {
        const double s = (samples[i] - samples[i - 1]).norm();
        if (l + s >= target || i + 1 == samples.size()) {
          const double u = s > 0 ? std::min(1.0, (target - l) / s) : 0.0;
          return samples[i - 1] + u * (samples[i] - samples[i - 1]);
        }
        l += s;
      }
      return samples.front();
    }
  }
  return a;
}

namespace {

DomainPiece segment(int tag, double x0, double y0, double x1, double y1) {
  DomainPiece p;
  p.tag = tag;
  p.kind = CurveKind::Segment;
  p.a = Vec3(x0, y0, 0);
  p.b = Vec3(x1, y1, 0);
  return p;
}

// A full circle traversed clockwise (a hole).
DomainPiece circle_hole(int tag, double cx, double cy, double r) {
  DomainPiece p;
  p.tag = tag;
  p.kind = CurveKind::Circle;
  p.center = Vec3(cx, cy, 0);
  p.radius = r;
  p.angle0 = 0.0;
  p.sweep = -2.0 * M_PI;
  return p;
}

std::vector<DomainPiece> box_loop(double x0, double y0, double x1, double y1, int left, int right, int bottom, int top) {
  return {segment(bottom, x0, y0, x1, y0), segment(right, x1, y0, x1, y1), segment(top, x1, y1, x0, y1), segment(left, x0, y1, x0, y0)};
}

}  // namespace

std::vector<std::string> builtin_domain_names() {
  return {"square", "disk-in-duct", "cylinder-channel", "notched-bar", "rotating-ellipse"};
}

PlanarDomain builtin_domain(const std::string& name) {
  PlanarDomain d;
  d.name = name;
  if (name == "square") {
    d.loops.push_back(box_loop(0, 0, 1, 1, 1, 2, 3, 3));
    d.tag_names = {{1, "left"}, {2, "right"}, {3, "walls"}};
    d.default_size = 0.05;
  } else if (name == "disk-in-duct") {
    d.loops.push_back(box_loop(0, 0, 8, 2, 1, 2, 3, 3));
    d.loops.push_back({circle_hole(4, 1, 1, 0.25)});
    d.tag_names = {{1, "inflow"}, {2, "outflow"}, {3, "walls"}, {4, "body"}};
    d.default_size = 0.1;
  } else if (name == "cylinder-channel") {
    d.loops.push_back(box_loop(0, 0, 2.2, 0.41, 1, 2, 3, 3));
    d.loops.push_back({circle_hole(4, 0.2, 0.2, 0.05)});
    d.tag_names = {{1, "inflow"}, {2, "outflow"}, {3, "walls"}, {4, "body"}};
    d.default_size = 0.02;
  } else if (name == "notched-bar") {
    // Upper edge from (4,1) to (0,1) with the notch (2.1,1) -> (2,0.9) -> (1.9,1).
    d.loops.push_back({segment(3, 0, 0, 4, 0), segment(2, 4, 0, 4, 1), segment(4, 4, 1, 2.1, 1), segment(4, 2.1, 1, 2, 0.9),
                       segment(4, 2, 0.9, 1.9, 1), segment(4, 1.9, 1, 0, 1), segment(1, 0, 1, 0, 0)});
    d.tag_names = {{1, "left"}, {2, "right"}, {3, "bottom"}, {4, "top"}};
    d.default_size = 0.05;
  } else if (name == "rotating-ellipse") {
    d.loops.push_back(box_loop(-2, -2, 2, 2, 1, 2, 3, 3));
    DomainPiece ellipse;
    ellipse.tag = 4;
    ellipse.kind = CurveKind::Polyline;
    const int n = 2048;
    for (int i = 0; i <= n; ++i) {
      const double t = -2.0 * M_PI * i / n;  // clockwise: a hole
      ellipse.samples.push_back(i == n ? ellipse.samples.front() : Vec3(0.6 * std::cos(t), 0.2 * std::sin(t), 0));
    }
    d.loops.push_back({ellipse});
    d.tag_names = {{1, "left"}, {2, "right"}, {3, "walls"}, {4, "body"}};
    d.default_size = 0.1;
  } else {
    std::string known;
    for (const std::string& n : builtin_domain_names()) known += (known.empty() ? "" : ", ") + n;
    throw RequestError("unknown domain '" + name + "' (built-in domains: " + known + ")");
  }
  return d;
}

}  // namespace evomesh::core2d
