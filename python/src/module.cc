// The extension module slung._slung; python/slung/__init__.py re-exports it.
#include <cmath>
#include <string>

#include "bindings.h"
#include "common/atomic_file.h"
#include "common/staged_output.h"
#include "config/config_error.h"
#include "systems/simulation/simulation_error.h"

namespace slung::python {

py::object JsonToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: {
      // As in summary.json, where nlohmann writes a non-finite number as null.
      const double v = j.get<double>();
      return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
    }
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const nlohmann::json& item : j) list.append(JsonToPython(item));
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (auto it = j.begin(); it != j.end(); ++it) dict[py::str(it.key())] = JsonToPython(*it);
      return dict;
    }
    default:
      return py::none();
  }
}

py::array DoubleView(const double* data, py::ssize_t size, py::ssize_t stride, py::handle owner,
                     bool writeable) {
  py::array view(py::dtype::of<double>(), {size},
                 {stride * static_cast<py::ssize_t>(sizeof(double))}, data, owner);
  if (!writeable) {
    py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  }
  return view;
}

void BindExceptions(py::module_& m) {
  // ConfigError is bad input, hence a ValueError; SimulationError keeps time and cause.
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<SimulationError> simulation_error(m, "SimulationError", PyExc_RuntimeError);
  config_error.doc() =
      "Bad input (scenario, gain schedule, override): the message names the file, the key and "
      "the expected range.";
  simulation_error.doc() =
      "A numerical or physical failure during a flight; `time` (s) and `cause` say when and "
      "why.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const SimulationError& e) {
      py::object error = py::handle(simulation_error.ptr())(e.what());
      error.attr("time") = e.time();
      error.attr("cause") = e.cause();
      PyErr_SetObject(simulation_error.ptr(), error.ptr());
    } catch (const FileError& e) {
      // As the CLI says it: the path the user asked for, not the staging directory's.
      PyErr_SetString(PyExc_OSError, WithFinalPaths(e.what()).c_str());
    }
  });
}

}  // namespace slung::python

PYBIND11_MODULE(_slung, m) {
  m.doc() = "slung: a quadrotor with a cable-suspended payload of unknown mass (C++ core)";
  slung::python::BindExceptions(m);
  slung::python::BindFramework(m);
  slung::python::BindBlocks(m);
  slung::python::BindFlights(m);
  slung::python::BindAnalysis(m);
  slung::python::BindCampaigns(m);
}
