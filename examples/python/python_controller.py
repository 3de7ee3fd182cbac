"""A position controller prototyped in Python inside the C++ closed loop: a PD law on the
quadrotor with the total mass known (it ignores the cable), feeding slung's geometric
attitude controller, flown on the paper's helix beside the adaptive var_param controller.

    PYTHONPATH=build/python python3 examples/python/python_controller.py

The Python block declares its ports in its constructor and computes its outputs in
callbacks that receive writeable numpy views (docs/python.md).
"""
import argparse

import numpy as np

import slung

G = 9.81


class PdPositionController(slung.LeafSystem):
    """F = m (a_d + g e3 + Kp e + Kd de), R_d from F and the heading x, thrust F . R e3."""

    def __init__(self, total_mass, kp=4.0, kd=3.6):
        super().__init__("position_controller")
        self.m, self.kp, self.kd = total_mass, kp, kd
        self.state = self.DeclareVectorInputPort("state", 19)
        self.reference = self.DeclareVectorInputPort("reference", 9)
        self.DeclareVectorOutputPort("thrust", 1, self.calc_thrust)
        self.DeclareVectorOutputPort("desired_attitude", 9, self.calc_attitude)

    def force(self, context):
        x, r = self.state.Eval(context), self.reference.Eval(context)
        return self.m * (r[6:9] + [0.0, 0.0, G] + self.kp * (r[0:3] - x[0:3]) +
                         self.kd * (r[3:6] - x[3:6]))

    def calc_thrust(self, context, thrust):
        w, qx, qy, qz = self.state.Eval(context)[12:16]
        body_z = np.array([2 * (qx * qz + w * qy), 2 * (qy * qz - w * qx),
                           1 - 2 * (qx * qx + qy * qy)])
        thrust[0] = self.force(context) @ body_z

    def calc_attitude(self, context, rd):
        f = self.force(context)
        b3 = f / np.linalg.norm(f)
        b2 = np.cross(b3, [1.0, 0.0, 0.0])
        b2 /= np.linalg.norm(b2)
        rd[:] = np.column_stack([np.cross(b2, b3), b2, b3]).ravel(order="F")  # column-major


def fly(make_controller, payload_mass=1.0, duration=20.0):
    vehicle = slung.SlungLoadParameters(payload_mass=payload_mass)
    b = slung.DiagramBuilder()
    plant = b.AddSystem(slung.QuadrotorSlungLoadPlant(
        vehicle, slung.QuadrotorSlungLoadPlant.MakeState([1.0, 0.0, 0.0])))
    helix = b.AddSystem(slung.HelixTrajectory(slung.HelixParameters()))
    position = make_controller(b, plant)
    attitude = b.AddSystem(slung.GeometricAttitudeController())
    drag = b.AddSystem(slung.DragDisturbance())
    zero = b.AddSystem(slung.ConstantVectorSource(np.zeros(3), "payload_force"))
    logger = b.AddSystem(slung.VectorLogSink(4, 0.01, ["alpha", "beta", "alpha_dot", "beta_dot"],
                                           "swing_log"))
    b.Connect(plant.GetOutputPort("state"), position.GetInputPort("state"))
    b.Connect(helix.GetOutputPort("reference"), position.GetInputPort("reference"))
    b.Connect(plant.GetOutputPort("state"), attitude.GetInputPort("state"))
    b.Connect(position.GetOutputPort("desired_attitude"),
              attitude.GetInputPort("desired_attitude"))
    b.Connect(position.GetOutputPort("thrust"), plant.GetInputPort("thrust"))
    b.Connect(attitude.GetOutputPort("torque"), plant.GetInputPort("torque"))
    b.Connect(plant.GetOutputPort("state"), drag.GetInputPort("state"))
    b.Connect(drag.GetOutputPort("force"), plant.GetInputPort("force_quadrotor"))
    b.Connect(zero.get_output_port(0), plant.GetInputPort("force_payload"))
    b.Connect(plant.GetOutputPort("swing"), logger.get_input_port(0))
    diagram = b.Build()
    sim = slung.Simulator(diagram)
    sim.AdvanceTo(duration)
    context = sim.get_context()
    x = plant.GetOutputPort("state").Eval(diagram.GetSubsystemContext(plant, context))
    swing = logger.FindLog(context)
    reference = np.array([np.cos(0.3 * duration), np.sin(0.3 * duration), 0.3 * duration])
    peak = max(np.max(np.abs(swing["alpha"])), np.max(np.abs(swing["beta"])))
    return np.linalg.norm(x[:3] - reference), peak, sim.statistics().rhs_evaluations


def python_pd(b, plant):
    return b.AddSystem(PdPositionController(total_mass=1.008 + 1.0))


def var_param(b, plant):
    table2 = slung.PaperGainSchedule()
    position = b.AddSystem(
        slung.ParameterAdaptivePositionController(slung.ControllerModel(), table2))
    estimator = b.AddSystem(slung.MassEstimator(table2))
    b.Connect(estimator.GetOutputPort("mass_estimate"), position.GetInputPort("mass_estimate"))
    b.Connect(position.GetOutputPort("u_q"), estimator.GetInputPort("u_q"))
    return position


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="unused (every example takes it)")
    parser.parse_args()
    for name, controller in (("Python PD, mass known", python_pd),
                             ("C++ var_param, mass estimated", var_param)):
        error, peak, evaluations = fly(controller)
        print(f"{name:30s} final |e_p| {error:.4f} m, peak swing {peak:.4f} rad "
              f"({evaluations} right-hand sides)")
        assert error < 0.2, f"{name}: did not track the helix"


if __name__ == "__main__":
    main()
