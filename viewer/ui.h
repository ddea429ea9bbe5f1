// The ImGui panels and the keyboard / mouse handling of the viewer (no GL calls, no algorithm).
#pragma once

#include "viewer/app.h"
#include "viewer/camera.h"

#include <array>

struct GLFWwindow;

namespace evomesh::viewer {

struct UiState {
  bool fit_requested = true;    // fit the camera to the mesh on the next frame
  bool reset_requested = false; // 3D: back to the default direction, then fit
  int drag_button = -1;         // the mouse button being dragged (-1: none)
  double last_x = 0, last_y = 0;
  std::array<bool, 512> keys_down{};  // edge detection of the keys
  std::size_t n_cut_tets = 0;   // 3D: tetrahedra the clipping plane cuts (from the last frame)
};

/// Keys (N, S, C, Space, R, F; in 3D also V reset view, P clipping plane, [ and ] move it), and the
/// mouse unless ImGui wants it: 2D left drag pans, 3D left drag orbits and right (or middle) drag
/// pans; the wheel zooms.
void handle_input(GLFWwindow* window, App& app, Camera2D& cam, Camera3D& cam3, UiState& ui, double wheel);
/// The panels: controls and shortcuts, parameters, colouring with its bar, histogram, per-cycle
/// plots, the 3D view's clipping plane, the event history, the status line.
void draw_panels(App& app, UiState& ui);
/// Fits the camera to the mesh's bounding box, leaving room for the panels.
void fit_camera(const App& app, Camera2D& cam);
/// 3D: the same; with `reset` the view direction goes back to the default first.
void fit_camera_3d(const App& app, Camera3D& cam, bool reset);

}  // namespace evomesh::viewer
