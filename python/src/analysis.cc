// Analysis from Python: the linearised closed loop A2 (eq. 70), the stability certificate of
// `slung verify`, and numerical linearisation of any system at a context.
#include <string>
#include <vector>

#include "bindings.h"
#include "stability/closed_loop_matrix.h"
#include "stability/linearization.h"
#include "stability/stability_certificate.h"

namespace slung::python {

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
      .def_readwrite("quadrotor_mass", &CertificateOptions::quadrotor_mass);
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
  m.def("StateIndicesExcept", &StateIndicesExcept, py::arg("size"), py::arg("held"));
}

}  // namespace slung::python
