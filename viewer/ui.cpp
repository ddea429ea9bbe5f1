#include "viewer/ui.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace evomesh::viewer {

void fit_camera(const App& app, Camera2D& cam) {
  if (!app.mesh) return;
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (core2d::VertexHandle v : app.mesh->vertices()) {
    const auto& p = app.mesh->point(v);
    x0 = std::min(x0, p[0]);
    x1 = std::max(x1, p[0]);
    y0 = std::min(y0, p[1]);
    y1 = std::max(y1, p[1]);
  }
  if (x0 > x1) return;
  cam.fit(x0, y0, x1, y1);
  // leave room for the panels: the left column and the status line
  const double left_px = std::min(360.0, 0.3 * cam.width);
  cam.zoom = 0.95 * std::min((cam.width - left_px) / std::max(x1 - x0, 1e-12), (cam.height - 80.0) / std::max(y1 - y0, 1e-12));
  cam.cx -= 0.5 * left_px / cam.zoom;
  cam.cy -= 0.5 * 48.0 / cam.zoom;
}

void fit_camera_3d(const App& app, Camera3D& cam, bool reset) {
  if (!app.mesh3d) return;
  const double width = cam.width, height = cam.height;
  const double left_px = std::min(360.0, 0.3 * width), bottom_px = 48.0;
  cam.width = std::max(64.0, width - left_px);
  cam.height = std::max(64.0, height - bottom_px);
  if (reset) cam.reset(app.bbox_lo, app.bbox_hi);
  else cam.fit(app.bbox_lo, app.bbox_hi);
  cam.width = width;
  cam.height = height;
  cam.pan_pixels(0.5 * left_px, -0.5 * bottom_px);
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
    if (pressed(window, ui, GLFW_KEY_S)) app.step_stage();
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

static void color_bar(double lo, double hi) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = std::max(100.0f, ImGui::GetContentRegionAvail().x), h = 14.0f;
  const int n = 48;
  for (int i = 0; i < n; ++i) {
    const Rgb a = colormap(static_cast<double>(i) / n), b = colormap(static_cast<double>(i + 1) / n);
    dl->AddRectFilledMultiColor(ImVec2(p.x + w * i / n, p.y), ImVec2(p.x + w * (i + 1) / n, p.y + h), ImColor(a.r, a.g, a.b),
                                ImColor(b.r, b.g, b.b), ImColor(b.r, b.g, b.b), ImColor(a.r, a.g, a.b));
  }
  ImGui::Dummy(ImVec2(w, h));
  ImGui::Text("%.3g", lo);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", hi);
  ImGui::SameLine(std::max(0.0f, w - ImGui::CalcTextSize(buf).x));
  ImGui::TextUnformatted(buf);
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
        ui.fit_requested = true;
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

  const bool cycle3d = three && app.demo == "sphere-in-box";
  if (cycle3d && ImGui::CollapsingHeader("3D cycle (next cycle)", ImGuiTreeNodeFlags_DefaultOpen)) {
    int scheme = static_cast<int>(app.params.scheme);
    ImGui::Combo("scheme", &scheme, "jacobi\0laplace\0elastic\0");
    app.params.scheme = static_cast<evomesh::MotionScheme>(scheme);
    slider_double("jacobi eps", app.params.jacobi_eps, 0.05f, 1.0f);
    slider_double("elastic nu", app.params.elastic_nu, 0.0f, 0.49f);
    slider_double("coarsen_sigma", app.params.coarsen_sigma, 0.0f, 1.0f);
    slider_double("coarsen dihedral deg", app.params.coarsen_dihedral_deg, 0.0f, 30.0f);
    slider_double("H (restart)", app.params.sphere_h, 0.1f, 1.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
    ImGui::SliderInt("cycles (restart)", &app.params.sphere_cycles, 1, 5);
    if (ImGui::Button("Restart with H")) {
      app.restart();
      ui.fit_requested = true;
    }
  }
  if (three && !cycle3d && ImGui::CollapsingHeader("Parameters (next restart)")) {
    ImGui::SliderInt("box3d cells", &app.params.box_cells, 1, 8);
    slider_double("box3d rho", app.params.box_rho, 0.05f, 0.5f, "%.3f", ImGuiSliderFlags_Logarithmic);
    slider_double("file rho scale", app.params.file_rho_scale_3d, 0.2f, 2.0f);
    slider_double("max radius/edge", app.params.max_radius_edge, 1.2f, 4.0f);
    slider_double("sliver above deg", app.params.sliver_max_dihedral, 90.0f, 175.0f);
    slider_double("sliver below deg", app.params.sliver_min_dihedral, 0.0f, 30.0f);
    if (ImGui::Button("Restart with these")) {
      app.restart();
      ui.fit_requested = true;
    }
  }
  if (!three && ImGui::CollapsingHeader("Parameters (next cycle)")) {
    int scheme = static_cast<int>(app.params.scheme);
    ImGui::Combo("scheme", &scheme, "jacobi\0laplace\0elastic\0");
    app.params.scheme = static_cast<MotionScheme>(scheme);
    slider_double("jacobi eps", app.params.jacobi_eps, 0.05f, 1.0f);
    slider_double("elastic nu", app.params.elastic_nu, 0.0f, 0.49f);
    slider_double("coarsen_sigma", app.params.coarsen_sigma, 0.0f, 1.0f);
    slider_double("coarsen_angle_deg", app.params.coarsen_angle_deg, 0.0f, 40.0f);
    slider_double("file rho scale (restart)", app.params.file_rho_scale, 0.1f, 4.0f);
    if (ImGui::Button("Restart with these")) {
      app.restart();
      ui.fit_requested = true;
    }
  }

  ImGui::Separator();
  int by = static_cast<int>(app.color_by);
  ImGui::Combo("colour", &by, three ? "minimum dihedral\0shape measure\0sigma_min (move)\0rho\0user field\0"
                                     : "minimum angle\0shape measure\0sigma_min (move)\0rho\0user field\0");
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
  double lo = 0, hi = 1;
  app.value_range(lo, hi);
  color_bar(lo, hi);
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

  ImGui::Separator();
  ImGui::Text("%zu %s, %zu vertices", app.info.elements, three ? "tetrahedra" : "triangles", app.info.vertices);
  ImGui::Text("%s %.2f .. %.2f deg", three ? "dihedral angles" : "angles", app.info.smallest_angle_deg(), app.info.largest_angle_deg());
  if (three) ImGui::Text("below 10 deg: %zu, above 170 deg: %zu", app.info.tets_below_10_deg, app.info.tets_above_170_deg);
  float hist[18];
  for (int i = 0; i < 18; ++i) hist[i] = static_cast<float>(app.info.histogram.counts[static_cast<std::size_t>(i)]);
  ImGui::PlotHistogram("##angles", hist, 18, 0, three ? "dihedral angles 0..180 deg" : "angles 0..180 deg", 0.0f, FLT_MAX, ImVec2(0, 60));
  if (app.per_cycle.size() >= 1) {
    std::vector<float> ang, cnt;
    for (const CycleStat& c : app.per_cycle) {
      ang.push_back(static_cast<float>(c.min_angle_deg));
      cnt.push_back(static_cast<float>(c.elements));
    }
    ImGui::PlotLines("##minang", ang.data(), static_cast<int>(ang.size()), 0, three ? "min dihedral per cycle" : "min angle per cycle", 0.0f,
                     three ? 70.5f : 60.0f, ImVec2(0, 45));
    ImGui::PlotLines("##count", cnt.data(), static_cast<int>(cnt.size()), 0, three ? "tetrahedra per cycle" : "triangles per cycle", FLT_MAX, FLT_MAX,
                     ImVec2(0, 45));
  }
  if (ImGui::CollapsingHeader("Event history")) {
    ImGui::BeginChild("events", ImVec2(0, 160), true);
    const auto& ev = app.history->events();
    for (auto it = ev.rbegin(); it != ev.rend(); ++it) {
      if (app.skip_refused && !it->applied()) continue;
      ImGui::TextColored(it->applied() ? ImVec4(0.1f, 0.5f, 0.1f, 1) : ImVec4(0.7f, 0.2f, 0.1f, 1), "#%ld c%d %s: %s", it->index, it->cycle,
                         it->stage.c_str(), it->describe().c_str());
    }
    ImGui::EndChild();
  }
  ImGui::End();

  // The status line
  ImGui::SetNextWindowPos(ImVec2(0, io.DisplaySize.y - 48), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(io.DisplaySize.x, 48), ImGuiCond_Always);
  ImGui::Begin("status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  ImGui::TextUnformatted(app.status_line().c_str());
  ImGui::End();
}

}  // namespace evomesh::viewer
