// What every demo writes: numbered frames (.vtu), a ParaView time series (.pvd) and SVG figures, in
// an output directory made on demand. They are written into a temporary folder inside it
// (OutputFiles::stage_folder) and moved into it when the run commits: a failed run leaves nothing,
// and the folder's other files are kept.
#pragma once

#include "apps/args.h"
#include "apps/output_files.h"
#include "common/boundary_motion.h"
#include "common/cycle_stage.h"
#include "common/point.h"
#include "io/json.h"
#include "io/mesh_info.h"
#include "common/motion_common.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/tri_mesh.h"
#include "core3d/dynamic_cycle.h"
#include "core3d/tet_mesh.h"

#include <algorithm>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace evomesh::app {

/// --scheme jacobi|laplace|elastic (default jacobi) of the dynamic demos and `move`; UsageError otherwise.
MotionScheme motion_scheme(const Args& args);
/// --jacobi-solver auto|sweeps|multigrid (default auto: common/motion_common.h); UsageError otherwise.
JacobiSolver jacobi_solver(const Args& args);
/// --settle K: the dynamic cycle's settling rounds per cycle (0-10; UsageError otherwise).
int settle_rounds(const Args& args);

/// One cycle's entry of a dynamic demo's report (2D and 3D alike): the INFO after the cycle, its
/// counts, sigma_min, the seconds of each stage and the adaptation share.
Json cycle_record_json(const CycleRecord& record, const MeshInfo& info);

/// What a dynamic run writes as it goes (--frames): nothing (only the report, when --report or --out
/// asks), one frame and (2D) one SVG per cycle, or a frame after every stage and an SVG per cycle.
enum class FrameMode { None, Cycle, Stage };
/// Without --frames: Stage up to this many cycles, Cycle above (a long run writes one frame per cycle).
constexpr long kStageFramesUpTo = 20;
/// A report's cycles carry the whole INFO of each cycle (cycle_record_json) up to this many cycles,
/// the compact figures of cycle_drift_json above.
constexpr long kFullCycleRecordsUpTo = 100;
/// The most cycles a dynamic run takes (--cycles).
constexpr long kMaxCycles = 100000;

/// --frames none|cycle|stage (default: stage up to kStageFramesUpTo cycles, cycle above); UsageError otherwise.
FrameMode frame_mode(const Args& args, long cycles);
/// --back-and-forth K: the motion reverses every K cycles (0, the default: never); UsageError unless 0 <= K <= kMaxCycles.
long back_and_forth(const Args& args);
/// --report-every K: the report's cycles hold every K-th cycle (and the last; default 1); UsageError unless 1 <= K.
long report_every(const Args& args);
/// Whether the report lists cycle `cycle` (1-based) of `cycles` with --report-every `every`: every
/// every-th, the first and the last.
inline bool reported_cycle(long cycle, long every, long cycles) { return cycle % every == 0 || cycle == 1 || cycle == cycles; }
/// The options of long dynamic runs, for the demos' command spec: --frames, --angle, --back-and-forth,
/// --report-every, --report.
std::vector<OptionSpec> endurance_option_specs();

/// The direction of cycle `cycle` (1-based) when the motion reverses every `k` cycles (k = 0: never):
/// +1 or -1.
int cycle_direction(long cycle, long k);
/// The net number of one-cycle motions after `cycles` cycles (forward minus backward).
long net_cycles(long cycles, long k);
/// The motion undoing `motion` (a rigid motion inverted exactly, a field or callback scaled by -1).
BoundaryMotion reversed(const BoundaryMotion& motion);

/// The body a long run watches for drift: the boundary tagged `tag` (-1: none).
struct DriftProbe {
  int tag = -1;
  double exact_measure = 0.0;  // the body's exact area (2D) or volume (3D); 0: unknown
  /// The distance of a point of the body's boundary from its exact shape after `cycle` cycles; empty: not known.
  std::function<double(const Point3& p, long cycle)> distance;
};

/// What a long run records per cycle (the report's compact cycles, the endurance soak's figures).
struct CycleDrift {
  long cycle = 0;
  std::size_t elements = 0;
  double min_angle_deg = 0.0, max_angle_deg = 0.0;  // 2D: triangle angles; 3D: dihedral angles
  bool valid = true;
  double sigma_min = 1.0;
  std::size_t substeps = 0, collapses = 0, insertions = 0, boundary_splits = 0;
  bool move_failed = false;
  double adaptation_share = 0.0;
  double body_measure = 0.0;        // the area (2D) or volume (3D) the body's boundary encloses
  double boundary_distance = -1.0;  // the largest distance of the body's boundary vertices from its exact shape (-1: unknown)
  double size_ratio_median = 0.0;   // edge length / rho (the mean of its ends' rho) over every edge: the median
  double size_ratio_share = 0.0;    // ... and the share within [0.7, 1.4] (both -1 when the mesh has no rho)
  long rss_kb = 0, peak_rss_kb = 0; // the process's resident set now and at its peak (VmRSS, VmHWM)
};

/// The figures of CycleDrift that depend on the mesh alone (cycle, elements, angles, validity from `info`).
CycleDrift measure_drift(const core2d::TriMesh& mesh, const MeshInfo& info, const DriftProbe& probe, long cycle);
CycleDrift measure_drift(const core3d::TetMesh& mesh, const MeshInfo& info, const DriftProbe& probe, long cycle);
/// One cycle's compact report entry: cycle, elements, min/max angle (dihedral in 3D), valid, sigma_min,
/// substeps, adaptation_share, body_measure, boundary_distance, size_ratio_median, size_ratio_share, rss_kb, peak_rss_kb.
Json cycle_drift_json(const CycleDrift& drift, int dim);
/// The drift figures of a cycle added to its full entry (cycle_record_json).
void add_drift_json(Json& entry, const CycleDrift& drift);

/// The whole run's drift against its first cycle (the bounds of the endurance soak), over every cycle.
class DriftSummary {
public:
  /// `cycles`: how many the run will have (the resident set's early window is its first tenth, at least 10).
  DriftSummary(int dim, double exact_measure, long cycles) : dim_(dim), exact_measure_(exact_measure), window_(std::max(10L, cycles / 10)) {}
  /// The mesh before the first cycle (reported beside the bounds, not compared).
  void set_initial(const CycleDrift& drift) { initial_ = drift; }
  void add(const CycleDrift& drift);
  Json to_json() const;

private:
  int dim_;
  double exact_measure_;
  long cycles_ = 0;
  CycleDrift initial_, first_, last_;
  std::size_t elements_min_ = 0, elements_max_ = 0;
  double min_angle_ = 0, max_angle_ = 0, measure_min_ = 0, measure_max_ = 0, distance_max_ = -1;
  double share_min_ = 1, share_sum_ = 0, median_min_ = 0, median_max_ = 0;
  long window_;
  long rss_early_max_ = 0, rss_late_max_ = 0;  // the largest resident set in the early window and after it
  bool valid_ = true;
};

/// A dynamic run of the demos and `move`: what it is called, where it writes, what it watches.
struct DynamicRun {
  std::string name;         // the report's "demo" and the .pvd's name
  std::string out;          // the frames folder (empty: none)
  std::string report_path;  // the report (empty: OUT/report.json when there is an OUT, else none)
  DriftProbe probe;         // the body watched for drift
  Json extra = Json::object();  // members added to the report's root
};

/// Runs `cycles` dynamic cycles, one DynamicCycle per cycle (the mesh's rho carried from one to the
/// next, as the viewer steps them), the motion reversed every --back-and-forth K cycles; after each
/// cycle the mesh is checked and measured (CycleDrift), frames and SVGs written per --frames. Prints a
/// row per reported cycle (--report-every), writes the report (cycles, the drift summary) and stages
/// everything in `outputs` (the caller commits). Throws Incomplete when a move fails.
void run_dynamic_cycles(core2d::TriMesh& mesh, const BoundaryMotion& motion, long cycles, const DynamicCycleOptions<core2d::TriMesh>& options,
                        const DynamicRun& run, const Args& args, OutputFiles& outputs);
void run_dynamic_cycles(core3d::TetMesh& mesh, const BoundaryMotion& motion, long cycles, const DynamicCycleOptions<core3d::TetMesh>& options,
                        const DynamicRun& run, const Args& args, OutputFiles& outputs);

/// The distance of (x, y) from the ellipse x^2 / a^2 + y^2 / b^2 = 1 (a >= b > 0).
double ellipse_distance(double a, double b, double x, double y);

class FrameWriter {
public:
  /// Stages the frames folder `directory` in `outputs` (created, with its parents, if needed; the
  /// caller has declared it: OutputFiles::folder); `name` names the .pvd file.
  FrameWriter(OutputFiles& outputs, std::string directory, std::string name);
  /// Writes DIR/frame_XXXX.vtu (quality as cell data, rho and fields as point data) at `time`.
  void write_frame(const core2d::TriMesh& mesh, double time);
  /// The same for a tetrahedral mesh (dihedral angles as cell data).
  void write_frame(const core3d::TetMesh& mesh, double time);
  /// Rewrites DIR/NAME.pvd listing every frame so far.
  void write_series() const;
  /// The folder the user named.
  const std::string& directory() const { return directory_; }
  /// Where to write `file` of the folder now: in its temporary folder, moved at the commit.
  std::string path(const std::string& file) const { return staged_ + "/" + file; }
  std::size_t n_frames() const { return frames_.size(); }

private:
  std::string directory_, staged_, name_;
  std::vector<std::pair<double, std::string>> frames_;
};

}  // namespace evomesh::app
