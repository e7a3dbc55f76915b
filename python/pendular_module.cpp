/// The Python module `pendular` (pybind11): the library interface of include/pendular/pendular.hpp
/// for Python, with NumPy arrays for tables. Its numbers are the program's to the last bit (the
/// same calls underneath); bad input raises ValueError with the program's message, a solver's
/// failure pendular.NumericalError (a RuntimeError); the GIL is released while solving.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "pendular/pendular.hpp"

namespace py = pybind11;
using namespace pendular::api;

namespace {

/// A Python value as the text `--set key=value` would carry: bools as true/false, floats with
/// the shortest digits that read back to the same double, strings as they are.
std::string set_text(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
  if (py::isinstance<py::float_>(value)) return fmt::format("{}", value.cast<double>());
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  throw py::type_error("Case.set: value must be a bool, int, float or str, not " +
                       py::str(py::type::of(value).attr("__name__")).cast<std::string>());
}

Impact impact_of(const std::optional<double>& St, const std::optional<double>& v0) {
  if (St.has_value() == v0.has_value()) throw pendular::InputError("give exactly one of --St and --v0");
  return St ? Impact::stokes(*St) : Impact::speed(*v0);
}

DemOptions dem_of(std::optional<double> dt, std::optional<long> stride, std::optional<std::string> readout,
                  std::optional<std::string> scheme) {
  return {dt, stride, std::move(readout), std::move(scheme)};
}

py::dict stats_dict(const Statistics& s) {
  py::dict d;
  d["steps"] = s.steps;
  d["rhs_evals"] = s.rhs_evals;
  d["root_evals"] = s.root_evals;
  d["error_test_failures"] = s.error_test_failures;
  d["nonlinear_iterations"] = s.nonlinear_iterations;
  d["nonlinear_convergence_failures"] = s.nonlinear_convergence_failures;
  d["restarts"] = s.restarts;
  d["rtol"] = s.rtol;
  return d;
}

/// The columns of `pendular table`, one NumPy array each.
py::dict table_dict(const std::vector<Collision>& rows) {
  auto column = [&](auto get) {
    py::array_t<double> a(static_cast<py::ssize_t>(rows.size()));
    auto m = a.mutable_unchecked<1>();
    for (std::size_t i = 0; i < rows.size(); ++i) m(static_cast<py::ssize_t>(i)) = static_cast<double>(get(rows[i]));
    return a;
  };
  py::list outcomes;
  for (const Collision& r : rows) outcomes.append(r.outcome);
  py::dict d;
  d["St"] = column([](const Collision& r) { return r.St; });
  d["v0"] = column([](const Collision& r) { return r.v0; });
  d["e"] = column([](const Collision& r) { return r.e; });
  d["outcome"] = py::module_::import("numpy").attr("array")(outcomes);
  d["Ca"] = column([](const Collision& r) { return r.Ca; });
  d["v_striker_final"] = column([](const Collision& r) { return r.v_striker_final; });
  d["v_target_final"] = column([](const Collision& r) { return r.v_target_final; });
  d["contact_duration"] = column([](const Collision& r) { return r.contact_duration; });
  d["max_overlap"] = column([](const Collision& r) { return r.max_overlap; });
  d["closest_gap"] = column([](const Collision& r) { return r.closest_gap; });
  d["t_final"] = column([](const Collision& r) { return r.t_final; });
  d["signed_outcome"] = column([](const Collision& r) { return r.signed_outcome; });
  d["energy_residual"] = column([](const Collision& r) { return r.energy_residual; });
  d["steps"] = column([](const Collision& r) { return r.stats.steps; });
  d["rhs_evals"] = column([](const Collision& r) { return r.stats.rhs_evals; });
  d["root_evals"] = column([](const Collision& r) { return r.stats.root_evals; });
  d["error_test_failures"] = column([](const Collision& r) { return r.stats.error_test_failures; });
  return d;
}

}  // namespace

PYBIND11_MODULE(pendular, m) {
  m.doc() =
      "pendular: the wet coefficient of restitution e(St) and the critical Stokes number of two "
      "spheres colliding through a viscous film. The same numbers as the pendular program, to the last bit.";
  m.attr("__version__") = version();

  py::register_exception<pendular::NumericalError>(m, "NumericalError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const pendular::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Case>(m, "Case",
                   "A validated case (docs/case-file.md): spheres, film, model switches, solver settings. Immutable.")
      .def(py::init<>(), "The built-in default case.")
      .def_property_readonly("name", &Case::name)
      .def("json", &Case::json, "The case as JSON text, with the case file's table and key names.")
      .def(
          "set",
          [](const Case& c, const std::string& key, const py::handle& value) { return c.set(key, set_text(value)); },
          py::arg("key"), py::arg("value"),
          "A new case with `table.key` set to value, checked exactly as the program's --set.")
      .def("stokes_number", &Case::stokes_number, py::arg("v0"), "St at impact speed v0 [m/s] (seed Eq. 2).")
      .def("impact_speed", &Case::impact_speed, py::arg("St"), "The impact speed [m/s] of Stokes number St.")
      .def("__repr__", [](const Case& c) { return "<pendular.Case " + c.name() + ">"; });

  py::class_<Event>(m, "Event", "One event of a collision: name, t [s], h [m], v [m/s].")
      .def_readonly("name", &Event::name)
      .def_readonly("t", &Event::t)
      .def_readonly("h", &Event::h)
      .def_readonly("v", &Event::v)
      .def("__iter__", [](const Event& e) { return py::iter(py::make_tuple(e.name, e.t, e.h, e.v)); })
      .def("__repr__",
           [](const Event& e) { return fmt::format("Event({}, t={}, h={}, v={})", e.name, e.t, e.h, e.v); });

  py::class_<Collision>(m, "Collision", "One collision, the quantities of `pendular collide --json`.")
      .def_readonly("St", &Collision::St)
      .def_readonly("Ca", &Collision::Ca)
      .def_readonly("v0", &Collision::v0)
      .def_readonly("e", &Collision::e)
      .def_readonly("outcome", &Collision::outcome)
      .def_readonly("v_striker_final", &Collision::v_striker_final)
      .def_readonly("v_target_final", &Collision::v_target_final)
      .def_readonly("t_final", &Collision::t_final)
      .def_readonly("contact_duration", &Collision::contact_duration)
      .def_readonly("max_overlap", &Collision::max_overlap)
      .def_readonly("closest_gap", &Collision::closest_gap)
      .def_readonly("signed_outcome", &Collision::signed_outcome)
      .def_readonly("energy_residual", &Collision::energy_residual)
      .def_readonly("events", &Collision::events)
      .def_property_readonly("stats", [](const Collision& r) { return stats_dict(r.stats); })
      .def("__repr__", [](const Collision& r) {
        return fmt::format("<pendular.Collision St={} v0={} e={} {}>", r.St, r.v0, r.e, r.outcome);
      });

  py::class_<Critical>(m, "Critical", "The critical Stokes number and how it was found.")
      .def_readonly("St_c", &Critical::St_c)
      .def_readonly("v0_c", &Critical::v0_c)
      .def_readonly("solves", &Critical::solves)
      .def_readonly("iterations", &Critical::iterations)
      .def_property_readonly("bracket", [](const Critical& r) { return py::make_tuple(r.bracket_lo, r.bracket_hi); })
      .def_readonly("rel_tol", &Critical::rel_tol)
      .def("__repr__", [](const Critical& r) { return fmt::format("<pendular.Critical St_c={}>", r.St_c); });

  m.def("presets", &preset_names, "The names of the built-in presets (the seed paper's Table I).");
  m.def("preset", &Case::preset, py::arg("name"), "A built-in preset.");
  m.def("load_case", &Case::from_file, py::arg("path"), "A TOML case file (docs/case-file.md).");
  m.def(
      "default_case", [] { return Case(); }, "The built-in default case.");

  m.def(
      "collide",
      [](const Case& c, std::optional<double> St, std::optional<double> v0, const std::string& solver,
         std::optional<double> dt, std::optional<long> stride, std::optional<std::string> readout,
         std::optional<std::string> scheme) {
        const Impact impact = impact_of(St, v0);
        const Solver s = parse_solver(solver);
        const DemOptions dem = dem_of(dt, stride, std::move(readout), std::move(scheme));
        py::gil_scoped_release unlocked;
        return collide(c, impact, s, dem);
      },
      py::arg("case"), py::kw_only(), py::arg("St") = py::none(), py::arg("v0") = py::none(),
      py::arg("solver") = "reference", py::arg("dt") = py::none(), py::arg("stride") = py::none(),
      py::arg("readout") = py::none(), py::arg("scheme") = py::none(),
      "One collision at Stokes number St or impact speed v0 [m/s]; dt, stride, readout, scheme for solver='dem'.");

  m.def(
      "table",
      [](const Case& c, std::optional<std::vector<double>> St, std::optional<std::vector<double>> v0,
         const std::string& solver, std::optional<double> dt, std::optional<long> stride,
         std::optional<std::string> readout, std::optional<std::string> scheme) {
        if (St.has_value() == v0.has_value()) throw pendular::InputError("give exactly one of --St and --v0");
        const Solver s = parse_solver(solver);
        const DemOptions dem = dem_of(dt, stride, std::move(readout), std::move(scheme));
        std::vector<Collision> rows;
        {
          py::gil_scoped_release unlocked;
          rows = table(c, St ? *St : *v0, St ? Impact::Given::St : Impact::Given::v0, s, dem);
        }
        return table_dict(rows);
      },
      py::arg("case"), py::kw_only(), py::arg("St") = py::none(), py::arg("v0") = py::none(),
      py::arg("solver") = "reference", py::arg("dt") = py::none(), py::arg("stride") = py::none(),
      py::arg("readout") = py::none(), py::arg("scheme") = py::none(),
      "Collisions at each St (or v0 [m/s]) of an array: a dict of NumPy arrays, the columns of `pendular table`.");

  m.def(
      "critical",
      [](const Case& c, const std::string& solver, double rel_tol, std::optional<double> dt, std::optional<long> stride,
         std::optional<std::string> readout, std::optional<std::string> scheme) {
        const Solver s = parse_solver(solver);
        const DemOptions dem = dem_of(dt, stride, std::move(readout), std::move(scheme));
        py::gil_scoped_release unlocked;
        return critical(c, s, rel_tol, dem);
      },
      py::arg("case"), py::kw_only(), py::arg("solver") = "reference", py::arg("rel_tol") = 1e-11,
      py::arg("dt") = py::none(), py::arg("stride") = py::none(), py::arg("readout") = py::none(),
      py::arg("scheme") = py::none(), "The critical Stokes number St_c (below it the spheres stick).");
}
