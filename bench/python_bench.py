"""Benchmark (not a test) of the Python module: the overhead of slung.simulate on the paper's
20-s helix against the same flight in-process in C++, and the cost per evaluation of a
Python-defined leaf system inside a C++ diagram.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--repeats 15]

Figures are the least CPU time of the calling thread over the repeats (the machines are
shared and noisy, so wall time is not a fair measure).
"""
import argparse
import math
import pathlib
import time

import numpy as np

import slung

ROOT = pathlib.Path(__file__).resolve().parents[1]


class PyDrag(slung.LeafSystem):
    """DragDisturbance's law (eq. 94) in Python."""

    def __init__(self):
        super().__init__("drag")
        self.state = self.DeclareVectorInputPort("state", 19)
        self.DeclareVectorOutputPort("force", 3, self.calc, slung.DirectFeedthrough.kYes)

    def calc(self, context, force):
        v = self.state.Eval(context)[3:6]
        force[:] = -(0.172 + 0.0025 * math.sqrt(v @ v)) * v


def best(f, repeats):
    """The least CPU time of this thread over `repeats` calls of f (the machines are shared)."""
    times = []
    for _ in range(repeats):
        start = time.thread_time()
        f()
        times.append(time.thread_time() - start)
    return min(times)


def helix_loop(drag):
    vehicle = slung.SlungLoadParameters(payload_mass=1.0)
    table2 = slung.PaperGainSchedule()
    b = slung.DiagramBuilder()
    plant = b.AddSystem(slung.QuadrotorSlungLoadPlant(
        vehicle, slung.QuadrotorSlungLoadPlant.MakeState([1.0, 0.0, 0.0])))
    ref = b.AddSystem(slung.HelixTrajectory())
    pos = b.AddSystem(slung.ParameterAdaptivePositionController(slung.ControllerModel(), table2))
    est = b.AddSystem(slung.MassEstimator(table2))
    att = b.AddSystem(slung.GeometricAttitudeController())
    b.AddSystem(drag)
    zero = b.AddSystem(slung.ConstantVectorSource(np.zeros(3), "payload_force"))
    for src, dst in ((plant.GetOutputPort("state"), pos.GetInputPort("state")),
                     (ref.GetOutputPort("reference"), pos.GetInputPort("reference")),
                     (est.GetOutputPort("mass_estimate"), pos.GetInputPort("mass_estimate")),
                     (pos.GetOutputPort("u_q"), est.GetInputPort("u_q")),
                     (plant.GetOutputPort("state"), att.GetInputPort("state")),
                     (pos.GetOutputPort("desired_attitude"), att.GetInputPort("desired_attitude")),
                     (pos.GetOutputPort("thrust"), plant.GetInputPort("thrust")),
                     (att.GetOutputPort("torque"), plant.GetInputPort("torque")),
                     (plant.GetOutputPort("state"), drag.GetInputPort("state")),
                     (drag.GetOutputPort("force"), plant.GetInputPort("force_quadrotor")),
                     (zero.get_output_port(0), plant.GetInputPort("force_payload"))):
        b.Connect(src, dst)
    return b.Build()


def fly(diagram):
    sim = slung.Simulator(diagram)
    sim.AdvanceTo(20.0)
    return sim.statistics().rhs_evaluations


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args()
    scenario = slung.load_scenario(ROOT / "examples/scenarios/paper-helix-1kg.yaml")

    # Interleaved, so that a change of the machine's load hits all three alike.
    cpp = py_call = py_full = math.inf
    for _ in range(args.repeats):
        cpp = min(cpp, slung._slung._cpp_flight_cpu_seconds(scenario._handle, 1))
        py_call = min(py_call, best(lambda: slung.simulate(scenario), 1))
        py_full = min(py_full, best(lambda: (lambda r: (r.log, r.summary))(
            slung.simulate(scenario)), 1))
    print("20-s paper helix, 1 kg (RunScenario + MakeSummary):")
    print(f"  C++ in-process           {cpp * 1e3:8.2f} ms")
    print(f"  slung.simulate()         {py_call * 1e3:8.2f} ms  ({py_call / cpp:.3f}x)")
    print(f"  + .log and .summary      {py_full * 1e3:8.2f} ms  ({py_full / cpp:.3f}x)")

    cpp_loop, py_loop = helix_loop(slung.DragDisturbance()), helix_loop(PyDrag())
    evaluations = fly(py_loop)
    t_cpp = best(lambda: fly(cpp_loop), args.repeats)
    t_py = best(lambda: fly(py_loop), max(3, args.repeats // 3))
    print("Same helix as a diagram built in Python, drag as a C++ block or a Python LeafSystem:")
    print(f"  C++ drag                 {t_cpp * 1e3:8.2f} ms")
    print(f"  Python drag              {t_py * 1e3:8.2f} ms  ({evaluations} evaluations: "
          f"{(t_py - t_cpp) / evaluations * 1e6:.2f} us each)")
    drag = PyDrag()
    context = drag.CreateDefaultContext()
    drag.GetInputPort("state").FixValue(context, np.ones(19))
    port = drag.GetOutputPort("force")
    n = 20000

    def evaluate():
        for i in range(n):
            context.SetTime(i * 1e-6)  # a new time invalidates the cache: the callback runs
            port.Eval(context)

    print(f"  Eval() from Python       {best(evaluate, 3) / n * 1e6:8.2f} us per call "
          f"(Python -> C++ -> Python callback)")


if __name__ == "__main__":
    main()
