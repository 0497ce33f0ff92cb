// Files the bindings read back (bindings.hpp): CSV tables as columns, temporary directories.
#include <pybind11/stl.h>

#include <filesystem>

#include "bindings.hpp"

namespace coxswain::python {

CsvColumns read_csv_columns(const std::string& path) {
  const py::object f = py::module_::import("io").attr("open")(path, "r", py::arg("newline") = "",
                                                              py::arg("encoding") = "utf-8",
                                                              py::arg("errors") = "replace");
  CsvColumns out;
  try {
    bool header = true;
    for (const auto& row : py::module_::import("csv").attr("reader")(f)) {
      const auto cells = row.cast<std::vector<std::string>>();
      if (header) {
        out.header = cells;
        out.cells.resize(cells.size());
        header = false;
        continue;
      }
      for (std::size_t j = 0; j < out.cells.size(); ++j)
        out.cells[j].push_back(j < cells.size() ? cells[j] : "");
    }
  } catch (...) {
    f.attr("close")();
    throw;
  }
  f.attr("close")();
  return out;
}

TemporaryDir::~TemporaryDir() {
  std::error_code ec;
  if (!path.empty()) std::filesystem::remove_all(path, ec);
}

const std::string& TemporaryDir::make(const char* prefix) {
  path = py::module_::import("tempfile")
             .attr("mkdtemp")(py::arg("prefix") = prefix)
             .cast<std::string>();
  return path;
}

}  // namespace coxswain::python
