#pragma once

// Shared pieces of the slung Python module (docs/python.md): one Bind* function per
// translation unit, and the conversions they share.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace slung::python {

namespace py = pybind11;

void BindExceptions(py::module_& m);
void BindFlights(py::module_& m);
void BindFramework(py::module_& m);
void BindBlocks(py::module_& m);
void BindAnalysis(py::module_& m);
void BindCampaigns(py::module_& m);

/// A JSON value as Python objects (dict, list, float, int, bool, str, None); doubles keep
/// every bit and non-finite ones become None (JSON's null), so a summary equals the parsed
/// summary.json exactly.
py::object JsonToPython(const nlohmann::json& j);

/// A numpy view of `size` doubles at `data` spaced `stride` doubles apart, kept valid by
/// `owner` (no copy). Read-only unless `writeable`.
py::array DoubleView(const double* data, py::ssize_t size, py::ssize_t stride, py::handle owner,
                     bool writeable = false);

}  // namespace slung::python
