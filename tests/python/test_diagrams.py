"""Diagrams from Python: the closed loop by hand, builder errors, LeafSystem subclasses."""
import gc
import math
import weakref

import numpy as np
import pytest

import slung


class PyDrag(slung.LeafSystem):
    """The drag law of DragDisturbance (eq. 94 as read in docs/paper-errata.md), in Python."""

    def __init__(self, mu1=0.172, mu2=0.0025):
        super().__init__("drag")
        self.mu1, self.mu2 = mu1, mu2
        self.state = self.DeclareVectorInputPort("state", 19)
        self.DeclareVectorOutputPort("force", 3, self.calc_force, slung.DirectFeedthrough.kYes)

    def calc_force(self, context, force):
        v = self.state.Eval(context)[3:6]
        force[:] = -(self.mu1 + self.mu2 * math.sqrt(v @ v)) * v


class Integrator(slung.LeafSystem):
    """dx/dt = u with continuous state: checks state, derivatives and outputs."""

    def __init__(self, x0, name="integrator"):
        super().__init__(name)
        self.u = self.DeclareVectorInputPort("u", len(x0))
        self.DeclareContinuousState(np.asarray(x0, float))
        self.DeclareVectorOutputPort("y", len(x0), self.calc_y, slung.DirectFeedthrough.kNo)

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives[:] = self.u.Eval(context)

    def calc_y(self, context, y):
        y[:] = context.get_continuous_state()


def closed_loop(drag, payload_mass=1.0, duration=4.0):
    """The paper's point-to-point loop (examples/cpp/first_closed_loop.cc) with `drag`."""
    vehicle = slung.SlungLoadParameters(payload_mass=payload_mass)
    table2 = slung.PaperGainSchedule()
    b = slung.DiagramBuilder()
    plant = b.AddSystem(slung.QuadrotorSlungLoadPlant(
        vehicle, slung.QuadrotorSlungLoadPlant.MakeState([0, 0, 0])))
    ref = b.AddSystem(slung.SetPointTrajectory([1, 1, 1]))
    pos = b.AddSystem(slung.ParameterAdaptivePositionController(slung.ControllerModel(), table2))
    est = b.AddSystem(slung.MassEstimator(table2))
    att = b.AddSystem(slung.GeometricAttitudeController())
    b.AddSystem(drag)
    zero = b.AddSystem(slung.ConstantVectorSource(np.zeros(3), "payload_force"))
    log = b.AddSystem(slung.VectorLogSink(19, 0.01, [], "logger"))
    b.Connect(plant.GetOutputPort("state"), pos.GetInputPort("state"))
    b.Connect(ref.GetOutputPort("reference"), pos.GetInputPort("reference"))
    b.Connect(est.GetOutputPort("mass_estimate"), pos.GetInputPort("mass_estimate"))
    b.Connect(pos.GetOutputPort("u_q"), est.GetInputPort("u_q"))
    b.Connect(plant.GetOutputPort("state"), att.GetInputPort("state"))
    b.Connect(pos.GetOutputPort("desired_attitude"), att.GetInputPort("desired_attitude"))
    b.Connect(pos.GetOutputPort("thrust"), plant.GetInputPort("thrust"))
    b.Connect(att.GetOutputPort("torque"), plant.GetInputPort("torque"))
    b.Connect(plant.GetOutputPort("state"), drag.GetInputPort("state"))
    b.Connect(drag.GetOutputPort("force"), plant.GetInputPort("force_quadrotor"))
    b.Connect(zero.get_output_port(0), plant.GetInputPort("force_payload"))
    b.Connect(plant.GetOutputPort("state"), log.get_input_port(0))
    diagram = b.Build("loop")
    sim = slung.Simulator(diagram)
    sim.AdvanceTo(duration)
    return log.FindLog(sim.get_context()), sim


def test_python_leaf_evaluates_the_cpp_law_to_1e12():
    cpp, py = slung.DragDisturbance(), PyDrag()
    cc, pc = cpp.CreateDefaultContext(), py.CreateDefaultContext()
    rng = np.random.default_rng(1)
    for _ in range(200):
        x = rng.normal(scale=5.0, size=19)
        cpp.GetInputPort("state").FixValue(cc, x)
        py.GetInputPort("state").FixValue(pc, x)
        f_cpp = cpp.GetOutputPort("force").Eval(cc)
        f_py = py.GetOutputPort("force").Eval(pc)
        assert np.max(np.abs(f_cpp - f_py)) <= 1e-12 * max(1.0, np.max(np.abs(f_cpp)))


def test_python_leaf_inside_a_cpp_diagram_flies_like_the_cpp_block():
    log_cpp, _ = closed_loop(slung.DragDisturbance())
    log_py, sim = closed_loop(PyDrag())
    np.testing.assert_array_equal(log_cpp["t"], log_py["t"])
    for c in log_cpp:
        np.testing.assert_allclose(log_py[c], log_cpp[c], rtol=0, atol=1e-12)
    assert sim.statistics().steps > 0
    # The flight is a real one: it closes in on the set point.
    end = np.array([log_py[f"c{i}"][-1] for i in range(3)])
    assert np.linalg.norm(end - 1.0) < 0.5


def test_python_continuous_state_against_the_closed_form():
    b = slung.DiagramBuilder()
    src = b.AddSystem(slung.ConstantVectorSource(np.array([2.0, -1.0]), "rate"))
    integ = b.AddSystem(Integrator([1.0, 0.5]))
    b.Connect(src.get_output_port(0), integ.GetInputPort("u"))
    b.ExportOutput(integ.GetOutputPort("y"), "y")
    diagram = b.Build()
    for config in (slung.SimulatorConfig(),
                   slung.SimulatorConfig(integrator=slung.SimulatorConfig.Integrator.kRungeKutta4,
                                         rk4_step_size=0.01)):
        sim = slung.Simulator(diagram, config)
        sim.AdvanceTo(3.0)
        y = diagram.GetOutputPort("y").Eval(sim.get_context())
        np.testing.assert_allclose(y, [1.0 + 2.0 * 3.0, 0.5 - 3.0], rtol=1e-9)


def test_builder_errors_are_python_exceptions_with_the_builders_text():
    b = slung.DiagramBuilder()
    plant = b.AddSystem(slung.QuadrotorSlungLoadPlant())
    gain = b.AddSystem(slung.Gain(2.0, 4, "g"))
    b.Connect(plant.GetOutputPort("state"), gain.get_input_port(0))  # 19 -> 4
    with pytest.raises(slung.BuilderError) as error:
        b.Build()
    assert isinstance(error.value, RuntimeError)
    text = str(error.value)
    assert "Connect: size mismatch: output 'state' of 'plant' (19) -> input 'u' of 'g' (4)" in text
    assert "not connected" in text or "neither connected nor exported" in text
    for late in (lambda: b.AddSystem(slung.Gain(1.0, 1)),
                 lambda: b.Connect(plant.GetOutputPort("state"), gain.get_input_port(0)),
                 lambda: b.ExportOutput(gain.get_output_port(0), "y"), b.Build):
        with pytest.raises(slung.BuilderError, match="already built"):
            late()


def test_ports_by_name_and_a_system_added_twice():
    g = slung.Gain(1.0, 3, "g")
    with pytest.raises(IndexError, match="nope"):
        g.GetInputPort("nope")
    b = slung.DiagramBuilder()
    b.AddSystem(g)
    with pytest.raises(slung.BuilderError, match="system 'g' already belongs"):
        slung.DiagramBuilder().AddSystem(g)


def test_python_exception_in_a_callback_becomes_a_simulation_error():
    class Broken(Integrator):
        def DoCalcTimeDerivatives(self, context, derivatives):
            if context.get_time() > 0.5:
                raise ZeroDivisionError("the prototype divided by zero")
            derivatives[:] = 0.0

    b = slung.DiagramBuilder()
    src = b.AddSystem(slung.ConstantVectorSource(np.zeros(1), "rate"))
    leaf = b.AddSystem(Broken([0.0]))
    b.Connect(src.get_output_port(0), leaf.GetInputPort("u"))
    sim = slung.Simulator(b.Build())
    with pytest.raises(slung.SimulationError) as error:
        sim.AdvanceTo(1.0)
    assert "ZeroDivisionError: the prototype divided by zero" in str(error.value)
    # The time the integration had reached: the step that tried t > 0.5 started before it.
    assert 0.0 < error.value.time < 1.0
    assert f"t = {error.value.time:g} s" in str(error.value)


class Falling(slung.LeafSystem):
    """x' = -1 from x = 1; a witness at x = 0 puts it back at 1 and counts the bounces."""

    def __init__(self):
        super().__init__("falling")
        self.DeclareContinuousState(np.array([1.0]))
        self.DeclareDiscreteState(np.array([0.0]))
        self.DeclareWitnessFunction("reached the ground",
                                    slung.WitnessDirection.kPositiveThenNonPositive,
                                    self.height, self.reset)

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives[0] = -1.0

    def height(self, context):
        return context.get_continuous_state()[0]

    def reset(self, context):
        context.SetContinuousState(np.array([1.0]))
        context.SetDiscreteState(context.get_discrete_state() + 1.0)


def test_python_witness_function_fires_at_the_crossings():
    diagram_builder = slung.DiagramBuilder()
    diagram_builder.AddSystem(Falling())
    sim = slung.Simulator(diagram_builder.Build())
    sim.AdvanceTo(3.5)
    events = sim.witness_events()
    # Crossings at t = 1, 2, 3 (closed form); localised to the event tolerance.
    assert [d for _, d in events] == ["falling: reached the ground"] * 3
    np.testing.assert_allclose([t for t, _ in events], [1.0, 2.0, 3.0], atol=1e-6)
    context = sim.get_context()
    leaf = context.system().GetSubsystemByName("falling")
    sub = context.system().GetSubsystemContext(leaf, context)
    assert sub.get_discrete_state()[0] == 3.0
    assert sub.get_continuous_state()[0] == pytest.approx(0.5, abs=1e-6)
    assert leaf.num_witness_functions() == 1
    assert leaf.CalcWitnessValue(sub, 0) == sub.get_continuous_state()[0]


class PyZeroOrderHold(slung.LeafSystem):
    """ZeroOrderHold's law in Python: a periodic discrete update samples the input."""

    def __init__(self, period, size):
        super().__init__("py_zoh")
        self.u = self.DeclareVectorInputPort("u", size)
        self.DeclareDiscreteState(np.zeros(size))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self.sample)
        self.DeclareVectorOutputPort("y", size, self.output, slung.DirectFeedthrough.kNo)

    def sample(self, context, next_state):
        next_state[:] = self.u.Eval(context)

    def output(self, context, y):
        y[:] = context.get_discrete_state()


def test_python_discrete_update_samples_as_the_cpp_zero_order_hold():
    b = slung.DiagramBuilder()
    helix = b.AddSystem(slung.HelixTrajectory())
    cpp = b.AddSystem(slung.ZeroOrderHold(0.1, 9, "zoh"))
    py = b.AddSystem(PyZeroOrderHold(0.1, 9))
    b.Connect(helix.get_output_port(0), cpp.get_input_port(0))
    b.Connect(helix.get_output_port(0), py.GetInputPort("u"))
    b.ExportOutput(cpp.get_output_port(0), "cpp")
    b.ExportOutput(py.GetOutputPort("y"), "py")
    diagram = b.Build()
    sim = slung.Simulator(diagram)
    for t in (0.05, 0.1, 0.37, 1.0, 2.45):
        sim.AdvanceTo(t)
        c = sim.get_context()
        np.testing.assert_array_equal(diagram.GetOutputPort("py").Eval(c),
                                      diagram.GetOutputPort("cpp").Eval(c))
    assert np.any(diagram.GetOutputPort("py").Eval(sim.get_context()) != 0.0)
    # Called directly, the update is the sampled input.
    context = py.CreateDefaultContext()
    py.GetInputPort("u").FixValue(context, np.arange(9.0))
    np.testing.assert_array_equal(py.CalcDiscreteUpdate(context, 0), np.arange(9.0))


def test_discrete_update_needs_discrete_state():
    class NoState(slung.LeafSystem):
        def __init__(self):
            super().__init__("no_state")
            self.DeclarePeriodicDiscreteUpdateEvent(0.1, 0.0, lambda c, x: None)

    with pytest.raises(Exception, match="DeclareDiscreteState"):
        NoState()


def _integrator_diagram(name="integrator"):
    b = slung.DiagramBuilder()
    src = b.AddSystem(slung.ConstantVectorSource(np.array([2.0]), "rate"))
    leaf = b.AddSystem(Integrator([1.0], name))
    b.Connect(src.get_output_port(0), leaf.GetInputPort("u"))
    b.ExportOutput(leaf.GetOutputPort("y"), "y")
    return b, leaf, b.Build()


def test_a_diagram_holding_a_python_leaf_is_freed_when_dropped():
    b, leaf, diagram = _integrator_diagram("to_be_freed")
    sim = slung.Simulator(diagram)
    sim.AdvanceTo(0.5)
    # References back from the leaf, as a prototype keeps them: a C++ block, a context.
    leaf.source = diagram.GetSubsystemByName("rate")
    leaf.scratch = leaf.CreateDefaultContext()
    assert "to_be_freed" in slung._slung._live_python_leaves()
    refs = [weakref.ref(o) for o in (b, leaf, diagram, sim)]
    del b, leaf, diagram, sim
    gc.collect()
    assert [r() for r in refs] == [None] * 4
    # The C++ half went with the diagram.
    assert "to_be_freed" not in slung._slung._live_python_leaves()


def test_a_simulator_stored_on_a_python_leaf_of_its_diagram_is_freed_with_it():
    b, leaf, diagram = _integrator_diagram("holds_its_simulator")
    leaf.sim = slung.Simulator(diagram)
    leaf.sim.AdvanceTo(0.5)
    leaf.context = leaf.sim.get_mutable_context()
    assert leaf.context.get_time() == 0.5
    refs = [weakref.ref(o) for o in (b, leaf, diagram, leaf.sim, leaf.context)]
    del b, leaf, diagram
    gc.collect()
    assert [r() for r in refs] == [None] * 5
    assert "holds_its_simulator" not in slung._slung._live_python_leaves()


def test_a_simulator_keeps_its_diagram_and_its_context_keeps_the_simulator():
    b, leaf, diagram = _integrator_diagram("kept_by_its_simulator")
    del b, leaf
    sim = slung.Simulator(diagram, slung.SimulatorConfig())
    context = sim.get_context()
    diagram_ref, sim_ref = weakref.ref(diagram), weakref.ref(sim)
    del diagram, sim
    gc.collect()
    assert diagram_ref() is not None and sim_ref() is not None
    sim = sim_ref()
    sim.AdvanceTo(1.0)
    assert context.get_time() == 1.0
    del sim, context
    gc.collect()
    assert diagram_ref() is None and sim_ref() is None


def test_a_python_leaf_lives_as_long_as_its_diagram_and_the_other_way_round():
    b, leaf, diagram = _integrator_diagram()
    leaf_ref, diagram_ref = weakref.ref(leaf), weakref.ref(diagram)
    del b, leaf
    gc.collect()
    assert leaf_ref() is not None  # the diagram still calls it
    sim = slung.Simulator(diagram)
    sim.AdvanceTo(1.0)
    assert diagram.GetOutputPort("y").Eval(sim.get_context())[0] == pytest.approx(3.0, rel=1e-9)
    leaf = leaf_ref()
    del diagram, sim
    gc.collect()
    assert diagram_ref() is not None  # the leaf's handle keeps its diagram
    assert leaf.get_name() == "integrator"


def test_a_python_leaf_alone_is_freed_with_its_ports_and_callbacks():
    leaf = Integrator([1.0], "alone")
    context = leaf.CreateDefaultContext()
    leaf.GetInputPort("u").FixValue(context, [1.0])
    ref = weakref.ref(leaf)
    del leaf, context
    gc.collect()
    assert ref() is None
    assert "alone" not in slung._slung._live_python_leaves()


def test_a_nested_diagram_keeps_its_python_leaf_and_is_freed_with_its_parent():
    inner_builder, leaf, inner = _integrator_diagram("nested_leaf")
    outer_builder = slung.DiagramBuilder()
    outer_builder.AddSystem(inner)
    outer = outer_builder.Build("outer")
    refs = [weakref.ref(o) for o in (inner_builder, leaf, inner, outer_builder, outer)]
    del inner_builder, leaf, inner, outer_builder
    gc.collect()
    assert all(r() is not None for r in refs)  # the parent still calls the leaf
    sim = slung.Simulator(outer)
    sim.AdvanceTo(1.0)
    child = outer.GetSubsystemByName("diagram")
    y = child.GetOutputPort("y").Eval(outer.GetSubsystemContext(child, sim.get_context()))
    assert y[0] == pytest.approx(1.0 + 2.0 * 1.0, rel=1e-9)  # x' = 2 from x = 1
    del outer, sim, child
    gc.collect()
    assert [r() for r in refs] == [None] * 5
    assert "nested_leaf" not in slung._slung._live_python_leaves()
