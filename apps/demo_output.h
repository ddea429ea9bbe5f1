// What every demo writes: numbered frames (.vtu), a ParaView time series (.pvd) and SVG figures, in
// an output directory made on demand. They are written into a temporary folder inside it
// (OutputFiles::stage_folder) and moved into it when the run commits: a failed run leaves nothing,
// and the folder's other files are kept.
#pragma once

#include "apps/args.h"
#include "apps/output_files.h"
#include "common/cycle_stage.h"
#include "io/json.h"
#include "io/mesh_info.h"
#include "common/motion_common.h"
#include "core2d/tri_mesh.h"
#include "core3d/tet_mesh.h"

#include <string>
#include <utility>
#include <vector>

namespace evomesh::app {

/// --scheme jacobi|laplace|elastic (default jacobi) of the dynamic demos and `move`; UsageError otherwise.
MotionScheme motion_scheme(const Args& args);
/// --settle K: the dynamic cycle's settling rounds per cycle (0-10; UsageError otherwise).
int settle_rounds(const Args& args);

/// One cycle's entry of a dynamic demo's report (2D and 3D alike): the INFO after the cycle, its
/// counts, sigma_min, the seconds of each stage and the adaptation share.
Json cycle_record_json(const CycleRecord& record, const MeshInfo& info);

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
