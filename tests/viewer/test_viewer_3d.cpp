// The 3D view's logic without a window: the orbit camera, stepping a tetrahedral mesh through the
// 3D enrichment, the events' resolution, the clipping plane's cut and the highlight, element fields
// coloured per tetrahedron.
#include "apps/in_place.h"
#include "core3d/check.h"
#include "io/mesh_io.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/same_mesh.h"
#include "viewer/app.h"
#include "viewer/batch.h"
#include "viewer/camera.h"
#include "viewer/drivers.h"
#include "viewer/scene3d.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

using namespace evomesh;
using namespace evomesh::viewer;
using evomesh_test::mesh_difference;

namespace {

// Pixel of world point p through the GL matrix (clip -> NDC -> pixels, y down).
std::array<double, 2> through_matrix(const Camera3D& cam, const Vec3d& p) {
  const std::array<float, 16> m = cam.matrix();
  double c[4];
  for (int r = 0; r < 4; ++r) c[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
  return {(c[0] / c[3] + 1) * 0.5 * cam.width, (1 - c[1] / c[3]) * 0.5 * cam.height};
}

bool has_magenta(const Batch& b) {
  for (std::size_t i = 0; i + 4 < b.data.size(); i += 5)
    if (b.data[i + 2] == 1.0f && b.data[i + 3] == 0.0f && b.data[i + 4] == 1.0f) return true;
  return false;
}

}  // namespace

TEST_CASE("orbit camera: fit, projection, orbit, pan and zoom", "[viewer][3d]") {
  Camera3D cam;
  cam.width = 1000;
  cam.height = 600;
  cam.fit({0, 0, 0}, {2, 1, 1});
  CHECK(cam.target[0] == Approx(1.0));
  CHECK(cam.target[2] == Approx(0.5));
  double sx = 0, sy = 0;
  REQUIRE(cam.to_screen(cam.target, sx, sy));
  CHECK(sx == Approx(500.0));
  CHECK(sy == Approx(300.0));
  // the box's corners are all inside the viewport
  for (double x : {0.0, 2.0})
    for (double y : {0.0, 1.0})
      for (double z : {0.0, 1.0}) {
        REQUIRE(cam.to_screen({x, y, z}, sx, sy));
        CHECK(sx > 0);
        CHECK(sx < 1000);
        CHECK(sy > 0);
        CHECK(sy < 600);
      }
  // the GL matrix and to_screen agree
  const Vec3d p{0.3, 0.9, 0.1};
  REQUIRE(cam.to_screen(p, sx, sy));
  const auto q = through_matrix(cam, p);
  CHECK(q[0] == Approx(sx).margin(1e-3));
  CHECK(q[1] == Approx(sy).margin(1e-3));
  // z is up: a point above the target is higher on the screen
  double ux = 0, uy = 0;
  REQUIRE(cam.to_screen({1.0, 0.5, 0.9}, ux, uy));
  CHECK(uy < 300.0);
  // orbit keeps the target and the distance; the pitch stays below 90 degrees
  const Vec3d e0 = cam.eye();
  const double d = cam.distance;
  cam.orbit_pixels(100, 50);
  CHECK(cam.yaw_deg == Approx(35.0 - 40.0));
  CHECK(cam.pitch_deg == Approx(25.0 + 20.0));
  const Vec3d e1 = cam.eye();
  CHECK(std::hypot(e1[0] - cam.target[0], e1[1] - cam.target[1], e1[2] - cam.target[2]) == Approx(d));
  CHECK(e1 != e0);
  cam.orbit_pixels(0, 1000);
  CHECK(cam.pitch_deg == 89.0);
  // pan: the target's pixel follows the mouse
  cam.orbit_pixels(0, -1000);
  cam.pitch_deg = 20;
  const Vec3d before = cam.target;
  double bx = 0, by = 0, ax = 0, ay = 0;
  REQUIRE(cam.to_screen(before, bx, by));
  cam.pan_pixels(30, -12);
  REQUIRE(cam.to_screen(before, ax, ay));
  CHECK(ax - bx == Approx(30.0).margin(1e-6));
  CHECK(ay - by == Approx(-12.0).margin(1e-6));
  cam.zoom(2.0);
  CHECK(cam.distance == Approx(0.5 * d));
  cam.reset({0, 0, 0}, {2, 1, 1});
  CHECK(cam.yaw_deg == 35.0);
  CHECK(cam.distance == Approx(d));
  // behind the eye: not projected
  const Vec3d behind{2 * cam.eye()[0] - cam.target[0], 2 * cam.eye()[1] - cam.target[1], 2 * cam.eye()[2] - cam.target[2]};
  CHECK_FALSE(cam.to_screen(behind, sx, sy));
}

TEST_CASE("box3d: one op is one attempt of the 3D enricher, events resolved to positions", "[viewer][3d]") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  REQUIRE(app.load_demo("box3d"));
  CHECK(app.dim() == 3);
  REQUIRE(app.mesh3d);
  CHECK_FALSE(app.mesh);
  CHECK(app.mesh3d->n_tets() == 6u * 4 * 4 * 4);
  CHECK(app.info.dim == 3);
  CHECK(app.info.elements == 384);
  CHECK(app.info.valid);
  CHECK(app.driver->stage_name() == "enrich");
  CHECK(app.per_cycle.size() == 1);
  CHECK(app.bbox_hi[2] == 1.0);

  bool split_seen = false, insertion_seen = false;
  for (int i = 0; i < 400 && !(split_seen && insertion_seen); ++i) {
    const long before = app.history->total();
    const StepStatus s = app.step_op();
    REQUIRE(s != StepStatus::Done);
    REQUIRE(app.history->total() == before + 1);  // one attempt, one event
    const RecordedEvent& e = *app.last_event();
    REQUIRE(e.resolved);
    CHECK(e.cavity_xyz.size() % 4 == 0);
    if (e.kind == OperationKind::BoundarySplit && e.applied()) {
      // the edge's ends and the new vertex, at the chord midpoint; the highlight is its star
      REQUIRE(e.vertex_found[0]);
      REQUIRE(e.vertex_found[1]);
      REQUIRE(e.vertex_found[2]);
      for (int k = 0; k < 3; ++k) CHECK(e.vertex_xyz[2][k] == Approx(0.5 * (e.vertex_xyz[0][k] + e.vertex_xyz[1][k])));
      CHECK(e.cavity_xyz.size() >= 4);
      split_seen = true;
    }
    if (e.kind == OperationKind::Insertion && e.applied()) {
      // the new vertex at the inserted point; the cavity copied (4 ids per tetrahedron)
      REQUIRE(e.vertex_found[0]);
      for (int k = 0; k < 3; ++k) CHECK(e.vertex_xyz[0][k] == e.point[k]);
      CHECK(e.cavity_stride == 4);
      CHECK(e.cavity.size() == e.cavity_xyz.size());
      CHECK(e.radius > 0);
      insertion_seen = true;
    }
  }
  CHECK(split_seen);
  CHECK(insertion_seen);
  CHECK(core3d::check_mesh(*app.mesh3d).ok());
  CHECK(app.status_line().find("section") != std::string::npos);
}

TEST_CASE("box3d: stage enrich then sliver, the cycle ends valid, finer and with better dihedrals", "[viewer][3d]") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  REQUIRE(app.load_demo("box3d"));
  app.step_stage();
  CHECK(app.driver->stages_ended() == 1);
  CHECK(app.driver->stage_name() == "sliver");
  CHECK(app.last_event()->stage == "sliver");  // the call that ended the stage made the first sliver attempt
  const double before_slivers = app.info.min_dihedral_deg;
  const std::size_t tets_enriched = app.info.elements;
  CHECK(tets_enriched > 3 * 384);
  CHECK(app.info.valid);
  app.step_cycle();
  CHECK(app.done);
  CHECK(app.driver->cycle() == 1);
  CHECK(app.driver->stages_ended() == 2);
  CHECK(app.driver->stage_name() == "done");
  REQUIRE(app.per_cycle.size() == 2);
  CHECK(app.per_cycle[1].elements == app.info.elements);
  CHECK(app.info.valid);
  CHECK(app.mesh3d->n_tet_slots() == app.mesh3d->n_tets());  // compacted
  CHECK(app.info.min_dihedral_deg > before_slivers);
  CHECK(app.info.min_dihedral_deg > 5.0);
  CHECK(app.history->applied(OperationKind::Insertion) > 0);
  CHECK(app.history->applied(OperationKind::BoundarySplit) > 0);
  CHECK(app.history->applied(OperationKind::Swap) > 0);
  CHECK(app.step_op() == StepStatus::Done);
  WARN("box3d: " << app.info.elements << " tetrahedra, dihedrals " << app.info.min_dihedral_deg << " - " << app.info.max_dihedral_deg << " (before sliver removal "
                 << before_slivers << "), " << app.history->total() << " attempts");
}

TEST_CASE("box3d: stepping by op and by cycle give the same mesh", "[viewer][3d]") {
  evomesh_test::FloatingPointTrap trap;
  App a, b;
  a.params.box_cells = b.params.box_cells = 2;
  a.params.box_rho = b.params.box_rho = 0.25;
  REQUIRE(a.load_demo("box3d"));
  REQUIRE(b.load_demo("box3d"));
  a.step_cycle();
  while (!b.done) b.step_op();
  CHECK(a.steps == b.steps);
  CHECK(a.history->total() == b.history->total());
  CHECK(mesh_difference(*a.mesh3d, *b.mesh3d) == "");
}

TEST_CASE("clipping plane: the cut tetrahedra and the surface behind, exactly on the Kuhn box", "[viewer][3d]") {
  App app;
  REQUIRE(app.load_demo("box3d"));
  Scene3D scene;
  build_scene_3d(app, scene);
  CHECK(scene.n_surface_faces == app.mesh3d->n_boundary_faces());
  CHECK(app.mesh3d->n_boundary_faces() == 6u * 16 * 2);
  CHECK(scene.n_cut_tets == 0);
  CHECK(scene.faces.n_vertices() == 3 * scene.n_surface_faces);
  // every edge once: 6 sides of a 4x4 grid of squares with one diagonal each, minus the shared box edges
  CHECK(scene.edges.n_vertices() == 2 * (6 * (2 * 4 * 5 + 16) - 12 * 4));
  {
    std::set<std::pair<std::array<float, 3>, std::array<float, 3>>> seen;
    for (std::size_t i = 0; i + 17 < scene.edges.data.size(); i += 18) {
      std::array<float, 3> a{scene.edges.data[i], scene.edges.data[i + 1], scene.edges.data[i + 2]};
      std::array<float, 3> b{scene.edges.data[i + 9], scene.edges.data[i + 10], scene.edges.data[i + 11]};
      if (b < a) std::swap(a, b);
      CHECK(seen.insert({a, b}).second);
    }
  }
  // x = 0.5 is a plane of the grid: the layer of cells in [0.5, 0.75] is cut (each Kuhn tetrahedron
  // spans its cell's x range), 16 cells of 6; behind it the x = 0 side (32 triangles) and half of
  // the four sides around (4 x 16); the slab shows its two 32-triangle walls and its 4 x 8 sides.
  app.view3d.clip = true;
  app.view3d.clip_axis = 0;
  app.view3d.clip_fraction = 0.5;
  CHECK(app.clip_value() == 0.5);
  build_scene_3d(app, scene);
  CHECK(scene.n_cut_tets == 96);
  CHECK(scene.n_surface_faces == 32 + 4 * 16);
  CHECK(scene.n_cut_faces == 2 * 32 + 4 * 8);
  CHECK(scene.faces.n_vertices() == 3 * (scene.n_surface_faces + scene.n_cut_faces));
  // inside a cell layer: the same layer is cut
  app.view3d.clip_fraction = 0.6;
  build_scene_3d(app, scene);
  CHECK(scene.n_cut_tets == 96);
  // the plane along z at the bottom: the bottom layer cut, nothing behind
  app.view3d.clip_axis = 2;
  app.view3d.clip_fraction = 0.0;
  build_scene_3d(app, scene);
  CHECK(scene.n_cut_tets == 96);
  CHECK(scene.n_surface_faces == 0);
  // at the top: nothing cut, the whole surface behind
  app.view3d.clip_fraction = 1.0;
  build_scene_3d(app, scene);
  CHECK(scene.n_cut_tets == 0);
  CHECK(scene.n_surface_faces == 192);
  // the cut tetrahedra are coloured by the measure: the Kuhn tetrahedra's minimum dihedral is 45 degrees
  CHECK(app.tet_value(0) == Approx(45.0));
  double lo = 0, hi = 0;
  const std::vector<double> v = app.tet_values(lo, hi);
  CHECK(v.size() == 384);
  CHECK(lo == 0);
  CHECK(hi == Approx(70.5288));
  app.color_by = ColorBy::Rho;
  app.value_range(lo, hi);
  CHECK(lo == 0.15);
  CHECK(hi == lo + 1.0);  // uniform: a unit range
  CHECK(app.tet_value(5) == Approx(0.15));
  app.color_by = ColorBy::Shape;
  CHECK(app.tet_value(0) > 0.5);
  CHECK(app.tet_value(0) < 1.0);
}

TEST_CASE("3D highlight: the operation's tetrahedra in the scene, magenta in the overlay", "[viewer][3d]") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  REQUIRE(app.load_demo("box3d"));
  Camera3D cam;
  cam.width = 800;
  cam.height = 600;
  cam.fit(app.bbox_lo, app.bbox_hi);
  Scene3D scene;
  Batch overlay;
  build_scene_3d(app, scene);
  build_overlay_3d(app, cam, overlay);
  CHECK(scene.highlight.n_vertices() == 0);  // no operation yet
  CHECK(overlay.n_vertices() == 0);
  app.step_op();
  REQUIRE(app.last_event());
  build_scene_3d(app, scene);
  build_overlay_3d(app, cam, overlay);
  CHECK(scene.highlight.n_vertices() == 3 * app.last_event()->cavity_xyz.size());  // 4 faces of 3 per tetrahedron of 4 points
  CHECK(scene.highlight.n_vertices() > 0);
  CHECK(has_magenta(overlay));
  app.show_highlight = false;
  build_scene_3d(app, scene);
  build_overlay_3d(app, cam, overlay);
  CHECK(scene.highlight.n_vertices() == 0);
  CHECK(overlay.n_vertices() == 0);
  // the pixel camera maps pixel coordinates (y up) to clip space
  const Camera2D px = pixel_camera(800, 600);
  const auto m = px.matrix();
  CHECK(m[0] * 800 + m[12] == Approx(1.0));
  CHECK(m[5] * 0 + m[13] == Approx(-1.0));
}

TEST_CASE("a tetrahedral file: the viewer's refine, op by op, makes the mesh of evomesh refine", "[viewer][3d]") {
  evomesh_test::FloatingPointTrap trap;
  const std::string path = std::string(EVOMESH_TEST_DATA) + "/viewer/slab_tets.mesh";
  const std::vector<std::string> options = {"--size", "0.35"};
  App app;
  REQUIRE(app.load_file(path, "refine", options));
  while (!app.done) app.step_op();
  const auto* driver = dynamic_cast<const PipelineDriver<core3d::TetMesh>*>(app.driver.get());
  REQUIRE(driver != nullptr);
  std::vector<PipelineStage> stages;
  for (const PipelineRecord& r : driver->pipeline().records()) stages.push_back(r.stage);
  CHECK(stages == std::vector<PipelineStage>{PipelineStage::Rho, PipelineStage::Enrich, PipelineStage::Slivers});
  // `evomesh refine FILE OUT --size 0.35`, in memory
  app::AnyMesh mesh = app::load_mesh(path, false, true);
  app::apply_command("refine", mesh, options, path);
  CHECK(mesh_difference(*app.mesh3d, mesh.tet) == "");
  CHECK(app.info.valid);
}

TEST_CASE("a tetrahedral file opens as it is, refine then sets rho and enriches, a 2D file is 2D", "[viewer][3d]") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  REQUIRE(app.load_file(std::string(EVOMESH_TEST_DATA) + "/viewer/slab_tets.mesh"));
  CHECK(app.dim() == 3);
  CHECK(app.mesh3d->n_tets() == 6u * 4 * 2 * 2);
  CHECK_FALSE(app.mesh3d->has_rho());
  CHECK(app.driver->stage_name() == "view");
  CHECK(app.done);
  CHECK(app.step_op() == StepStatus::Done);  // view: nothing changes
  CHECK(app.mesh3d->n_tets() == 96u);
  REQUIRE(app.start_action("refine", {"--size", "0.35"}));
  CHECK(app.driver->stage_name() == "rho");
  app.step_op();  // the refine pipeline's rho stage: one attempt, no event
  CHECK(app.history->total() == 0);
  REQUIRE(app.mesh3d->has_rho());
  CHECK(app.mesh3d->rho(0) == Approx(0.35));
  app.step_cycle();
  CHECK(app.done);
  CHECK(app.info.valid);
  CHECK(app.info.elements > 96);
  REQUIRE(app.load_file(std::string(EVOMESH_TEST_DATA) + "/io/medit_square.mesh"));
  CHECK(app.dim() == 2);
  CHECK_FALSE(app.mesh3d);
  REQUIRE(app.load_demo("box3d"));
  CHECK(app.dim() == 3);
  CHECK_FALSE(app.mesh);
  CHECK(std::string(to_string(ColorBy::MinAngle, 3)) == "minimum dihedral angle");
  for (int tag = 0; tag < 16; ++tag) {
    const Rgb c = tag_color(tag);
    CHECK_FALSE((c.r == c.g && c.g == c.b));
    CHECK_FALSE((c.r > 0.9f && c.g < 0.1f && c.b > 0.9f));
  }
}

// --- the 3D dynamic cycle (sphere-in-box) ------------------------------------------------------------

namespace {

double sphere_x(const core3d::TetMesh& m) {
  for (const auto& [tag, shape] : m.surfaces())
    if (tag == 4) return shape.point[0];
  return -1.0;
}

// The middle of the x range of the corners of the boundary faces on tag 4 (the sphere).
double sphere_vertices_x(const core3d::TetMesh& m) {
  double lo = 1e300, hi = -1e300;
  for (const core3d::BoundaryFace& f : m.boundary_faces()) {
    if (f.tag != 4) continue;
    for (int v : f.v) {
      lo = std::min(lo, m.point(v)[0]);
      hi = std::max(hi, m.point(v)[0]);
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST_CASE("sphere-in-box: stage by stage the 3D cycle moves the sphere and stays valid", "[viewer][3d][cycle3d]") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  REQUIRE(app.load_demo("sphere-in-box"));
  REQUIRE(app.dim() == 3);
  const double x0 = sphere_x(*app.mesh3d);
  const double v0 = sphere_vertices_x(*app.mesh3d);
  CHECK(x0 == Approx(0.75));
  CHECK(v0 == Approx(0.75).margin(0.02));
  CHECK(app.driver->stage_name() == "move");
  CHECK(app.driver->n_cycles() == 5);
  CHECK(app.per_cycle.size() == 1);
  app.step_stage();  // the move: on this coarse mesh it stops short, the rest in a further round
  CHECK(app.driver->stages_ended() == 1);
  CHECK(app.driver->stage_name() == "coarsen");
  const double x1 = sphere_x(*app.mesh3d);
  CHECK(x1 > x0 + 0.05);
  CHECK(x1 <= 1.25 + 1e-12);
  CHECK(sphere_vertices_x(*app.mesh3d) == Approx(v0 + (x1 - x0)).margin(1e-9));  // the sphere's vertices moved rigidly with it
  CHECK(app.history->applied(OperationKind::MoveSubstep) >= 1);
  CHECK(core3d::check_mesh(*app.mesh3d).ok());
  // sigma_min of the move, kept by slot after the stage: below 1 somewhere, at least the monitor's limit
  const std::vector<double>* sigma = app.driver->sigma_min();
  REQUIRE(sigma != nullptr);
  REQUIRE(sigma->size() == app.mesh3d->n_tet_slots());
  const double smin = *std::min_element(sigma->begin(), sigma->end());
  CHECK(smin < 1.0);
  CHECK(smin >= 0.1);
}

TEST_CASE("sphere-in-box: by cycle, one plot entry per cycle, the scheme changes from the next cycle", "[viewer][3d][cycle3d]") {
  evomesh_test::FloatingPointTrap trap;
  App app;
  app.params.sphere_h = 0.5;  // coarser than the default 0.3: the test stays fast
  REQUIRE(app.load_demo("sphere-in-box"));
  const double v0 = sphere_vertices_x(*app.mesh3d);
  auto* d = dynamic_cast<DynamicCycleDriver<core3d::TetMesh>*>(app.driver.get());
  REQUIRE(d != nullptr);
  app.step_cycle();
  CHECK(app.driver->cycle() == 1);
  CHECK(d->scheme() == MotionScheme::Jacobi);
  CHECK(sphere_x(*app.mesh3d) == Approx(1.25).margin(1e-12));
  CHECK(sphere_vertices_x(*app.mesh3d) == Approx(v0 + 0.5).margin(1e-9));  // the sphere's extreme vertices moved rigidly
  CHECK(core3d::check_mesh(*app.mesh3d).ok());
  REQUIRE(app.per_cycle.size() == 2);  // one entry per cycle, whatever the rounds
  CHECK(app.per_cycle[1].cycle == 1);
  CHECK(app.per_cycle[1].elements == app.mesh3d->n_tets());
  CHECK(app.per_cycle[1].min_angle_deg > 0.0);
  REQUIRE(d->records().size() == 1);
  CHECK(d->records()[0].cycle == 1);
  CHECK(d->records()[0].substeps == app.history->applied(OperationKind::MoveSubstep));
  // the parameter panel: the next cycle moves by Laplace
  app.params.scheme = MotionScheme::Laplace;
  CHECK(d->scheme() == MotionScheme::Jacobi);
  CHECK(app.driver->stage_name() == "move");
  app.step_stage();
  CHECK(d->scheme() == MotionScheme::Laplace);
  CHECK(sphere_x(*app.mesh3d) > 1.25);
  CHECK(core3d::check_mesh(*app.mesh3d).ok());
}

// --- element fields (per tetrahedron) in the Field colouring --------------------------------------------

TEST_CASE("element fields in 3D: listed, and each tetrahedron's visible faces coloured by its value", "[3d]") {
  App app;
  REQUIRE(app.load_demo("box3d"));
  core3d::TetMesh& m = *app.mesh3d;
  const int slots = static_cast<int>(m.n_tet_slots());
  REQUIRE(slots == 384);
  // "slot": the tetrahedron's slot; "dir": a vector (slot, 0, 0), shown by its magnitude (the same)
  const int slot = m.add_element_field(ElementFieldInfo{"slot", 1, ElementRule::Conserve});
  const int dir = m.add_element_field(ElementFieldInfo{"dir", 3, ElementRule::Conserve});
  for (int t = 0; t < slots; ++t) {
    m.element_field(t, slot, 0) = t;
    m.element_field(t, dir, 0) = -t;
  }
  const std::vector<std::string> names = app.field_names();
  CHECK(std::find(names.begin(), names.end(), "slot (element)") != names.end());
  CHECK(std::find(names.begin(), names.end(), "dir (element)") != names.end());
  REQUIRE(app.select_field("slot"));
  app.color_by = ColorBy::Field;
  for (int t : {0, 7, 383}) CHECK(app.tet_value(t) == t);
  double lo = -1, hi = -1;
  app.value_range(lo, hi);
  CHECK(lo == 0);
  CHECK(hi == 383);
  REQUIRE(app.select_field("dir (element)"));
  CHECK(app.chosen_field().components == 3);
  CHECK(app.tet_value(7) == 7);  // |(-7, 0, 0)|
  REQUIRE(app.select_field("slot"));

  auto colour = [](const Batch3D& b, std::size_t j) { return std::array<float, 3>{b.data[9 * j + 6], b.data[9 * j + 7], b.data[9 * j + 8]}; };
  auto expected = [&](int t) {
    const Rgb c = colormap((t - lo) / (hi - lo));
    return std::array<float, 3>{c.r, c.g, c.b};
  };
  // The surface by measure: each boundary face the colour of the tetrahedron behind it.
  app.view3d.surface_by_tag = false;
  Scene3D scene;
  build_scene_3d(app, scene);
  REQUIRE(scene.n_surface_faces == m.n_boundary_faces());
  for (std::size_t k = 0; k < m.n_boundary_faces(); ++k)
    for (std::size_t j = 0; j < 3; ++j) CHECK(colour(scene.faces, 3 * k + j) == expected(m.boundary_faces()[k].tet));
  // The cut (x = 0.5): every face drawn is flat, and the faces of the cut show the colours of the
  // cut tetrahedra that have a face outside the slab (those inside it show none), each its own.
  app.view3d.clip = true;
  app.view3d.clip_axis = 0;
  app.view3d.clip_fraction = 0.5;
  build_scene_3d(app, scene);
  REQUIRE(scene.n_cut_tets == 96);
  std::set<std::array<float, 3>> cut_colours;
  for (std::size_t k = 0; k < scene.n_surface_faces + scene.n_cut_faces; ++k) {
    CHECK(colour(scene.faces, 3 * k + 1) == colour(scene.faces, 3 * k));
    CHECK(colour(scene.faces, 3 * k + 2) == colour(scene.faces, 3 * k));
    if (k >= scene.n_surface_faces) cut_colours.insert(colour(scene.faces, 3 * k));
  }
  auto cut = [&](int t) {
    if (!core3d::is_tet(t) || m.is_deleted(t)) return false;
    double a = 1e300, b = -1e300;
    for (int v : m.tet(t)) {
      a = std::min(a, m.point(v)[0]);
      b = std::max(b, m.point(v)[0]);
    }
    return a <= 0.5 && 0.5 < b;
  };
  std::set<std::array<float, 3>> want;
  for (int t = 0; t < slots; ++t) {
    if (!cut(t)) continue;
    bool shown = false;
    for (int n : m.neighbours(t)) shown = shown || !cut(n);
    if (shown) want.insert(expected(t));
  }
  CHECK(want.size() > 48);
  CHECK(cut_colours == want);
}
