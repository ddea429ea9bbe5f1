// evomesh-viewer: the frame loop only (STYLE rule 15). State and logic live in App (app.h), the
// panels and input in ui.h, the drawing in renderer.h.
//
//   evomesh-viewer [--demo NAME | FILE] [--steps SCRIPT --screenshot OUT.png] [--size WxH] [--color MODE]
//                  [--field NAME]   (a vertex or element field of the mesh; implies --color field)
//                  [--clip AXIS:F | --clip none] [--orbit YAW,PITCH] [--surface tag|measure]   (3D)
//                  [--scheme jacobi|laplace|elastic] [--H SIZE] [--cycles N]   (the dynamic demos)
#define GL_GLEXT_PROTOTYPES 1
#include <GLFW/glfw3.h>
#include <GL/glext.h>

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "viewer/app.h"
#include "viewer/renderer.h"
#include "viewer/step_script.h"
#include "viewer/ui.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

int usage(const char* msg) {
  std::fprintf(stderr, "evomesh-viewer: %s\n", msg);
  std::fprintf(stderr,
               "usage: evomesh-viewer [--demo disk-in-duct|rotating-ellipse|cylinder-channel|box3d|sphere-in-box | MESHFILE]\n"
               "                      [--steps SCRIPT --screenshot OUT.png] [--size WxH] [--color angle|shape|sigma|rho|field]\n"
               "                      [--field NAME]\n"
               "                      [--clip x|y|z[:F] | --clip none] [--orbit YAW,PITCH] [--surface tag|measure]\n"
               "  SCRIPT: comma-separated op, stage, cycle, each with an optional *N (e.g. cycle,stage,op*10)\n"
               "  --field: colour by the mesh's vertex or element field NAME (an element field flat per element,\n"
               "      a vector by its magnitude; \"NAME (element)\" when both kinds have NAME); --color field alone: the\n"
               "      first field (the vertex fields first)\n"
               "  3D: --clip puts the clipping plane normal to an axis at fraction F (default 0.5) of the mesh's box;\n"
               "      --orbit sets the camera's azimuth and elevation in degrees (default 35,25)\n"
               "  --scheme: the movement scheme of the dynamic demos (default jacobi);\n"
               "  sphere-in-box: --H the mesh size on the walls (default 0.3; 0.4 H on the sphere), --cycles 1..5 (default 5)\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace evomesh::viewer;
  std::string demo, file, script, screenshot, color, field, clip = "none", orbit, surface = "tag", scheme = "jacobi";
  double sphere_h = 0.3;
  int cycles = 5;
  int width = 1280, height = 800;
  bool has_steps = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    if (a == "--help" || a == "-h") {
      usage("interactive viewer of evomesh's adaptation steps");
      return 0;
    } else if (a == "--demo") {
      if (!value(demo)) return usage("--demo needs a name");
    } else if (a == "--steps") {
      if (!value(script)) return usage("--steps needs a script");
      has_steps = true;
    } else if (a == "--screenshot") {
      if (!value(screenshot)) return usage("--screenshot needs a file name");
    } else if (a == "--color") {
      if (!value(color)) return usage("--color needs angle, shape, sigma, rho or field");
    } else if (a == "--field") {
      if (!value(field) || field.empty()) return usage("--field needs a field name");
    } else if (a == "--clip") {
      if (!value(clip)) return usage("--clip needs x, y or z with an optional :F, or none");
    } else if (a == "--orbit") {
      if (!value(orbit)) return usage("--orbit needs YAW,PITCH in degrees");
    } else if (a == "--surface") {
      if (!value(surface)) return usage("--surface needs tag or measure");
    } else if (a == "--scheme") {
      if (!value(scheme)) return usage("--scheme needs jacobi, laplace or elastic");
    } else if (a == "--H") {
      std::string s;
      char extra = 0;
      if (!value(s) || std::sscanf(s.c_str(), "%lf%c", &sphere_h, &extra) != 1 || !(sphere_h >= 0.1 && sphere_h <= 1.0))
        return usage("--H needs a size in [0.1, 1]");
    } else if (a == "--cycles") {
      std::string s;
      char extra = 0;
      if (!value(s) || std::sscanf(s.c_str(), "%d%c", &cycles, &extra) != 1 || cycles < 1 || cycles > 5) return usage("--cycles needs 1..5");
    } else if (a == "--size") {
      std::string s;
      if (!value(s) || std::sscanf(s.c_str(), "%dx%d", &width, &height) != 2 || width < 64 || height < 64 || width > 8192 || height > 8192)
        return usage("--size needs WxH (64..8192)");
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else if (file.empty()) {
      file = a;
    } else {
      return usage("more than one mesh file");
    }
  }
  if (!demo.empty() && !file.empty()) return usage("give --demo NAME or a mesh file, not both");
  if (demo.empty() && file.empty()) demo = "disk-in-duct";
  std::vector<ScriptWord> words;
  std::string err;
  if (!parse_step_script(script, words, err)) return usage(("--steps: " + err).c_str());
  if (has_steps && screenshot.empty()) return usage("--steps needs --screenshot OUT.png (the headless mode)");
  const bool headless = !screenshot.empty();

  App app;
  if (color.empty()) color = field.empty() ? "angle" : "field";
  if (!field.empty() && color != "field") return usage(("--field " + field + " colours by a field, not by --color " + color).c_str());
  if (color == "angle") app.color_by = ColorBy::MinAngle;
  else if (color == "shape") app.color_by = ColorBy::Shape;
  else if (color == "sigma") app.color_by = ColorBy::SigmaMin;
  else if (color == "rho") app.color_by = ColorBy::Rho;
  else if (color == "field") app.color_by = ColorBy::Field;
  else return usage(("unknown --color " + color + " (angle, shape, sigma, rho, field)").c_str());
  if (clip != "none") {
    const char axis = clip.empty() ? '?' : clip[0];
    double f = 0.5;
    char extra = 0;
    const bool ok = (axis == 'x' || axis == 'y' || axis == 'z') &&
                    (clip.size() == 1 || (clip[1] == ':' && std::sscanf(clip.c_str() + 2, "%lf%c", &f, &extra) == 1 && f >= 0 && f <= 1));
    if (!ok) return usage(("bad --clip " + clip + " (x, y or z with an optional :F, 0 <= F <= 1, or none)").c_str());
    app.view3d.clip = true;
    app.view3d.clip_axis = axis - 'x';
    app.view3d.clip_fraction = f;
  }
  double yaw = 35.0, pitch = 25.0;
  if (!orbit.empty()) {
    char extra = 0;
    if (std::sscanf(orbit.c_str(), "%lf,%lf%c", &yaw, &pitch, &extra) != 2 || !(pitch >= -89 && pitch <= 89) || !(yaw >= -360 && yaw <= 360))
      return usage(("bad --orbit " + orbit + " (YAW,PITCH in degrees, |PITCH| <= 89)").c_str());
  }
  if (surface == "tag") app.view3d.surface_by_tag = true;
  else if (surface == "measure") app.view3d.surface_by_tag = false;
  else return usage(("unknown --surface " + surface + " (tag, measure)").c_str());
  if (scheme == "jacobi") app.params.scheme = evomesh::MotionScheme::Jacobi;
  else if (scheme == "laplace") app.params.scheme = evomesh::MotionScheme::Laplace;
  else if (scheme == "elastic") app.params.scheme = evomesh::MotionScheme::Elastic;
  else return usage(("unknown --scheme " + scheme + " (jacobi, laplace, elastic)").c_str());
  app.params.sphere_h = sphere_h;
  app.params.sphere_cycles = cycles;
  if (!(demo.empty() ? app.load_file(file) : app.load_demo(demo))) {
    std::fprintf(stderr, "evomesh-viewer: %s\n", app.error.c_str());
    return demo.empty() ? 1 : 2;
  }
  if (!field.empty() && !app.select_field(field)) {
    std::string list;
    for (const std::string& n : app.field_names()) list += (list.empty() ? "" : ", ") + n;
    return usage(("no field '" + field + "' in the mesh (fields: " + (list.empty() ? "none" : list) + ")").c_str());
  }

  if (!glfwInit()) {
    std::fprintf(stderr, "evomesh-viewer: cannot initialise GLFW (no display? run under xvfb-run -a for the headless mode)\n");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(width, height, "evomesh viewer", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "evomesh-viewer: cannot create an OpenGL 3.3 core window\n");
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(headless ? 0 : 1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsLight();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330");
  int status = 0;
  {
    Renderer renderer;
    if (!renderer.init(err)) {
      std::fprintf(stderr, "evomesh-viewer: %s\n", err.c_str());
      status = 1;
    } else {
      if (headless)
        for (const ScriptWord& w : words) app.run_word(w);
      Camera2D cam;
      Camera3D cam3;
      cam3.yaw_deg = yaw;
      cam3.pitch_deg = pitch;
      UiState ui;
      for (int frame = 0; !glfwWindowShouldClose(window); ++frame) {
        glfwPollEvents();
        int fw = 1, fh = 1;
        glfwGetFramebufferSize(window, &fw, &fh);
        cam.width = cam3.width = fw;
        cam.height = cam3.height = fh;
        if (ui.fit_requested || ui.reset_requested) {
          fit_camera(app, cam);
          fit_camera_3d(app, cam3, ui.reset_requested);
          ui.fit_requested = ui.reset_requested = false;
        }
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        if (!headless) {
          handle_input(window, app, cam, cam3, ui, ImGui::GetIO().MouseWheel);
          app.frame();
        }
        draw_panels(app, ui);
        ImGui::Render();
        renderer.draw(app, cam, cam3, fw, fh);
        ui.n_cut_tets = renderer.scene3d().n_cut_tets;
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        if (headless && frame >= 2) {
          if (!write_screenshot(screenshot, fw, fh)) {
            std::fprintf(stderr, "evomesh-viewer: cannot write %s\n", screenshot.c_str());
            status = 1;
          } else {
            std::printf("%s\nwrote %s (%dx%d)\n", app.status_line().c_str(), screenshot.c_str(), fw, fh);
          }
          break;
        }
        glfwSwapBuffers(window);
      }
    }
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return status;
}
