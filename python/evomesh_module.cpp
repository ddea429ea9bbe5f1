// The compiled half of `import evomesh` (pybind11): the two meshes built from NumPy arrays and read
// back as arrays, files, fields, and the commands that change a mesh run in memory
// (apps/in_place.h), so that mesh.refine(size=0.05) is `evomesh refine IN OUT --size 0.05` without
// the files. The Python half (python/evomesh/__init__.py) turns keyword arguments into the command's
// options and JSON into dicts, and adds the meshio interop. Long C++ calls release the GIL.
//
// Errors: the library's InputError becomes evomesh.InputError, RequestError (the command's
// UsageError among them) evomesh.UsageError, the command's Incomplete evomesh.AlgorithmError, an
// InternalError (a bug) RuntimeError; each carries the C++ message.
#include "apps/commands.h"
#include "apps/in_place.h"
#include "apps/mesh_file.h"
#include "common/error.h"
#include "core2d/check.h"
#include "core2d/mesh_info.h"
#include "core3d/check.h"
#include "core3d/mesh_info.h"
#include "core2d/dynamic_cycle.h"
#include "core3d/dynamic_cycle.h"
#include "io/mesh_io.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace evomesh;
using evomesh::app::AnyMesh;

namespace {

// A mesh of dimension Dim as Python sees it: the command's AnyMesh, so that the in-memory commands
// take it as they are.
template <int Dim>
struct PyMesh {
  AnyMesh any;
};

using Floats = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Checks that `a` is an integer array and returns it as int64 (a float array is refused: indices
// are not rounded silently).
py::array_t<std::int64_t> integer_array(const py::object& object, const char* what) {
  const py::array a = py::array::ensure(object);
  if (!a) throw InputError("arrays", 0, std::string(what) + " is not an array");
  if (a.dtype().kind() != 'i' && a.dtype().kind() != 'u')
    throw InputError("arrays", 0, std::string(what) + " must be an integer array (its dtype is " + std::string(py::str(a.dtype())) + ")");
  return py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
}

Floats float_array(const py::object& object, const char* what) {
  const py::array a = py::array::ensure(object);
  if (!a) throw InputError("arrays", 0, std::string(what) + " is not an array");
  if (a.dtype().kind() != 'f' && a.dtype().kind() != 'i' && a.dtype().kind() != 'u')
    throw InputError("arrays", 0, std::string(what) + " must be a numeric array (its dtype is " + std::string(py::str(a.dtype())) + ")");
  return Floats::ensure(a);
}

std::int32_t index_of(std::int64_t i, std::size_t n, const char* what, std::size_t row) {
  if (i < 0 || static_cast<std::size_t>(i) >= n)
    throw InputError("arrays", 0, std::string(what) + "[" + std::to_string(row) + "] names vertex " + std::to_string(i) + ", which does not exist (" +
                                std::to_string(n) + " points)");
  return static_cast<std::int32_t>(i);
}

// The neutral element list from NumPy arrays, checked: shapes, dtypes, finite points, indices in range.
template <int Dim>
MeshData data_from_arrays(const py::object& points_object, const py::object& elements_object, const py::object& facets_object,
                          const py::object& facet_tags_object, const py::object& regions_object) {
  constexpr int kNodes = Dim + 1;
  MeshData data;
  data.dim = Dim;
  data.source = "arrays";
  const Floats points = float_array(points_object, "points");
  if (points.ndim() != 2 || (points.shape(1) != Dim && points.shape(1) != 3))
    throw InputError("arrays", 0, "points must have shape (n, " + std::to_string(Dim) + ")" + (Dim == 2 ? " or (n, 3) with z = 0" : ""));
  const std::size_t n = static_cast<std::size_t>(points.shape(0));
  const auto p = points.unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) {
    std::array<double, 3> x{0, 0, 0};
    for (py::ssize_t c = 0; c < points.shape(1); ++c) x[static_cast<std::size_t>(c)] = p(static_cast<py::ssize_t>(i), c);
    for (double v : x)
      if (!std::isfinite(v)) throw InputError("arrays", 0, "points[" + std::to_string(i) + "] is not finite");
    data.points.push_back(x);
  }
  const auto elements = integer_array(elements_object, "elements");
  if (elements.ndim() != 2 || elements.shape(1) != kNodes)
    throw InputError("arrays", 0, "elements must have shape (m, " + std::to_string(kNodes) + ")");
  const auto e = elements.unchecked<2>();
  for (py::ssize_t i = 0; i < elements.shape(0); ++i)
    for (int k = 0; k < kNodes; ++k) data.elements.push_back(index_of(e(i, k), n, "elements", static_cast<std::size_t>(i)));
  const std::size_t m = static_cast<std::size_t>(elements.shape(0));
  if (!regions_object.is_none()) {
    const auto regions = integer_array(regions_object, "regions");
    if (regions.ndim() != 1 || static_cast<std::size_t>(regions.shape(0)) != m)
      throw InputError("arrays", 0, "regions must have one value per element (" + std::to_string(m) + ")");
    const auto r = regions.unchecked<1>();
    for (py::ssize_t i = 0; i < regions.shape(0); ++i) data.element_tags.push_back(static_cast<int>(r(i)));
  } else {
    data.element_tags.assign(m, 0);
  }
  if (!facets_object.is_none()) {
    const auto facets = integer_array(facets_object, "facets");
    if (facets.ndim() != 2 || facets.shape(1) != Dim) throw InputError("arrays", 0, "facets must have shape (k, " + std::to_string(Dim) + ")");
    const auto f = facets.unchecked<2>();
    for (py::ssize_t i = 0; i < facets.shape(0); ++i)
      for (int k = 0; k < Dim; ++k) data.facets.push_back(index_of(f(i, k), n, "facets", static_cast<std::size_t>(i)));
    const std::size_t kf = static_cast<std::size_t>(facets.shape(0));
    if (!facet_tags_object.is_none()) {
      const auto tags = integer_array(facet_tags_object, "facet_tags");
      if (tags.ndim() != 1 || static_cast<std::size_t>(tags.shape(0)) != kf)
        throw InputError("arrays", 0, "facet_tags must have one value per facet (" + std::to_string(kf) + ")");
      const auto t = tags.unchecked<1>();
      for (py::ssize_t i = 0; i < tags.shape(0); ++i) data.facet_tags.push_back(static_cast<int>(t(i)));
    } else {
      data.facet_tags.assign(kf, 0);
    }
  } else if (!facet_tags_object.is_none()) {
    throw InputError("arrays", 0, "facet_tags without facets");
  }
  return data;
}

void warn(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) PyErr_WarnEx(PyExc_UserWarning, ("evomesh: " + w).c_str(), 2);
}

template <int Dim>
AnyMesh build(const MeshData& data, bool reorient) {
  std::vector<std::string> warnings;
  AnyMesh any = evomesh::app::build_mesh(data, reorient, warnings);
  warn(warnings);
  return any;
}

template <int Dim>
auto& core(PyMesh<Dim>& m) {
  if constexpr (Dim == 2) return m.any.tri;
  else return m.any.tet;
}
template <int Dim>
const auto& core(const PyMesh<Dim>& m) {
  if constexpr (Dim == 2) return m.any.tri;
  else return m.any.tet;
}

// The mesh's neutral data (live elements in order, as written to files).
template <int Dim>
MeshData data_of(const PyMesh<Dim>& m) {
  return core(m).to_data();
}

template <int Dim>
py::array_t<double> points_of(const PyMesh<Dim>& m) {
  const MeshData data = data_of(m);
  py::array_t<double> out({static_cast<py::ssize_t>(data.points.size()), static_cast<py::ssize_t>(Dim)});
  auto o = out.template mutable_unchecked<2>();
  for (std::size_t i = 0; i < data.points.size(); ++i)
    for (int c = 0; c < Dim; ++c) o(static_cast<py::ssize_t>(i), c) = data.points[i][static_cast<std::size_t>(c)];
  return out;
}

py::array_t<std::int64_t> table(const std::vector<std::int32_t>& flat, int width) {
  const py::ssize_t rows = width > 0 ? static_cast<py::ssize_t>(flat.size()) / width : 0;
  py::array_t<std::int64_t> out({rows, static_cast<py::ssize_t>(width)});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < rows; ++i)
    for (int k = 0; k < width; ++k) o(i, k) = flat[static_cast<std::size_t>(i * width + k)];
  return out;
}

py::array_t<std::int64_t> column(const std::vector<int>& values) {
  py::array_t<std::int64_t> out(static_cast<py::ssize_t>(values.size()));
  auto o = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < values.size(); ++i) o(static_cast<py::ssize_t>(i)) = values[i];
  return out;
}

TransferRule vertex_rule(const std::string& name) {
  TransferRule r;
  if (!parse_rule(name, r)) throw RequestError("unknown vertex field rule '" + name + "' (interpolate, move-with-vertex, keep-survivor, recompute)");
  return r;
}
ElementRule element_rule(const std::string& name) {
  ElementRule r;
  if (!parse_rule(name, r)) throw RequestError("unknown element field rule '" + name + "' (conserve, conserve-linear, inject, recompute)");
  return r;
}

// Values of a field from an array of shape (count,) or (count, components <= 3), checked finite.
std::pair<int, std::vector<double>> field_values(const py::object& object, std::size_t count, const std::string& name, const char* per) {
  const Floats a = float_array(object, ("field '" + name + "'").c_str());
  if (a.ndim() < 1 || a.ndim() > 2 || static_cast<std::size_t>(a.shape(0)) != count)
    throw InputError("arrays", 0, "field '" + name + "' must have one row per " + per + " (" + std::to_string(count) + "), not shape " +
                                std::string(py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()))))));
  const int components = a.ndim() == 1 ? 1 : static_cast<int>(a.shape(1));
  if (components < 1 || components > 3) throw InputError("arrays", 0, "field '" + name + "' has " + std::to_string(components) + " components (1 to 3)");
  std::vector<double> values(a.data(), a.data() + count * static_cast<std::size_t>(components));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) throw InputError("arrays", 0, "field '" + name + "' is not finite at " + per + " " + std::to_string(i / static_cast<std::size_t>(components)));
  return {components, std::move(values)};
}

py::array_t<double> values_array(const std::vector<double>& values, int components) {
  const py::ssize_t rows = static_cast<py::ssize_t>(values.size()) / components;
  if (components == 1) {
    py::array_t<double> out(rows);
    std::copy(values.begin(), values.end(), out.mutable_data());
    return out;
  }
  py::array_t<double> out({rows, static_cast<py::ssize_t>(components)});
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

template <int Dim>
void bind_mesh(py::module_& m, const char* name, const char* doc) {
  using M = PyMesh<Dim>;
  py::class_<M>(m, name, doc)
      .def(py::init([](const py::object& points, const py::object& elements, const py::object& facets, const py::object& facet_tags,
                       const py::object& regions, bool reorient) {
             return M{build<Dim>(data_from_arrays<Dim>(points, elements, facets, facet_tags, regions), reorient)};
           }),
           py::arg("points"), py::arg("elements"), py::arg("facets") = py::none(), py::arg("facet_tags") = py::none(),
           py::arg("regions") = py::none(), py::arg("reorient") = false,
           "Builds the mesh from arrays: points (n, dim) float, elements (m, dim+1) integer (0-based), and optionally the\n"
           "boundary facets (k, dim) with their tags and the elements' regions. Without facets the boundary is found and\n"
           "tagged 0 (with a warning). Everything is checked as a file is: InputError names the problem.")
      .def_property_readonly("dim", [](const M&) { return Dim; })
      .def_property_readonly("points", &points_of<Dim>, "the live vertices' coordinates, (n, dim) float64 (a copy)")
      .def_property_readonly("elements", [](const M& self) { return table(data_of(self).elements, Dim + 1); },
                             "the live elements' vertices, (m, dim+1) int64 (a copy, indices into points)")
      .def_property_readonly("facets", [](const M& self) { return table(data_of(self).facets, Dim); },
                             "the boundary facets and the tagged interface facets, (k, dim) int64 (a copy)")
      .def_property_readonly("facet_tags", [](const M& self) { return column(data_of(self).facet_tags); }, "the facets' tags (a copy)")
      .def_property_readonly("regions", [](const M& self) { return column(data_of(self).element_tags); }, "the elements' regions (a copy)")
      .def_property_readonly("tag_names", [](const M& self) { return core(self).tag_names(); })
      .def_property_readonly("rho", [](const M& self) -> py::object {
        const auto& mesh = core(self);
        if (!mesh.has_rho()) return py::none();
        std::vector<double> values;
        for (int v = 0; v < static_cast<int>(mesh.n_vertex_slots()); ++v)
          if (mesh.is_vertex_live(v)) values.push_back(mesh.rho(v));
        return values_array(values, 1);
      }, "the length density rho (section 3: a target edge length) at the live vertices, or None before any sizes")
      .def("__len__", [](const M& self) { return core(self).n_elements(); })
      .def("_info_json", [](const M& self) { return evomesh::app::info_of(self.any).to_json().dump(2); })
      .def("_info_text", [](const M& self) { return evomesh::app::info_of(self.any).to_text(); })
      .def("_check", [](const M& self) {
        if constexpr (Dim == 2) return core2d::check_mesh(self.any.tri).problems;
        else return core3d::check_mesh(self.any.tet).problems;
      })
      .def("_write", [](const M& self, const std::string& path, bool binary, bool ascii, bool msh22) {
        WriteOptions options;
        options.msh22 = msh22;
        if (binary && ascii) throw RequestError("binary and ascii exclude each other");
        options.encoding = binary ? Encoding::Binary : ascii ? Encoding::Ascii : Encoding::Auto;
        py::gil_scoped_release release;
        evomesh::app::save_mesh(path, self.any, options);
      })
      .def("_apply", [](M& self, const std::string& command, const std::vector<std::string>& options) {
        // All or nothing: a command that throws (a refused size, a bad option found late, a failed
        // movement stage) leaves the mesh as it was, rho and fields included.
        py::gil_scoped_release release;
        AnyMesh before = self.any;
        try {
          evomesh::app::apply_command(command, self.any, options);
        } catch (...) {
          self.any = std::move(before);
          throw;
        }
      })
      .def("copy", [](const M& self) { return M{self.any}; }, "an independent copy of the mesh, fields included")
      // --- fields ---
      .def("_vertex_field_names", [](const M& self) {
        std::vector<std::string> names;
        for (int f = 0; f < core(self).n_fields(); ++f)
          if (!core(self).field_info(f).internal) names.push_back(core(self).field_info(f).name);
        return names;
      })
      .def("_element_field_names", [](const M& self) {
        std::vector<std::string> names;
        for (int f = 0; f < core(self).n_element_fields(); ++f) names.push_back(core(self).element_field_info(f).name);
        return names;
      })
      .def("_set_vertex_field", [](M& self, const std::string& field, const py::object& values, const std::string& rule) {
        auto& mesh = core(self);
        const TransferRule r = vertex_rule(rule);
        const MeshData data = mesh.to_data();
        auto [components, v] = field_values(values, data.n_points(), field, "vertex");
        int f = mesh.find_field(field);
        if (f >= 0 && mesh.field_info(f).components != components) {
          mesh.remove_field(f);
          f = -1;
        }
        if (f < 0) f = mesh.add_field(FieldInfo{field, components, r});
        mesh.set_field_rule(f, r);
        std::size_t k = 0;  // live vertices in order, as to_data numbers them
        for (int vtx = 0; vtx < static_cast<int>(mesh.n_vertex_slots()); ++vtx) {
          if (!mesh.is_vertex_live(vtx)) continue;
          for (int c = 0; c < 3; ++c) mesh.field(vtx, f, c) = c < components ? v[k * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] : 0.0;
          ++k;
        }
      })
      .def("_vertex_field", [](const M& self, const std::string& field) {
        const auto& mesh = core(self);
        const int f = mesh.find_field(field);
        if (f < 0) throw py::key_error("no vertex field '" + field + "'" + field_list(mesh));
        const int components = mesh.field_info(f).components;
        std::vector<double> values;
        for (int v = 0; v < static_cast<int>(mesh.n_vertex_slots()); ++v)
          if (mesh.is_vertex_live(v))
            for (int c = 0; c < components; ++c) values.push_back(mesh.field(v, f, c));
        return py::make_tuple(values_array(values, components), to_string(mesh.field_info(f).rule));
      })
      .def("_remove_vertex_field", [](M& self, const std::string& field) {
        const int f = core(self).find_field(field);
        if (f < 0) throw py::key_error("no vertex field '" + field + "'");
        core(self).remove_field(f);
      })
      .def("_set_element_field", [](M& self, const std::string& field, const py::object& values, const std::string& rule) {
        auto& mesh = core(self);
        const ElementRule r = element_rule(rule);
        auto [components, v] = field_values(values, mesh.n_elements(), field, "element");
        int f = mesh.find_element_field(field);
        if (f >= 0 && mesh.element_field_info(f).components != components) {
          mesh.remove_element_field(f);
          f = -1;
        }
        if (f < 0) f = mesh.add_element_field(ElementFieldInfo{field, components, r});
        mesh.set_element_field_rule(f, r);
        std::size_t k = 0;  // live elements in order, as to_data numbers them
        for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e) {
          if (!mesh.is_element_live(e)) continue;
          for (int c = 0; c < 3; ++c)
            mesh.element_field(e, f, c) = c < components ? v[k * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] : 0.0;
          ++k;
        }
      })
      .def("_element_field", [](const M& self, const std::string& field) {
        const auto& mesh = core(self);
        const int f = mesh.find_element_field(field);
        if (f < 0) throw py::key_error("no element field '" + field + "'" + element_field_list(mesh));
        const int components = mesh.element_field_info(f).components;
        std::vector<double> values;
        for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e)
          if (mesh.is_element_live(e))
            for (int c = 0; c < components; ++c) values.push_back(mesh.element_field(e, f, c));
        return py::make_tuple(values_array(values, components), to_string(mesh.element_field_info(f).rule));
      })
      .def("_remove_element_field", [](M& self, const std::string& field) {
        const int f = core(self).find_element_field(field);
        if (f < 0) throw py::key_error("no element field '" + field + "'");
        core(self).remove_element_field(f);
      })
      .def("_vertex_ids", [](const M& self) {
        const auto& mesh = core(self);
        std::vector<std::int64_t> ids;
        for (int v = 0; v < static_cast<int>(mesh.n_vertex_slots()); ++v)
          if (mesh.is_vertex_live(v)) ids.push_back(mesh.id(v));
        return py::array_t<std::int64_t>(static_cast<py::ssize_t>(ids.size()), ids.data());
      })
      .def("_element_ids", [](const M& self) {
        const auto& mesh = core(self);
        std::vector<std::int64_t> ids;
        for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e)
          if (mesh.is_element_live(e)) ids.push_back(mesh.element_id(e));
        return py::array_t<std::int64_t>(static_cast<py::ssize_t>(ids.size()), ids.data());
      });
}

// The dynamic cycle of `evomesh move` as an object: step() makes one elementary attempt (a collapse,
// a swap, an insertion, a movement sub-step), run() all of them; an observer, when given, is called
// with each attempt as a dict. If it raises, the attempt in progress completes (the mesh stays valid)
// and the exception propagates from step() or run().
template <int Dim>
class PyCycle : public OperationObserver {
public:
  using Mesh = std::conditional_t<Dim == 2, core2d::TriMesh, core3d::TetMesh>;
  PyCycle(PyMesh<Dim>& mesh, const std::vector<std::string>& options, py::object observer)
      : request_(evomesh::app::cycle_request(core(mesh), options)), observer_(std::move(observer)) {
    cycle_ = std::make_unique<DynamicCycle<Mesh>>(core(mesh), request_.motion, request_.cycles, request_.options,
                                                  observer_.is_none() ? nullptr : this);
  }
  std::string step() {
    const StepStatus status = cycle_->step();
    rethrow();
    return status == StepStatus::Done ? "done" : status == StepStatus::Applied ? "applied" : "refused";
  }
  bool run() {
    if (observer_.is_none()) {
      py::gil_scoped_release release;
      return cycle_->run();
    }
    while (cycle_->step() != StepStatus::Done) rethrow();
    rethrow();
    return !cycle_->failed();
  }
  std::string stage() const { return to_string(cycle_->stage()); }
  int cycle() const { return cycle_->cycle(); }
  bool failed() const { return cycle_->failed(); }
  int cycles() const { return request_.cycles; }
  py::list records() const {
    py::list out;
    for (const CycleRecord& r : cycle_->records()) {
      py::dict d;
      d["cycle"] = r.cycle;
      d["collapses"] = r.collapses;
      d["swaps"] = r.swaps;
      d["insertions"] = r.insertions;
      d["boundary_splits"] = r.boundary_splits;
      d["substeps"] = r.substeps;
      d["refused"] = r.refused;
      d["rounds"] = r.rounds;
      d["sigma_min"] = r.sigma_min;
      d["move_failed"] = r.move_failed;
      d["adaptation_share"] = r.adaptation_share();
      out.append(d);
    }
    return out;
  }
  void on_operation(const OperationEvent& event) override {
    if (error_) return;  // the observer failed: no more calls until the exception is raised
    py::dict d;
    d["kind"] = to_string(event.kind);
    d["applied"] = event.applied();
    d["refusal"] = to_string(event.refusal);
    d["stage"] = event.stage;
    d["vertices"] = py::make_tuple(event.vertices[0], event.vertices[1], event.vertices[2], event.vertices[3]);
    d["point"] = py::make_tuple(event.point[0], event.point[1], event.point[2]);
    d["radius"] = event.radius;
    d["detail"] = event.detail;
    try {
      observer_(d);
    } catch (py::error_already_set& e) {
      error_ = std::make_unique<py::error_already_set>(std::move(e));
    }
  }

private:
  void rethrow() {
    if (!error_) return;
    std::unique_ptr<py::error_already_set> e = std::move(error_);
    throw std::move(*e);
  }
  evomesh::app::CycleRequest<Mesh> request_;
  py::object observer_;
  std::unique_ptr<DynamicCycle<Mesh>> cycle_;
  std::unique_ptr<py::error_already_set> error_;
};

template <int Dim>
void bind_cycle(py::module_& m, const char* name) {
  using C = PyCycle<Dim>;
  py::class_<C>(m, name)
      .def(py::init<PyMesh<Dim>&, const std::vector<std::string>&, py::object>(), py::keep_alive<1, 2>(), py::arg("mesh"), py::arg("options"),
           py::arg("observer") = py::none())
      .def("step", &C::step, "one elementary attempt: 'applied', 'refused', or 'done' when every cycle is over")
      .def("run", &C::run, "every attempt; False when a movement stage failed (the mesh is the last valid state)")
      .def_property_readonly("stage", &C::stage, "the current stage: move, coarsen, swap, boundary, rho, enrich")
      .def_property_readonly("cycle", &C::cycle, "the current cycle (0-based)")
      .def_property_readonly("cycles", &C::cycles)
      .def_property_readonly("failed", &C::failed)
      .def_property_readonly("records", &C::records, "a dict per finished cycle: counts, sub-steps, sigma_min, the adaptation share");
}

}  // namespace

PYBIND11_MODULE(_evomesh, m) {
  m.doc() = "evomesh: adaptive modification of time-evolving triangle and tetrahedral meshes (compiled core)";
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<RequestError> usage_error(m, "UsageError", PyExc_ValueError);
  static py::exception<evomesh::app::Incomplete> algorithm_error(m, "AlgorithmError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const RequestError& e) {
      PyErr_SetString(usage_error.ptr(), e.what());
    } catch (const evomesh::app::Incomplete& e) {
      PyErr_SetString(algorithm_error.ptr(), e.what());
    } catch (const InternalError& e) {
      PyErr_SetString(PyExc_RuntimeError, (std::string("evomesh internal error (a bug): ") + e.what()).c_str());
    }
  });
  bind_mesh<2>(m, "TriMesh", "A triangle mesh (core2d::TriMesh: OpenMesh half-edges) with its tags, regions, rho and fields.");
  bind_mesh<3>(m, "TetMesh", "A tetrahedral mesh (core3d::TetMesh) with its tags, regions, rho and fields.");
  bind_cycle<2>(m, "_TriCycle");
  bind_cycle<3>(m, "_TetCycle");
  m.def("_read", [](const std::string& path, bool reorient) -> py::object {
    AnyMesh any;
    {
      py::gil_scoped_release release;
      any = evomesh::app::load_mesh(path, reorient, true);
    }
    if (any.dim == 2) return py::cast(PyMesh<2>{std::move(any)});
    return py::cast(PyMesh<3>{std::move(any)});
  }, py::arg("path"), py::arg("reorient") = false);
  m.def("_commands", &evomesh::app::in_place_commands);
  m.def("_command_help", &evomesh::app::command_help);
  m.def("_run_command", [](const std::vector<std::string>& words) {
    py::gil_scoped_release release;
    return evomesh::app::run_command(words);
  });
  m.attr("__version__") = evomesh::app::version();
}
