"""Design, reproduction and capacity from Python: the same results as the CLI's files."""
import json

import numpy as np
import pytest

import slung
from conftest import SCENARIOS

SHORT_P2P = """name: short-p2p
payload: {mass: 0.5}
trajectory: {type: set_point, position: [1, 1, 1]}
controller: {type: var_param, gain_schedule: paper, initial_mass_estimate: 0.0}
simulation: {duration: 4}
"""


def _tiny_design(tmp_path):
    """One short scenario at two masses, a handful of COBYLA evaluations (as the CLI's test)."""
    scenario = tmp_path / "short.yaml"
    scenario.write_text(SHORT_P2P)
    config = tmp_path / "design.yaml"
    config.write_text(f"name: tiny\nobjective: {{scenarios: [{scenario}], masses: [0.4, 1.0]}}\n"
                      "start: initial\nsmooth_stage: {enabled: false}\n"
                      "local_stage: {max_evaluations: 4}\n")
    return config


def test_design_gives_the_schedule_bytes_of_the_cli(cli, tmp_path):
    config = _tiny_design(tmp_path)
    out = tmp_path / "cli" / "designed.yaml"
    run = cli("design", config, "--out", out, "--jobs", "2", "-q")
    assert run.returncode == 0, run.stderr
    result = slung.design(config, jobs=1)  # the thread count does not change the result
    assert result["feasible"]
    assert result["schedule_yaml"] == out.read_text()
    summary = json.loads((out.parent / "designed.summary.json").read_text())
    assert result["evaluations"] == summary["evaluations"]
    assert result["designed"]["objective"] == summary["objective"]["designed"]
    assert result["start"]["objective"] == summary["objective"]["start"]
    assert result["designed"]["objective"] <= result["start"]["objective"]
    assert len(result["x"]) == len(result["x_names"])
    # The schedule object is the file's schedule, and it passes the design's constraint.
    from_file = slung.LoadGainSchedule(str(out))
    for mass in (0.0, 0.4, 0.7, 1.0, 1.5):
        a, b = result["schedule"].Evaluate(mass), from_file.Evaluate(mass)
        for gain in ("kpq", "kdq", "kpl", "kdl"):
            np.testing.assert_array_equal(getattr(a, gain), getattr(b, gain))
        assert slung.SpectralAbscissa(slung.ClosedLoopMatrix(a)) <= -0.1
    assert slung.EmitGainSchedule(result["schedule"]) == result["schedule_yaml"]


def test_bad_design_file_is_a_config_error(tmp_path):
    config = _tiny_design(tmp_path)
    config.write_text(config.read_text() + "constraints: {margin: -0.5}\n")
    with pytest.raises(slung.ConfigError, match="margin"):
        slung.design(config)


def test_reproduce_gives_table3_of_the_cli(cli, tmp_path):
    out = tmp_path / "cli"
    run = cli("reproduce", "--cases", "p2p-0.5", "--no-figures", "--no-design",
              "--no-conditions", "-q", "--out", out)
    assert run.returncode == 0, run.stderr
    py_out = tmp_path / "py"
    result = slung.reproduce(["p2p-0.5"], out=py_out)
    assert result["table3_csv"] == (out / "table3.csv").read_text()
    assert (py_out / "table3.csv").read_text() == result["table3_csv"]
    assert (py_out / "runs" / "p2p-0.5-var_param.csv").read_bytes() == \
        (out / "runs" / "p2p-0.5-var_param.csv").read_bytes()
    (case,) = result["cases"]
    assert case["name"] == "p2p-0.5"
    for c in ("x", "y", "z", "alpha", "beta"):  # eta is eq. (95): IAE(var-param) / IAE(SMC)
        assert case["eta"][c] == pytest.approx(case["var_param"]["iae"][c] / case["smc"]["iae"][c],
                                               rel=1e-12)
    same = sum(case["same_side_as_paper"])
    assert result["agreement"] == (same, 5)


def test_capacity_equals_the_clis_capacity_json(cli, tmp_path):
    scenario = tmp_path / "short.yaml"
    scenario.write_text("name: short\ntrajectory: {type: set_point, position: [0.5, 0.5, 0.5]}\n"
                        "rotors: {max_thrust: 6}\nsimulation: {duration: 3}\n")
    options = ["--controllers", "var_param", "--tolerance", "0.2", "--check-points", "1",
               "--final-error", "0.3"]
    run = cli("capacity", scenario, *options, "-q", "--out", tmp_path / "cli")
    assert run.returncode == 0, run.stderr
    expected = json.loads((tmp_path / "cli" / "capacity.json").read_text())
    del expected["slung"]
    result = slung.capacity(scenario, controllers=["var_param"], tolerance=0.2, check_points=1,
                            final_error=0.3)
    assert result.pop("table") == run.stdout
    markdown = result.pop("markdown")
    assert (tmp_path / "cli" / "capacity.md").read_text().startswith(markdown)
    assert result == expected
    # The static hover bound is 4 f_max / g - m_q, and the capacity lies below it.
    assert result["static_hover_bound"] == pytest.approx(24.0 / 9.81 - result["quadrotor_mass"])
    assert result["controllers"][0]["capacity"] < result["static_hover_bound"]


def test_capacity_errors_are_the_clis():
    with pytest.raises(slung.ConfigError, match="capacity needs rotors.max_thrust"):
        slung.capacity(SCENARIOS / "paper-p2p-0.5kg.yaml")
    with pytest.raises(slung.ConfigError, match="pid"):
        slung.capacity(SCENARIOS / "paper-p2p-0.5kg.yaml", controllers=["pid"],
                       **{"rotors.max_thrust": 6})
