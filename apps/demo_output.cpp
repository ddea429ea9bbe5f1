#include "apps/demo_output.h"

#include "apps/mesh_file.h"
#include "core2d/common/error.h"
#include "core2d/common/io_vtu.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

namespace evomesh::app {

FrameWriter::FrameWriter(std::string directory, std::string name) : directory_(std::move(directory)), name_(std::move(name)) {
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec || !std::filesystem::is_directory(directory_)) throw InputError(directory_, 0, "cannot create the output directory: " + ec.message());
}

void FrameWriter::write_frame(const core2d::TriMesh& mesh, double time) {
  char file[32];
  std::snprintf(file, sizeof file, "frame_%04zu.vtu", frames_.size());
  AnyMesh any;
  any.dim = 2;
  any.tri = mesh;
  write_vtu(path(file), mesh_data_with_quality(any));
  frames_.emplace_back(time, file);
}

void FrameWriter::write_frame(const core3d::TetMesh& mesh, double time) {
  char file[32];
  std::snprintf(file, sizeof file, "frame_%04zu.vtu", frames_.size());
  AnyMesh any;
  any.dim = 3;
  any.tet = mesh;
  write_vtu(path(file), mesh_data_with_quality(any));
  frames_.emplace_back(time, file);
}

void FrameWriter::write_series() const { write_pvd(path(name_ + ".pvd"), frames_); }

}  // namespace evomesh::app
