// The report of a core pipeline (common/pipeline.h) run by the command: seconds and counts per stage,
// and in 3D the dihedral angles before sliver removal.
#pragma once

#include "apps/report.h"
#include "common/length_density.h"
#include "common/pipeline.h"
#include "core2d/mesh_info.h"
#include "core2d/tri_mesh.h"
#include "core3d/mesh_info.h"
#include "core3d/tet_mesh.h"
#include "io/json.h"

#include <cstdio>
#include <map>
#include <string>

namespace evomesh::app {

inline MeshInfo mesh_info_of(const core2d::TriMesh& mesh) { return core2d::mesh_info(mesh); }
inline MeshInfo mesh_info_of(const core3d::TetMesh& mesh) { return core3d::mesh_info(mesh); }

/// The dihedral summary of a tetrahedral mesh, for the report's record before sliver removal.
Json dihedral_summary(const core3d::TetMesh& mesh);

// The report of a pipeline: seconds and counts per stage, and in 3D the dihedral angles before the
// sliver removal.
template <class Mesh>
class PipelineReport : public PipelineListener<Mesh> {
public:
  /// With `verbose`, each stage's figures are printed on standard error as it ends.
  explicit PipelineReport(Report& report, bool verbose = false) : report_(report), verbose_(verbose) {}
  void on_stage_begin(PipelineStage stage, const Mesh& mesh) override {
    if constexpr (Mesh::dim == 3)
      if (stage == PipelineStage::Swap || stage == PipelineStage::Slivers) report_.root()["before_sliver_removal"] = dihedral_summary(mesh);
  }
  void on_stage_end(const PipelineRecord& r, const Mesh& mesh) override {
    if (r.stage == PipelineStage::Rho && mesh.has_rho()) report_.root()["estimated_elements"] = estimated_elements(mesh);
    if (verbose_)
      std::fprintf(stderr, "  stage %-8s %8.3f s  %zu %s, %zu collapses, %zu swaps, %zu insertions, %zu boundary splits, %zu refused\n",
                   to_string(r.stage), r.seconds, mesh.n_elements(), Mesh::dim == 3 ? "tetrahedra" : "triangles", r.collapses, r.swaps,
                   r.insertions, r.boundary_splits, r.refused);
    const bool sliver = Mesh::dim == 3 && (r.stage == PipelineStage::Swap || r.stage == PipelineStage::Slivers);
    seconds_[sliver ? "sliver" : to_string(r.stage)] += r.seconds;
    totals_.collapses += r.collapses;
    totals_.swaps += r.swaps;
    totals_.boundary_splits += r.boundary_splits;
    if (!sliver) {  // in 3D the sliver removal's insertions and refusals are its own counts
      totals_.insertions += r.insertions;
      totals_.refused += r.refused;
    }
    for (const auto& [name, n] : r.details) details_[name] += n;
  }
  void write_counts(bool collapses, bool insertions) {
    for (const auto& [stage, s] : seconds_) report_.seconds(stage, s);
    report_.count("swaps", totals_.swaps);
    if (collapses) report_.count("collapses", totals_.collapses);
    if (insertions) {
      report_.count("insertions", totals_.insertions);
      report_.count("boundary_splits", totals_.boundary_splits);
    }
    if (collapses || insertions) report_.count("refused", totals_.refused);
    for (const auto& [name, n] : details_) report_.count(name, n);
  }

private:
  Report& report_;
  bool verbose_ = false;
  std::map<std::string, double> seconds_;
  PipelineRecord totals_;
  std::map<std::string, std::size_t> details_;
};

}  // namespace evomesh::app
