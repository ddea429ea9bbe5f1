// The sandbox the command's tests run evomesh in (tests/apps): a fresh directory whose `work/` is the
// command's working directory and holds its files, stdout and stderr captured beside it, so that
// listing `work/` shows exactly what a run left. One class for cli_test.cpp and failure_paths_test.cpp.
#pragma once

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef EVOMESH_BIN
#error "EVOMESH_BIN must name the evomesh executable"
#endif

namespace evomesh_test {

namespace fs = std::filesystem;

inline std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline bool contains(const std::string& haystack, const std::string& needle) { return haystack.find(needle) != std::string::npos; }

struct RunResult {
  int status = -1;  // the exit status; 128 + signal when killed by a signal
  std::string out, err;
  double seconds = 0;
};

inline std::ostream& operator<<(std::ostream& os, const RunResult& r) {
  return os << "exit " << r.status << " after " << r.seconds << " s\n--- stdout ---\n" << r.out << "\n--- stderr ---\n" << r.err;
}

// How to run: stdout to a file of the sandbox (default) or to a path such as /dev/full; an
// address-space limit (ulimit -v) in bytes, 0 for none.
struct RunOptions {
  std::string stdout_path;
  rlim_t address_space = 0;
  rlim_t cpu_seconds = 0;  // a watchdog (RLIMIT_CPU: SIGXCPU, then SIGKILL), 0 for none
};

/// A fresh directory: `work/` is the command's working directory and holds its files; stdout and
/// stderr are captured beside it, so that listing `work/` (recursively) shows exactly what a run left.
class Sandbox {
public:
  explicit Sandbox(const std::string& prefix = "evomesh_test_") {
    static int counter = 0;
    root_ = fs::temp_directory_path() / (prefix + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(root_);
    fs::create_directories(root_ / "work");
  }
  ~Sandbox() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;

  std::string path(const std::string& name) const { return (root_ / "work" / name).string(); }
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(path(name), std::ios::binary) << content;
    return path(name);
  }
  std::string read(const std::string& name) const { return slurp(path(name)); }
  bool exists(const std::string& name) const { return fs::exists(path(name)); }
  /// The names in work/ (not recursive), sorted.
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(root_ / "work")) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  /// Every file and folder under work/ with its size (folders -1), sorted: what a run left.
  std::map<std::string, long long> listing() const {
    std::map<std::string, long long> entries;
    for (const auto& e : fs::recursive_directory_iterator(root_ / "work")) {
      const std::string name = fs::relative(e.path(), root_ / "work").string();
      entries[name] = e.is_regular_file() ? static_cast<long long>(e.file_size()) : -1;
    }
    return entries;
  }

  /// Starts `evomesh ARGS...` in work/ with stdin from /dev/null; returns its pid.
  pid_t start(const std::vector<std::string>& args, const RunOptions& options = {}, int slot = 0) const {
    const std::string out_path = options.stdout_path.empty() ? (root_ / ("stdout" + std::to_string(slot))).string() : options.stdout_path;
    const std::string err_path = (root_ / ("stderr" + std::to_string(slot))).string();
    const std::string work = (root_ / "work").string();
    std::vector<std::string> words{EVOMESH_BIN};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      const int in = ::open("/dev/null", O_RDONLY), out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
                err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (in < 0 || out < 0 || err < 0 || ::dup2(in, 0) < 0 || ::dup2(out, 1) < 0 || ::dup2(err, 2) < 0 || ::chdir(work.c_str()) != 0) ::_exit(127);
      if (options.address_space > 0) {
        struct rlimit limit {options.address_space, options.address_space};
        ::setrlimit(RLIMIT_AS, &limit);
      }
      if (options.cpu_seconds > 0) {
        struct rlimit limit {options.cpu_seconds, options.cpu_seconds + 1};
        ::setrlimit(RLIMIT_CPU, &limit);
      }
      ::execv(EVOMESH_BIN, argv.data());
      ::_exit(127);
    }
    return pid;
  }
  RunResult wait(pid_t pid, const RunOptions& options = {}, int slot = 0) const {
    int wstatus = 0;
    while (::waitpid(pid, &wstatus, 0) < 0) {
    }
    RunResult r;
    r.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
    if (options.stdout_path.empty()) r.out = slurp(root_ / ("stdout" + std::to_string(slot)));
    r.err = slurp(root_ / ("stderr" + std::to_string(slot)));
    return r;
  }
  RunResult run(const std::vector<std::string>& args, const RunOptions& options = {}) const {
    const auto t0 = std::chrono::steady_clock::now();
    RunResult r = wait(start(args, options), options);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

private:
  fs::path root_;
};

}  // namespace evomesh_test
