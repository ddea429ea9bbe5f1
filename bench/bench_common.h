// Shared by the benchmark executables (bench_evomesh, bench_cgal): argument parsing, the timing
// protocol (one warm-up, then the median of N runs) and peak memory.
//
// Memory: each executable runs ONE workload per process (the driver, bench/run_bench.py, starts a
// process per workload), so VmHWM (the peak resident set, /proc/self/status) at the end is the
// workload's peak. bytes_per_element = (VmHWM - VmRSS at process start) / elements: the start RSS
// (the loaded program and libraries, a few MB) is subtracted. Inputs the workload needs (the W1
// mesh for W5, the initial mesh for W4) are part of that peak.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace evomesh::bench {

inline long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(in, line))
    if (line.compare(0, n, key) == 0 && line.size() > n && line[n] == ':') return std::atol(line.c_str() + n + 1);
  return 0;
}

inline double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The process's CPU time (all threads): on a machine shared with other jobs it drifts much less than
/// the wall clock, so both are reported.
inline double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// A point in time on both clocks, and the span between two of them.
struct Timed {
  double wall = 0, cpu = 0;
  static Timed now() { return {now_seconds(), cpu_seconds()}; }
  Timed operator-(const Timed& start) const { return {wall - start.wall, cpu - start.cpu}; }
  Timed operator+(const Timed& span) const { return {wall + span.wall, cpu + span.cpu}; }
};

struct Args {
  std::string workload;
  std::map<std::string, std::string> opt;
  Args(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      if (a.rfind("--", 0) == 0) {
        std::string key = a.substr(2), value = "1";
        const auto eq = key.find('=');
        if (eq != std::string::npos) { value = key.substr(eq + 1); key = key.substr(0, eq); }
        else if (i + 1 < argc && std::strncmp(argv[i + 1], "--", 2) != 0) value = argv[++i];
        opt[key] = value;
      } else {
        workload = a;
      }
    }
  }
  double num(const std::string& k, double def) const { auto it = opt.find(k); return it == opt.end() ? def : std::atof(it->second.c_str()); }
  std::string str(const std::string& k, const std::string& def) const { auto it = opt.find(k); return it == opt.end() ? def : it->second; }
  bool has(const std::string& k) const { return opt.count(k) != 0; }
};

/// One warm-up (unless warmup is false) then `runs` timed runs of `run` (which returns its own
/// measured span, so that setup inside it can be excluded); returns all timed spans.
inline std::vector<Timed> repeat(int runs, bool warmup, const std::function<Timed()>& run) {
  if (warmup) run();
  std::vector<Timed> t;
  for (int i = 0; i < runs; ++i) t.push_back(run());
  return t;
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

/// A flat JSON object, written in insertion order.
class Record {
public:
  Record& num(const std::string& k, double v) {
    char b[64]; std::snprintf(b, sizeof b, "%.17g", v); items_.push_back("\"" + k + "\": " + b); return *this;
  }
  Record& str(const std::string& k, const std::string& v) { items_.push_back("\"" + k + "\": \"" + v + "\""); return *this; }
  Record& raw(const std::string& k, const std::string& json) { items_.push_back("\"" + k + "\": " + json); return *this; }
  Record& list(const std::string& k, const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) { char b[64]; std::snprintf(b, sizeof b, "%s%.6g", i ? ", " : "", v[i]); s += b; }
    return raw(k, s + "]");
  }
  /// The common keys: elements, seconds (median wall clock), elements_per_s, the runs, cpu_seconds
  /// (median CPU time), memory.
  Record& timing(double elements, const std::vector<Timed>& runs, long rss_start_kb) {
    std::vector<double> seconds, cpu;
    for (const Timed& t : runs) {
      seconds.push_back(t.wall);
      cpu.push_back(t.cpu);
    }
    const double s = median(seconds);
    num("elements", elements).num("seconds", s).num("elements_per_s", s > 0 ? elements / s : 0.0).list("runs_seconds", seconds);
    num("cpu_seconds", median(cpu)).list("runs_cpu_seconds", cpu);
    const long hwm = status_kb("VmHWM");
    num("peak_rss_mb", hwm / 1024.0).num("bytes_per_element", elements > 0 ? (hwm - rss_start_kb) * 1024.0 / elements : 0.0);
    return str("memory_method", "VmHWM minus start VmRSS, one process per workload");
  }
  std::string json() const {
    std::string s = "{";
    for (std::size_t i = 0; i < items_.size(); ++i) s += (i ? ", " : "") + items_[i];
    return s + "}";
  }

private:
  std::vector<std::string> items_;
};

}  // namespace evomesh::bench
