"""The paper's baseline from Python: the sliding-mode law, block and design, the input shaper;
checked against independent derivations (sliding motion, hover balance, the shaper's sum)."""
import math

import numpy as np
import pytest

import slung
from conftest import SCENARIOS

L, G = 1.0, 9.81


def test_designed_surface_has_the_requested_sliding_poles():
    design = slung.SlidingModeDesign(position_bandwidth=0.7, swing_frequency=3.0,
                                     swing_damping=0.3, horizontal_reaching_rate=2.0,
                                     vertical_bandwidth=1.2, vertical_reaching_rate=5.0)
    gains = slung.DesignSlidingModeGains(design, L, G)
    lam, c1, c0 = gains.lambda_horizontal, gains.swing_rate, gains.swing_angle
    # One horizontal axis, e'' = v, theta'' = -(g/L) theta - v/L, with v holding s constant:
    # s' = v + lam e' + c1 theta'' + c0 theta' = 0. State (e, e', theta, theta').
    v = np.array([0.0, -lam, c1 * G / L, -c0]) / (1.0 - c1 / L)
    a = np.array([[0, 1, 0, 0], v, [0, 0, 0, 1], -np.array([0, 0, G / L, 0]) - v / L])
    poles = np.sort_complex(np.linalg.eigvals(a))
    zeta, ws = design.swing_damping, design.swing_frequency
    pair = -zeta * ws + 1j * ws * np.sqrt(1 - zeta**2)
    expected = np.sort_complex([0.0, -design.position_bandwidth, pair, np.conj(pair)])
    np.testing.assert_allclose(poles, expected, atol=1e-9)
    # The boundary layers make K/phi the reaching rates; lambda_z is the vertical pole.
    k = np.asarray(design.switching_gain)
    np.testing.assert_allclose(k / np.asarray(gains.boundary_layer),
                               [2.0, 2.0, 5.0], rtol=1e-12)
    assert gains.lambda_vertical == pytest.approx(1.2, rel=1e-12)


def test_matching_the_var_param_loop_at_hover_against_a2():
    table2 = slung.PaperGainSchedule().Evaluate(0.5)
    design = slung.MatchVarParamAtHover(table2, L, G)
    np.testing.assert_allclose(slung.SmcHorizontalPolynomial(design),
                               slung.VarParamHorizontalPolynomial(table2, L, G), rtol=1e-9)
    # The x-beta quartic's roots are eigenvalues of A2 (eq. 70), a separate derivation.
    eig = np.linalg.eigvals(slung.ClosedLoopMatrix(table2, L, G))
    for root in np.roots(slung.VarParamHorizontalPolynomial(table2, L, G)):
        assert np.min(np.abs(eig - root)) < 1e-8


def _smc():
    model = slung.ControllerModel()
    gains = slung.DesignSlidingModeGains(slung.SlidingModeDesign(), L, G)
    return model, gains


def test_law_holds_hover_with_the_weight_of_vehicle_and_payload():
    model, gains = _smc()
    law = slung.SlidingModeControlLaw(model, gains)
    p = np.array([1.0, -2.0, 3.0])
    state = slung.QuadrotorSlungLoadPlant.MakeState(p)
    out = law.Compute(state, np.concatenate([p, np.zeros(6)]), 0.5)
    weight = (model.quadrotor_mass + 0.5) * model.gravity
    np.testing.assert_allclose(out.force, [0, 0, weight], atol=1e-12)
    assert out.thrust == pytest.approx(weight, rel=1e-14)
    np.testing.assert_allclose(out.desired_attitude, np.eye(3), atol=1e-14)
    np.testing.assert_allclose(out.surface, 0.0, atol=1e-14)


def test_controller_block_runs_the_law():
    model, gains = _smc()
    law = slung.SlidingModeControlLaw(model, gains)
    block = slung.SlidingModeController(model, gains)
    context = block.CreateDefaultContext()
    rng = np.random.default_rng(3)
    for _ in range(20):
        state = slung.QuadrotorSlungLoadPlant.MakeState(rng.normal(size=3), *rng.normal(
            scale=0.2, size=4))
        state[3:6] = rng.normal(size=3)
        reference = rng.normal(size=9)
        block.GetInputPort("state").FixValue(context, state)
        block.GetInputPort("reference").FixValue(context, reference)
        block.GetInputPort("mass_estimate").FixValue(context, [0.3])
        out = law.Compute(state, reference, 0.3)
        assert block.GetOutputPort("thrust").Eval(context)[0] == out.thrust
        np.testing.assert_array_equal(block.GetOutputPort("surface").Eval(context), out.surface)
        np.testing.assert_array_equal(block.GetOutputPort("u_q").Eval(context), out.u_q)


def _residual(impulses, omega, zeta):
    """Residual vibration of a damped mode after the impulses, from its definition."""
    a, t = np.asarray(impulses.amplitudes), np.asarray(impulses.times)
    wd = omega * np.sqrt(1 - zeta**2)
    c = np.sum(a * np.exp(zeta * omega * t) * np.cos(wd * t))
    s = np.sum(a * np.exp(zeta * omega * t) * np.sin(wd * t))
    return np.exp(-zeta * omega * t[-1]) * np.hypot(c, s)


def test_shapers_cancel_their_mode_and_sum_to_one():
    for design in (slung.DesignZvShaper, slung.DesignZvdShaper, slung.DesignZvddShaper):
        imp = design(3.13, 0.05)
        assert sum(imp.amplitudes) == pytest.approx(1.0, rel=1e-14)
        assert slung.ResidualVibration(imp, 3.13, 0.05) < 1e-12
        for omega in (2.0, 3.5, 5.0):
            assert slung.ResidualVibration(imp, omega, 0.05) == pytest.approx(
                _residual(imp, omega, 0.05), rel=1e-12, abs=1e-15)


def test_input_shaper_block_turns_a_step_into_the_impulse_staircase():
    imp = slung.DesignZvdShaper(3.13, 0.05)
    h = slung.SuggestShaperSamplePeriod(imp, 0.02)
    b = slung.DiagramBuilder()
    step = b.AddSystem(slung.ConstantVectorSource(np.array([2.0]), "step"))
    shaper = b.AddSystem(slung.InputShaper(1, imp, h, initial_input=np.zeros(1)))
    b.Connect(step.get_output_port(0), shaper.GetInputPort("u"))
    b.ExportOutput(shaper.GetOutputPort("y"), "y")
    diagram = b.Build()
    sim = slung.Simulator(diagram)
    times = list(imp.times) + [imp.times[-1] + 1.0]
    for k in range(len(imp.times)):
        t = 0.5 * (times[k] + times[k + 1])  # between two impulses: a flat step of the staircase
        sim.AdvanceTo(t)
        y = diagram.GetOutputPort("y").Eval(sim.get_context())[0]
        assert y == pytest.approx(2.0 * sum(imp.amplitudes[:k + 1]), abs=1e-12)


def _controller_context(block, state, reference, mass):
    context = block.CreateDefaultContext()
    block.GetInputPort("state").FixValue(context, state)
    block.GetInputPort("reference").FixValue(context, reference)
    block.GetInputPort("mass_estimate").FixValue(context, [mass])
    return context


def test_disturbance_adaptive_controller_adds_the_drag_feed_forward():
    table2, model = slung.PaperGainSchedule(), slung.ControllerModel()
    drag = slung.DragParameters(linear=0.172, quadratic=0.0025)
    plain = slung.ParameterAdaptivePositionController(model, table2)
    adaptive = slung.DisturbanceAdaptivePositionController(model, table2)
    compensated = slung.DisturbanceAdaptivePositionController(
        model, table2, slung.DisturbanceCompensation(drag_compensation=True, drag=drag))
    rng = np.random.default_rng(5)
    for _ in range(10):
        state = slung.QuadrotorSlungLoadPlant.MakeState(rng.normal(size=3), *rng.normal(
            scale=0.2, size=4))
        v = rng.normal(size=3)
        state[3:6] = v
        reference = rng.normal(size=9)
        f = {}
        for name, block in (("plain", plain), ("adaptive", adaptive), ("comp", compensated)):
            context = _controller_context(block, state, reference, 0.6)
            if name != "plain":
                block.GetInputPort("disturbance_estimate").FixValue(context, np.zeros(3))
            f[name] = block.GetOutputPort("force").Eval(context)
        # With no estimate and no compensation it is the paper's law (docs/disturbance.md);
        # compensation subtracts the modelled drag force -(mu1 + mu2 |v|) v.
        np.testing.assert_allclose(f["adaptive"], f["plain"], rtol=0, atol=1e-12)
        np.testing.assert_allclose(f["comp"] - f["plain"],
                                   (drag.linear + drag.quadratic * np.linalg.norm(v)) * v,
                                   rtol=0, atol=1e-12)


def test_disturbance_estimator_rate_law():
    params = slung.DisturbanceEstimatorParameters(rate=[1.0, 2.0, 0.5], leakage=[0.1, 0.0, 1.0])
    estimator = slung.DisturbanceEstimator(params)
    context = estimator.CreateDefaultContext()
    delta, u_q = np.array([0.3, -0.2, 0.1]), np.array([0.5, 1.0, -2.0])
    context.SetContinuousState(delta)
    estimator.GetInputPort("u_q").FixValue(context, u_q)
    # Inside the bound: d(delta)/dt = -c u_q - sigma delta, per axis.
    np.testing.assert_allclose(estimator.CalcTimeDerivatives(context),
                               -np.array(params.rate) * u_q - np.array(params.leakage) * delta,
                               rtol=1e-14)
    np.testing.assert_array_equal(estimator.GetOutputPort("disturbance_estimate").Eval(context),
                                  delta)


def test_swing_reference_and_the_new_gains_from_python():
    """controller.swing_reference, drag_compensation and the estimator's gains reach the block,
    the certificate and the flights; EquilibriumSwing is the hanging equilibrium of §10."""
    for a in ([0.0, 0.0, 0.0], [0.4, -0.3, 0.2], [-1.0, 2.0, -1.5]):
        alpha, beta = slung.EquilibriumSwing(a, G)
        specific = np.array(a) + [0.0, 0.0, G]
        # The cable p1 = [s_beta, -c_beta s_alpha, -c_beta c_alpha] hangs along -(a + g e3).
        p1 = [math.sin(beta), -math.cos(beta) * math.sin(alpha), -math.cos(beta) * math.cos(alpha)]
        np.testing.assert_allclose(p1, -specific / np.linalg.norm(specific), atol=1e-12)
    table2, model = slung.PaperGainSchedule(), slung.ControllerModel()
    compensation = slung.DisturbanceCompensation()
    assert compensation.swing_reference == slung.SwingReference.kZero  # the printed (68)
    lean = slung.DisturbanceAdaptivePositionController(
        model, table2, slung.DisturbanceCompensation(
            swing_reference=slung.SwingReference.kAcceleration))
    plain = slung.DisturbanceAdaptivePositionController(model, table2, compensation)
    state = slung.QuadrotorSlungLoadPlant.MakeState([0.1, -0.2, 1.0], 0.05, -0.02, 0.0, 0.0)
    for accel, same in (([0.0, 0.0, 0.0], True), ([0.5, 0.3, 0.0], False)):
        reference = np.concatenate([[0.0, 0.0, 1.0], [0.0, 0.0, 0.0], accel])
        f = []
        for block in (lean, plain):
            context = _controller_context(block, state, reference, 0.6)
            block.GetInputPort("disturbance_estimate").FixValue(context, np.zeros(3))
            f.append(block.GetOutputPort("force").Eval(context))
        # The reference only matters where the reference accelerates.
        assert np.allclose(f[0], f[1], rtol=0, atol=1e-12) == same
    estimator = slung.DisturbanceEstimatorParameters(cable_taut_input=True)
    assert estimator.cable_taut_input
    slung.DisturbanceEstimator(estimator).GetInputPort("cable_taut")  # declared by the flag
    # The 14-state certificate of slung verify: c = 1 passes at 1 kg, c = 4 is too fast.
    fine = slung.certify(table2, [1.0], disturbance_adaptive=True,
                         disturbance=slung.DisturbanceEstimatorParameters(rate=[1.0, 1.0, 0.0]))
    fast = slung.certify(table2, [1.0], disturbance_adaptive=True,
                         disturbance=slung.DisturbanceEstimatorParameters(rate=[4.0, 4.0, 0.0]))
    assert fine["pass"] and not fast["pass"]
    assert len(fine["masses"][0]["eigenvalues"]) == 14
    # In a flight: the keys are read, reported and change the helix, not a set point.
    helix = slung.load_scenario(str(SCENARIOS / "paper-helix-1kg-disturbance-adaptive.yaml"))
    runs = {ref: slung.simulate(helix, simulation__duration=4, controller__swing_reference=ref,
                                controller__drag_compensation=True)
            for ref in ("zero", "acceleration")}
    for ref, run in runs.items():
        assert run.summary["scenario"]["controller"]["swing_reference"] == ref
        assert run.summary["scenario"]["controller"]["drag_compensation"] is True
    assert not np.array_equal(runs["zero"].log["x"], runs["acceleration"].log["x"])
