// shearzone._core: the pybind11 bindings of the Python package (python/
// shearzone/engine.py wraps them). Everything here goes through facade.hpp.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <type_traits>

#include "facade.hpp"
#include "io/config_loader.hpp"
#include "io/source_version.hpp"

namespace py = pybind11;
using shz::py::Cell;

namespace {

// The particle arrays are viewed in place: a Vec3 array is an (N, 3) array
// of doubles with a row stride of sizeof(Vec3).
static_assert(std::is_standard_layout_v<shz::Vec3> && sizeof(shz::Vec3) == 3 * sizeof(double),
              "Vec3 must be three packed doubles to be viewed as an (N, 3) array");

// A read-only numpy array over `n` elements at `data` (`comps` per particle,
// `stride` bytes apart), owned by `owner`: the array keeps the Python Cell
// (and so the engine and its arrays) alive, and copies nothing.
template <class T>
py::array view(const py::object& owner, const T* data, std::size_t n, py::ssize_t comps, py::ssize_t stride) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(n)}, strides{stride};
  if (comps > 1) {
    shape.push_back(comps);
    strides.push_back(sizeof(T));
  }
  if (n == 0) return py::array(py::dtype::of<T>(), shape, strides);  // no buffer to view
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array particle_array(const py::object& self, const std::string& name) {
  const Cell& c = self.cast<const Cell&>();
  const shz::Particles& p = c.engine().particles();
  const std::size_t n = p.size();
  auto scalar = [&](const auto& v) { return view(self, v.data(), n, 1, sizeof(v[0])); };
  auto vec3 = [&](const std::vector<shz::Vec3>& v) {
    return view(self, n ? &v.data()->x : static_cast<const double*>(nullptr), n, 3, sizeof(shz::Vec3));
  };
  if (name == "id") return scalar(p.id);
  if (name == "species") return scalar(p.species);
  if (name == "motion") return scalar(p.motion);
  if (name == "radius") return scalar(p.radius);
  if (name == "mass") return scalar(p.mass);
  if (name == "x") return vec3(p.x);
  if (name == "v") return vec3(p.v);
  if (name == "w") return vec3(p.w);
  if (name == "f") return vec3(p.f);
  if (name == "t") return vec3(p.t);
  throw py::key_error("no particle array '" + name + "' (id, species, motion, radius, mass, x, v, w, f, t)");
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "shearzone's engine, run driver and contact calibrator (use the shearzone package, not this module)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const shz::io::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());  // bad input, as the CLI's exit code 2
    }
  });
  m.def("source_version", []() { return std::string(shz::io::source_version()); });
  m.def("run", &shz::py::run_config, py::arg("config"), py::arg("sets"), py::arg("out"), py::arg("threads"),
        py::arg("force"), py::arg("quiet"), py::call_guard<py::gil_scoped_release>());
  m.def("resume", &shz::py::resume_run, py::arg("dir"), py::arg("sets"), py::arg("threads"), py::arg("quiet"),
        py::call_guard<py::gil_scoped_release>());
  m.def("contact_json", &shz::py::contact_json, py::arg("config"), py::arg("sets"), py::arg("species"),
        py::arg("speed"), py::arg("target_e"), py::call_guard<py::gil_scoped_release>());

  py::class_<Cell>(m, "Cell")
      .def(py::init([](const std::string& config, const std::vector<std::string>& sets, int threads) {
             const shz::SimConfig c = shz::py::load_config(config, sets);
             py::gil_scoped_release unlocked;
             return std::make_unique<Cell>(c, threads);
           }),
           py::arg("config"), py::arg("sets"), py::arg("threads"))
      .def("run", &Cell::run, py::arg("n"), py::call_guard<py::gil_scoped_release>())
      .def("set_disk_omega", &Cell::set_disk_omega, py::arg("omega"))
      .def_property_readonly("disk_omega", &Cell::disk_omega)
      .def_property_readonly("disk_angle", &Cell::disk_angle)
      .def_property_readonly("time", [](const Cell& c) { return c.engine().time(); })
      .def_property_readonly("steps", [](const Cell& c) { return c.engine().steps(); })
      .def_property_readonly("shear_steps_done", &Cell::shear_steps_done)
      .def_property_readonly("dt", [](const Cell& c) { return c.model().dt; })
      .def_property_readonly("config_omega", [](const Cell& c) { return c.model().omega; })
      .def_property_readonly("shear_steps", [](const Cell& c) { return c.model().shear_steps(); })
      .def("steps_for_lambda", [](const Cell& c, double lambda) { return c.model().steps_for_lambda(lambda); })
      .def_property_readonly("filling_height", [](const Cell& c) { return c.bed().filling_height; })
      .def_property_readonly("glued_rotating", [](const Cell& c) { return c.bed().glued_rotating; })
      .def_property_readonly("glued_still", [](const Cell& c) { return c.bed().glued_still; })
      .def_property_readonly("settle_time", [](const Cell& c) { return c.bed().settle_time; })
      .def_property_readonly("split_radius", [](const Cell& c) { return c.model().config.cell.split_radius; })
      .def_property_readonly("outer_radius", [](const Cell& c) { return c.model().config.cell.outer_radius; })
      .def_property_readonly("threads", &Cell::threads)
      .def_property_readonly("size", [](const Cell& c) { return c.engine().particles().size(); })
      .def_property_readonly("layout_version", &Cell::layout_version)
      .def("digest", [](const Cell& c) { return c.engine().digest(); })
      .def("stats",
           [](const Cell& c) {
             const shz::EngineStats s = c.engine().stats();
             py::dict d;
             d["kinetic_energy"] = s.kinetic_energy;
             d["contacts"] = s.contacts;
             d["max_overlap_over_d"] = s.max_overlap_over_d;
             d["disk_torque"] = s.disk_torque;
             d["free_particles"] = s.free_particles;
             return d;
           })
      .def("array", &particle_array, py::arg("name"));
}
