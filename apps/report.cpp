#include "apps/report.h"

#include "io/format_support.h"

namespace evomesh::app {

void Report::write(const std::string& path) const {
  if (path.empty()) return;
  io_detail::write_file_atomically(path, root_.dump() + "\n");
}

}  // namespace evomesh::app
