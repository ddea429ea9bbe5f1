// The viewer's state and logic, without a window (STYLE rule 15): which mesh and driver are loaded,
// stepping by operation / stage / cycle, the event history, colouring. The GL renderer and the ImGui
// panels read it; tests drive it directly.
//
// The App holds either a 2D model (a core2d::TriMesh, `mesh`) or a 3D one (a core3d::TetMesh,
// `mesh3d`), never both, and in either case a Driver: anything with a resumable step() that reports
// its attempts to the App's EventHistory (an OperationObserver). Stepping, the history, the status
// line and the per-cycle plots do not depend on the dimension; colouring, the resolution of an
// event's vertices to positions and the drawing do.
#pragma once

#include "io/mesh_info.h"
#include "common/operation_log.h"
#include "core2d/mesh_motion.h"
#include "core2d/tri_mesh.h"
#include "core3d/tet_mesh.h"
#include "viewer/step_script.h"

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace evomesh::viewer {

struct Rgb {
  float r = 0, g = 0, b = 0;
};
/// The viridis colour map at t in [0, 1] (clamped; NaN gives grey). Never pure magenta.
Rgb colormap(double t);

/// What elements are coloured by. MinAngle is the minimum angle of a triangle in 2D and the minimum
/// dihedral angle of a tetrahedron in 3D. Field is a user field (App::field_index): a vertex field
/// gives each element the mean of its corners' values, an element field (per triangle, per
/// tetrahedron) each element its own value; a vector field (2 or 3 components) is shown by its
/// magnitude. Either way the colour is constant per element (the renderer draws every element
/// with its own copies of its corners).
///
/// Region and Tag are categorical: Region colours every element by its region (its physical tag,
/// category_color of the region's rank among the mesh's regions); Tag draws the boundary and
/// interface edges (2D) thick in the colour of their tag, over light elements (in 3D: Region colours
/// the surface and the cut by region; Tag the surface by tag and the cut by region; otherwise the
/// surface follows View3D::surface_by_tag). Both come with a legend (legend()).
enum class ColorBy { MinAngle, Shape, SigmaMin, Rho, Field, Region, Tag };
const char* to_string(ColorBy c);
const char* to_string(ColorBy c, int dim);

/// A colour per boundary tag for the 3D surface (soft, distinct for tags 0..7, then repeating;
/// never grey, never magenta).
Rgb tag_color(int tag);

/// A strong categorical colour for entry `rank` of a legend (distinct for 0..9, then repeating; never
/// grey, never magenta, none a colour of the viridis map).
Rgb category_color(int rank);
/// The light colour of the elements when the boundary tags are shown (ColorBy::Tag, 2D).
constexpr Rgb kTagBackground{0.93f, 0.93f, 0.90f};

/// The paper's section for an operation kind ("§2", ...).
const char* paper_section(OperationKind kind);

/// A user field as the Field colouring names it: a vertex field or an element field, by its index
/// among the mesh's fields of that kind (TriMesh / TetMesh field_info(i) or element_field_info(i)).
struct FieldChoice {
  bool element = false;  // an element field (per triangle / tetrahedron), else a vertex field
  int index = -1;        // -1: no field
  int components = 1;    // 1 scalar; 2, 3 a vector (coloured by its magnitude)
  bool valid() const { return index >= 0; }
};

/// The suffix that marks an element field among the Field colouring's entries: "density (element)".
constexpr const char* kElementFieldMark = " (element)";

/// The parameter panel's values, put on top of a demo's or mode's own options (viewer/runs.h): the
/// dynamic cycle's (scheme to the coarsening thresholds) from the next cycle on, the rest from the
/// next restart. The movement and coarsening defaults are the command's (its rho scale is 1, its H 0.2).
struct Parameters {
  MotionScheme scheme = MotionScheme::Jacobi;
  double jacobi_eps = 1.0;          // Jacobi relaxation eps, (0, 1]
  double elastic_nu = 0.3;          // Poisson's ratio, [0, 0.5)
  double coarsen_sigma = 0.5;       // dynamic cycle: coarsen where sigma_min < this
  double coarsen_angle_deg = 20.0;  // ... or the minimum angle < this
  // 3D
  int box_cells = 4;                // box3d: the unit cube in box_cells^3 Kuhn cells (6 tetrahedra each)
  double box_rho = 0.15;            // box3d: the uniform target edge length of the enrichment
  double max_radius_edge = 2.0;     // 3D enrichment: shape bound on circumradius / shortest edge
  double sliver_max_dihedral = 120; // sliver removal: a candidate has a dihedral angle above this ...
  double sliver_min_dihedral = 10;  // ... or below this
  // 3D dynamic cycle (sphere-in-box; scheme, jacobi_eps, elastic_nu and coarsen_sigma above apply too,
  // from the next cycle on)
  double sphere_h = 0.3;            // sphere-in-box: mesh size H on the walls, 0.4 H on the sphere (next restart)
  int sphere_cycles = 5;            // sphere-in-box: cycles of 0.5 along x each, 1..5 (next restart)
  double coarsen_dihedral_deg = 10; // 3D cycle: coarsen where the minimum dihedral angle fell below this
};

/// The 3D view's settings (the camera lives with the window: see camera.h).
struct View3D {
  bool clip = false;            // the clipping plane is on
  int clip_axis = 0;            // its normal: 0 x, 1 y, 2 z
  double clip_fraction = 0.5;   // its position along the mesh's bounding box, in [0, 1]
  bool surface_by_tag = true;   // boundary faces coloured by tag (else by their tetrahedron's measure)
};

/// One event as recorded (the cavity copied; positions resolved for the newest event).
struct RecordedEvent {
  long index = 0;  // 1-based count of events so far
  int cycle = 0;   // 1-based cycle of the driver when it happened
  OperationKind kind = OperationKind::Swap;
  Refusal refusal = Refusal::None;
  std::string stage;
  std::array<std::int64_t, 4> vertices{{-1, -1, -1, -1}};
  std::array<double, 3> point{{0, 0, 0}};
  double radius = 0.0;
  std::vector<std::int64_t> cavity;  // 3 ids per triangle (2D), 4 per tetrahedron (3D)
  int cavity_stride = 3;
  // Resolved positions at the time of the event; `resolved` false until done. 2D: vertex_xy and
  // cavity_xy; 3D: vertex_xyz and cavity_xyz.
  bool resolved = false;
  std::array<std::array<double, 2>, 4> vertex_xy{};
  std::array<bool, 4> vertex_found{{false, false, false, false}};
  std::vector<std::array<double, 2>> cavity_xy;  // 3 per triangle; triangles with a lost vertex dropped
  std::array<std::array<double, 3>, 4> vertex_xyz{};
  /// 4 points per tetrahedron: the cavity (insertion), the ring (swap), the new vertex's star
  /// (boundary split), or the tetrahedron a refused attempt was about.
  std::vector<std::array<double, 3>> cavity_xyz;
  bool applied() const { return refusal == Refusal::None; }
  /// "swap applied (section 2)" / "insertion refused: encroachment (section 3)".
  std::string describe() const;
  /// The operation as the paper names it in dimension `dim`: in 3D every swap is a step of sliver
  /// removal ("sliver removal: edge removal" / "2-3 face swap"), and so are the insertions and
  /// smoothings of the sliver stage; in 2D "Delaunay swap", "edge collapse", ...
  std::string operation_name(int dim) const;
  /// describe() with operation_name(dim): "sliver removal: edge removal applied (section 2)".
  std::string describe(int dim) const;
};

/// The observer the viewer gives to the drivers: keeps the last `capacity` events and counts all.
class EventHistory : public OperationObserver {
public:
  explicit EventHistory(std::size_t capacity = 400) : capacity_(capacity) {}
  void on_operation(const OperationEvent& event) override;
  const std::deque<RecordedEvent>& events() const { return events_; }
  std::deque<RecordedEvent>& events() { return events_; }
  long total() const { return total_; }
  std::size_t applied(OperationKind k) const { return applied_[static_cast<std::size_t>(k)]; }
  std::size_t refused(OperationKind k) const { return refused_[static_cast<std::size_t>(k)]; }
  std::size_t n_refused() const;
  int current_cycle = 1;  // set by the App before each step

private:
  std::size_t capacity_;
  std::deque<RecordedEvent> events_;
  long total_ = 0;
  std::array<std::size_t, 6> applied_{}, refused_{};
};

/// A resumable driver the viewer steps: an adapter over one of the core's drivers (viewer/drivers.h).
class Driver {
public:
  virtual ~Driver() = default;
  virtual StepStatus step() = 0;
  virtual std::string stage_name() const = 0;
  virtual int cycle() const = 0;     // 0-based, == n_cycles() when done
  virtual int n_cycles() const = 0;
  virtual long stages_ended() const = 0;  // how many stages have ended so far
  virtual const std::vector<double>* sigma_min() const { return nullptr; }
  virtual bool failed() const { return false; }
};

/// The action "view": the mesh as it is; step() changes nothing and is Done.
class ViewDriver : public Driver {
public:
  StepStatus step() override { return StepStatus::Done; }
  std::string stage_name() const override { return "view"; }
  int cycle() const override { return 0; }
  int n_cycles() const override { return 0; }
  long stages_ended() const override { return 0; }
};

struct CycleStat {
  int cycle = 0;
  double min_angle_deg = 0, max_angle_deg = 0;  // dihedral angles in 3D
  std::size_t elements = 0;
};

const std::vector<std::string>& demo_names();

/// One entry of the legend of a categorical colouring: a region or a boundary / interface tag, its
/// number, its name in the mesh (gmsh's physical names, a .vtu's FieldData, Medit's comments; empty
/// when it has none), its colour, and how many elements (regions) or facets (tags) carry it.
struct LegendEntry {
  bool region = false;  // a region (of elements), else a tag (of boundary or interface facets)
  int number = 0;
  std::string name;
  Rgb color;
  std::size_t count = 0;
  /// "10 upstream" or "3" (no name).
  std::string label() const;
};

/// The actions a file can be given (`--action`, the panel): view (nothing changes), and the
/// commands that change a mesh, by their names: swap, coarsen, refine, adapt, move.
const std::vector<std::string>& action_names();

struct App {
  // --- what is loaded -----------------------------------------------------------------------------
  std::string demo;       // a demo name, or empty when a file is shown
  std::string file;       // the mesh file, or empty
  Parameters params;
  std::unique_ptr<core2d::TriMesh> mesh;      // the 2D model, or null
  std::unique_ptr<core3d::TetMesh> mesh3d;    // the 3D model, or null
  std::unique_ptr<EventHistory> history;
  std::unique_ptr<Driver> driver;
  std::vector<CycleStat> per_cycle;  // entry 0: the initial mesh
  MeshInfo info;                     // of the current mesh, refreshed after steps
  std::array<double, 3> bbox_lo{{0, 0, 0}}, bbox_hi{{1, 1, 1}};  // of the mesh's points, refreshed with info
  std::string error;                 // the last load error
  int error_status = 0;              // of the last error: 1 bad input (a file), 2 bad usage (an option)
  std::string action = "view";       // a file's action (action_names()); "view" for none
  std::vector<std::string> action_options;  // its options, as on the command line
  bool auto_view = true;             // 3D: put the clipping plane through the moving body on load
  bool done = false;
  long steps = 0;                    // driver step() calls since restart
  long mesh_version = 0;             // incremented whenever the mesh may have changed

  // --- interaction state --------------------------------------------------------------------------
  ColorBy color_by = ColorBy::MinAngle;
  int field_index = 0;  // the Field colouring's entry: an index into field_names()
  bool skip_refused = false;
  bool running = false;
  int ops_per_frame = 1;
  bool show_edges = true;
  bool show_highlight = true;
  View3D view3d;

  /// 2 or 3 for the model loaded, 0 when none is.
  int dim() const { return mesh3d ? 3 : (mesh ? 2 : 0); }
  /// Loads a demo by name or a mesh file; false (and `error`) when it cannot. A file opens as it is
  /// (the action "view": no driver steps it, nothing changes) unless `action` names another action,
  /// which then starts on it with `options` (start_action).
  bool load_demo(const std::string& name);
  bool load_file(const std::string& path, const std::string& action = "view", const std::vector<std::string>& options = {});
  /// Rebuilds the mesh and the driver from the source with the current parameters (a file: read
  /// again, then its action started afresh).
  bool restart();
  /// Starts `action` (action_names()) on the current mesh with `options` as on the command line of
  /// `evomesh ACTION` (`--size 0.1`, `--tag body --translate 1,0 --cycles 2`): the core driver the
  /// command runs, built as the command builds it (viewer/actions.h), to be stepped. The events so
  /// far are kept. False, with `error` (and error_status 2 for a bad option, 1 for bad input), when
  /// the command would refuse it; the mesh and the driver are then unchanged.
  bool start_action(const std::string& action, const std::vector<std::string>& options);
  /// Writes the current mesh to `path` by its extension (.msh, .vtu, .mesh), as the command writes
  /// its output (the io library's writers). False, with `error`, when it cannot.
  bool save(const std::string& path);
  /// The legend of the colouring: the regions (ColorBy::Region; in 3D also ColorBy::Tag, whose cut
  /// is by region) and the tags (ColorBy::Tag; in 3D also whenever the surface is coloured by tag,
  /// not by region), in increasing number. Empty for a colour map (2D) without tags.
  std::vector<LegendEntry> legend() const;
  /// The regions of the live elements and the tags of the constrained facets, in increasing order.
  std::vector<int> regions() const;
  std::vector<int> facet_tags() const;
  /// The name of a tag or region in the mesh ("" when it has none).
  std::string tag_name(int number) const;

  /// One elementary attempt (with skip_refused: attempts until one is applied or the driver is done).
  StepStatus step_op();
  /// Steps until the current stage has ended (or done); returns the number of attempts.
  long step_stage();
  /// Steps until the current cycle has ended (or done).
  long step_cycle();
  /// Runs one script word (count times).
  void run_word(const ScriptWord& w);
  /// Called once per frame: when running, ops_per_frame operations.
  void frame();

  const RecordedEvent* last_event() const;
  /// The status (two lines): the last operation as the paper names it, its section and the stage it
  /// belongs to; the cycle, the stage the next step will be in, the counts. In view mode: the file,
  /// its counts, and that nothing changes until an action is chosen.
  std::string status_line() const;
  /// Per live face (by face idx; deleted faces NaN) the value coloured, and the range of the bar (2D).
  std::vector<double> face_values(double& lo, double& hi) const;
  /// The value coloured of tetrahedron t (NaN when it has none) and, per tetrahedron slot (deleted
  /// ones NaN), all of them with the range of the bar (3D).
  double tet_value(int t) const;
  std::vector<double> tet_values(double& lo, double& hi) const;
  /// The range of the colour bar, in either dimension.
  void value_range(double& lo, double& hi) const;
  /// The position of the clipping plane along its axis (3D).
  double clip_value() const;
  /// The entries of the Field colouring: the vertex fields by name, then the element fields marked
  /// (kElementFieldMark: "density (element)").
  std::vector<std::string> field_names() const;
  /// The field that field_index names (invalid when it names none, or nothing is loaded).
  FieldChoice chosen_field() const;
  /// Sets field_index to the entry called `name`: an entry of field_names() ("density (element)"),
  /// or a bare field name (the vertex field when both kinds have it). False, and nothing changed,
  /// when there is none.
  bool select_field(const std::string& name);
  void refresh_info();
  void record_cycle_stat(const core2d::TriMesh& m, int cycle);
  void record_cycle_stat(const core3d::TetMesh& m, int cycle);

private:
  StepStatus raw_step();
  void resolve_last_event();
  void resolve_last_event_3d();
  std::unordered_map<std::int64_t, int> id2vertex3d_;  // stable id -> vertex index (3D; vertices are never removed)
  std::size_t vertices_mapped3d_ = 0;
};

}  // namespace evomesh::viewer
