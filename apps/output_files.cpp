#include "apps/output_files.h"

#include "apps/args.h"
#include "apps/report.h"
#include "common/error.h"
#include "io/format_support.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <system_error>

#include <unistd.h>

namespace evomesh::app {

namespace fs = std::filesystem;

namespace {

// The path made absolute with its symlinks resolved as far as it exists (weakly_canonical), or
// lexically when even that fails.
fs::path resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::path(path), ec);
  if (ec) p = fs::absolute(fs::path(path), ec).lexically_normal();
  return p;
}

// The same file: one inode (hard links, symlinks) when both exist, else the same resolved path.
bool same_file(const std::string& a, const std::string& b) {
  std::error_code ea, eb, ec;
  if (fs::exists(a, ea) && fs::exists(b, eb)) {
    const bool same = fs::equivalent(a, b, ec);
    if (!ec) return same;
  }
  return resolved(a) == resolved(b);
}

// `path` lies inside folder `dir` (at any depth).
bool is_inside(const std::string& path, const std::string& dir) {
  const fs::path p = resolved(path), d = resolved(dir);
  auto pi = p.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++pi) {
    if (di->empty()) continue;  // a trailing separator
    if (pi == p.end() || *pi != *di) return false;
  }
  return pi != p.end();
}

std::string folder_part(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string file_part(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The extension of the file name (".vtu"), when it is short; "" otherwise.
std::string short_extension(const std::string& path) {
  const std::string name = file_part(path);
  const std::size_t dot = name.find_last_of('.');
  if (dot == std::string::npos || dot == 0 || name.size() - dot > 8) return std::string();
  return name.substr(dot);
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

}  // namespace

bool is_frames_folder_name(const std::string& name) {
  for (const char* prefix : {"frame_", "cycle_", "step_", "tip_"})
    if (name.rfind(prefix, 0) == 0) return true;
  return name == "report.json" || (name.size() > 4 && name.compare(name.size() - 4, 4, ".pvd") == 0);
}

void OutputFiles::input(const std::string& path, const std::string& role) {
  if (path.empty() || path == "-") return;
  for (const auto& [out, out_role] : outputs_)
    if (same_file(path, out)) throw UsageError(out_role + " " + quoted(out) + " is " + role + " " + quoted(path) + ": the run would overwrite what it reads");
  for (const auto& [dir, dir_role] : folders_)
    if (is_inside(path, dir))
      throw UsageError(dir_role + " " + quoted(dir) + " holds " + role + " " + quoted(path) + ": write the frames to another folder");
  inputs_.emplace_back(path, role);
}

void OutputFiles::output(const std::string& path, const std::string& role) {
  if (path.empty() || path == "-") return;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw UsageError(role + " " + quoted(path) + " is a folder, not a file");
  for (const auto& [in, in_role] : inputs_)
    if (same_file(path, in)) throw UsageError(role + " " + quoted(path) + " is " + in_role + " " + quoted(in) + ": the run would overwrite what it reads");
  for (const auto& [out, out_role] : outputs_)
    if (same_file(path, out)) throw UsageError(role + " " + quoted(path) + " and " + out_role + " " + quoted(out) + " are the same file");
  for (const auto& [dir, dir_role] : folders_)
    if (is_inside(path, dir) && is_frames_folder_name(file_part(path)) && same_file(folder_part(path).empty() ? "." : folder_part(path), dir))
      throw UsageError(role + " " + quoted(path) + " is a name " + dir_role + " " + quoted(dir) + " receives (frames, .pvd, figures, report.json)");
  outputs_.emplace_back(path, role);
}

void OutputFiles::folder(const std::string& path, const std::string& role) {
  if (path.empty()) return;
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_directory(path, ec)) throw UsageError(role + " " + quoted(path) + " is a file, not a folder");
  for (const auto& [in, in_role] : inputs_)
    if (is_inside(in, path) || same_file(in, path))
      throw UsageError(role + " " + quoted(path) + " holds " + in_role + " " + quoted(in) + ": write the frames to another folder");
  for (const auto& [out, out_role] : outputs_)
    if (is_frames_folder_name(file_part(out)) && same_file(folder_part(out).empty() ? "." : folder_part(out), path))
      throw UsageError(out_role + " " + quoted(out) + " is a name " + role + " " + quoted(path) + " receives (frames, .pvd, figures, report.json)");
  for (const auto& [dir, dir_role] : folders_)
    if (same_file(path, dir)) throw UsageError(role + " " + quoted(path) + " and " + dir_role + " are the same folder");
  folders_.emplace_back(path, role);
}

std::string OutputFiles::stage(const std::string& path) {
  for (const Staged& s : files_)
    if (s.target == path) return s.temporary;
  int fd = -1;
  const std::string temporary = io_detail::create_unique_file(folder_part(path), short_extension(path), fd);
  if (temporary.empty()) throw InputError(path, 0, std::string("cannot create a temporary file beside it: ") + std::strerror(errno));
  ::close(fd);
  files_.push_back({temporary, path});
  return temporary;
}

void OutputFiles::write_text(const std::string& path, const std::string& text) {
  if (path.empty()) return;
  if (path == "-") {
    standard_output_ = text;
    has_standard_output_ = true;
    return;
  }
  io_detail::write_file_atomically(stage(path), text);
}

std::string OutputFiles::stage_folder(const std::string& path) {
  for (const Folder& f : staged_folders_)
    if (f.target == path) return f.temporary;
  Folder folder;
  folder.target = path;
  // The folders mkdir makes, innermost first (removed again when the run fails).
  std::error_code ec;
  for (fs::path p = fs::path(path).lexically_normal(); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    folder.created.push_back(p.string());
    if (p == p.parent_path()) break;
  }
  fs::create_directories(path, ec);
  if (ec || !fs::is_directory(path)) {
    for (const std::string& d : folder.created) fs::remove(d, ec);
    throw InputError(path, 0, "cannot create the output folder: " + (ec ? ec.message() : std::string("not a folder")));
  }
  std::string pattern = (fs::path(path) / ".evomesh-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) {
    const int err = errno;
    for (const std::string& d : folder.created) fs::remove(d, ec);
    throw InputError(path, 0, std::string("cannot create a temporary folder in it: ") + std::strerror(err));
  }
  folder.temporary = pattern;
  staged_folders_.push_back(folder);
  return pattern;
}

void check_standard_output() {
  std::cout.flush();
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int err = errno;
  if (!flushed || std::ferror(stdout) || !std::cout.good())
    throw InputError("standard output", 0, std::string("cannot write: ") + (err != 0 ? std::strerror(err) : "write error"));
}

void OutputFiles::commit() {
  check_standard_output();
  if (has_standard_output_) write_standard_report(standard_output_);
  for (const Staged& s : files_)
    if (std::rename(s.temporary.c_str(), s.target.c_str()) != 0)
      throw InputError(s.target, 0, std::string("cannot write: ") + std::strerror(errno));
  for (const Folder& f : staged_folders_) {
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(f.temporary, ec)) {
      const fs::path target = fs::path(f.target) / entry.path().filename();
      if (std::rename(entry.path().c_str(), target.c_str()) != 0)
        throw InputError(target.string(), 0, std::string("cannot write: ") + std::strerror(errno));
    }
    fs::remove(f.temporary, ec);
  }
  committed_ = true;
}

OutputFiles::~OutputFiles() {
  if (committed_) return;
  std::error_code ec;
  for (const Staged& s : files_) fs::remove(s.temporary, ec);
  for (const Folder& f : staged_folders_) {
    fs::remove_all(f.temporary, ec);
    for (const std::string& d : f.created) fs::remove(d, ec);  // only when empty: never a user's file
  }
}

}  // namespace evomesh::app
