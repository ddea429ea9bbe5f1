#include "apps/demo_output.h"

#include "apps/mesh_file.h"
#include "common/error.h"
#include "core2d/dynamic_cycle.h"
#include "io/vtu.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

namespace evomesh::app {

int settle_rounds(const Args& args) {
  const long k = args.get_int("settle", DynamicCycleOptions<core2d::TriMesh>{}.settle_rounds);
  if (k < 0 || k > 10) throw UsageError("--settle must be between 0 and 10");
  return static_cast<int>(k);
}

MotionScheme motion_scheme(const Args& args) {
  const std::string s = args.get("scheme", "jacobi");
  if (s == "jacobi") return MotionScheme::Jacobi;
  if (s == "laplace") return MotionScheme::Laplace;
  if (s == "elastic") return MotionScheme::Elastic;
  throw UsageError("unknown --scheme '" + s + "' (available: jacobi, laplace, elastic)");
}

Json cycle_record_json(const CycleRecord& r, const MeshInfo& info) {
  Json j = info.to_json();
  j["cycle"] = r.cycle;
  Json c = Json::object();
  c["collapses"] = r.collapses;
  c["swaps"] = r.swaps;
  c["insertions"] = r.insertions;
  c["boundary_splits"] = r.boundary_splits;
  c["substeps"] = r.substeps;
  c["rounds"] = r.rounds;
  c["settle_rounds"] = r.settle_rounds;
  c["refused"] = r.refused;
  j["counts"] = c;
  j["sigma_min"] = r.sigma_min;
  Json st = Json::object();
  for (int s = 0; s < kCycleStages; ++s) st[to_string(static_cast<CycleStage>(s))] = r.stage_seconds[static_cast<std::size_t>(s)];
  j["stage_seconds"] = st;
  j["adaptation_share"] = r.adaptation_share();
  return j;
}

FrameWriter::FrameWriter(OutputFiles& outputs, std::string directory, std::string name)
    : directory_(std::move(directory)), staged_(outputs.stage_folder(directory_)), name_(std::move(name)) {}

void FrameWriter::write_frame(const core2d::TriMesh& mesh, double time) {
  char file[32];
  std::snprintf(file, sizeof file, "frame_%04zu.vtu", frames_.size());
  AnyMesh any;
  any.dim = 2;
  any.tri = mesh;
  write_mesh(path(file), mesh_data_with_quality(any), WriteOptions{});
  frames_.emplace_back(time, file);
}

void FrameWriter::write_frame(const core3d::TetMesh& mesh, double time) {
  char file[32];
  std::snprintf(file, sizeof file, "frame_%04zu.vtu", frames_.size());
  AnyMesh any;
  any.dim = 3;
  any.tet = mesh;
  write_mesh(path(file), mesh_data_with_quality(any), WriteOptions{});
  frames_.emplace_back(time, file);
}

void FrameWriter::write_series() const { write_pvd(path(name_ + ".pvd"), frames_); }

}  // namespace evomesh::app
