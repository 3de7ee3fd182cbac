"""The closed loop of `slung simulate` wired by hand from Python (the C++ version is
examples/cpp/first_closed_loop.cc): plant, the paper's position controller with Table 2's
gain schedule, the mass estimator, the geometric attitude controller and drag, flying the
point-to-point task of Sec. IV-A with a 1 kg payload the controller does not know.

    PYTHONPATH=build/python python3 examples/python/compose_diagram.py
"""
import argparse

import numpy as np

import slung


def build(payload_mass=1.0, target=(1.0, 1.0, 1.0)):
    vehicle = slung.SlungLoadParameters(payload_mass=payload_mass)  # only the plant knows it
    table2 = slung.PaperGainSchedule()
    b = slung.DiagramBuilder()
    plant = b.AddSystem(slung.QuadrotorSlungLoadPlant(
        vehicle, slung.QuadrotorSlungLoadPlant.MakeState([0.0, 0.0, 0.0])))
    reference = b.AddSystem(slung.SetPointTrajectory(list(target)))
    position = b.AddSystem(
        slung.ParameterAdaptivePositionController(slung.ControllerModel(), table2))
    estimator = b.AddSystem(slung.MassEstimator(table2))  # eq. (69), m_hat(0) = 0
    attitude = b.AddSystem(slung.GeometricAttitudeController())
    drag = b.AddSystem(slung.DragDisturbance())  # eq. (94), no wind
    no_payload_force = b.AddSystem(slung.ConstantVectorSource(np.zeros(3), "payload_force"))

    # The wires of docs/architecture.md section 1, ports by name.
    b.Connect(plant.GetOutputPort("state"), position.GetInputPort("state"))
    b.Connect(reference.GetOutputPort("reference"), position.GetInputPort("reference"))
    b.Connect(estimator.GetOutputPort("mass_estimate"), position.GetInputPort("mass_estimate"))
    b.Connect(position.GetOutputPort("u_q"), estimator.GetInputPort("u_q"))
    b.Connect(plant.GetOutputPort("state"), attitude.GetInputPort("state"))
    b.Connect(position.GetOutputPort("desired_attitude"),
              attitude.GetInputPort("desired_attitude"))
    b.Connect(position.GetOutputPort("thrust"), plant.GetInputPort("thrust"))
    b.Connect(attitude.GetOutputPort("torque"), plant.GetInputPort("torque"))
    b.Connect(plant.GetOutputPort("state"), drag.GetInputPort("state"))
    b.Connect(drag.GetOutputPort("force"), plant.GetInputPort("force_quadrotor"))
    b.Connect(no_payload_force.get_output_port(0), plant.GetInputPort("force_payload"))
    return b.Build("first_closed_loop"), plant, estimator


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="unused (every example takes it)")
    parser.parse_args()
    target = np.array([1.0, 1.0, 1.0])
    diagram, plant, estimator = build(target=target)
    config = slung.SimulatorConfig(relative_tolerance=1e-6)  # CVODE Adams, as the CLI
    simulator = slung.Simulator(diagram, config)
    for t in np.arange(0.0, 20.0 + 1e-9, 4.0):
        simulator.AdvanceTo(t)
        context = simulator.get_context()
        x = plant.GetOutputPort("state").Eval(diagram.GetSubsystemContext(plant, context))
        swing = plant.GetOutputPort("swing").Eval(diagram.GetSubsystemContext(plant, context))
        m_hat = estimator.GetOutputPort("mass_estimate").Eval(
            diagram.GetSubsystemContext(estimator, context))[0]
        error = np.linalg.norm(x[:3] - target)
        print(f"t = {t:4.1f} s  |e_p| = {error:.4f} m  alpha = {swing[0]:+.4f} rad  "
              f"m_hat = {m_hat:.4f} kg")
    stats = simulator.statistics()
    print(f"{simulator.integrator_description()}: {stats.steps} steps, "
          f"{stats.rhs_evaluations} right-hand sides")
    assert error < 0.02 and abs(m_hat - 1.0) < 0.01, "did not reach the target"


if __name__ == "__main__":
    main()
