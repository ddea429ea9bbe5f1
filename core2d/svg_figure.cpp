#include "core2d/svg_figure.h"

#include "common/element_quality.h"
#include "common/error.h"
#include "io/format_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <map>

namespace evomesh::core2d {

namespace {

// matplotlib's viridis at t = 0, 1/8, ..., 1.
constexpr std::uint8_t kViridis[9][3] = {{68, 1, 84},    {72, 40, 120},  {62, 73, 137},   {49, 104, 142}, {38, 130, 142},
                                         {31, 158, 137}, {53, 183, 121}, {110, 206, 88}, {253, 231, 37}};

// Okabe-Ito without black (black is tag 0): distinguishable by colour-blind readers.
constexpr const char* kTagColours[7] = {"#d55e00", "#0072b2", "#009e73", "#cc79a7", "#e69f00", "#56b4e9", "#f0e442"};

constexpr const char* kStrokeColour = "#2b2b2b";
constexpr const char* kNoneFill = "#eeeeee";
constexpr const char* kNaNFill = "#bfbfbf";
constexpr double kMinAngleScaleDeg = 60.0;
constexpr double kTitleHeight = 28.0;
constexpr double kPanelWidth = 96.0;  // colour bar, its ticks and its label
constexpr double kBarWidth = 16.0;
constexpr double kLegendRow = 18.0;

std::string hex(const std::array<std::uint8_t, 3>& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

/// Pixels with two decimals; tiny values as 0 so that no "-0.00" appears.
std::string px(double v) {
  if (std::fabs(v) < 0.005) v = 0.0;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

/// Text content: XML-escaped, control characters (not allowed in XML 1.0) replaced by '?'.
std::string text(const std::string& s) {
  std::string clean = s;
  for (char& c : clean)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  return io_detail::xml_escape(clean);
}

const char* tag_colour(int tag) {
  if (tag == 0) return "#000000";
  const long long t = tag < 0 ? -static_cast<long long>(tag) : tag;
  return kTagColours[(t - 1) % 7];
}

/// Width of a legend label in pixels at font size 11 (an estimate: no font metrics here).
double label_width(const std::string& s) { return 6.2 * static_cast<double>(s.size()); }

struct LegendItem {
  int tag;
  std::string label;
  double x, y;  // start of the sample line, baseline of the row
};

}  // namespace

std::array<std::uint8_t, 3> viridis(double t) {
  if (!(t > 0.0)) t = 0.0;  // NaN too
  if (t > 1.0) t = 1.0;
  const double s = t * 8.0;
  const int k = std::min(static_cast<int>(s), 7);
  const double w = s - k;
  std::array<std::uint8_t, 3> c{};
  for (int i = 0; i < 3; ++i) {
    const double v = (1.0 - w) * kViridis[k][i] + w * kViridis[k + 1][i];
    c[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(std::lround(v));
  }
  return c;
}

std::string viridis_hex(double t) { return hex(viridis(t)); }

std::string svg_text(const TriMesh& mesh, const SvgOptions& options) {
  EVOMESH_ASSERT_MSG(options.width_px > 0 && std::isfinite(options.width_px), "the figure needs a positive width");
  const bool field = options.colouring == SvgColouring::FaceField;
  if (field) EVOMESH_ASSERT_MSG(options.face_field.size() >= mesh.n_faces(), "face_field needs one value per face index");

  // Per face a value in [0, 1] of the colour scale (NaN: no value), and the scale's ends for the bar.
  double lo = 0.0, hi = kMinAngleScaleDeg;
  if (field) {
    lo = options.field_min;
    hi = options.field_max;
    if (std::isnan(lo) || std::isnan(hi)) {
      double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
      for (FaceHandle f : mesh.faces()) {
        const double v = options.face_field[static_cast<std::size_t>(f.idx())];
        if (!std::isfinite(v)) continue;
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
      }
      if (vmin > vmax) vmin = vmax = 0.0;
      if (std::isnan(lo)) lo = vmin;
      if (std::isnan(hi)) hi = vmax;
    }
  }
  auto scale_position = [&](double v) {
    if (std::isnan(v)) return v;
    if (!(hi > lo)) return 0.5;
    return std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
  };

  // Bounding box of the live vertices.
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  for (VertexHandle v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    xmin = std::min(xmin, p[0]);
    xmax = std::max(xmax, p[0]);
    ymin = std::min(ymin, p[1]);
    ymax = std::max(ymax, p[1]);
  }
  if (xmin > xmax) {  // no vertex: an empty unit box
    xmin = ymin = 0.0;
    xmax = ymax = 1.0;
  }
  const std::array<double, 4>& window = options.window;
  const bool windowed = !std::isnan(window[0]);
  if (windowed) {
    EVOMESH_ASSERT_MSG(window[2] > window[0] && window[3] > window[1], "an SVG window has xmin < xmax and ymin < ymax");
    xmin = window[0];
    ymin = window[1];
    xmax = window[2];
    ymax = window[3];
  }
  // Whether the box of points lies wholly outside the window (never without one).
  auto outside = [&](std::initializer_list<Point3> points) {
    if (!windowed) return false;
    double lx = std::numeric_limits<double>::infinity(), ly = lx, hx = -lx, hy = -lx;
    for (const Point3& q : points) {
      lx = std::min(lx, q[0]);
      hx = std::max(hx, q[0]);
      ly = std::min(ly, q[1]);
      hy = std::max(hy, q[1]);
    }
    return hx < xmin || lx > xmax || hy < ymin || ly > ymax;
  };
  double box_w = xmax - xmin, box_h = ymax - ymin;
  if (!(box_w > 0)) box_w = box_h > 0 ? box_h : 1.0;

  // Boundary edges by tag, in tag order then edge order.
  std::map<int, std::vector<EdgeHandle>> boundary;
  for (EdgeHandle e : mesh.edges())
    if (mesh.is_boundary(e)) boundary[mesh.tag(e)].push_back(e);

  const double W = options.width_px, m = options.margin_px;
  const bool bar = options.colour_bar && options.colouring != SvgColouring::None;
  const double title_h = options.title.empty() ? 0.0 : kTitleHeight;
  const double panel_w = bar ? kPanelWidth : 0.0;
  const double plot_x0 = m, plot_y0 = m + title_h;
  const double plot_w = std::max(W - 2 * m - panel_w, 1.0);
  const double scale = plot_w / box_w;
  const double plot_h = box_h * scale;
  auto X = [&](double x) { return plot_x0 + (x - xmin) * scale; };
  auto Y = [&](double y) { return plot_y0 + (ymax - y) * scale; };

  std::vector<LegendItem> legend;
  double legend_h = 0.0;
  if (options.tag_legend && !boundary.empty()) {
    double x = plot_x0, y = plot_y0 + plot_h + 8.0 + 12.0;
    for (const auto& [tag, edges] : boundary) {
      auto name = mesh.tag_names().find(tag);
      std::string label = tag == 0 ? "untagged" : "tag " + std::to_string(tag);
      if (name != mesh.tag_names().end() && !name->second.empty()) label += " " + name->second;
      label += " (" + std::to_string(edges.size()) + ")";
      const double item_w = 18.0 + 6.0 + label_width(label) + 16.0;
      if (x > plot_x0 && x + item_w > plot_x0 + plot_w) {
        x = plot_x0;
        y += kLegendRow;
      }
      legend.push_back({tag, label, x, y});
      x += item_w;
    }
    legend_h = 8.0 + kLegendRow * (1.0 + (legend.back().y - legend.front().y) / kLegendRow);
  }

  const double bar_x = W - m - panel_w + 12.0, bar_top = plot_y0 + 16.0;
  const double bar_h = std::max(plot_h - 16.0, 120.0);
  double H = plot_y0 + plot_h + legend_h;
  if (bar) H = std::max(H, bar_top + bar_h + 8.0);
  H += m;

  std::string s;
  s.reserve(256 + 96 * mesh.n_faces() + 64 * mesh.n_edges());
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + px(W) + "\" height=\"" + px(H) + "\" viewBox=\"0 0 " + px(W) + " " + px(H) +
       "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  s += "<rect x=\"0\" y=\"0\" width=\"" + px(W) + "\" height=\"" + px(H) + "\" fill=\"#ffffff\"/>\n";
  if (!options.title.empty())
    s += "<text x=\"" + px(W / 2) + "\" y=\"" + px(m + 18.0) + "\" font-size=\"16\" text-anchor=\"middle\">" + text(options.title) + "</text>\n";

  // The window's clip (only with one: the default figure is unchanged).
  if (windowed) {
    s += "<clipPath id=\"window\"><rect x=\"" + px(plot_x0) + "\" y=\"" + px(plot_y0) + "\" width=\"" + px(plot_w) + "\" height=\"" +
         px(plot_h) + "\"/></clipPath>\n<g clip-path=\"url(#window)\">\n";
  }
  // Triangles.
  s += "<g class=\"triangles\" stroke=\"" + std::string(kStrokeColour) + "\" stroke-width=\"" + px(options.stroke_width_px) +
       "\" stroke-linejoin=\"round\">\n";
  for (FaceHandle f : mesh.faces()) {
    Point3 p[3];
    int k = 0;
    for (VertexHandle v : mesh.fv_range(f)) {
      const auto& q = mesh.point(v);
      p[k++] = {q[0], q[1], 0.0};
    }
    if (outside({p[0], p[1], p[2]})) continue;
    std::string fill;
    if (options.colouring == SvgColouring::None) {
      fill = kNoneFill;
    } else {
      const double value = field ? options.face_field[static_cast<std::size_t>(f.idx())] : triangle_quality(p[0], p[1], p[2]).min_angle_deg;
      const double t = scale_position(value);
      fill = std::isnan(t) ? kNaNFill : viridis_hex(t);
    }
    s += "<polygon points=\"";
    for (int i = 0; i < 3; ++i) s += (i ? " " : "") + px(X(p[i][0])) + "," + px(Y(p[i][1]));
    s += "\" fill=\"" + fill + "\"/>\n";
  }
  s += "</g>\n";

  // Boundary edges, one group per tag.
  for (const auto& [tag, edges] : boundary) {
    s += "<g class=\"boundary tag-" + std::to_string(tag) + "\" stroke=\"" + tag_colour(tag) + "\" stroke-width=\"" +
         px(options.boundary_width_px) + "\" stroke-linecap=\"round\">\n";
    for (EdgeHandle e : edges) {
      const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
      const auto& a = mesh.point(mesh.from_vertex_handle(h));
      const auto& b = mesh.point(mesh.to_vertex_handle(h));
      if (outside({Point3{a[0], a[1], 0.0}, Point3{b[0], b[1], 0.0}})) continue;
      s += "<line x1=\"" + px(X(a[0])) + "\" y1=\"" + px(Y(a[1])) + "\" x2=\"" + px(X(b[0])) + "\" y2=\"" + px(Y(b[1])) + "\"/>\n";
    }
    s += "</g>\n";
  }
  if (windowed) s += "</g>\n";

  if (!legend.empty()) {
    s += "<g class=\"legend\" font-size=\"11\">\n";
    for (const LegendItem& item : legend) {
      s += "<line x1=\"" + px(item.x) + "\" y1=\"" + px(item.y - 4.0) + "\" x2=\"" + px(item.x + 18.0) + "\" y2=\"" + px(item.y - 4.0) +
           "\" stroke=\"" + tag_colour(item.tag) + "\" stroke-width=\"" + px(options.boundary_width_px) + "\"/>\n";
      s += "<text x=\"" + px(item.x + 24.0) + "\" y=\"" + px(item.y) + "\">" + text(item.label) + "</text>\n";
    }
    s += "</g>\n";
  }

  if (bar) {
    s += "<defs>\n<linearGradient id=\"colour-bar\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">\n";
    for (int k = 0; k <= 8; ++k) {
      char offset[16];
      std::snprintf(offset, sizeof offset, "%.3f", k / 8.0);
      s += std::string("<stop offset=\"") + offset + "\" stop-color=\"" + hex({kViridis[k][0], kViridis[k][1], kViridis[k][2]}) + "\"/>\n";
    }
    s += "</linearGradient>\n</defs>\n";
    s += "<g class=\"colour-bar\" font-size=\"11\">\n";
    const std::string label = field ? options.field_label : "min angle (deg)";
    s += "<text x=\"" + px(W - m - panel_w / 2) + "\" y=\"" + px(bar_top - 6.0) + "\" text-anchor=\"middle\">" + text(label) + "</text>\n";
    s += "<rect x=\"" + px(bar_x) + "\" y=\"" + px(bar_top) + "\" width=\"" + px(kBarWidth) + "\" height=\"" + px(bar_h) +
         "\" fill=\"url(#colour-bar)\" stroke=\"" + kStrokeColour + "\" stroke-width=\"0.50\"/>\n";
    const int ticks = field ? 4 : 6;
    for (int k = 0; k <= ticks; ++k) {
      const double y = bar_top + bar_h * (1.0 - static_cast<double>(k) / ticks);
      char value[32];
      if (field) std::snprintf(value, sizeof value, "%.3g", lo + (hi - lo) * k / ticks);
      else std::snprintf(value, sizeof value, "%d", 10 * k);
      s += "<line x1=\"" + px(bar_x + kBarWidth) + "\" y1=\"" + px(y) + "\" x2=\"" + px(bar_x + kBarWidth + 4.0) + "\" y2=\"" + px(y) +
           "\" stroke=\"" + kStrokeColour + "\" stroke-width=\"1.00\"/>\n";
      s += "<text x=\"" + px(bar_x + kBarWidth + 7.0) + "\" y=\"" + px(y + 4.0) + "\">" + text(value) + "</text>\n";
    }
    s += "</g>\n";
  }
  s += "</svg>\n";
  return s;
}

void write_svg(const std::string& path, const TriMesh& mesh, const SvgOptions& options) {
  io_detail::write_file_atomically(path, svg_text(mesh, options));
}

}  // namespace evomesh::core2d
