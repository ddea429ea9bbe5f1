// OpenGL 3.3 core rendering of the App's mesh: faces coloured by the App's chosen quantity, edges,
// and the highlight of the last operation (pure magenta, the colour tests look for). No ImGui here.
//  - 2D: the batches of build_batches (batch.h), flat colours, in world coordinates (Camera2D).
//  - 3D: the batches of build_scene_3d (scene3d.h), flat-shaded with a head light (a point light
//    at the eye: brightness 0.4 + 0.6 |n . l|, l towards the eye), edges unlit over the faces
//    (polygon offset), the last operation's tetrahedra over everything (the depth buffer cleared
//    before them), then the screen-space overlay (build_overlay_3d). The 3D batches are rebuilt
//    only when the mesh or the view settings change, not when the camera moves.
#pragma once

#include "viewer/app.h"
#include "viewer/batch.h"
#include "viewer/camera.h"
#include "viewer/scene3d.h"

#include <string>
#include <vector>

namespace evomesh::viewer {

class Renderer {
public:
  Renderer() = default;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  ~Renderer();
  /// Compiles the shaders and creates the buffers (needs a current GL 3.3 context).
  bool init(std::string& error);
  /// Clears the framebuffer (fb_w x fb_h pixels) and draws the mesh: the 2D one with `cam`, the 3D
  /// one with `cam3`.
  void draw(const App& app, const Camera2D& cam, const Camera3D& cam3, int fb_w, int fb_h);
  /// The 3D scene last drawn (for the panel's counts).
  const Scene3D& scene3d() const { return scene_; }

private:
  void upload_and_draw(const Batch& b, unsigned mode);
  void draw_2d(const App& app, const Camera2D& cam);
  void draw_3d(const App& app, const Camera3D& cam);
  void draw_3d_batch(unsigned vbo, std::size_t n_vertices, unsigned mode, bool lit);
  unsigned program_ = 0, vao_ = 0, vbo_ = 0;
  int matrix_location_ = -1;
  // 3D: a program with position, normal, colour; one buffer per batch (faces, edges, highlight)
  unsigned program3_ = 0, vao3_ = 0, vbo3_[3] = {0, 0, 0};
  int matrix3_location_ = -1, eye3_location_ = -1, lit3_location_ = -1;
  Scene3D scene_;
  std::vector<double> scene_key_;  // what the uploaded 3D batches were built from
  std::size_t uploaded_[3] = {0, 0, 0};
};

/// Reads the back buffer (before the swap) and writes it as PNG, rows flipped. False on failure.
bool write_screenshot(const std::string& path, int fb_w, int fb_h);

}  // namespace evomesh::viewer
