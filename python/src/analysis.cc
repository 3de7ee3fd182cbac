// Analysis from Python: the linearised closed loop A2 (eq. 70), the stability certificate of
// `slung verify`, and numerical linearisation of any system at a context.
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "bindings.h"
#include "campaigns/sweep_campaign.h"
#include "config/sweep_config.h"
#include "stability/closed_loop_matrix.h"
#include "stability/linearization.h"
#include "stability/stability_certificate.h"

namespace slung::python {
namespace {

// A sweep campaign flown on threads, as flights.csv's columns: numbers as numpy arrays,
// statuses, reasons and text values as lists.
py::dict Sweep(const std::string& path, int jobs, int max_flights) {
  const SweepCampaign campaign(LoadSweepConfig(path));
  const int n =
      max_flights > 0 ? std::min(max_flights, campaign.flight_count()) : campaign.flight_count();
  std::vector<int> indices(n);
  for (int i = 0; i < n; ++i) indices[i] = i;
  std::vector<SweepFlight> flights;
  {
    py::gil_scoped_release release;
    flights = FlySweepFlights(campaign, indices, jobs, [](const SweepFlight&) {});
  }
  const SweepConfig& config = campaign.config();
  py::dict out;
  std::vector<long long> index;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> status, reason;
  for (const SweepFlight& f : flights) {
    index.push_back(f.index);
    seeds.push_back(f.seed);
    status.push_back(f.status);
    reason.push_back(f.reason);
  }
  out["index"] = py::array_t<long long>(index.size(), index.data());
  out["seed"] = py::array_t<std::uint64_t>(seeds.size(), seeds.data());
  out["status"] = status;
  out["reason"] = reason;
  py::dict parameters;
  for (size_t p = 0; p < config.parameters.size(); ++p) {
    bool numeric = true;
    std::vector<SweepValue> values;
    for (const SweepFlight& f : flights) {
      values.push_back(campaign.ParameterValues(f.index)[p]);
      numeric = numeric && values.back().is_number;
    }
    if (numeric) {
      std::vector<double> v;
      for (const SweepValue& value : values) v.push_back(value.number);
      parameters[py::str(config.parameters[p].key)] = py::array_t<double>(v.size(), v.data());
    } else {
      py::list v;
      for (const SweepValue& value : values) v.append(value.ToString());
      parameters[py::str(config.parameters[p].key)] = v;
    }
  }
  out["parameters"] = parameters;
  py::dict metrics;
  for (size_t m = 0; m < config.metrics.size(); ++m) {
    std::vector<double> v;
    for (const SweepFlight& f : flights) v.push_back(f.metrics[m]);
    metrics[py::str(config.metrics[m])] = py::array_t<double>(v.size(), v.data());
  }
  out["metrics"] = metrics;
  return out;
}

}  // namespace

void BindAnalysis(py::module_& m) {
  m.def(
      "ClosedLoopMatrix",
      [](const PositionGains& gains, double cable_length, double gravity) {
        return Eigen::MatrixXd(ClosedLoopMatrix(gains, cable_length, gravity));
      },
      py::arg("gains"), py::arg("cable_length") = 1.0, py::arg("gravity") = 9.81,
      "A2 of eq. (70): the 10x10 linearised closed loop in (e_p, de_p, gamma, dgamma).");
  m.def("SpectralAbscissa", &SpectralAbscissa, py::arg("a"));

  py::class_<CertificateOptions>(m, "CertificateOptions")
      .def(py::init<>())
      .def_readwrite("cable_length", &CertificateOptions::cable_length)
      .def_readwrite("gravity", &CertificateOptions::gravity)
      .def_readwrite("margin", &CertificateOptions::margin)
      .def_readwrite("quadrotor_mass", &CertificateOptions::quadrotor_mass)
      .def_readwrite("disturbance_adaptive", &CertificateOptions::disturbance_adaptive)
      .def_readwrite("disturbance", &CertificateOptions::disturbance);
  m.def(
      "_certify",
      [](const GainSchedule& schedule, const std::vector<double>& masses,
         const CertificateOptions& options) {
        StabilityCertificate c;
        {
          py::gil_scoped_release release;
          c = CertifyGainSchedule(schedule, masses, options);
        }
        py::dict out = JsonToPython(CertificateToJson(c));
        out["text"] = FormatCertificateText(c);
        return out;
      },
      py::arg("schedule"), py::arg("masses"), py::arg("options"));
  m.def("ParseMassRange", &ParseMassRange, py::arg("spec"));

  py::class_<LinearizationOptions>(m, "LinearizationOptions")
      .def(py::init<>())
      .def_readwrite("relative_step", &LinearizationOptions::relative_step)
      .def_readwrite("state_indices", &LinearizationOptions::state_indices)
      .def_readwrite("inputs", &LinearizationOptions::inputs)
      .def_readwrite("outputs", &LinearizationOptions::outputs);
  py::class_<LinearModel>(m, "LinearModel")
      .def_readonly("A", &LinearModel::a)
      .def_readonly("B", &LinearModel::b)
      .def_readonly("C", &LinearModel::c)
      .def_readonly("D", &LinearModel::d)
      .def_readonly("x0", &LinearModel::x0)
      .def_readonly("u0", &LinearModel::u0)
      .def_readonly("y0", &LinearModel::y0)
      .def_readonly("xdot0", &LinearModel::xdot0)
      .def_readonly("state_indices", &LinearModel::state_indices)
      .def_readonly("input_offsets", &LinearModel::input_offsets)
      .def_readonly("output_offsets", &LinearModel::output_offsets);
  m.def("Linearize", &Linearize, py::arg("system"), py::arg("context"),
        py::arg("options") = LinearizationOptions{},
        "Central-difference linearisation of `system` at `context` (x' = A x + B u, "
        "y = C x + D u); the context is not changed.");
  m.def("sweep", &Sweep, py::arg("path"), py::arg("jobs") = 0, py::arg("max_flights") = 0,
        "Flies a sweep file (docs/sweeps.md) on `jobs` threads (0: one per core), the first "
        "`max_flights` flights (0: all); returns flights.csv's columns: index, seed, status, "
        "reason, parameters {key: values}, metrics {name: values}. Raises ConfigError for a bad "
        "file.");
  m.def("StateIndicesExcept", &StateIndicesExcept, py::arg("size"), py::arg("held"));
}

}  // namespace slung::python
