// The viewer's logic without a window: the step script, the camera, the colour map, stepping; and
// that what the viewer steps is what the command runs (the same mesh, vertex by vertex); element
// fields in the Field colouring (flat per triangle).
#include "core2d/pipeline.h"
#include "core2d/rectangle_mesh.h"
#include "demos/demos.h"
#include "io/mesh_io.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/same_mesh.h"
#include "viewer/app.h"
#include "viewer/batch.h"
#include "viewer/camera.h"
#include "viewer/drivers.h"
#include "viewer/step_script.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

using namespace evomesh;
using namespace evomesh::viewer;
using evomesh_test::mesh_difference;

TEST_CASE("step script parses words with repeats") {
  std::vector<ScriptWord> w;
  std::string err;
  REQUIRE(parse_step_script("cycle,stage,op*10", w, err));
  REQUIRE(w.size() == 3);
  CHECK(w[0].unit == StepUnit::Cycle);
  CHECK(w[0].count == 1);
  CHECK(w[1].unit == StepUnit::Stage);
  CHECK(w[2].unit == StepUnit::Op);
  CHECK(w[2].count == 10);
  REQUIRE(parse_step_script(" op * 0 , cycle*2 ", w, err));
  REQUIRE(w.size() == 2);
  CHECK(w[0].count == 0);
  CHECK(w[1].count == 2);
  REQUIRE(parse_step_script("", w, err));
  CHECK(w.empty());
}

TEST_CASE("step script rejects bad words") {
  std::vector<ScriptWord> w;
  std::string err;
  CHECK_FALSE(parse_step_script("jump", w, err));
  CHECK(err.find("jump") != std::string::npos);
  CHECK_FALSE(parse_step_script("op*", w, err));
  CHECK_FALSE(parse_step_script("op*-1", w, err));
  CHECK_FALSE(parse_step_script("op*x", w, err));
  CHECK_FALSE(parse_step_script("op,,stage", w, err));
  CHECK(w.empty());
}

TEST_CASE("camera maps world to screen and back, pans and zooms about the cursor") {
  Camera2D cam;
  cam.width = 800;
  cam.height = 400;
  cam.fit(0, 0, 8, 2, 1.0);
  CHECK(cam.zoom == Approx(100.0));
  auto s = cam.to_screen(0, 0);
  CHECK(s[0] == Approx(0.0));
  CHECK(s[1] == Approx(300.0));
  auto w = cam.to_world(s[0], s[1]);
  CHECK(w[0] == Approx(0.0).margin(1e-12));
  CHECK(w[1] == Approx(0.0).margin(1e-12));
  const auto before = cam.to_world(123, 45);
  cam.zoom_at(123, 45, 2.5);
  const auto after = cam.to_world(123, 45);
  CHECK(after[0] == Approx(before[0]));
  CHECK(after[1] == Approx(before[1]));
  const auto p = cam.to_screen(1, 1);
  cam.pan_pixels(10, -20);
  const auto q = cam.to_screen(1, 1);
  CHECK(q[0] - p[0] == Approx(10.0));
  CHECK(q[1] - p[1] == Approx(-20.0));
  // the GL matrix takes the centre to clip (0, 0)
  const auto m = cam.matrix();
  CHECK(m[0] * cam.cx + m[12] == Approx(0.0).margin(1e-6));
  CHECK(m[5] * cam.cy + m[13] == Approx(0.0).margin(1e-6));
}

TEST_CASE("colour map is viridis, clamped, grey for NaN, never magenta") {
  const Rgb a = colormap(0.0), b = colormap(1.0), c = colormap(-3.0), d = colormap(std::nan(""));
  CHECK(a.r == Approx(0.267f));
  CHECK(b.g == Approx(0.906f));
  CHECK(c.r == a.r);
  CHECK(d.r == Approx(0.6f));
  for (int i = 0; i <= 100; ++i) {
    const Rgb x = colormap(i / 100.0);
    CHECK_FALSE((x.r > 0.9f && x.g < 0.1f && x.b > 0.9f));
  }
}

TEST_CASE("stepping the disk in the duct: one op is one attempt, stage and cycle end where they should") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  REQUIRE(app.load_demo("disk-in-duct"));
  REQUIRE(app.mesh);
  CHECK(app.per_cycle.size() == 1);
  CHECK(app.driver->stage_name() == "move");
  app.run_word({StepUnit::Op, 1});
  CHECK(app.steps == 1);
  CHECK(app.history->total() == 1);
  REQUIRE(app.last_event());
  CHECK(app.last_event()->kind == OperationKind::MoveSubstep);
  CHECK(app.status_line().find("sections 6, 8") != std::string::npos);
  app.run_word({StepUnit::Op, 2});
  CHECK(app.steps == 3);
  CHECK(app.history->total() <= 3);
  const long ended = app.driver->stages_ended();
  app.step_stage();
  CHECK(app.driver->stages_ended() == ended + 1);
  app.step_cycle();
  CHECK(app.driver->cycle() == 1);
  CHECK(app.per_cycle.size() == 2);
  CHECK(app.info.valid);
  CHECK(app.history->applied(OperationKind::MoveSubstep) > 0);

  // colour by minimum angle: every live face in [0, 60]
  double lo = 0, hi = 0;
  const std::vector<double> v = app.face_values(lo, hi);
  CHECK(lo == 0);
  CHECK(hi == 60);
  for (core2d::FaceHandle f : app.mesh->faces()) {
    const double x = v[static_cast<std::size_t>(f.idx())];
    CHECK(x > 0);
    CHECK(x <= 60);
  }
  app.color_by = ColorBy::Rho;
  app.face_values(lo, hi);
  CHECK(lo > 0);
  CHECK(hi > lo);
}

TEST_CASE("stepping by op and by cycle give the same mesh") {
  evomesh_test::FloatingPointTrap trap;
  App a, b;
  REQUIRE(a.load_demo("rotating-ellipse"));
  REQUIRE(b.load_demo("rotating-ellipse"));
  a.step_cycle();
  while (b.driver->cycle() == 0 && !b.done) b.step_op();
  CHECK(a.steps == b.steps);
  CHECK(a.history->total() == b.history->total());
  CHECK(a.history->applied(OperationKind::Collapse) == b.history->applied(OperationKind::Collapse));
  CHECK(mesh_difference(*a.mesh, *b.mesh) == "");
}

TEST_CASE("rotating-ellipse: the viewer's cycles are the command's (the demo's mesh, motion and options)") {
  evomesh_test::FloatingPointTrap trap;
  constexpr int kCycles = 2;
  App app;
  REQUIRE(app.load_demo("rotating-ellipse"));
  for (int c = 0; c < kCycles; ++c) app.step_cycle();
  REQUIRE(app.driver->cycle() == kCycles);
  // apps/demo_dynamic.cpp: one DynamicCycle over the cycles (here the first two of the demo's six)
  demos::DynamicDemo<core2d::TriMesh> demo = demos::rotating_ellipse();
  DynamicCycle<core2d::TriMesh> cycle(demo.mesh, demo.motion, kCycles, demo.options);
  REQUIRE(cycle.run());
  CHECK(mesh_difference(*app.mesh, demo.mesh) == "");
}

TEST_CASE("skip refused: every op is applied") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  REQUIRE(app.load_demo("disk-in-duct"));
  app.step_stage();  // the move
  app.skip_refused = true;
  for (int i = 0; i < 20 && !app.done; ++i) {
    const StepStatus s = app.step_op();
    CHECK(s != StepStatus::Refused);
  }
}

TEST_CASE("cylinder-channel steps the static adaptation and refines at the vortices") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  REQUIRE(app.load_demo("cylinder-channel"));
  const std::size_t before = app.mesh->n_live_faces();
  CHECK(app.driver->stage_name() == "estimate");
  CHECK(app.driver->n_cycles() == 20);
  app.step_cycle();
  CHECK(app.driver->cycle() == 1);
  CHECK(app.driver->stages_ended() == 2 * 4);  // two passes of estimate, coarsen, swap, enrich
  CHECK(app.driver->stage_name() == "estimate");
  std::set<std::string> stages;
  for (const RecordedEvent& e : app.history->events()) stages.insert(e.stage);
  CHECK(stages == std::set<std::string>{"coarsen", "swap", "enrich"});  // the estimate makes no event
  CHECK(app.mesh->n_live_faces() > before);
  CHECK(app.history->applied(OperationKind::Insertion) > 0);
  CHECK(app.info.valid);
  CHECK(app.field_names().size() == 1);
}

TEST_CASE("a mesh file: the refine pipeline stepped, insertion events with cavity and circle") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  REQUIRE(app.load_file(std::string(EVOMESH_TEST_DATA) + "/io/medit_square.mesh"));
  const std::size_t before = app.mesh->n_live_faces();
  app.step_cycle();
  CHECK(app.done);
  CHECK(app.mesh->n_live_faces() > before);
  bool found = false;
  for (const RecordedEvent& e : app.history->events())
    if (e.kind == OperationKind::Insertion && e.applied() && !e.cavity.empty()) found = true;
  CHECK(found);
  CHECK(app.step_op() == StepStatus::Done);
}

TEST_CASE("bad sources are refused with a message") {
  App app;
  CHECK_FALSE(app.load_demo("no-such-demo"));
  CHECK(app.error.find("no-such-demo") != std::string::npos);
  CHECK_FALSE(app.load_file("/nonexistent/file.msh"));
  CHECK_FALSE(app.error.empty());
  CHECK(app.step_op() == StepStatus::Done);
}

TEST_CASE("running: ops_per_frame attempts per frame; colour by sigma_min of the last move") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  REQUIRE(app.load_demo("rotating-ellipse"));
  app.frame();
  CHECK(app.steps == 0);  // not running
  app.running = true;
  app.ops_per_frame = 1;
  app.frame();
  CHECK(app.steps == 1);
  app.step_stage();  // the rest of the move
  CHECK(app.driver->stage_name() == "coarsen");
  app.color_by = ColorBy::SigmaMin;
  double lo = 0, hi = 0;
  const std::vector<double> v = app.face_values(lo, hi);
  double smallest = 1.0;
  for (core2d::FaceHandle f : app.mesh->faces()) smallest = std::min(smallest, v[static_cast<std::size_t>(f.idx())]);
  CHECK(smallest < 1.0);  // the rotation deformed some triangles
  CHECK(smallest >= 0.1); // the monitor's limit
  app.running = true;
  app.ops_per_frame = 5;
  const long before = app.steps;
  app.frame();
  CHECK(app.steps == before + 5);
}

// --- what the viewer steps is what the command runs ------------------------------------------------

TEST_CASE("cylinder-channel: the viewer, op by op, makes the mesh of evomesh demo cylinder-channel") {
  evomesh_test::FloatingPointTrap trap;
  constexpr int kSteps = 3;
  App app;
  REQUIRE(app.load_demo("cylinder-channel"));
  while (app.driver->cycle() < kSteps && !app.done) app.step_op();
  REQUIRE(app.driver->cycle() == kSteps);
  // apps/demo_cylinder_channel.cpp: the demo of 20 steps, its adaptation run per step, then the
  // vorticity recorded
  const demos::CylinderChannel demo;
  core2d::TriMesh mesh = demo.initial_mesh();
  const int field = mesh.add_field(FieldInfo{"vorticity", 1, TransferRule::Recompute});
  for (int step = 0; step < kSteps; ++step) {
    demo.adaptation(mesh, step).run();
    demo.record_vorticity(mesh, field, step);
  }
  CHECK(mesh_difference(*app.mesh, mesh) == "");
  CHECK(app.info.valid);
}

namespace {

std::string temporary_path(const std::string& name) { return (std::filesystem::temp_directory_path() / name).string(); }

// A fine square (16 x 16 cells), written as .vtu; with rho = `rho` at every vertex when positive.
std::string write_fine_square(const std::string& name, double rho) {
  core2d::RectangleOptions rectangle;
  rectangle.nx = rectangle.ny = 16;
  core2d::TriMesh mesh = core2d::make_rectangle_mesh(rectangle);
  if (rho > 0) set_uniform_density(mesh, rho);
  const std::string path = temporary_path(name);
  write_mesh(path, mesh.to_data());
  return path;
}

core2d::TriMesh read_tri_mesh(const std::string& path) {
  std::vector<std::string> warnings;
  return core2d::TriMesh::from_data(read_mesh(path, warnings), warnings);
}

}  // namespace

TEST_CASE("a 2D mesh file: the viewer, op by op, makes the mesh of the refine pipeline (evomesh refine FILE)") {
  evomesh_test::FloatingPointTrap trap;
  struct Case {
    std::string path;
    double scale;  // the panel's file rho scale
  };
  const std::vector<Case> cases = {
      {std::string(EVOMESH_TEST_DATA) + "/io/medit_square.mesh", 0.25},    // rho a quarter of the boundary's: refined
      {write_fine_square("evomesh_viewer_fine_square.vtu", 0.0), 3.0},      // three times: coarsened, then enriched
      {write_fine_square("evomesh_viewer_fine_square_rho.vtu", 0.2), 3.0}};  // the file's rho kept (not scaled)
  for (const Case& c : cases) {
    INFO(c.path << ", rho scale " << c.scale);
    App app;
    app.params.file_rho_scale = c.scale;
    REQUIRE(app.load_file(c.path));
    const std::size_t before = app.mesh->n_live_faces();
    while (!app.done) app.step_op();
    const auto* driver = dynamic_cast<const PipelineDriver<core2d::TriMesh>*>(app.driver.get());
    REQUIRE(driver != nullptr);
    std::vector<PipelineStage> stages;
    for (const PipelineRecord& r : driver->pipeline().records()) stages.push_back(r.stage);
    CHECK(stages == std::vector<PipelineStage>{PipelineStage::Swap, PipelineStage::Rho, PipelineStage::Coarsen, PipelineStage::Swap,
                                               PipelineStage::Enrich});
    // the same pipeline, run directly
    core2d::TriMesh mesh = read_tri_mesh(c.path);
    PipelineOptions<core2d::TriMesh> options = refine_pipeline<core2d::TriMesh>();
    options.keep_rho = true;
    options.rho_scale = c.scale;
    const bool had_rho = mesh.has_rho();
    Pipeline<core2d::TriMesh>(mesh, options).run();
    CHECK(mesh_difference(*app.mesh, mesh) == "");
    CHECK(app.info.valid);
    if (c.scale > 1 && !had_rho) {
      CHECK(app.history->applied(OperationKind::Collapse) > 0);
      CHECK(app.mesh->n_live_faces() < before);
    }
    if (had_rho)
      for (core2d::VertexHandle v : app.mesh->vertices()) CHECK(app.mesh->rho(v) == Approx(0.2));
  }
}

// --- element fields (per triangle) in the Field colouring ---------------------------------------------

namespace {

// The colour of vertex j of the 2D batch `b` (x, y, r, g, b per vertex).
std::array<float, 3> batch_color(const Batch& b, std::size_t j) { return {b.data[5 * j + 2], b.data[5 * j + 3], b.data[5 * j + 4]}; }

std::array<float, 3> rgb(const Rgb& c) { return {c.r, c.g, c.b}; }

}  // namespace

TEST_CASE("element fields: listed beside the vertex fields, each triangle coloured flat by its value") {
  evomesh_test::FloatingPointTrap trap;
  // The unit square as two triangles, written to a file and loaded as a user's mesh: a vertex field
  // "t", element fields "density" (0 and 1) and "flux" (a vector: (3, 4) and (0, 0.5)).
  core2d::RectangleOptions rectangle;
  rectangle.nx = rectangle.ny = 1;
  core2d::TriMesh source = core2d::make_rectangle_mesh(rectangle);
  REQUIRE(source.n_live_faces() == 2);
  const int t = source.add_field(FieldInfo{"t", 1, TransferRule::Interpolate});
  const int density = source.add_element_field(ElementFieldInfo{"density", 1, ElementRule::Conserve});
  const int flux = source.add_element_field(ElementFieldInfo{"flux", 2, ElementRule::Conserve});
  for (core2d::VertexHandle v : source.vertices()) source.field(v, t)[0] = source.point(v)[0];
  int k = 0;
  for (core2d::FaceHandle f : source.faces()) {
    source.element_field(f.idx(), density, 0) = k;
    source.element_field(f.idx(), flux, 0) = k == 0 ? 3.0 : 0.0;
    source.element_field(f.idx(), flux, 1) = k == 0 ? 4.0 : 0.5;
    ++k;
  }
  const std::string path = temporary_path("evomesh_viewer_element_fields.vtu");
  write_mesh(path, source.to_data());

  App app;
  REQUIRE(app.load_file(path));
  CHECK(app.field_names() == std::vector<std::string>{"t", "density (element)", "flux (element)"});
  CHECK_FALSE(app.select_field("pressure"));
  CHECK(app.field_index == 0);
  CHECK_FALSE(app.chosen_field().element);  // entry 0: the vertex field t
  REQUIRE(app.select_field("density"));     // a bare element field's name
  CHECK(app.field_index == 1);
  const FieldChoice chosen = app.chosen_field();
  CHECK(chosen.element);
  CHECK(chosen.index == app.mesh->find_element_field("density"));
  CHECK(chosen.components == 1);

  app.color_by = ColorBy::Field;
  double lo = -1, hi = -1;
  std::vector<double> v = app.face_values(lo, hi);
  CHECK(lo == 0.0);
  CHECK(hi == 1.0);
  std::vector<double> seen;
  for (core2d::FaceHandle f : app.mesh->faces()) {
    CHECK(v[static_cast<std::size_t>(f.idx())] == app.mesh->element_field(f.idx(), chosen.index, 0));
    seen.push_back(v[static_cast<std::size_t>(f.idx())]);
  }
  std::sort(seen.begin(), seen.end());
  CHECK(seen == std::vector<double>{0.0, 1.0});

  // The draw buffer: three vertices of its own per triangle, all of the triangle's colour, the two
  // ends of the colour map.
  Camera2D cam;
  cam.width = 400;
  cam.height = 400;
  cam.fit(0, 0, 1, 1);
  Batch faces, edges, highlight;
  build_batches(app, cam, faces, edges, highlight);
  REQUIRE(faces.n_vertices() == 6);
  std::vector<std::array<float, 3>> colours;
  k = 0;
  for (core2d::FaceHandle f : app.mesh->faces()) {
    const std::size_t first = 3 * static_cast<std::size_t>(k++);
    CHECK(batch_color(faces, first + 1) == batch_color(faces, first));
    CHECK(batch_color(faces, first + 2) == batch_color(faces, first));
    const double value = app.mesh->element_field(f.idx(), chosen.index, 0);
    CHECK(batch_color(faces, first) == rgb(colormap(value)));
    colours.push_back(batch_color(faces, first));
  }
  std::sort(colours.begin(), colours.end());
  std::vector<std::array<float, 3>> ends = {rgb(colormap(0.0)), rgb(colormap(1.0))};
  std::sort(ends.begin(), ends.end());
  CHECK(colours == ends);

  // A vector element field: its magnitude (5 and 0.5), the bar over that range.
  REQUIRE(app.select_field("flux (element)"));
  CHECK(app.chosen_field().components == 2);
  v = app.face_values(lo, hi);
  CHECK(lo == Approx(0.5));
  CHECK(hi == Approx(5.0));
  const int flux_read = app.mesh->find_element_field("flux");
  for (core2d::FaceHandle f : app.mesh->faces())
    CHECK(v[static_cast<std::size_t>(f.idx())] ==
          Approx(std::hypot(app.mesh->element_field(f.idx(), flux_read, 0), app.mesh->element_field(f.idx(), flux_read, 1))));
  double bar_lo = 0, bar_hi = 0;
  app.value_range(bar_lo, bar_hi);
  CHECK(bar_lo == lo);
  CHECK(bar_hi == hi);

  // The vertex field still: the mean over the corners (t = x: 1/3 and 2/3 on the two triangles).
  REQUIRE(app.select_field("t"));
  v = app.face_values(lo, hi);
  seen.clear();
  for (core2d::FaceHandle f : app.mesh->faces()) seen.push_back(v[static_cast<std::size_t>(f.idx())]);
  std::sort(seen.begin(), seen.end());
  REQUIRE(seen.size() == 2);
  CHECK(seen[0] == Approx(1.0 / 3));
  CHECK(seen[1] == Approx(2.0 / 3));

  // Through the pipeline the element field is carried (common/element_transfer.h) and still coloured.
  REQUIRE(app.select_field("density"));
  app.step_cycle();
  REQUIRE(app.done);
  CHECK(app.mesh->n_live_faces() > 2);
  CHECK(app.field_names() == std::vector<std::string>{"t", "density (element)", "flux (element)"});
  v = app.face_values(lo, hi);
  for (core2d::FaceHandle f : app.mesh->faces()) {
    const double x = v[static_cast<std::size_t>(f.idx())];
    CHECK(x == app.mesh->element_field(f.idx(), app.chosen_field().index, 0));
    CHECK(x >= lo);
    CHECK(x <= hi);
  }
}
