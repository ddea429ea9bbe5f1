#include "viewer/renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GLFW/glfw3.h>
#include <GL/glext.h>

#include <stb_image_write.h>

#include <cmath>
#include <vector>

namespace evomesh::viewer {

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 position;
layout(location = 1) in vec3 color;
uniform mat4 world_to_clip;
out vec3 v_color;
void main() { v_color = color; gl_Position = world_to_clip * vec4(position, 0.0, 1.0); }
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 v_color;
out vec4 frag;
void main() { frag = vec4(v_color, 1.0); }
)";

const char* kVertexShader3 = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 color;
uniform mat4 world_to_clip;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_color;
void main() {
  v_world = position;
  v_normal = normal;
  v_color = color;
  gl_Position = world_to_clip * vec4(position, 1.0);
}
)";

// Flat shading with a head light: the light is at the eye; unlit batches (edges) keep their exact colour.
const char* kFragmentShader3 = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
in vec3 v_color;
uniform vec3 eye;
uniform int lit;
out vec4 frag;
void main() {
  if (lit == 0) { frag = vec4(v_color, 1.0); return; }
  float n = length(v_normal);
  float d = n > 0.0 ? abs(dot(v_normal / n, normalize(eye - v_world))) : 1.0;
  frag = vec4(v_color * (0.4 + 0.6 * d), 1.0);
}
)";

GLuint compile(GLenum type, const char* src, std::string& error) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    error = std::string("shader: ") + log;
    glDeleteShader(s);
    return 0;
  }
  return s;
}

GLuint link(const char* vertex_src, const char* fragment_src, std::string& error) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex_src, error);
  if (!vs) return 0;
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment_src, error);
  if (!fs) {
    glDeleteShader(vs);
    return 0;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    error = "shader program failed to link";
    glDeleteProgram(program);
    return 0;
  }
  return program;
}

}  // namespace

Renderer::~Renderer() {
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (program_) glDeleteProgram(program_);
  if (vbo3_[0]) glDeleteBuffers(3, vbo3_);
  if (vao3_) glDeleteVertexArrays(1, &vao3_);
  if (program3_) glDeleteProgram(program3_);
}

bool Renderer::init(std::string& error) {
  program_ = link(kVertexShader, kFragmentShader, error);
  if (!program_) return false;
  program3_ = link(kVertexShader3, kFragmentShader3, error);
  if (!program3_) return false;
  matrix3_location_ = glGetUniformLocation(program3_, "world_to_clip");
  eye3_location_ = glGetUniformLocation(program3_, "eye");
  lit3_location_ = glGetUniformLocation(program3_, "lit");
  glGenVertexArrays(1, &vao3_);
  glGenBuffers(3, vbo3_);
  matrix_location_ = glGetUniformLocation(program_, "world_to_clip");
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<void*>(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<void*>(2 * sizeof(float)));
  glBindVertexArray(0);
  return true;
}

void Renderer::upload_and_draw(const Batch& b, unsigned mode) {
  if (b.data.empty()) return;
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(b.data.size() * sizeof(float)), b.data.data(), GL_STREAM_DRAW);
  glDrawArrays(mode, 0, static_cast<GLsizei>(b.n_vertices()));
}

void Renderer::draw(const App& app, const Camera2D& cam, const Camera3D& cam3, int fb_w, int fb_h) {
  glViewport(0, 0, fb_w, fb_h);
  glClearColor(0.97f, 0.97f, 0.97f, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  if (app.dim() == 3) draw_3d(app, cam3);
  else draw_2d(app, cam);
}

void Renderer::draw_3d_batch(unsigned vbo, std::size_t n_vertices, unsigned mode, bool lit) {
  if (n_vertices == 0) return;
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float), reinterpret_cast<void*>(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float), reinterpret_cast<void*>(6 * sizeof(float)));
  glUniform1i(lit3_location_, lit ? 1 : 0);
  glDrawArrays(mode, 0, static_cast<GLsizei>(n_vertices));
}

void Renderer::draw_3d(const App& app, const Camera3D& cam) {
  // Rebuild and upload the world-space batches only when what they show changed.
  const View3D& v = app.view3d;
  const std::vector<double> key = {static_cast<double>(app.mesh_version), v.clip ? 1.0 : 0.0, static_cast<double>(v.clip_axis), v.clip_fraction,
                                   v.surface_by_tag ? 1.0 : 0.0, static_cast<double>(app.color_by), static_cast<double>(app.field_index),
                                   app.show_edges ? 1.0 : 0.0, app.show_highlight ? 1.0 : 0.0, static_cast<double>(app.history ? app.history->total() : 0)};
  if (key != scene_key_) {
    build_scene_3d(app, scene_);
    const Batch3D* batches[3] = {&scene_.faces, &scene_.edges, &scene_.highlight};
    for (int i = 0; i < 3; ++i) {
      glBindBuffer(GL_ARRAY_BUFFER, vbo3_[i]);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(batches[i]->data.size() * sizeof(float)), batches[i]->data.data(), GL_STATIC_DRAW);
      uploaded_[i] = batches[i]->n_vertices();
    }
    scene_key_ = key;
  }
  glUseProgram(program3_);
  const std::array<float, 16> m = cam.matrix();
  glUniformMatrix4fv(matrix3_location_, 1, GL_FALSE, m.data());
  const Vec3d eye = cam.eye();
  glUniform3f(eye3_location_, static_cast<float>(eye[0]), static_cast<float>(eye[1]), static_cast<float>(eye[2]));
  glBindVertexArray(vao3_);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  draw_3d_batch(vbo3_[0], uploaded_[0], GL_TRIANGLES, true);
  glDisable(GL_POLYGON_OFFSET_FILL);
  draw_3d_batch(vbo3_[1], uploaded_[1], GL_LINES, false);
  if (uploaded_[2] > 0) {
    glClear(GL_DEPTH_BUFFER_BIT);
    draw_3d_batch(vbo3_[2], uploaded_[2], GL_TRIANGLES, true);
  }
  glDisable(GL_DEPTH_TEST);
  glBindVertexArray(0);

  Batch overlay;
  build_overlay_3d(app, cam, overlay);
  glUseProgram(program_);
  const std::array<float, 16> px = pixel_camera(cam.width, cam.height).matrix();
  glUniformMatrix4fv(matrix_location_, 1, GL_FALSE, px.data());
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  upload_and_draw(overlay, GL_TRIANGLES);
  glBindVertexArray(0);
  glUseProgram(0);
}

void Renderer::draw_2d(const App& app, const Camera2D& cam) {
  Batch faces, edges, highlight;
  build_batches(app, cam, faces, edges, highlight);
  glUseProgram(program_);
  const std::array<float, 16> m = cam.matrix();
  glUniformMatrix4fv(matrix_location_, 1, GL_FALSE, m.data());
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  upload_and_draw(faces, GL_TRIANGLES);
  upload_and_draw(edges, GL_LINES);
  upload_and_draw(highlight, GL_TRIANGLES);
  glBindVertexArray(0);
  glUseProgram(0);
}

bool write_screenshot(const std::string& path, int fb_w, int fb_h) {
  if (fb_w <= 0 || fb_h <= 0) return false;
  std::vector<unsigned char> pixels(static_cast<std::size_t>(fb_w) * fb_h * 3), flipped(pixels.size());
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, fb_w, fb_h, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
  const std::size_t row = static_cast<std::size_t>(fb_w) * 3;
  for (int y = 0; y < fb_h; ++y)
    std::copy(pixels.begin() + static_cast<std::ptrdiff_t>(y * row), pixels.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
              flipped.begin() + static_cast<std::ptrdiff_t>((fb_h - 1 - y) * row));
  return stbi_write_png(path.c_str(), fb_w, fb_h, 3, flipped.data(), static_cast<int>(row)) != 0;
}

}  // namespace evomesh::viewer
