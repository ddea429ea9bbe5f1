// The ImGui panels and the keyboard / mouse handling of the viewer (no GL calls, no algorithm).
#pragma once

#include "viewer/app.h"
#include "viewer/camera.h"
#include "viewer/layout.h"

#include <array>
#include <string>

struct GLFWwindow;

namespace evomesh::viewer {

/// The right column's width in pixels: the legend, the counts and the plots (fixed, so that the
/// view's framing and the tests know where the legend is: its swatches in the top right corner).
constexpr float kRightWidth = 250.0f;

struct UiState {
  bool fit_requested = true;    // fit the camera to the mesh on the next frame
  bool reset_requested = false; // 3D: back to the default direction, then fit
  bool auto_fit = true;         // refit when the panels change size, until the user moves the camera
  Margins margins;              // what the panels took in the last frame (measured by draw_panels)
  Margins fitted;               // the margins of the last fit
  int drag_button = -1;         // the mouse button being dragged (-1: none)
  double last_x = 0, last_y = 0;
  std::array<bool, 512> keys_down{};  // edge detection of the keys
  std::size_t n_cut_tets = 0;   // 3D: tetrahedra the clipping plane cuts (from the last frame)
  // the action panel (a file)
  int action_index = -1;                 // into action_names(), -1: the App's
  std::array<char, 512> options_text{};  // the action's options, as on the command line
  std::array<char, 512> save_path{};     // the file Ctrl+S writes
  std::string message;                   // the last save's or action's outcome
  bool save_requested = false;           // Ctrl+S
  // move's helpers
  int move_tag_index = -1, move_kind = 0, move_cycles = 1, move_scheme = 0;
  std::array<float, 3> move_vector{{0.5f, 0.0f, 0.0f}};
  float move_degrees = 30.0f;
};

/// Keys (N, S, C, Space, R, F, Ctrl+S; in 3D also V reset view, P clipping plane, [ and ] move it),
/// and the mouse unless ImGui wants it: 2D left drag pans, 3D left drag orbits and right (or middle)
/// drag pans; the wheel zooms.
void handle_input(GLFWwindow* window, App& app, Camera2D& cam, Camera3D& cam3, UiState& ui, double wheel);
/// The panels: at the left controls and shortcuts, a file's action and saving, parameters, colouring
/// with its bar (values under it), the 3D view's clipping plane, the event history; at the right
/// (kRightWidth) the legend of a categorical colouring, the counts, the angle histogram and the
/// per-cycle plots (labelled axes with values); the status line at the bottom. Records the pixels
/// they take in ui.margins.
void draw_panels(App& app, UiState& ui);
/// Fits the camera to the mesh's bounding box in the area the panels leave free (ui.margins).
void fit_camera(const App& app, Camera2D& cam, const Margins& margins);
/// 3D: the same; with `reset` the view direction goes back to the default first (default_orbit).
void fit_camera_3d(const App& app, Camera3D& cam, bool reset, const Margins& margins);
/// Fits when asked (ui.fit_requested, ui.reset_requested) or, while ui.auto_fit, when the panels'
/// margins changed since the last fit. Called after draw_panels, before the view is drawn.
void update_framing(const App& app, Camera2D& cam, Camera3D& cam3, UiState& ui);

}  // namespace evomesh::viewer
