// The viewer's logic without a window: the step script, the camera, the colour map, stepping.
#include "viewer/app.h"
#include "viewer/camera.h"
#include "viewer/step_script.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace evomesh;
using namespace evomesh::viewer;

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
  App a, b;
  REQUIRE(a.load_demo("rotating-ellipse"));
  REQUIRE(b.load_demo("rotating-ellipse"));
  a.step_cycle();
  while (b.driver->cycle() == 0 && !b.done) b.step_op();
  CHECK(a.steps == b.steps);
  CHECK(a.mesh->n_live_faces() == b.mesh->n_live_faces());
  CHECK(a.history->total() == b.history->total());
  CHECK(a.history->applied(OperationKind::Collapse) == b.history->applied(OperationKind::Collapse));
}

TEST_CASE("skip refused: every op is applied") {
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
  App app;
  REQUIRE(app.load_demo("cylinder-channel"));
  const std::size_t before = app.mesh->n_live_faces();
  CHECK(app.driver->stage_name() == "estimate");
  app.step_cycle();
  CHECK(app.driver->cycle() == 1);
  CHECK(app.mesh->n_live_faces() > before);
  CHECK(app.history->applied(OperationKind::Insertion) > 0);
  CHECK(app.info.valid);
  CHECK(app.field_names().size() == 1);
}

TEST_CASE("a mesh file: swap and enrichment stepping, insertion events with cavity and circle") {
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
