// The framework from Python: System, Context, ports, DiagramBuilder, Diagram, Simulator, and
// LeafSystem subclasses written in Python (PyLeafSystem, as pydrake's).
#include <array>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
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

// A LeafSystem whose ports, state, events and callbacks are declared from Python. The
// callables live in the Python object's __dict__ ("_slung_callbacks"), where the garbage
// collector sees them (a bound method refers back to its object), and the C++ half keeps
// only a borrowed pointer to that object: the objects that own the C++ half (the Python
// object itself, or a builder or diagram that refers to it, see AddSystem) keep it alive.
// Callbacks take the GIL (the simulator releases it) and receive the output, derivative or
// next-state vector as a writeable numpy view: no copy on the way back.
class PyLeafSystem : public LeafSystem {
 public:
  /// Periodic discrete updates and witness functions a Python leaf may declare (each).
  static constexpr int kMaxEvents = 8;

  explicit PyLeafSystem(std::string name) : LeafSystem(std::move(name)) {
    std::lock_guard<std::mutex> lock(live_mutex());
    live().insert(this->name());
  }
  ~PyLeafSystem() override {
    std::lock_guard<std::mutex> lock(live_mutex());
    live().erase(live().find(name()));
  }
  /// Names of the C++ halves of Python leaves alive: lets a test check that a diagram was freed.
  static std::vector<std::string> LiveNames() {
    std::lock_guard<std::mutex> lock(live_mutex());
    return {live().begin(), live().end()};
  }

  void DeclareState(const Eigen::VectorXd& x0) { DeclareContinuousState(x0); }
  void DeclareDiscrete(const Eigen::VectorXd& x0) { DeclareDiscreteState(x0); }
  void DeclareParameters(const Eigen::VectorXd& p0) { DeclareNumericParameters(p0); }
  const InputPort& DeclareInput(std::string name, int size) {
    return DeclareVectorInputPort(std::move(name), size);
  }
  const OutputPort& DeclareOutput(py::handle self, std::string name, int size, py::function calc,
                                  DirectFeedthrough feedthrough) {
    const int i = AddCallback(self, std::move(calc));
    return DeclareVectorOutputPort(
        std::move(name), size,
        [this, i](const Context& c, Eigen::VectorXd* y) { CallVector(i, c, y->data(), y->size()); },
        feedthrough);
  }
  void DeclareUpdate(py::handle self, double period, double offset, py::function update) {
    if (num_updates_ == kMaxEvents) throw std::length_error(TooMany("periodic discrete updates"));
    if (num_discrete_states() == 0) {
      throw std::logic_error(name() + ": DeclareDiscreteState before a discrete update");
    }
    updates_[num_updates_] = AddCallback(self, std::move(update));
    DeclarePeriodicDiscreteUpdateEvent(period, offset, UpdateSlot(num_updates_));
    ++num_updates_;
  }
  void DeclareWitness(py::handle self, std::string description, WitnessDirection direction,
                      py::function guard, py::function handler) {
    if (num_witnesses_ == kMaxEvents) throw std::length_error(TooMany("witness functions"));
    guards_[num_witnesses_] = AddCallback(self, std::move(guard));
    handlers_[num_witnesses_] = AddCallback(self, std::move(handler));
    DeclareWitnessFunction(std::move(description), direction, GuardSlot(num_witnesses_),
                           HandlerSlot(num_witnesses_));
    ++num_witnesses_;
  }

 private:
  using UpdateFn = void (PyLeafSystem::*)(const Context&, Eigen::VectorXd*) const;
  using GuardFn = double (PyLeafSystem::*)(const Context&) const;
  using HandlerFn = void (PyLeafSystem::*)(Context*) const;
  // LeafSystem takes member functions for events; one instantiation per event slot.
  template <int N>
  void Update(const Context& c, Eigen::VectorXd* next) const {
    CallVector(updates_[N], c, next->data(), next->size());
  }
  template <int N>
  double Guard(const Context& c) const {
    return CallGuard(guards_[N], c);
  }
  template <int N>
  void Handle(Context* c) const {
    CallHandler(handlers_[N], c);
  }
  template <size_t... N>
  static constexpr std::array<UpdateFn, sizeof...(N)> Updates(std::index_sequence<N...>) {
    return {&PyLeafSystem::Update<N>...};
  }
  template <size_t... N>
  static constexpr std::array<GuardFn, sizeof...(N)> Guards(std::index_sequence<N...>) {
    return {&PyLeafSystem::Guard<N>...};
  }
  template <size_t... N>
  static constexpr std::array<HandlerFn, sizeof...(N)> Handlers(std::index_sequence<N...>) {
    return {&PyLeafSystem::Handle<N>...};
  }
  static UpdateFn UpdateSlot(int n) {
    static constexpr auto table = Updates(std::make_index_sequence<kMaxEvents>());
    return table[n];
  }
  static GuardFn GuardSlot(int n) {
    static constexpr auto table = Guards(std::make_index_sequence<kMaxEvents>());
    return table[n];
  }
  static HandlerFn HandlerSlot(int n) {
    static constexpr auto table = Handlers(std::make_index_sequence<kMaxEvents>());
    return table[n];
  }

  std::string TooMany(const char* what) const {
    return name() + ": a Python LeafSystem declares at most " + std::to_string(kMaxEvents) + " " +
           what;
  }
  int AddCallback(py::handle self, py::function f) {
    if (self_ != nullptr && self_ != self.ptr()) {
      throw std::logic_error(name() + ": declarations must be made on the system itself");
    }
    self_ = self.ptr();
    if (!py::hasattr(self, "_slung_callbacks")) self.attr("_slung_callbacks") = py::list();
    py::list callbacks = self.attr("_slung_callbacks");
    callbacks.append(std::move(f));
    return static_cast<int>(callbacks.size()) - 1;
  }
  py::object Callback(int i) const {
    return py::handle(self_).attr("_slung_callbacks")[py::int_(i)];
  }
  // Python exceptions become C++ ones carrying their text (the simulator adds the time).
  [[noreturn]] static void Rethrow(py::error_already_set& e) {
    // "ZeroDivisionError: ..." without the traceback, which names only this module's frames.
    throw std::runtime_error(py::str(e.type().attr("__name__")).cast<std::string>() + ": " +
                             py::str(e.value()).cast<std::string>());
  }
  static py::object ContextRef(const Context& c) {
    return py::cast(&c, py::return_value_policy::reference);
  }
  void CallVector(int i, const Context& c, double* out, Eigen::Index n) const {
    py::gil_scoped_acquire gil;
    try {
      Callback(i)(ContextRef(c), DoubleView(out, n, 1, py::none(), /*writeable=*/true));
    } catch (py::error_already_set& e) {
      Rethrow(e);
    }
  }
  // On CVODE's root-function path: the GIL and a Python call, as every Python callback.
  double CallGuard(int i, const Context& c) const {
    py::gil_scoped_acquire gil;
    try {
      return Callback(i)(ContextRef(c)).cast<double>();
    } catch (py::error_already_set& e) {
      Rethrow(e);
    }
  }
  void CallHandler(int i, Context* c) const {
    py::gil_scoped_acquire gil;
    try {
      Callback(i)(py::cast(c, py::return_value_policy::reference));
    } catch (py::error_already_set& e) {
      Rethrow(e);
    }
  }
  void DoCalcTimeDerivatives(const Context& c,
                             Eigen::Ref<Eigen::VectorXd> derivatives) const override {
    py::gil_scoped_acquire gil;
    py::function f =
        py::get_override(static_cast<const PyLeafSystem*>(this), "DoCalcTimeDerivatives");
    if (!f) throw std::logic_error(name() + ": has continuous state but no DoCalcTimeDerivatives");
    try {
      f(ContextRef(c), DoubleView(derivatives.data(), derivatives.size(), 1, py::none(), true));
    } catch (py::error_already_set& e) {
      Rethrow(e);
    }
  }

  static std::multiset<std::string>& live() {
    static std::multiset<std::string> names;
    return names;
  }
  static std::mutex& live_mutex() {
    static std::mutex mutex;
    return mutex;
  }

  PyObject* self_ = nullptr;  // borrowed: see the class comment
  std::array<int, kMaxEvents> updates_{}, guards_{}, handlers_{};
  int num_updates_ = 0;
  int num_witnesses_ = 0;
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

/// A wiring mistake found by the builder (slung.BuilderError, a RuntimeError), with the
/// builder's text naming the systems and ports.
class BuilderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Runs a builder call, its errors as BuilderError with the same text.
template <class F>
auto AsBuilderError(F&& f) {
  try {
    return f();
  } catch (const std::logic_error& e) {
    throw BuilderError(e.what());
  }
}

// `owner` (a builder) keeps `child` (a system it now owns) alive and the other way round, as
// attributes the garbage collector sees: a system's handle refers to its builder while the
// builder (through the Python leaves it owns) refers back, a cycle that pybind11's keep_alive
// (invisible to the collector) would free only at exit. Python leaves have a __dict__, and
// so do the C++ blocks (py::dynamic_attr, given to each concrete class: on Python 3.11 a
// Python subclass of a pybind11 class with a managed __dict__ hides its attributes from the
// collector, so LeafSystem itself has none); keep_alive is the fallback for a class without.
void Link(py::handle owner, py::handle child) {
  if (!py::hasattr(child, "__dict__")) {
    py::detail::keep_alive_impl(child, owner);
    return;
  }
  if (!py::hasattr(owner, "_slung_children")) owner.attr("_slung_children") = py::list();
  py::list(owner.attr("_slung_children")).append(child);
  child.attr("_slung_owner") = owner;
}

// A port of `system` as a handle that keeps the system alive through an attribute the garbage
// collector sees (reference_internal's keep_alive would hide the edge, so that a Python leaf
// storing its own ports, as `self.u = self.DeclareVectorInputPort(...)`, were never freed).
template <class Port>
py::object PortOf(const Port& port, py::handle system) {
  py::object handle = py::cast(&port, py::return_value_policy::reference);
  handle.attr("_slung_system") = system;
  return handle;
}

// Moves the C++ system out of its Python object, which stays a non-owning handle that keeps
// the builder, hence the diagram, alive (Link).
System* TakeOwnership(py::object system, py::object builder) {
  System* raw = system.cast<System*>();
  auto* inst = reinterpret_cast<py::detail::instance*>(system.ptr());
  py::detail::value_and_holder v_h = inst->get_value_and_holder();
  if (!v_h.holder_constructed()) {
    throw BuilderError("AddSystem: system '" + raw->name() +
                       "' already belongs to a builder or diagram");
  }
  v_h.holder<std::unique_ptr<System>>().release();
  v_h.set_holder_constructed(false);
  inst->owned = false;
  Link(builder, system);
  return raw;
}

Eigen::VectorXd Copy(const Eigen::VectorXd& v) { return v; }

void BindContextAndPorts(py::module_& m) {
  py::enum_<DirectFeedthrough>(m, "DirectFeedthrough")
      .value("kYes", DirectFeedthrough::kYes)
      .value("kNo", DirectFeedthrough::kNo);
  py::enum_<WitnessDirection>(m, "WitnessDirection")
      .value("kPositiveThenNonPositive", WitnessDirection::kPositiveThenNonPositive)
      .value("kNegativeThenNonNegative", WitnessDirection::kNegativeThenNonNegative)
      .value("kCrossesZero", WitnessDirection::kCrossesZero);
  py::class_<Context>(m, "Context", py::dynamic_attr())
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
  py::class_<InputPort>(m, "InputPort", py::dynamic_attr())
      .def("name", &InputPort::name)
      .def("size", &InputPort::size)
      .def("get_index", &InputPort::index)
      .def("Eval", [](const InputPort& p, const Context& c) { return Copy(p.Eval(c)); })
      .def("FixValue",
           [](const InputPort& p, Context* c, const Eigen::VectorXd& v) { p.FixValue(c, v); })
      .def("__repr__", [](const InputPort& p) {
        return "<InputPort '" + p.name() + "' of '" + p.system().name() + "'>";
      });
  py::class_<OutputPort>(m, "OutputPort", py::dynamic_attr())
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
  py::class_<System>(m, "System")
      .def("get_name", &System::name)
      .def("num_input_ports", &System::num_input_ports)
      .def("num_output_ports", &System::num_output_ports)
      .def("num_continuous_states", &System::num_continuous_states)
      .def("get_input_port",
           [](py::object self, int i) {
             return PortOf(self.cast<const System&>().get_input_port(i), self);
           })
      .def("get_output_port",
           [](py::object self, int i) {
             return PortOf(self.cast<const System&>().get_output_port(i), self);
           })
      .def(
          "GetInputPort",
          [](py::object self, const std::string& name) {
            return PortOf(self.cast<const System&>().GetInputPort(name), self);
          },
          py::arg("name"))
      .def(
          "GetOutputPort",
          [](py::object self, const std::string& name) {
            return PortOf(self.cast<const System&>().GetOutputPort(name), self);
          },
          py::arg("name"))
      .def("CreateDefaultContext",
           [](py::object self) {
             py::object context = py::cast(self.cast<const System&>().CreateDefaultContext());
             context.attr("_slung_system") = self;  // seen by the collector, unlike keep_alive
             return context;
           })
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
          [](py::object self, std::string name, int size) {
            return PortOf(AsPy(self.cast<LeafSystem&>()).DeclareInput(std::move(name), size), self);
          },
          py::arg("name"), py::arg("size"))
      .def(
          "DeclareVectorOutputPort",
          [](py::object self, std::string name, int size, py::function calc,
             DirectFeedthrough feedthrough) {
            return PortOf(
                AsPy(self.cast<LeafSystem&>())
                    .DeclareOutput(self, std::move(name), size, std::move(calc), feedthrough),
                self);
          },
          py::arg("name"), py::arg("size"), py::arg("calc"),
          py::arg("direct_feedthrough") = DirectFeedthrough::kYes)
      .def(
          "DeclarePeriodicDiscreteUpdateEvent",
          [](py::object self, double period, double offset, py::function update) {
            AsPy(self.cast<LeafSystem&>()).DeclareUpdate(self, period, offset, std::move(update));
          },
          py::arg("period_sec"), py::arg("offset_sec"), py::arg("update"),
          "update(context, next): `next` (writeable) arrives holding the current discrete state; "
          "at t = offset + k period.")
      .def(
          "DeclareWitnessFunction",
          [](py::object self, std::string description, WitnessDirection direction,
             py::function guard, py::function handler) {
            AsPy(self.cast<LeafSystem&>())
                .DeclareWitness(self, std::move(description), direction, std::move(guard),
                                std::move(handler));
          },
          py::arg("description"), py::arg("direction"), py::arg("guard"), py::arg("handler"),
          "An event when guard(context) crosses zero in `direction`; the simulator localises it "
          "and calls handler(context), which may change the state (Drake's unrestricted "
          "update).")
      .def("num_discrete_states", &LeafSystem::num_discrete_states)
      .def("num_witness_functions", &LeafSystem::num_witness_functions)
      .def("CalcWitnessValue", &LeafSystem::CalcWitnessValue, py::arg("context"), py::arg("index"))
      .def(
          "CalcDiscreteUpdate",
          [](const LeafSystem& s, const Context& c, int index) {
            Eigen::VectorXd next;
            s.CalcDiscreteUpdate(c, index, &next);
            return next;
          },
          py::arg("context"), py::arg("index"));
  py::class_<Diagram, System>(m, "Diagram", py::dynamic_attr())
      .def("num_subsystems", &Diagram::num_subsystems)
      .def(
          "GetSubsystemByName",
          [](py::object self, const std::string& name) {
            py::object system = py::cast(&self.cast<const Diagram&>().GetSubsystemByName(name),
                                         py::return_value_policy::reference);
            // A handle made by AddSystem is linked to its builder already (Link); a new one
            // keeps the diagram alive, as reference_internal would but seen by the collector.
            if (!py::hasattr(system, "__dict__")) {
              py::detail::keep_alive_impl(system, self);
            } else if (!py::hasattr(system, "_slung_owner")) {
              system.attr("_slung_owner") = self;
            }
            return system;
          },
          py::arg("name"))
      .def("GetSubsystemContext", &Diagram::GetSubsystemContext, py::return_value_policy::reference,
           py::keep_alive<0, 3>(), py::arg("system"), py::arg("context"))
      .def("GetMutableSubsystemContext", &Diagram::GetMutableSubsystemContext,
           py::return_value_policy::reference, py::keep_alive<0, 3>(), py::arg("system"),
           py::arg("context"));
  py::class_<Builder>(m, "DiagramBuilder", py::dynamic_attr())
      .def(py::init<>())
      .def(
          "AddSystem",
          [](py::object self, py::object system) {
            Builder& b = self.cast<Builder&>();
            if (b.built) throw BuilderError("AddSystem: the DiagramBuilder was already built");
            b.builder.AddSystem(std::unique_ptr<System>(TakeOwnership(system, self)));
            return system;
          },
          py::arg("system"))
      .def(
          "Connect",
          [](Builder& b, const OutputPort& out, const InputPort& in) {
            AsBuilderError([&] { b.builder.Connect(out, in); });
          },
          py::arg("source"), py::arg("destination"))
      .def(
          "ExportInput",
          [](Builder& b, const InputPort& in, std::string name) {
            return AsBuilderError([&] { return b.builder.ExportInput(in, std::move(name)); });
          },
          py::arg("input"), py::arg("name") = "")
      .def(
          "ExportOutput",
          [](Builder& b, const OutputPort& out, std::string name) {
            return AsBuilderError([&] { return b.builder.ExportOutput(out, std::move(name)); });
          },
          py::arg("output"), py::arg("name") = "")
      .def(
          "Build",
          [](py::object self, std::string name) {
            Builder& b = self.cast<Builder&>();
            if (b.built) throw BuilderError("Build: the DiagramBuilder was already built");
            b.built = true;  // single use, even when Build() throws
            py::object diagram =
                py::cast(AsBuilderError([&] { return b.builder.Build(std::move(name)); }));
            // The diagram owns the builder's systems; the builder keeps their Python halves.
            self.attr("_slung_diagram") = diagram;
            diagram.attr("_slung_builder") = self;
            return diagram;
          },
          py::arg("name") = "diagram",
          "The diagram; raises BuilderError listing every wiring mistake (systems and ports by "
          "name).");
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
  // The simulator keeps its system alive, and its context handle the simulator, through
  // attributes the garbage collector sees (as Link): with keep_alive, a simulator stored on a
  // Python leaf of its own diagram (self.sim = Simulator(diagram)) were freed only at exit.
  const auto context_of = [](py::object self, bool mutable_context) {
    Simulator& sim = self.cast<Simulator&>();
    py::object context = py::cast(mutable_context ? &sim.get_mutable_context() : &sim.get_context(),
                                  py::return_value_policy::reference);
    context.attr("_slung_simulator") = self;
    return context;
  };
  py::class_<Simulator> simulator(m, "Simulator", py::dynamic_attr());
  simulator
      .def(py::init([](const System& system, const Config& config) {
             return std::make_unique<Simulator>(system, nullptr, config);
           }),
           py::arg("system"), py::arg("config") = Config{})
      .def("get_context", [context_of](py::object self) { return context_of(self, false); })
      .def("get_mutable_context", [context_of](py::object self) { return context_of(self, true); })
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
  py::object construct = simulator.attr("__init__");
  simulator.attr("__init__") = py::cpp_function(
      [construct](py::object self, py::object system, py::object config) {
        construct(self, system, config);
        self.attr("_slung_system") = system;
      },
      py::is_method(simulator), py::arg("system"), py::arg("config") = Config{},
      "A simulator of `system` (kept alive by it) with the integrator options `config`.");
}

}  // namespace

void BindFramework(py::module_& m) {
  py::register_exception<BuilderError>(m, "BuilderError", PyExc_RuntimeError).doc() =
      "A wiring mistake (a size mismatch, an unconnected input, an algebraic loop, a system "
      "added twice); the message names the systems and ports.";
  m.def("_live_python_leaves", &PyLeafSystem::LiveNames,
        "C++ halves of Python LeafSystems alive (for tests of the ownership)");
  BindContextAndPorts(m);
  BindSystems(m);
  BindSimulator(m);
}

}  // namespace slung::python
