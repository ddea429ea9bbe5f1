#include "viewer/ui.h"

#include "viewer/actions.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace evomesh::viewer {

void fit_camera(const App& app, Camera2D& cam, const Margins& margins) {
  if (!app.mesh) return;
  const double width = cam.width, height = cam.height;
  cam = frame_2d(app.bbox_lo[0], app.bbox_lo[1], app.bbox_hi[0], app.bbox_hi[1], width, height, margins);
}

void fit_camera_3d(const App& app, Camera3D& cam, bool reset, const Margins& margins) {
  if (!app.mesh3d) return;
  if (reset) {
    const std::array<double, 2> orbit = default_orbit(app.view3d);
    cam.yaw_deg = orbit[0];
    cam.pitch_deg = orbit[1];
  }
  frame_3d(cam, app.bbox_lo, app.bbox_hi, margins);
}

void update_framing(const App& app, Camera2D& cam, Camera3D& cam3, UiState& ui) {
  const Margins& m = ui.margins;
  const Margins& f = ui.fitted;
  const bool moved = std::abs(m.left - f.left) > 1 || std::abs(m.right - f.right) > 1 || std::abs(m.top - f.top) > 1 || std::abs(m.bottom - f.bottom) > 1;
  if (!(ui.fit_requested || ui.reset_requested || (ui.auto_fit && moved))) return;
  fit_camera(app, cam, m);
  fit_camera_3d(app, cam3, ui.reset_requested, m);
  if (ui.fit_requested || ui.reset_requested) ui.auto_fit = true;
  ui.fit_requested = ui.reset_requested = false;
  ui.fitted = m;
}

static bool pressed(GLFWwindow* w, UiState& ui, int key) {
  const bool now = glfwGetKey(w, key) == GLFW_PRESS;
  const bool was = ui.keys_down[static_cast<std::size_t>(key)];
  ui.keys_down[static_cast<std::size_t>(key)] = now;
  return now && !was;
}

void handle_input(GLFWwindow* window, App& app, Camera2D& cam, Camera3D& cam3, UiState& ui, double wheel) {
  const ImGuiIO& io = ImGui::GetIO();
  if (!io.WantCaptureKeyboard) {
    if (pressed(window, ui, GLFW_KEY_N)) app.step_op();
    const bool control = glfwGetKey(window, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS || glfwGetKey(window, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
    const bool s_key = pressed(window, ui, GLFW_KEY_S);
    if (s_key && control) ui.save_requested = true;
    else if (s_key) app.step_stage();
    if (pressed(window, ui, GLFW_KEY_C)) app.step_cycle();
    if (pressed(window, ui, GLFW_KEY_SPACE)) app.running = !app.running && !app.done;
    if (pressed(window, ui, GLFW_KEY_R)) {
      app.restart();
      ui.fit_requested = true;
    }

    if (pressed(window, ui, GLFW_KEY_F)) ui.fit_requested = true;
    if (app.dim() == 3) {
      if (pressed(window, ui, GLFW_KEY_V)) ui.reset_requested = true;
      if (pressed(window, ui, GLFW_KEY_P)) app.view3d.clip = !app.view3d.clip;
      if (pressed(window, ui, GLFW_KEY_LEFT_BRACKET)) app.view3d.clip_fraction = std::max(0.0, app.view3d.clip_fraction - 0.05);
      if (pressed(window, ui, GLFW_KEY_RIGHT_BRACKET)) app.view3d.clip_fraction = std::min(1.0, app.view3d.clip_fraction + 0.05);
    }
  }
  int ww = 1, wh = 1, fw = 1, fh = 1;
  glfwGetWindowSize(window, &ww, &wh);
  glfwGetFramebufferSize(window, &fw, &fh);
  const double sx = static_cast<double>(fw) / std::max(ww, 1), sy = static_cast<double>(fh) / std::max(wh, 1);
  double mx = 0, my = 0;
  glfwGetCursorPos(window, &mx, &my);
  mx *= sx;
  my *= sy;
  if (io.WantCaptureMouse) {
    ui.drag_button = -1;
    return;
  }
  int button = -1;
  for (int b : {GLFW_MOUSE_BUTTON_LEFT, GLFW_MOUSE_BUTTON_RIGHT, GLFW_MOUSE_BUTTON_MIDDLE})
    if (glfwGetMouseButton(window, b) == GLFW_PRESS) {
      button = b;
      break;
    }
  if (button >= 0 && button == ui.drag_button) {
    const double dx = mx - ui.last_x, dy = my - ui.last_y;
    if (dx != 0 || dy != 0) ui.auto_fit = false;
    if (app.dim() == 3) {
      if (button == GLFW_MOUSE_BUTTON_LEFT) cam3.orbit_pixels(dx, dy);
      else cam3.pan_pixels(dx, dy);
    } else {
      cam.pan_pixels(dx, dy);
    }
  }
  ui.drag_button = button;
  ui.last_x = mx;
  ui.last_y = my;
  if (wheel != 0) {
    ui.auto_fit = false;
    if (app.dim() == 3) cam3.zoom(std::pow(1.15, wheel));
    else cam.zoom_at(mx, my, std::pow(1.15, wheel));
  }
}

// A float slider over a double parameter that writes it back only when moved, so that a default
// such as 0.3 stays the value the command uses rather than becoming its nearest float.
static bool slider_double(const char* label, double& value, float lo, float hi, const char* format = "%.3f", ImGuiSliderFlags flags = 0) {
  float f = static_cast<float>(value);
  if (!ImGui::SliderFloat(label, &f, lo, hi, format, flags)) return false;
  value = f;
  return true;
}

static ImU32 im_color(const Rgb& c) { return ImColor(c.r, c.g, c.b); }

// The colour bar with its tick values under it.
static void color_bar(double lo, double hi) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = std::max(100.0f, ImGui::GetContentRegionAvail().x - 12.0f), h = 14.0f;
  const int n = 48;
  for (int i = 0; i < n; ++i) {
    const Rgb a = colormap(static_cast<double>(i) / n), b = colormap(static_cast<double>(i + 1) / n);
    dl->AddRectFilledMultiColor(ImVec2(p.x + w * i / n, p.y), ImVec2(p.x + w * (i + 1) / n, p.y + h), im_color(a), im_color(b), im_color(b), im_color(a));
  }
  const ImU32 ink = ImGui::GetColorU32(ImGuiCol_Text);
  const float text_h = ImGui::GetTextLineHeight();
  float last_right = -1e9f;
  for (double t : nice_ticks(lo, hi, 5)) {
    const float x = p.x + static_cast<float>((t - lo) / (hi - lo)) * w;
    dl->AddLine(ImVec2(x, p.y + h), ImVec2(x, p.y + h + 4), ink);
    const std::string label = tick_label(t);
    const float tw = ImGui::CalcTextSize(label.c_str()).x;
    const float left = std::clamp(x - 0.5f * tw, p.x, p.x + w - tw + 12.0f);
    if (left < last_right + 4) continue;
    dl->AddText(ImVec2(left, p.y + h + 4), ink, label.c_str());
    last_right = left + tw;
  }
  ImGui::Dummy(ImVec2(w, h + 6 + text_h));
}

// A plot with labelled axes, drawn with the draw list: a frame, ticks with their values on both
// axes, the axis names. `draw` gets the mapping from data to screen.
struct PlotFrame {
  ImVec2 lo, hi;  // the inner rectangle (screen)
  double x0, x1, y0, y1;
  ImVec2 at(double x, double y) const {
    const float fx = static_cast<float>((x - x0) / (x1 - x0)), fy = static_cast<float>((y - y0) / (y1 - y0));
    return ImVec2(lo.x + fx * (hi.x - lo.x), hi.y - fy * (hi.y - lo.y));
  }
};

template <class Draw>
static void plot(const char* title, const char* x_name, const char* y_name, double x0, double x1, double y0, double y1,
                 const std::vector<double>& x_ticks, float height, Draw draw) {
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) y1 = y0 + 1;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 ink = ImGui::GetColorU32(ImGuiCol_Text), faint = ImGui::GetColorU32(ImGuiCol_TextDisabled);
  const float text_h = ImGui::GetTextLineHeight();
  ImGui::TextUnformatted(title);
  ImGui::SameLine();
  ImGui::TextDisabled("(y: %s)", y_name);
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = std::max(160.0f, ImGui::GetContentRegionAvail().x - 8.0f);
  const std::vector<double> y_ticks = nice_ticks(y0, y1, 4);
  float label_w = 0;
  for (double t : y_ticks) label_w = std::max(label_w, ImGui::CalcTextSize(tick_label(t).c_str()).x);
  PlotFrame f{ImVec2(p.x + label_w + 8, p.y + 4), ImVec2(p.x + w, p.y + height), x0, x1, y0, y1};
  dl->AddRectFilled(f.lo, f.hi, IM_COL32(255, 255, 255, 255));
  dl->AddRect(f.lo, f.hi, faint);
  for (double t : y_ticks) {
    const ImVec2 q = f.at(x0, t);
    dl->AddLine(ImVec2(f.lo.x - 4, q.y), ImVec2(f.lo.x, q.y), ink);
    dl->AddLine(ImVec2(f.lo.x, q.y), ImVec2(f.hi.x, q.y), IM_COL32(0, 0, 0, 24));
    const std::string label = tick_label(t);
    dl->AddText(ImVec2(f.lo.x - 6 - ImGui::CalcTextSize(label.c_str()).x, q.y - 0.5f * text_h), ink, label.c_str());
  }
  float last_right = -1e9f;
  for (double t : x_ticks) {
    const ImVec2 q = f.at(t, y0);
    dl->AddLine(ImVec2(q.x, f.hi.y), ImVec2(q.x, f.hi.y + 4), ink);
    const std::string label = tick_label(t);
    const float tw = ImGui::CalcTextSize(label.c_str()).x;
    if (q.x - 0.5f * tw < last_right + 3) continue;
    dl->AddText(ImVec2(q.x - 0.5f * tw, f.hi.y + 4), ink, label.c_str());
    last_right = q.x + 0.5f * tw;
  }
  draw(f, dl);
  // the x axis's name under its values (the y axis's is on the title line)
  dl->AddText(ImVec2(f.lo.x + 0.5f * (f.hi.x - f.lo.x - ImGui::CalcTextSize(x_name).x), f.hi.y + 4 + text_h), faint, x_name);
  ImGui::Dummy(ImVec2(w, height + 8 + 2 * text_h));
}

static std::vector<double> integer_ticks(int n) {
  std::vector<double> ticks = nice_ticks(0, std::max(1, n), 6);
  ticks.erase(std::remove_if(ticks.begin(), ticks.end(), [](double t) { return t != std::floor(t); }), ticks.end());
  return ticks;
}

// The action panel of a file: the action and its options (the command's names), helpers for move,
// starting it on the current mesh, reloading the file, saving.
static void action_panel(App& app, UiState& ui) {
  const std::vector<std::string>& names = action_names();
  if (ui.action_index < 0) {
    ui.action_index = static_cast<int>(std::find(names.begin(), names.end(), app.action) - names.begin());
    if (ui.action_index >= static_cast<int>(names.size())) ui.action_index = 0;
    std::string text;
    for (const std::string& o : app.action_options) text += (text.empty() ? "" : " ") + o;
    std::snprintf(ui.options_text.data(), ui.options_text.size(), "%s", text.c_str());
  }
  if (ui.save_path[0] == 0) {
    const std::string& f = app.file;
    const std::size_t dot = f.find_last_of('.'), slash = f.find_last_of('/');
    const std::string stem = (dot != std::string::npos && (slash == std::string::npos || dot > slash)) ? f.substr(0, dot) : f;
    std::snprintf(ui.save_path.data(), ui.save_path.size(), "%s-viewer.msh", stem.c_str());
  }
  if (!ImGui::CollapsingHeader("Action on the mesh", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const bool three = app.dim() == 3;
  const int before = ui.action_index;
  ImGui::Combo("action", &ui.action_index, "view (as it is)\0swap\0coarsen\0refine\0adapt\0move\0");
  const std::string action = names[static_cast<std::size_t>(std::clamp(ui.action_index, 0, static_cast<int>(names.size()) - 1))];
  const std::vector<int> tags = app.facet_tags();
  if (before != ui.action_index) {
    // a starting point for the options, in the command's names
    std::string text;
    const double dx = app.bbox_hi[0] - app.bbox_lo[0], dy = app.bbox_hi[1] - app.bbox_lo[1], dz = app.bbox_hi[2] - app.bbox_lo[2];
    const double n = std::max<double>(1.0, static_cast<double>(app.info.elements));
    const double h = three ? std::cbrt(std::max(dx * dy * dz, 1e-300) / n) * 2.5 : std::sqrt(std::max(dx * dy, 1e-300) / n) * 2.5;
    char size[64];
    std::snprintf(size, sizeof size, "--size %.3g", h);
    if (action == "coarsen") text = size;
    if (action == "adapt") {
      const std::vector<std::string> fields = app.field_names();
      text = "--error " + (fields.empty() ? std::string("FIELD") : fields.front());
    }
    if (action == "move" && !tags.empty()) text = "--tag " + std::to_string(tags.back()) + (three ? " --translate 0.5,0,0" : " --translate 0.5,0");
    std::snprintf(ui.options_text.data(), ui.options_text.size(), "%s", text.c_str());
  }
  ImGui::InputText("options", ui.options_text.data(), ui.options_text.size());
  if (action == "move" && !tags.empty()) {
    // helpers that write move's options
    if (ui.move_tag_index < 0) ui.move_tag_index = static_cast<int>(tags.size()) - 1;
    ui.move_tag_index = std::clamp(ui.move_tag_index, 0, static_cast<int>(tags.size()) - 1);
    const auto tag_label = [&](int t) {
      const std::string name = app.tag_name(t);
      return name.empty() ? std::to_string(t) : std::to_string(t) + " " + name;
    };
    if (ImGui::BeginCombo("tag", tag_label(tags[static_cast<std::size_t>(ui.move_tag_index)]).c_str())) {
      for (int i = 0; i < static_cast<int>(tags.size()); ++i)
        if (ImGui::Selectable(tag_label(tags[static_cast<std::size_t>(i)]).c_str(), i == ui.move_tag_index)) ui.move_tag_index = i;
      ImGui::EndCombo();
    }
    ImGui::RadioButton("translate", &ui.move_kind, 0);
    ImGui::SameLine();
    ImGui::RadioButton("rotate", &ui.move_kind, 1);
    if (ui.move_kind == 0) ImGui::InputFloat3("by", ui.move_vector.data(), "%.3g");
    else ImGui::InputFloat("degrees", &ui.move_degrees, 0, 0, "%.3g");
    ImGui::SliderInt("cycles", &ui.move_cycles, 1, 20);
    ImGui::Combo("scheme##move", &ui.move_scheme, "jacobi\0laplace\0elastic\0");
    if (ImGui::Button("Write these options")) {
      const int tag = tags[static_cast<std::size_t>(ui.move_tag_index)];
      char text[512];
      const char* scheme = ui.move_scheme == 0 ? "jacobi" : ui.move_scheme == 1 ? "laplace" : "elastic";
      if (ui.move_kind == 0) {
        if (three) std::snprintf(text, sizeof text, "--tag %d --translate %g,%g,%g --cycles %d --scheme %s", tag, ui.move_vector[0], ui.move_vector[1], ui.move_vector[2], ui.move_cycles, scheme);
        else std::snprintf(text, sizeof text, "--tag %d --translate %g,%g --cycles %d --scheme %s", tag, ui.move_vector[0], ui.move_vector[1], ui.move_cycles, scheme);
      } else {
        // about the middle of the tag's facets
        double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
        auto grow = [&](double x, double y, double z) {
          const double q[3] = {x, y, z};
          for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], q[k]);
            hi[k] = std::max(hi[k], q[k]);
          }
        };
        if (app.mesh)
          app.mesh->for_each_constrained_facet([&](const std::array<int, 2>& v, int t) {
            if (t != tag) return;
            for (int u : v) grow(app.mesh->point(core2d::VertexHandle(u))[0], app.mesh->point(core2d::VertexHandle(u))[1], 0);
          });
        if (app.mesh3d)
          app.mesh3d->for_each_constrained_facet([&](const std::array<int, 3>& v, int t) {
            if (t != tag) return;
            for (int u : v) grow(app.mesh3d->point(u)[0], app.mesh3d->point(u)[1], app.mesh3d->point(u)[2]);
          });
        const double c[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
        if (three) std::snprintf(text, sizeof text, "--tag %d --rotate %g --about %.6g,%.6g,%.6g --cycles %d --scheme %s", tag, ui.move_degrees, c[0], c[1], c[2], ui.move_cycles, scheme);
        else std::snprintf(text, sizeof text, "--tag %d --rotate %g --about %.6g,%.6g --cycles %d --scheme %s", tag, ui.move_degrees, c[0], c[1], ui.move_cycles, scheme);
      }
      std::snprintf(ui.options_text.data(), ui.options_text.size(), "%s", text);
    }
  }
  if (ImGui::Button("Start on the current mesh")) {
    const bool clipped = app.view3d.clip;
    ui.message = app.start_action(action, split_options(ui.options_text.data())) ? "started " + action + " (N op, S stage, C cycle)" : app.error;
    if (app.view3d.clip != clipped) ui.reset_requested = true;  // a 3D move cut through its body: face the cut
  }
  ImGui::SameLine();
  if (ImGui::Button("Reload the file")) {
    app.load_file(app.file);
    ui.fit_requested = true;
    ui.message = app.error.empty() ? "the file as it is" : app.error;
  }
  ImGui::InputText("save as", ui.save_path.data(), ui.save_path.size());
  if (ImGui::Button("Save (Ctrl+S)")) ui.save_requested = true;
  if (!ui.message.empty()) ImGui::TextWrapped("%s", ui.message.c_str());
}

// The right column, kRightWidth wide: the legend of a categorical colouring (the regions, the tags,
// their names and counts), then the mesh's counts, the angle histogram and the per-cycle plots.
static void right_column(const App& app, UiState& ui) {
  const bool three = app.dim() == 3;
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 8, 8), ImGuiCond_Always, ImVec2(1, 0));
  ImGui::SetNextWindowSizeConstraints(ImVec2(kRightWidth, 0), ImVec2(kRightWidth, io.DisplaySize.y - 64));
  ImGui::Begin("legend and statistics", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
  const std::vector<LegendEntry> entries = app.legend();
  bool region = entries.empty() || !entries.front().region;
  for (const LegendEntry& e : entries) {
    if (e.region != region) {
      region = e.region;
      ImGui::TextUnformatted(region ? "regions (elements)" : (three ? "boundary tags (faces)" : "boundary tags (edges)"));
    }
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float side = ImGui::GetTextLineHeight();
    ImGui::GetWindowDrawList()->AddRectFilled(p, ImVec2(p.x + side, p.y + side), im_color(e.color));
    ImGui::Dummy(ImVec2(side, side));
    ImGui::SameLine();
    ImGui::Text("%s (%zu)", e.label().c_str(), e.count);
  }
  if (!entries.empty()) ImGui::Separator();
  ImGui::Text("%zu %s, %zu vertices", app.info.elements, three ? "tetrahedra" : "triangles", app.info.vertices);
  ImGui::Text("%s %.2f .. %.2f deg", three ? "dihedral angles" : "angles", app.info.smallest_angle_deg(), app.info.largest_angle_deg());
  if (three) ImGui::Text("below 10 deg: %zu, above 170 deg: %zu", app.info.tets_below_10_deg, app.info.tets_above_170_deg);
  {
    const auto& counts = app.info.histogram.counts;
    double top = 1;
    for (std::size_t c : counts) top = std::max(top, static_cast<double>(c));
    const std::size_t bins = counts.size();
    plot(three ? "dihedral angles" : "angles", "degrees (10-degree bins)", "count", 0, 180, 0, top * 1.05,
         {0, 30, 60, 90, 120, 150, 180}, 70.0f, [&](const PlotFrame& f, ImDrawList* dl) {
           for (std::size_t i = 0; i < bins; ++i) {
             if (counts[i] == 0) continue;
             const double a = 180.0 * i / bins, b = 180.0 * (i + 1) / bins;
             dl->AddRectFilled(f.at(a, static_cast<double>(counts[i])), f.at(b, 0), IM_COL32(70, 110, 170, 255));
           }
         });
  }
  if (!app.per_cycle.empty()) {
    const int n = std::max(1, app.per_cycle.back().cycle);
    const double top_angle = three ? 70.5287793655 : 60.0;
    const auto series = [&](const PlotFrame& f, ImDrawList* dl, auto value) {
      ImVec2 last;
      bool first = true;
      for (const CycleStat& c : app.per_cycle) {
        const ImVec2 q = f.at(c.cycle, value(c));
        if (!first) dl->AddLine(last, q, IM_COL32(200, 80, 30, 255), 2.0f);
        dl->AddCircleFilled(q, 2.5f, IM_COL32(200, 80, 30, 255));
        last = q;
        first = false;
      }
    };
    plot(three ? "min dihedral" : "min angle", "cycle", "degrees", 0, n, 0, top_angle, integer_ticks(n), 50.0f,
         [&](const PlotFrame& f, ImDrawList* dl) { series(f, dl, [](const CycleStat& c) { return c.min_angle_deg; }); });
    double top = 1;
    for (const CycleStat& c : app.per_cycle) top = std::max(top, static_cast<double>(c.elements));
    plot(three ? "tetrahedra" : "triangles", "cycle", "count", 0, n, 0, top * 1.1, integer_ticks(n), 50.0f,
         [&](const PlotFrame& f, ImDrawList* dl) { series(f, dl, [](const CycleStat& c) { return static_cast<double>(c.elements); }); });
  }
  ui.margins.right = kRightWidth + 16;
  ImGui::End();
}

void draw_panels(App& app, UiState& ui) {
  const bool three = app.dim() == 3;
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_Always);
  ImGui::SetNextWindowSizeConstraints(ImVec2(300, 0), ImVec2(340, io.DisplaySize.y - 64));
  ImGui::Begin("evomesh", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::Text("%s", app.demo.empty() ? app.file.c_str() : app.demo.c_str());
  if (ImGui::BeginCombo("demo", app.demo.empty() ? "(file)" : app.demo.c_str())) {
    for (const std::string& name : demo_names())
      if (ImGui::Selectable(name.c_str(), name == app.demo)) {
        app.load_demo(name);
        ui.reset_requested = true;  // 3D: the default direction for its plane
      }
    ImGui::EndCombo();
  }
  if (ImGui::Button("Op (N)")) app.step_op();
  ImGui::SameLine();
  if (ImGui::Button("Stage (S)")) app.step_stage();
  ImGui::SameLine();
  if (ImGui::Button("Cycle (C)")) app.step_cycle();
  if (ImGui::Button(app.running ? "Pause (Space)" : "Run (Space)")) app.running = !app.running && !app.done;
  ImGui::SameLine();
  if (ImGui::Button("Restart (R)")) {
    app.restart();
    ui.fit_requested = true;
  }
  ImGui::SliderInt("ops / frame", &app.ops_per_frame, 1, 500, "%d", ImGuiSliderFlags_Logarithmic);
  ImGui::Checkbox("skip refused attempts", &app.skip_refused);
  ImGui::TextDisabled("N op, S stage, C cycle, Space run, R restart");
  if (three) {
    ImGui::TextDisabled("drag orbit, right drag pan, wheel zoom");
    ImGui::TextDisabled("F fit, V reset view, P clip, [ ] move plane");
  } else {
    ImGui::TextDisabled("drag pan, wheel zoom, F fit");
  }
  if (!app.file.empty() && app.dim() > 0) action_panel(app, ui);
  if (ui.save_requested) {
    ui.save_requested = false;
    ui.message = app.save(ui.save_path.data()) ? std::string("saved ") + ui.save_path.data() : app.error;
  }

  const bool cycle3d = three && (app.demo == "sphere-in-box" || (app.demo.empty() && app.action == "move"));
  if (cycle3d && ImGui::CollapsingHeader("3D cycle (next cycle)", ImGuiTreeNodeFlags_DefaultOpen)) {
    int scheme = static_cast<int>(app.params.scheme);
    ImGui::Combo("scheme", &scheme, "jacobi\0laplace\0elastic\0");
    app.params.scheme = static_cast<evomesh::MotionScheme>(scheme);
    slider_double("jacobi eps", app.params.jacobi_eps, 0.05f, 1.0f);
    slider_double("elastic nu", app.params.elastic_nu, 0.0f, 0.49f);
    slider_double("coarsen_sigma", app.params.coarsen_sigma, 0.0f, 1.0f);
    slider_double("coarsen dihedral deg", app.params.coarsen_dihedral_deg, 0.0f, 30.0f);
    if (app.demo == "sphere-in-box") {
      slider_double("H (restart)", app.params.sphere_h, 0.1f, 1.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
      ImGui::SliderInt("cycles (restart)", &app.params.sphere_cycles, 1, 5);
      if (ImGui::Button("Restart with H")) {
        app.restart();
        ui.fit_requested = true;
      }
    }
  }
  if (three && app.demo == "box3d" && ImGui::CollapsingHeader("Parameters (next restart)")) {
    ImGui::SliderInt("box3d cells", &app.params.box_cells, 1, 8);
    slider_double("box3d rho", app.params.box_rho, 0.05f, 0.5f, "%.3f", ImGuiSliderFlags_Logarithmic);
    slider_double("max radius/edge", app.params.max_radius_edge, 1.2f, 4.0f);
    slider_double("sliver above deg", app.params.sliver_max_dihedral, 90.0f, 175.0f);
    slider_double("sliver below deg", app.params.sliver_min_dihedral, 0.0f, 30.0f);
    if (ImGui::Button("Restart with these")) {
      app.restart();
      ui.fit_requested = true;
    }
  }
  const bool dynamic2d = !three && (app.demo == "disk-in-duct" || app.demo == "rotating-ellipse" || (app.demo.empty() && app.action == "move"));
  if (dynamic2d && ImGui::CollapsingHeader("Parameters (next cycle)")) {
    int scheme = static_cast<int>(app.params.scheme);
    ImGui::Combo("scheme", &scheme, "jacobi\0laplace\0elastic\0");
    app.params.scheme = static_cast<MotionScheme>(scheme);
    slider_double("jacobi eps", app.params.jacobi_eps, 0.05f, 1.0f);
    slider_double("elastic nu", app.params.elastic_nu, 0.0f, 0.49f);
    slider_double("coarsen_sigma", app.params.coarsen_sigma, 0.0f, 1.0f);
    slider_double("coarsen_angle_deg", app.params.coarsen_angle_deg, 0.0f, 40.0f);
  }

  ImGui::Separator();
  int by = static_cast<int>(app.color_by);
  ImGui::Combo("colour", &by, three ? "minimum dihedral\0shape measure\0sigma_min (move)\0rho\0user field\0region\0region (cut), tags (surface)\0"
                                     : "minimum angle\0shape measure\0sigma_min (move)\0rho\0user field\0region\0boundary tag\0");
  app.color_by = static_cast<ColorBy>(by);
  if (app.color_by == ColorBy::Field) {
    const std::vector<std::string> names = app.field_names();
    if (names.empty()) ImGui::TextDisabled("no user field");
    else {
      app.field_index = std::clamp(app.field_index, 0, static_cast<int>(names.size()) - 1);
      if (ImGui::BeginCombo("field", names[static_cast<std::size_t>(app.field_index)].c_str())) {
        for (int i = 0; i < static_cast<int>(names.size()); ++i)
          if (ImGui::Selectable(names[static_cast<std::size_t>(i)].c_str(), i == app.field_index)) app.field_index = i;
        ImGui::EndCombo();
      }
      const FieldChoice f = app.chosen_field();
      if (f.valid())
        ImGui::TextDisabled("%s%s", f.element ? (three ? "per tetrahedron, flat" : "per triangle, flat") : "per vertex, mean over the corners",
                            f.components > 1 ? "; vector: its magnitude" : "");
    }
  }
  if (app.color_by == ColorBy::Region || app.color_by == ColorBy::Tag) {
    ImGui::TextDisabled("the legend (right) names them");
  } else {
    double lo = 0, hi = 1;
    app.value_range(lo, hi);
    ImGui::TextDisabled("%s", to_string(app.color_by, app.dim()));
    color_bar(lo, hi);
  }
  ImGui::Checkbox("edges", &app.show_edges);
  ImGui::SameLine();
  ImGui::Checkbox("highlight", &app.show_highlight);
  if (three) {
    ImGui::Checkbox("surface by tag", &app.view3d.surface_by_tag);
    ImGui::Checkbox("clipping plane (P)", &app.view3d.clip);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(60);
    ImGui::Combo("##axis", &app.view3d.clip_axis, "x\0y\0z\0");
    float f = static_cast<float>(app.view3d.clip_fraction);
    ImGui::SliderFloat("plane", &f, 0.0f, 1.0f, "%.2f");
    app.view3d.clip_fraction = f;
    if (app.view3d.clip) ImGui::Text("plane %c = %.3g cuts %zu tetrahedra", "xyz"[std::clamp(app.view3d.clip_axis, 0, 2)], app.clip_value(), ui.n_cut_tets);
  }

  if (ImGui::CollapsingHeader("Event history")) {
    ImGui::BeginChild("events", ImVec2(0, 160), true);
    const auto& ev = app.history->events();
    for (auto it = ev.rbegin(); it != ev.rend(); ++it) {
      if (app.skip_refused && !it->applied()) continue;
      ImGui::TextColored(it->applied() ? ImVec4(0.1f, 0.5f, 0.1f, 1) : ImVec4(0.7f, 0.2f, 0.1f, 1), "#%ld c%d %s: %s", it->index, it->cycle,
                         it->stage.c_str(), it->describe(app.dim()).c_str());
    }
    ImGui::EndChild();
  }
  ui.margins.left = ImGui::GetWindowPos().x + ImGui::GetWindowSize().x + 8;
  ImGui::End();

  right_column(app, ui);

  // The status line
  ImGui::SetNextWindowPos(ImVec2(0, io.DisplaySize.y - 48), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(io.DisplaySize.x, 48), ImGuiCond_Always);
  ImGui::Begin("status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  ImGui::TextUnformatted(app.status_line().c_str());
  ImGui::End();
  ui.margins.bottom = 48;
  ui.margins.top = 0;
}

}  // namespace evomesh::viewer
