#include "apps/report.h"

#include "io/format_support.h"

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include <unistd.h>

namespace evomesh::app {

namespace {
int report_fd = 1;  // where "-" writes: the original standard output
}  // namespace

void reserve_stdout_for_report() {
  std::cout.flush();
  std::fflush(stdout);
  const int saved = dup(1);
  if (saved < 0 || dup2(2, 1) < 0) throw std::runtime_error("--report -: cannot keep standard output for the report");
  report_fd = saved;
}

void write_report_text(const std::string& path, const std::string& text) {
  if (path != "-") {
    io_detail::write_file_atomically(path, text);
    return;
  }
  std::cout.flush();
  std::fflush(stdout);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(report_fd, text.data() + done, text.size() - done);
    if (n <= 0) throw std::runtime_error("--report -: cannot write the report to standard output");
    done += static_cast<std::size_t>(n);
  }
}

void Report::write(const std::string& path) const {
  if (path.empty()) return;
  write_report_text(path, root_.dump() + "\n");
}

}  // namespace evomesh::app
