// Every file one run of the command writes, as one transaction: a failed run leaves nothing.
//
//   declare   before anything runs, the run names what it reads (input) and what it will write
//             (output: a file; folder: a frames folder). An output that is an input (the same file,
//             through symlinks or hard links: std::filesystem::equivalent, weakly_canonical), two
//             outputs on one path, an output file among the names a frames folder writes, or a
//             frames folder that holds an input, is refused (UsageError, exit 2), so nothing ran.
//   stage     each file is written to a temporary of its own beside its target (stage: an empty
//             file ".evomesh-XXXXXXXX.ext" created with O_EXCL, so that no two runs share it and a
//             user's OUT.tmp is never touched, short so that a 255-byte target name has one); a
//             frames folder is written into a temporary folder inside it (stage_folder).
//   commit    at the end, when everything succeeded: standard output is flushed and checked (a
//             write error there is exit 1 and renames nothing), a report to "-" is written to
//             standard output, then every staged file is renamed over its target and every staged
//             folder's files are moved into their folder (each rename atomic within its folder).
//   otherwise the destructor (an exception on its way to main's handler) removes the temporaries
//             and the folders the run created; a folder that existed keeps the user's files.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace evomesh::app {

/// The names a frames folder receives (frame_XXXX.vtu, NAME.pvd, cycle_XX.svg, step_XX.svg,
/// tip_XXXX.svg, report.json): an output file of the same run may not take one of them.
bool is_frames_folder_name(const std::string& file_name);

class OutputFiles {
public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  /// Removes whatever was staged and not committed, and the folders the run created.
  ~OutputFiles();

  /// A file the run reads (an empty path or "-" is ignored).
  void input(const std::string& path, const std::string& role = "the input");
  /// A file the run will write: UsageError when it is an input or another output, or when it is
  /// an existing folder ("" and "-" are ignored).
  void output(const std::string& path, const std::string& role);
  /// A folder the run writes frames into: UsageError when it holds an input, when an output file
  /// lies in it under a name it receives (is_frames_folder_name), or when it is an existing file.
  void folder(const std::string& path, const std::string& role);

  /// The temporary to write `path` to (beside it, with its extension, so that the writers choose the
  /// format by it); renamed over `path` at commit. Throws InputError naming `path` when it cannot.
  std::string stage(const std::string& path);
  /// `text` to `path` at commit: staged as a file, or for "-" kept for standard output.
  void write_text(const std::string& path, const std::string& text);
  /// The temporary folder to write the files of the frames folder `path` into (created, with `path`
  /// itself when it does not exist); its files are moved into `path` at commit.
  std::string stage_folder(const std::string& path);

  /// Checks standard output, writes the "-" text, renames everything into place. Throws InputError
  /// (exit 1) when standard output or a rename fails.
  void commit();

private:
  struct Staged {
    std::string temporary, target;
  };
  struct Folder {
    std::string temporary, target;
    std::vector<std::string> created;  // the folders mkdir made for it, innermost first
  };
  std::vector<std::pair<std::string, std::string>> inputs_, outputs_, folders_;  // (path, role)
  std::vector<Staged> files_;
  std::vector<Folder> staged_folders_;
  std::string standard_output_;
  bool has_standard_output_ = false;
  bool committed_ = false;
};

/// Flushes standard output and throws InputError ("standard output: cannot write: ...") when a
/// write to it failed (a full disk, /dev/full).
void check_standard_output();

}  // namespace evomesh::app
