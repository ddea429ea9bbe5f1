// The viewer's logic without a window: the step script, the camera, the colour map, stepping; and
// that what the viewer steps is what the command runs (the same mesh, vertex by vertex); element
// fields in the Field colouring (flat per triangle).
#include "apps/in_place.h"
#include "core2d/pipeline.h"
#include "core2d/rectangle_mesh.h"
#include "demos/demos.h"
#include "io/mesh_io.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/same_mesh.h"
#include "viewer/actions.h"
#include "viewer/app.h"
#include "viewer/batch.h"
#include "viewer/camera.h"
#include "viewer/drivers.h"
#include "viewer/layout.h"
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

TEST_CASE("a mesh file's refine stepped, insertion events with cavity and circle") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  REQUIRE(app.load_file(std::string(EVOMESH_TEST_DATA) + "/io/medit_square.mesh", "refine", {"--size", "0.1"}));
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

TEST_CASE("running: ops_per_frame attempts per frame, colour by sigma_min of the last move") {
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

}  // namespace

TEST_CASE("a 2D mesh file: the viewer's refine, op by op, makes the mesh of evomesh refine FILE") {
  evomesh_test::FloatingPointTrap trap;
  struct Case {
    std::string path;
    std::vector<std::string> options;  // those of `evomesh refine`
  };
  const std::vector<Case> cases = {
      {std::string(EVOMESH_TEST_DATA) + "/io/medit_square.mesh", {"--size", "0.1"}},     // refined
      {write_fine_square("evomesh_viewer_fine_square.vtu", 0.0), {"--size", "0.25"}},    // coarsened, then enriched
      {write_fine_square("evomesh_viewer_fine_square_rho.vtu", 0.2), {}}};              // the file's rho kept
  for (const Case& c : cases) {
    INFO(c.path);
    App app;
    REQUIRE(app.load_file(c.path, "refine", c.options));
    const std::size_t before = app.mesh->n_live_faces();
    while (!app.done) app.step_op();
    const auto* driver = dynamic_cast<const PipelineDriver<core2d::TriMesh>*>(app.driver.get());
    REQUIRE(driver != nullptr);
    std::vector<PipelineStage> stages;
    for (const PipelineRecord& r : driver->pipeline().records()) stages.push_back(r.stage);
    CHECK(stages == std::vector<PipelineStage>{PipelineStage::Swap, PipelineStage::Rho, PipelineStage::Coarsen, PipelineStage::Swap,
                                               PipelineStage::Enrich});
    // the command, in memory
    app::AnyMesh mesh = app::load_mesh(c.path, false, true);
    const bool had_rho = mesh.tri.has_rho();
    app::apply_command("refine", mesh, c.options, c.path);
    CHECK(mesh_difference(*app.mesh, mesh.tri) == "");
    CHECK(app.info.valid);
    if (c.path.find("fine_square.vtu") != std::string::npos) {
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
  REQUIRE(app.start_action("refine", {"--size", "0.2"}));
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

// --- issue 26: a user's own mesh, as it is; its actions are the command's -----------------------------

namespace {

const std::string kGraded = std::string(EVOMESH_TEST_DATA) + "/core2d/graded.msh";
const std::string kTwoRegions = std::string(EVOMESH_TEST_DATA) + "/core2d/two_regions.msh";

// Same counts and the same coordinates, vertex by vertex (live vertices in order).
void check_same_points(const core2d::TriMesh& a, const core2d::TriMesh& b) {
  REQUIRE(a.n_live_vertices() == b.n_live_vertices());
  REQUIRE(a.n_live_faces() == b.n_live_faces());
  std::vector<std::array<double, 2>> pa, pb;
  for (core2d::VertexHandle v : a.vertices()) pa.push_back({a.point(v)[0], a.point(v)[1]});
  for (core2d::VertexHandle v : b.vertices()) pb.push_back({b.point(v)[0], b.point(v)[1]});
  CHECK(pa == pb);
}

}  // namespace

TEST_CASE("issue 26: a user's file opens as it is, and nothing changes until an action is chosen") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  REQUIRE(app.load_file(kGraded));
  CHECK(app.action == "view");
  CHECK(app.done);
  const app::AnyMesh file = app::load_mesh(kGraded, false, true);
  CHECK(app.mesh->n_live_faces() == 2611u);  // not swapped, not refined
  CHECK(mesh_difference(*app.mesh, file.tri) == "");
  CHECK(app.step_op() == StepStatus::Done);
  app.step_stage();
  app.step_cycle();
  app.run_word(ScriptWord{StepUnit::Cycle, 3});
  CHECK(mesh_difference(*app.mesh, file.tri) == "");
  CHECK(app.history->total() == 0);
  CHECK(app.status_line().find("as it is") != std::string::npos);
  CHECK_FALSE(app.mesh->has_rho());
  // restart reads the file again, as it is
  REQUIRE(app.restart());
  CHECK(mesh_difference(*app.mesh, file.tri) == "");
}

TEST_CASE("issue 26: --save writes the mesh as it is (round trip), and after an action the mesh of the action") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  REQUIRE(app.load_file(kGraded));
  for (const char* ext : {".msh", ".vtu", ".mesh"}) {
    INFO(ext);
    const std::string path = temporary_path(std::string("evomesh_viewer_save") + ext);
    REQUIRE(app.save(path));
    App again;
    REQUIRE(again.load_file(path));
    check_same_points(*again.mesh, *app.mesh);
    CHECK(again.facet_tags() == app.facet_tags());
    CHECK(again.tag_name(4) == "body");
  }
  REQUIRE(app.start_action("swap", {}));
  app.step_cycle();
  const std::string path = temporary_path("evomesh_viewer_save_swapped.msh");
  REQUIRE(app.save(path));
  App again;
  REQUIRE(again.load_file(path));
  check_same_points(*again.mesh, *app.mesh);
  CHECK_FALSE(app.save("/nonexistent/dir/out.msh"));
  CHECK(app.error.find("/nonexistent/dir/out.msh") != std::string::npos);
  CHECK_FALSE(app.save(temporary_path("evomesh_viewer_save.txt")));  // an unknown extension
}

TEST_CASE("issue 26: the move action is evomesh move (the same options on the same file)") {
  evomesh_test::FloatingPointTrap trap;
  const std::vector<std::vector<std::string>> runs = {{"--tag", "body", "--translate", "0.6,0", "--cycles", "2"},
                                                      {"--tag", "4", "--rotate", "30", "--about", "1.5,1", "--cycles", "1", "--scheme", "laplace"}};
  for (const std::vector<std::string>& options : runs) {
    INFO(options[3]);
    App app;
    REQUIRE(app.load_file(kGraded, "move", options));
    CHECK(app.driver->n_cycles() == std::stoi(options[5]));
    while (!app.done) app.step_op();
    CHECK_FALSE(app.driver->failed());
    app::AnyMesh command = app::load_mesh(kGraded, false, true);
    app::apply_command("move", command, options, kGraded);
    check_same_points(*app.mesh, command.tri);
    CHECK(app.info.valid);
  }
  // the panel follows the request: --scheme laplace
  App app;
  REQUIRE(app.load_file(kGraded, "move", runs[1]));
  CHECK(app.params.scheme == MotionScheme::Laplace);
}

TEST_CASE("issue 26: swap and coarsen are the command's too") {
  evomesh_test::FloatingPointTrap trap;
  for (const auto& [action, options] : std::vector<std::pair<std::string, std::vector<std::string>>>{{"swap", {}}, {"coarsen", {"--size", "0.3"}}}) {
    INFO(action);
    App app;
    REQUIRE(app.load_file(kGraded, action, options));
    app.step_cycle();
    REQUIRE(app.done);
    app::AnyMesh command = app::load_mesh(kGraded, false, true);
    app::apply_command(action, command, options, kGraded);
    CHECK(mesh_difference(*app.mesh, command.tri) == "");
  }
}

TEST_CASE("issue 26: adapt to a vertex field is the command's") {
  evomesh_test::FloatingPointTrap trap;
  // a fine square with the field f = exp(-20 |x - (0.3, 0.6)|^2), written as .vtu
  core2d::RectangleOptions rectangle;
  rectangle.nx = rectangle.ny = 12;
  core2d::TriMesh square = core2d::make_rectangle_mesh(rectangle);
  const int f = square.add_field(FieldInfo{"f", 1, TransferRule::Interpolate});
  for (core2d::VertexHandle v : square.vertices()) {
    const double dx = square.point(v)[0] - 0.3, dy = square.point(v)[1] - 0.6;
    square.field(v, f)[0] = std::exp(-20 * (dx * dx + dy * dy));
  }
  const std::string path = temporary_path("evomesh_viewer_adapt.vtu");
  write_mesh(path, square.to_data());
  const std::vector<std::string> options = {"--error", "f", "--passes", "2"};
  App app;
  REQUIRE(app.load_file(path, "adapt", options));
  CHECK(app.driver->n_cycles() == 1);
  while (!app.done) app.step_op();
  CHECK(app.history->applied(OperationKind::Insertion) > 0);
  app::AnyMesh command = app::load_mesh(path, false, true);
  app::apply_command("adapt", command, options, path);
  CHECK(mesh_difference(*app.mesh, command.tri) == "");
}

TEST_CASE("issue 26: bad actions and options are refused with a message naming them, the mesh kept") {
  App app;
  REQUIRE(app.load_file(kGraded));
  CHECK_FALSE(app.start_action("jump", {}));
  CHECK(app.error.find("jump") != std::string::npos);
  CHECK(app.error_status == 2);
  CHECK_FALSE(app.start_action("move", {"--translate", "1,0"}));
  CHECK(app.error.find("--tag") != std::string::npos);
  CHECK_FALSE(app.start_action("move", {"--tag", "nozzle", "--translate", "1,0"}));
  CHECK(app.error.find("nozzle") != std::string::npos);
  CHECK(app.error.find("body") != std::string::npos);  // the tags the mesh has
  CHECK(app.error_status == 2);
  CHECK_FALSE(app.start_action("coarsen", {}));
  CHECK(app.error.find("--size") != std::string::npos);
  CHECK_FALSE(app.start_action("adapt", {"--error", "pressure"}));
  CHECK(app.error.find("pressure") != std::string::npos);
  CHECK(app.error_status == 1);
  CHECK_FALSE(app.start_action("refine", {"--report", "r.json"}));
  CHECK(app.error.find("--report") != std::string::npos);
  CHECK(app.mesh->n_live_faces() == 2611u);
  CHECK(app.action == "view");
  CHECK_FALSE(app.load_file("/nonexistent/mesh.msh"));
  CHECK(app.error.find("/nonexistent/mesh.msh") != std::string::npos);
  CHECK(app.error_status == 1);
  // the viewer's option table: the command's names, the files' options refused
  bool takes_value = false;
  CHECK(is_action_option("move", "tag", takes_value));
  CHECK(takes_value);
  CHECK(is_action_option("refine", "size", takes_value));
  CHECK(is_action_option("coarsen", "no-swap", takes_value));
  CHECK_FALSE(takes_value);
  CHECK_FALSE(is_action_option("refine", "report", takes_value));
  CHECK_FALSE(is_action_option("swap", "size", takes_value));
  CHECK_FALSE(is_action_option("view", "size", takes_value));
  CHECK(split_options("--tag 'my body' --translate 1,0") == std::vector<std::string>{"--tag", "my body", "--translate", "1,0"});
}

TEST_CASE("issue 26: the legend names the regions and the tags (gmsh physical names), each its own colour") {
  App app;
  REQUIRE(app.load_file(kTwoRegions));
  app.color_by = ColorBy::Region;
  std::vector<LegendEntry> legend = app.legend();
  REQUIRE(legend.size() == 2);
  CHECK(legend[0].region);
  CHECK(legend[0].label() == "10 upstream");
  CHECK(legend[1].label() == "11 downstream");
  CHECK(legend[0].count + legend[1].count == app.mesh->n_live_faces());
  CHECK(rgb(legend[0].color) != rgb(legend[1].color));
  // the triangles are drawn in their region's colour
  Camera2D cam;
  cam.width = cam.height = 400;
  Batch faces, edges, highlight;
  build_batches(app, cam, faces, edges, highlight);
  std::set<std::array<float, 3>> colours;
  for (std::size_t j = 0; j < faces.n_vertices(); ++j) colours.insert(batch_color(faces, j));
  CHECK(colours == std::set<std::array<float, 3>>{rgb(legend[0].color), rgb(legend[1].color)});
  app.color_by = ColorBy::Tag;
  legend = app.legend();
  std::vector<std::string> labels;
  for (const LegendEntry& e : legend) {
    CHECK_FALSE(e.region);
    labels.push_back(e.label());
  }
  CHECK(std::find(labels.begin(), labels.end(), "1 inlet") != labels.end());
  CHECK(std::find(labels.begin(), labels.end(), "4 ellipse") != labels.end());
  build_batches(app, cam, faces, edges, highlight);
  CHECK(highlight.n_vertices() > 0);  // the tagged edges, thick
  for (std::size_t j = 0; j < faces.n_vertices(); ++j) CHECK(batch_color(faces, j) == rgb(kTagBackground));
  // a colour map has no legend; a file without names: the numbers
  app.color_by = ColorBy::MinAngle;
  CHECK(app.legend().empty());
  REQUIRE(app.load_file(std::string(EVOMESH_TEST_DATA) + "/io/medit_square.mesh"));
  app.color_by = ColorBy::Tag;
  for (const LegendEntry& e : app.legend()) CHECK(e.label() == std::to_string(e.number) + (e.name.empty() ? "" : " " + e.name));
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < i; ++j) CHECK(rgb(category_color(i)) != rgb(category_color(j)));
}

TEST_CASE("issue 26: framing fills the free area, ticks are round values, the 3D view faces the cut") {
  // 2D: a 4 x 1 box in a 1000 x 600 viewport with panels 356 left, 266 right, 48 at the bottom
  const Margins m{356, 266, 0, 48};
  const Camera2D cam = frame_2d(0, 0, 4, 1, 1000, 600, m);
  const auto a = cam.to_screen(0, 0), b = cam.to_screen(4, 1);
  CHECK(a[0] >= m.left);
  CHECK(b[0] <= 1000 - m.right);
  CHECK(b[1] >= 0);
  CHECK(a[1] <= 600 - m.bottom);
  CHECK(b[0] - a[0] == Approx(0.96 * (1000 - m.left - m.right)));  // the width limits it
  CHECK(0.5 * (a[1] + b[1]) == Approx(0.5 * (600 - m.bottom)));    // centred in the free height
  // 3D: every corner of the box projects inside the free area, one close to its edge
  Camera3D cam3;
  cam3.width = 1000;
  cam3.height = 600;
  cam3.yaw_deg = 90;
  cam3.pitch_deg = 15;
  frame_3d(cam3, {0, 0, 0}, {4, 1, 1}, m);
  double lo_x = 1e9, hi_x = -1e9;
  for (int c = 0; c < 8; ++c) {
    double sx = 0, sy = 0;
    REQUIRE(cam3.to_screen({(c & 1) ? 4.0 : 0.0, (c & 2) ? 1.0 : 0.0, (c & 4) ? 1.0 : 0.0}, sx, sy));
    CHECK(sx >= m.left - 1e-6);
    CHECK(sx <= 1000 - m.right + 1e-6);
    CHECK(sy >= -1e-6);
    CHECK(sy <= 600 - m.bottom + 1e-6);
    lo_x = std::min(lo_x, sx);
    hi_x = std::max(hi_x, sx);
  }
  CHECK(hi_x - lo_x > 0.85 * (1000 - m.left - m.right));
  CHECK(nice_ticks(0, 180, 7) == std::vector<double>{0, 50, 100, 150});
  CHECK(nice_ticks(0, 2611, 4) == std::vector<double>{0, 1000, 2000});
  CHECK(nice_ticks(0.25, 0.5, 3) == std::vector<double>{0.3, 0.4, 0.5});
  CHECK(tick_label(0.25) == "0.25");
  CHECK(tick_label(20000) == "2e+04");
  View3D view;
  CHECK(default_orbit(view) == std::array<double, 2>{35, 25});
  view.clip = true;
  view.clip_axis = 1;
  CHECK(default_orbit(view) == std::array<double, 2>{90, 15});
  // sphere-in-box opens cut through the sphere, seen from the cut's side
  App app;
  REQUIRE(app.load_demo("sphere-in-box"));
  CHECK(app.view3d.clip);
  CHECK(app.view3d.clip_axis == 1);
  CHECK(default_orbit(app.view3d) == std::array<double, 2>{90, 15});
}

TEST_CASE("issue 26: the status line names the operation shown, in 3D sliver removal") {
  RecordedEvent e;
  e.kind = OperationKind::Swap;
  e.stage = "sliver";
  e.vertices = {{3, 4, -1, -1}};
  CHECK(e.operation_name(3) == "sliver removal: edge removal");
  e.vertices = {{3, 4, 5, 6}};
  CHECK(e.operation_name(3) == "sliver removal: 2-3 face swap");
  CHECK(e.operation_name(2) == "Delaunay swap");
  e.kind = OperationKind::Insertion;
  CHECK(e.operation_name(3) == "sliver removal: insertion");
  e.stage = "enrich";
  CHECK(e.operation_name(3) == "insertion");
  App app;
  REQUIRE(app.load_demo("box3d"));
  app.step_stage();  // the enrich stage ended: the next step is in the sliver stage
  for (int i = 0; i < 40 && app.last_event()->stage != "sliver"; ++i) app.step_op();
  REQUIRE(app.last_event()->stage == "sliver");
  const std::string status = app.status_line();
  CHECK(status.find("sliver removal") != std::string::npos);
  CHECK(status.find("[stage sliver]") != std::string::npos);
}
