// evomesh-viewer: the frame loop only (STYLE rule 15). State and logic live in App (app.h), the
// panels and input in ui.h, the drawing in renderer.h.
//
//   evomesh-viewer [--demo NAME | FILE [--action view|swap|coarsen|refine|adapt|move ACTION-OPTIONS...]]
//                  [--steps SCRIPT] [--screenshot OUT.png] [--save MESH] [--window WxH] [--color MODE]
//                  [--field NAME]   (a vertex or element field of the mesh; implies --color field)
//                  [--clip AXIS:F | --clip none] [--orbit YAW,PITCH] [--surface tag|measure]   (3D)
//                  [--scheme jacobi|laplace|elastic] [--H SIZE] [--cycles N]   (the dynamic demos)
// ACTION-OPTIONS are those of `evomesh ACTION` (--size H, --tag T, --translate DX,DY, --cycles K, ...).
#define GL_GLEXT_PROTOTYPES 1
#include <GLFW/glfw3.h>
#include <GL/glext.h>

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "viewer/actions.h"
#include "viewer/app.h"
#include "viewer/layout.h"
#include "viewer/renderer.h"
#include "viewer/step_script.h"
#include "viewer/ui.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

int usage(const std::string& msg) {
  std::fprintf(stderr, "evomesh-viewer: %s\n", msg.c_str());
  std::fprintf(stderr,
               "usage: evomesh-viewer [--demo disk-in-duct|rotating-ellipse|cylinder-channel|box3d|sphere-in-box | MESHFILE]\n"
               "                      [--action view|swap|coarsen|refine|adapt|move [OPTIONS of `evomesh ACTION`]]\n"
               "                      [--steps SCRIPT] [--screenshot OUT.png] [--save MESH] [--window WxH]\n"
               "                      [--color angle|shape|sigma|rho|field|region|tag] [--field NAME]\n"
               "                      [--clip x|y|z[:F] | --clip none] [--orbit YAW,PITCH] [--surface tag|measure]\n"
               "  a file opens as it is (--action view); --action runs the command's driver on it, stepped by --steps or\n"
               "      the keys, with the command's option names: --size H (the mesh size, as `evomesh refine`),\n"
               "      --tag T --translate DX,DY | --rotate DEG --about X,Y, --cycles K, --scheme S, --error NAME, ...\n"
               "  SCRIPT: comma-separated op, stage, cycle, each with an optional *N (e.g. cycle,stage,op*10)\n"
               "  --screenshot: headless, the window after the script as PNG; --save: the mesh after the script (by\n"
               "      extension: .msh, .vtu, .pvtu, .mesh; without --steps the input as it is); --save alone needs no display\n"
               "  --window: the window's size in pixels (default 1280x800)\n"
               "  --field: colour by the mesh's vertex or element field NAME (an element field flat per element,\n"
               "      a vector by its magnitude; \"NAME (element)\" when both kinds have NAME); --color field alone: the\n"
               "      first field (the vertex fields first); --color region|tag: by region or boundary tag, with a legend\n"
               "  3D: --clip puts the clipping plane normal to an axis at fraction F (default 0.5) of the mesh's box;\n"
               "      --orbit sets the camera's azimuth and elevation in degrees (default 35,25; with a plane, from its\n"
               "      removed side: x 0,15, y 90,15, z 35,70)\n"
               "  the demos: --scheme the movement scheme of the dynamic demos (default jacobi);\n"
               "      sphere-in-box: --H (or --size) the mesh size on the walls (default 0.3; 0.4 H on the sphere), --cycles 1..5\n");
  return 2;
}

bool parse_window(const std::string& s, int& width, int& height) {
  char extra = 0;
  return std::sscanf(s.c_str(), "%dx%d%c", &width, &height, &extra) == 2 && width >= 64 && height >= 64 && width <= 8192 && height <= 8192;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace evomesh::viewer;
  std::string demo, file, script, screenshot, save, color, field, clip, orbit, surface = "tag", scheme, action;
  double sphere_h = 0.3;
  int cycles = 5;
  int width = 1280, height = 800;
  bool has_steps = false, has_cycles = false, has_h = false;
  std::vector<std::string> action_options;
  // --action and --demo first: the options of an action are the command's and go to it
  for (int i = 1; i + 1 < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--action") action = argv[i + 1];
    if (a == "--demo") demo = argv[i + 1];
  }
  if (!action.empty() && std::find(action_names().begin(), action_names().end(), action) == action_names().end()) {
    std::string list;
    for (const std::string& n : action_names()) list += (list.empty() ? "" : ", ") + n;
    return usage("unknown --action '" + action + "' (available: " + list + ")");
  }
  const bool for_action = !action.empty() && action != "view" && demo.empty();
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    std::string inline_value;
    bool has_inline = false;
    if (a.rfind("--", 0) == 0 && a.find('=') != std::string::npos) {
      inline_value = a.substr(a.find('=') + 1);
      a = a.substr(0, a.find('='));
      has_inline = true;
    }
    auto value = [&](std::string& out) {
      if (has_inline) {
        out = inline_value;
        return true;
      }
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    const std::string name = a.size() > 2 ? a.substr(2) : "";
    bool takes_value = false;
    if (a == "--help" || a == "-h") {
      usage("interactive viewer of evomesh's adaptation steps");
      return 0;
    } else if (a == "--demo" || a == "--action") {
      std::string ignored;
      if (!value(ignored)) return usage(a + " needs a name");
    } else if (for_action && is_action_option(action, name, takes_value)) {
      // an option of `evomesh ACTION`, passed on as written (--size, --tag, --cycles, --scheme, ...)
      action_options.push_back(a);
      if (takes_value) {
        std::string v;
        if (!value(v)) return usage(a + " needs a value (an option of `evomesh " + action + "`)");
        if (a == "--size" && v.find('x') != std::string::npos && v.find_first_not_of("0123456789x") == std::string::npos)
          return usage("--size " + v + ": --size is now the mesh size H (as in `evomesh " + action + "`); the window's size is --window WxH");
        action_options.push_back(v);
      }
    } else if (a == "--steps") {
      if (!value(script)) return usage("--steps needs a script");
      has_steps = true;
    } else if (a == "--screenshot") {
      if (!value(screenshot)) return usage("--screenshot needs a file name");
    } else if (a == "--save") {
      if (!value(save) || save.empty()) return usage("--save needs a file name (.msh, .vtu, .pvtu or .mesh)");
    } else if (a == "--color") {
      if (!value(color)) return usage("--color needs angle, shape, sigma, rho, field, region or tag");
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
    } else if (a == "--H" || (a == "--size" && demo == "sphere-in-box")) {
      std::string s;
      char extra = 0;
      if (!value(s) || std::sscanf(s.c_str(), "%lf%c", &sphere_h, &extra) != 1 || !(sphere_h >= 0.1 && sphere_h <= 1.0))
        return usage(a + " needs a size in [0.1, 1] (sphere-in-box's H)");
      has_h = true;
    } else if (a == "--cycles") {
      std::string s;
      char extra = 0;
      if (!value(s) || std::sscanf(s.c_str(), "%d%c", &cycles, &extra) != 1 || cycles < 1 || cycles > 5) return usage("--cycles needs 1..5 (sphere-in-box)");
      has_cycles = true;
    } else if (a == "--window") {
      std::string s;
      if (!value(s) || !parse_window(s, width, height)) return usage("--window needs WxH (64..8192)");
    } else if (a == "--size") {
      std::string s;
      value(s);
      if (parse_window(s, width, height))
        return usage("--size " + s + ": --size is the mesh size H of an --action (as in `evomesh refine`); the window's size is --window WxH");
      return usage("--size H is an option of --action refine|coarsen|adapt|move on a mesh file (or sphere-in-box's H)");
    } else if (!a.empty() && a[0] == '-') {
      for (const std::string& act : action_names())
        if (is_action_option(act, name, takes_value))
          return usage(a + " is an option of `evomesh " + act + "`: give --action " + act + " with a mesh file");
      return usage("unknown option " + a);
    } else if (file.empty()) {
      file = a;
    } else {
      return usage("more than one mesh file");
    }
  }
  if (!demo.empty() && !file.empty()) return usage("give --demo NAME or a mesh file, not both");
  if (!demo.empty() && !action.empty()) return usage("--action runs on a mesh file; a demo runs its own driver");
  if (demo.empty() && file.empty()) {
    if (!action.empty()) return usage("--action needs a mesh file");
    demo = "disk-in-duct";
  }
  if (action.empty()) action = "view";
  if (has_cycles && demo != "sphere-in-box") return usage("--cycles is sphere-in-box's (a file's move: --action move --cycles K)");
  if (has_h && demo != "sphere-in-box") return usage("--H is sphere-in-box's (a file's sizes: --action refine --size H)");
  std::vector<ScriptWord> words;
  std::string err;
  if (!parse_step_script(script, words, err)) return usage("--steps: " + err);
  if (has_steps && screenshot.empty() && save.empty()) return usage("--steps needs --screenshot OUT.png or --save MESH (the headless mode)");
  const bool headless = !screenshot.empty() || !save.empty();

  App app;
  if (color.empty()) color = field.empty() ? "angle" : "field";
  if (!field.empty() && color != "field") return usage("--field " + field + " colours by a field, not by --color " + color);
  if (color == "angle") app.color_by = ColorBy::MinAngle;
  else if (color == "shape") app.color_by = ColorBy::Shape;
  else if (color == "sigma") app.color_by = ColorBy::SigmaMin;
  else if (color == "rho") app.color_by = ColorBy::Rho;
  else if (color == "field") app.color_by = ColorBy::Field;
  else if (color == "region") app.color_by = ColorBy::Region;
  else if (color == "tag") app.color_by = ColorBy::Tag;
  else return usage("unknown --color " + color + " (angle, shape, sigma, rho, field, region, tag)");
  if (!clip.empty()) app.auto_view = false;
  if (!clip.empty() && clip != "none") {
    const char axis = clip[0];
    double f = 0.5;
    char extra = 0;
    const bool ok = (axis == 'x' || axis == 'y' || axis == 'z') &&
                    (clip.size() == 1 || (clip[1] == ':' && std::sscanf(clip.c_str() + 2, "%lf%c", &f, &extra) == 1 && f >= 0 && f <= 1));
    if (!ok) return usage("bad --clip " + clip + " (x, y or z with an optional :F, 0 <= F <= 1, or none)");
    app.view3d.clip = true;
    app.view3d.clip_axis = axis - 'x';
    app.view3d.clip_fraction = f;
  }
  double yaw = 35.0, pitch = 25.0;
  if (!orbit.empty()) {
    char extra = 0;
    if (std::sscanf(orbit.c_str(), "%lf,%lf%c", &yaw, &pitch, &extra) != 2 || !(pitch >= -89 && pitch <= 89) || !(yaw >= -360 && yaw <= 360))
      return usage("bad --orbit " + orbit + " (YAW,PITCH in degrees, |PITCH| <= 89)");
  }
  if (surface == "tag") app.view3d.surface_by_tag = true;
  else if (surface == "measure") app.view3d.surface_by_tag = false;
  else return usage("unknown --surface " + surface + " (tag, measure)");
  if (!scheme.empty() && !demo.empty()) {
    if (scheme == "jacobi") app.params.scheme = evomesh::MotionScheme::Jacobi;
    else if (scheme == "laplace") app.params.scheme = evomesh::MotionScheme::Laplace;
    else if (scheme == "elastic") app.params.scheme = evomesh::MotionScheme::Elastic;
    else return usage("unknown --scheme " + scheme + " (jacobi, laplace, elastic)");
  } else if (!scheme.empty()) {
    return usage("--scheme is the dynamic demos' (a file's move: --action move --scheme S)");
  }
  app.params.sphere_h = sphere_h;
  app.params.sphere_cycles = cycles;
  if (!(demo.empty() ? app.load_file(file, action, action_options) : app.load_demo(demo))) {
    std::fprintf(stderr, "evomesh-viewer: %s\n", app.error.c_str());
    return app.error_status == 0 ? 1 : app.error_status;
  }
  if (!field.empty() && !app.select_field(field)) {
    std::string list;
    for (const std::string& n : app.field_names()) list += (list.empty() ? "" : ", ") + n;
    return usage("no field '" + field + "' in the mesh (fields: " + (list.empty() ? "none" : list) + ")");
  }
  if (orbit.empty()) {
    const std::array<double, 2> o = default_orbit(app.view3d);
    yaw = o[0];
    pitch = o[1];
  }
  if (headless)
    for (const ScriptWord& w : words) app.run_word(w);
  const bool run_stopped = !app.error.empty();
  if (run_stopped) std::fprintf(stderr, "evomesh-viewer: %s\n", app.error.c_str());
  if (!save.empty()) {
    if (!app.save(save)) {
      std::fprintf(stderr, "evomesh-viewer: %s\n", app.error.c_str());
      return 1;
    }
    std::printf("saved %s (%zu %s, %zu vertices)\n", save.c_str(), app.info.elements, app.dim() == 3 ? "tetrahedra" : "triangles", app.info.vertices);
    if (screenshot.empty()) return run_stopped ? 3 : 0;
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
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        if (!headless) {
          handle_input(window, app, cam, cam3, ui, ImGui::GetIO().MouseWheel);
          app.frame();
        }
        draw_panels(app, ui);
        update_framing(app, cam, cam3, ui);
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
  return status != 0 ? status : run_stopped ? 3 : 0;
}
