// The framework from Python: System, Context, ports, DiagramBuilder, Diagram, Simulator, and
// LeafSystem subclasses written in Python (PyLeafSystem, as pydrake's).
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "systems/framework/context.h"
#include "systems/framework/diagram.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/simulation/simulator.h"

namespace slung::python {
namespace {

// A LeafSystem whose ports, state and callbacks are declared from Python. Callbacks take the
// GIL (the simulator releases it) and receive the output or derivative vector as a writeable
// numpy view: no copy on the way back.
class PyLeafSystem : public LeafSystem {
 public:
  explicit PyLeafSystem(std::string name) : LeafSystem(std::move(name)) {}
  ~PyLeafSystem() override {
    py::gil_scoped_acquire gil;
    calls_.clear();
    self_ = py::object();
  }

  void DeclareState(const Eigen::VectorXd& x0) { DeclareContinuousState(x0); }
  void DeclareDiscrete(const Eigen::VectorXd& x0) { DeclareDiscreteState(x0); }
  void DeclareParameters(const Eigen::VectorXd& p0) { DeclareNumericParameters(p0); }
  const InputPort& DeclareInput(std::string name, int size) {
    return DeclareVectorInputPort(std::move(name), size);
  }
  const OutputPort& DeclareOutput(std::string name, int size, py::function calc,
                                  DirectFeedthrough feedthrough) {
    const size_t i = AddCall(std::move(calc));
    return DeclareVectorOutputPort(
        std::move(name), size,
        [this, i](const Context& c, Eigen::VectorXd* y) { Call(i, c, y->data(), y->size()); },
        feedthrough);
  }
  // The Python half lives as long as the C++ half once a builder owns it.
  void set_self(py::object self) { self_ = std::move(self); }

 private:
  size_t AddCall(py::function f) {
    calls_.push_back(std::move(f));
    return calls_.size() - 1;
  }
  // Python exceptions become C++ ones carrying their text (the simulator adds the time).
  void Invoke(const py::object& f, const Context& c, double* out, Eigen::Index n) const {
    try {
      f(py::cast(&c, py::return_value_policy::reference),
        DoubleView(out, n, 1, py::none(), /*writeable=*/true));
    } catch (py::error_already_set& e) {
      // "ZeroDivisionError: ..." without the traceback, which names only this module's frames.
      throw std::runtime_error(py::str(e.type().attr("__name__")).cast<std::string>() + ": " +
                               py::str(e.value()).cast<std::string>());
    }
  }
  void Call(size_t i, const Context& c, double* out, Eigen::Index n) const {
    py::gil_scoped_acquire gil;
    Invoke(calls_[i], c, out, n);
  }
  void DoCalcTimeDerivatives(const Context& c,
                             Eigen::Ref<Eigen::VectorXd> derivatives) const override {
    py::gil_scoped_acquire gil;
    py::function f =
        py::get_override(static_cast<const PyLeafSystem*>(this), "DoCalcTimeDerivatives");
    if (!f) throw std::logic_error(name() + ": has continuous state but no DoCalcTimeDerivatives");
    Invoke(f, c, derivatives.data(), derivatives.size());
  }

  std::vector<py::object> calls_;
  py::object self_;
};

// The Python-declared system behind `s`; C++ blocks declare everything in their constructors.
PyLeafSystem& AsPy(LeafSystem& s) {
  auto* py_leaf = dynamic_cast<PyLeafSystem*>(&s);
  if (py_leaf == nullptr) {
    throw std::logic_error("'" + s.name() + "' is a C++ block: its ports and state are fixed");
  }
  return *py_leaf;
}

// A builder that remembers whether it was built, so AddSystem never hands over a system it
// would then destroy.
struct Builder {
  DiagramBuilder builder;
  bool built = false;
};

// Moves the C++ system out of its Python object (which stays a non-owning handle and keeps
// the builder, hence the diagram, alive).
System* TakeOwnership(py::object system, py::object builder) {
  System* raw = system.cast<System*>();
  auto* inst = reinterpret_cast<py::detail::instance*>(system.ptr());
  py::detail::value_and_holder v_h = inst->get_value_and_holder();
  if (!v_h.holder_constructed()) {
    throw std::invalid_argument("AddSystem: system '" + raw->name() +
                                "' already belongs to a builder or diagram");
  }
  v_h.holder<std::unique_ptr<System>>().release();
  v_h.set_holder_constructed(false);
  inst->owned = false;
  py::detail::keep_alive_impl(system, builder);
  if (auto* leaf = dynamic_cast<PyLeafSystem*>(raw)) leaf->set_self(system);
  return raw;
}

Eigen::VectorXd Copy(const Eigen::VectorXd& v) { return v; }

void BindContextAndPorts(py::module_& m) {
  py::enum_<DirectFeedthrough>(m, "DirectFeedthrough")
      .value("kYes", DirectFeedthrough::kYes)
      .value("kNo", DirectFeedthrough::kNo);
  py::class_<Context>(m, "Context")
      .def("get_time", &Context::get_time)
      .def("SetTime", &Context::SetTime, py::arg("t"))
      .def("num_continuous_states", &Context::num_continuous_states)
      .def("get_continuous_state",
           [](const Context& c) { return Eigen::VectorXd(c.get_continuous_state()); })
      .def("SetContinuousState",
           [](Context& c, const Eigen::VectorXd& x) { c.SetContinuousState(x); })
      .def("get_discrete_state", [](const Context& c) { return Copy(c.get_discrete_state()); })
      .def("SetDiscreteState",
           [](Context& c, const Eigen::VectorXd& x) {
             if (x.size() != c.get_discrete_state().size()) {
               throw std::invalid_argument("SetDiscreteState: size mismatch");
             }
             c.get_mutable_discrete_state() = x;
           })
      .def("get_numeric_parameters",
           [](const Context& c) { return Copy(c.get_numeric_parameters()); })
      .def("SetNumericParameters",
           [](Context& c, const Eigen::VectorXd& p) {
             if (p.size() != c.get_numeric_parameters().size()) {
               throw std::invalid_argument("SetNumericParameters: size mismatch");
             }
             c.get_mutable_numeric_parameters() = p;
           })
      .def("system", &Context::system, py::return_value_policy::reference);
  py::class_<InputPort>(m, "InputPort")
      .def("name", &InputPort::name)
      .def("size", &InputPort::size)
      .def("get_index", &InputPort::index)
      .def("Eval", [](const InputPort& p, const Context& c) { return Copy(p.Eval(c)); })
      .def("FixValue",
           [](const InputPort& p, Context* c, const Eigen::VectorXd& v) { p.FixValue(c, v); })
      .def("__repr__", [](const InputPort& p) {
        return "<InputPort '" + p.name() + "' of '" + p.system().name() + "'>";
      });
  py::class_<OutputPort>(m, "OutputPort")
      .def("name", &OutputPort::name)
      .def("size", &OutputPort::size)
      .def("get_index", &OutputPort::index)
      .def("direct_feedthrough", &OutputPort::direct_feedthrough)
      .def("Eval", [](const OutputPort& p, const Context& c) { return Copy(p.Eval(c)); })
      .def("__repr__", [](const OutputPort& p) {
        return "<OutputPort '" + p.name() + "' of '" + p.system().name() + "'>";
      });
}

void BindSystems(py::module_& m) {
  const auto internal = py::return_value_policy::reference_internal;
  py::class_<System>(m, "System")
      .def("get_name", &System::name)
      .def("num_input_ports", &System::num_input_ports)
      .def("num_output_ports", &System::num_output_ports)
      .def("num_continuous_states", &System::num_continuous_states)
      .def("get_input_port", py::overload_cast<int>(&System::get_input_port, py::const_), internal)
      .def("get_output_port", py::overload_cast<int>(&System::get_output_port, py::const_),
           internal)
      .def("GetInputPort", &System::GetInputPort, internal, py::arg("name"))
      .def("GetOutputPort", &System::GetOutputPort, internal, py::arg("name"))
      .def("CreateDefaultContext", &System::CreateDefaultContext, py::keep_alive<0, 1>())
      .def("CalcTimeDerivatives",
           [](const System& s, const Context& c) {
             Eigen::VectorXd d(s.num_continuous_states());
             s.CalcTimeDerivatives(c, d);
             return d;
           })
      .def("CheckInvariants", &System::CheckInvariants)
      .def("__repr__", [](const System& s) { return "<System '" + s.name() + "'>"; });
  py::class_<LeafSystem, PyLeafSystem, System>(m, "LeafSystem")
      .def(py::init_alias<std::string>(), py::arg("name"))
      .def(
          "DeclareContinuousState",
          [](LeafSystem& s, const Eigen::VectorXd& x0) { AsPy(s).DeclareState(x0); },
          py::arg("initial_value"))
      .def(
          "DeclareDiscreteState",
          [](LeafSystem& s, const Eigen::VectorXd& x0) { AsPy(s).DeclareDiscrete(x0); },
          py::arg("initial_value"))
      .def(
          "DeclareNumericParameters",
          [](LeafSystem& s, const Eigen::VectorXd& p0) { AsPy(s).DeclareParameters(p0); },
          py::arg("default_value"))
      .def(
          "DeclareVectorInputPort",
          [](LeafSystem& s, std::string name, int size) -> const InputPort& {
            return AsPy(s).DeclareInput(std::move(name), size);
          },
          internal, py::arg("name"), py::arg("size"))
      .def(
          "DeclareVectorOutputPort",
          [](LeafSystem& s, std::string name, int size, py::function calc,
             DirectFeedthrough feedthrough) -> const OutputPort& {
            return AsPy(s).DeclareOutput(std::move(name), size, std::move(calc), feedthrough);
          },
          internal, py::arg("name"), py::arg("size"), py::arg("calc"),
          py::arg("direct_feedthrough") = DirectFeedthrough::kYes);
  py::class_<Diagram, System>(m, "Diagram")
      .def("num_subsystems", &Diagram::num_subsystems)
      .def("GetSubsystemByName", &Diagram::GetSubsystemByName, internal, py::arg("name"))
      .def("GetSubsystemContext", &Diagram::GetSubsystemContext, py::return_value_policy::reference,
           py::keep_alive<0, 3>(), py::arg("system"), py::arg("context"))
      .def("GetMutableSubsystemContext", &Diagram::GetMutableSubsystemContext,
           py::return_value_policy::reference, py::keep_alive<0, 3>(), py::arg("system"),
           py::arg("context"));
  py::class_<Builder>(m, "DiagramBuilder")
      .def(py::init<>())
      .def(
          "AddSystem",
          [](py::object self, py::object system) {
            Builder& b = self.cast<Builder&>();
            if (b.built) throw std::logic_error("AddSystem: the builder was already built");
            b.builder.AddSystem(std::unique_ptr<System>(TakeOwnership(system, self)));
            return system;
          },
          py::arg("system"))
      .def(
          "Connect",
          [](Builder& b, const OutputPort& out, const InputPort& in) {
            b.builder.Connect(out, in);
          },
          py::arg("source"), py::arg("destination"))
      .def(
          "ExportInput",
          [](Builder& b, const InputPort& in, std::string name) {
            return b.builder.ExportInput(in, std::move(name));
          },
          py::arg("input"), py::arg("name") = "")
      .def(
          "ExportOutput",
          [](Builder& b, const OutputPort& out, std::string name) {
            return b.builder.ExportOutput(out, std::move(name));
          },
          py::arg("output"), py::arg("name") = "")
      .def(
          "Build",
          [](Builder& b, std::string name) {
            b.built = true;  // single use, even when Build() throws
            return b.builder.Build(std::move(name));
          },
          py::keep_alive<1, 0>(), py::arg("name") = "diagram");
}

void BindSimulator(py::module_& m) {
  using Config = SimulatorConfig;
  py::class_<Config> config(m, "SimulatorConfig");
  py::enum_<Config::Integrator>(config, "Integrator")
      .value("kCvodeAdams", Config::Integrator::kCvodeAdams)
      .value("kCvodeBdf", Config::Integrator::kCvodeBdf)
      .value("kRungeKutta4", Config::Integrator::kRungeKutta4);
  config.def(py::init<>())
      .def_readwrite("integrator", &Config::integrator)
      .def_readwrite("relative_tolerance", &Config::relative_tolerance)
      .def_readwrite("absolute_tolerance", &Config::absolute_tolerance)
      .def_readwrite("max_steps", &Config::max_steps)
      .def_readwrite("max_step_size", &Config::max_step_size)
      .def_readwrite("rk4_step_size", &Config::rk4_step_size)
      .def_readwrite("min_event_interval", &Config::min_event_interval);
  py::class_<IntegratorStatistics>(m, "IntegratorStatistics")
      .def_readonly("steps", &IntegratorStatistics::steps)
      .def_readonly("rhs_evaluations", &IntegratorStatistics::rhs_evaluations)
      .def_readonly("error_test_failures", &IntegratorStatistics::error_test_failures)
      .def_readonly("reinitializations", &IntegratorStatistics::reinitializations);
  py::class_<Simulator>(m, "Simulator")
      .def(py::init([](const System& system, const Config& config) {
             return std::make_unique<Simulator>(system, nullptr, config);
           }),
           py::keep_alive<1, 2>(), py::arg("system"), py::arg("config") = Config{})
      .def("get_context", &Simulator::get_context, py::return_value_policy::reference_internal)
      .def("get_mutable_context", &Simulator::get_mutable_context,
           py::return_value_policy::reference_internal)
      .def("Initialize", &Simulator::Initialize, py::call_guard<py::gil_scoped_release>())
      .def("AdvanceTo", &Simulator::AdvanceTo, py::call_guard<py::gil_scoped_release>(),
           py::arg("t_final"))
      .def("statistics", &Simulator::statistics)
      .def("integrator_description",
           [](const Simulator& s) { return s.integrator().description(); })
      .def("witness_events", [](const Simulator& s) {
        py::list events;
        for (const WitnessEventRecord& r : s.witness_events()) {
          events.append(py::make_tuple(r.time, r.description));
        }
        return events;
      });
}

}  // namespace

void BindFramework(py::module_& m) {
  BindContextAndPorts(m);
  BindSystems(m);
  BindSimulator(m);
}

}  // namespace slung::python
