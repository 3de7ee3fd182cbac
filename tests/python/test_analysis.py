"""Analysis from Python: A2, the verify certificate, linearisation of a diagram."""
import json

import numpy as np

import slung
from conftest import ROOT

PAPER = ROOT / "examples" / "schedules" / "paper-table2.yaml"


def test_certificate_equals_verify(cli, tmp_path):
    out = tmp_path / "cert.json"
    run = cli("verify", PAPER, "--masses", "0.5:1:0.25", "--out", out)
    assert run.returncode == 0, run.stderr
    cert = slung.certify(str(PAPER), "0.5:1:0.25")
    assert cert["text"] == run.stdout
    expected = json.loads(out.read_text())
    for key in ("schedule_file", "slung"):
        expected.pop(key)
    assert {k: v for k, v in cert.items() if k != "text"} == expected
    assert cert["pass"] is True


def test_a2_spectrum_is_the_union_of_its_blocks():
    # A2 of eq. (70) decouples into x-beta, y-alpha (4x4) and z (2x2) blocks: its spectrum is
    # theirs, and the vertical block's is that of s^2 + kdq_z s + kpq_z.
    gains = slung.PaperGainSchedule().Evaluate(0.75)
    a2 = slung.ClosedLoopMatrix(gains, 1.0, 9.81)
    assert a2.shape == (10, 10)
    lam = np.linalg.eigvals(a2)
    vertical = np.roots([1.0, gains.kdq[2], gains.kpq[2]])
    for root in vertical:
        assert np.min(np.abs(lam - root)) < 1e-9
    assert slung.SpectralAbscissa(a2) == max(lam.real) or \
        abs(slung.SpectralAbscissa(a2) - max(lam.real)) < 1e-12


def test_linearize_a_diagram_at_a_context():
    # dx/dt = K u through an exported input: A = 0, B = K; y = 3 x: C = 3 I.
    b = slung.DiagramBuilder()
    gain = b.AddSystem(slung.Gain(np.array([[1.0, 2.0], [0.0, -1.0]]), "k"))

    class Integrator(slung.LeafSystem):
        def __init__(self):
            super().__init__("integrator")
            self.u = self.DeclareVectorInputPort("u", 2)
            self.DeclareContinuousState(np.zeros(2))
            self.DeclareVectorOutputPort("y", 2, self.out, slung.DirectFeedthrough.kNo)

        def DoCalcTimeDerivatives(self, context, derivatives):
            derivatives[:] = self.u.Eval(context)

        def out(self, context, y):
            y[:] = 3.0 * context.get_continuous_state()

    integ = b.AddSystem(Integrator())
    b.Connect(gain.get_output_port(0), integ.GetInputPort("u"))
    b.ExportInput(gain.get_input_port(0), "u")
    b.ExportOutput(integ.GetOutputPort("y"), "y")
    diagram = b.Build()
    context = diagram.CreateDefaultContext()
    diagram.get_input_port(0).FixValue(context, np.array([0.3, -0.2]))
    model = slung.Linearize(diagram, context, slung.LinearizationOptions(outputs=True))
    np.testing.assert_allclose(model.A, np.zeros((2, 2)), atol=1e-9)
    np.testing.assert_allclose(model.B, [[1.0, 2.0], [0.0, -1.0]], atol=1e-9)
    np.testing.assert_allclose(model.C, 3.0 * np.eye(2), atol=1e-9)
    np.testing.assert_allclose(model.xdot0, [0.3 - 0.4, 0.2], atol=1e-12)


def test_sweep_rows_are_the_flights_of_their_scenarios():
    sweep = ROOT / "examples" / "sweeps" / "p2p-mass-grid.yaml"
    result = slung.sweep(str(sweep), jobs=2, max_flights=6)
    assert list(result["index"]) == list(range(6))
    again = slung.sweep(str(sweep), jobs=1, max_flights=6)  # independent of the threads
    for name, values in result["metrics"].items():
        np.testing.assert_array_equal(values, again["metrics"][name])
    masses = result["parameters"]["payload.mass"]
    assert set(masses) <= {0.25, 0.5, 0.75, 1.0, 1.25, 1.5}
    for i in range(6):  # each row is the flight of its scenario, flown alone
        summary = slung.simulate(ROOT / "examples/scenarios/paper-p2p-1kg.yaml", **{
            "payload.mass": masses[i],
            "controller.initial_mass_estimate":
                result["parameters"]["controller.initial_mass_estimate"][i],
            "seed": int(result["seed"][i])}).summary
        assert result["metrics"]["final_mass_estimate"][i] == summary["final_mass_estimate"]
        assert result["metrics"]["peak_swing"][i] == summary["peak_swing"]
