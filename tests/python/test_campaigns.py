"""Design, reproduction and capacity from Python: the same results as the CLI's files."""
import json
import subprocess
import sys

import numpy as np
import pytest

import slung
from conftest import ROOT, SCENARIOS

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


def _tree(root):
    """Every file under `root` (relative path: bytes)."""
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in root.rglob("*") if p.is_file()}


def test_reproduce_writes_the_report_of_the_cli(cli, tmp_path, monkeypatch):
    # The slow sections left out on both sides; the guarantees and wind sections stay in.
    out = tmp_path / "cli"
    run = cli("reproduce", "--cases", "p2p-0.5", "--no-figures", "--no-design",
              "--no-conditions", "-q", "--out", out)
    assert run.returncode == 0, run.stderr
    monkeypatch.chdir(ROOT)  # the CLI runs there too: the wind scenarios are found the same way
    py_out = tmp_path / "py"
    result = slung.reproduce(["p2p-0.5"], out=py_out, design=False, conditions=False)
    cli_files, py_files = _tree(out), _tree(py_out)
    assert sorted(py_files) == sorted(cli_files)
    for name, data in cli_files.items():
        assert py_files[name] == data, name
    report = (py_out / "report.md").read_text()
    assert "## Guarantees: what is proven for each schedule" in report
    assert "## Beyond the paper: the controllers in wind" in report
    assert "Designed gain schedule" not in report
    assert result["files"]["html"] == str(py_out / "report.html")
    assert result["table3_csv"] == (out / "table3.csv").read_text()
    (case,) = result["cases"]
    assert case["name"] == "p2p-0.5"
    for c in ("x", "y", "z", "alpha", "beta"):  # eta is eq. (95): IAE(var-param) / IAE(SMC)
        assert case["eta"][c] == pytest.approx(case["var_param"]["iae"][c] / case["smc"]["iae"][c],
                                               rel=1e-12)
    same = sum(case["same_side_as_paper"])
    assert result["agreement"] == (same, 5)


def test_reproduce_without_out_flies_the_cases_only(cli, tmp_path):
    out = tmp_path / "cli"
    run = cli("reproduce", "--cases", "p2p-0.5", "--no-figures", "--no-design",
              "--no-conditions", "--no-guarantees", "--no-wind", "-q", "--out", out)
    assert run.returncode == 0, run.stderr
    result = slung.reproduce(["p2p-0.5"])
    assert "files" not in result
    assert result["table3_csv"] == (out / "table3.csv").read_text()


def test_reproduce_out_is_all_or_nothing(tmp_path):
    out = tmp_path / "out"
    (out / "runs").mkdir(parents=True)
    (out / "table3.csv").write_text("old table\n")
    (out / "runs" / "old.csv").write_text("old run\n")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\npayload: {mass: -1}\n")
    before = _tree(tmp_path)
    # Bad input is found before anything is written.
    with pytest.raises(slung.ConfigError, match="bad.yaml"):
        slung.reproduce(["p2p-0.5"], out=out, condition_files=[bad])
    with pytest.raises(ValueError, match="design section left out"):
        slung.reproduce(["p2p-0.5"], out=out, design=False, designed_schedule=bad)
    with pytest.raises(ValueError, match="unknown case 'circle'"):
        slung.reproduce(["circle"], out=tmp_path / "new")
    # A write that fails half-way (files limited to 4 kB) leaves `out` as it was.
    script = (
        "import resource, signal, sys, slung\n"
        "signal.signal(signal.SIGXFSZ, signal.SIG_IGN)\n"
        "resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))\n"
        "try:\n"
        "    slung.reproduce(['p2p-0.5'], out=sys.argv[1], design=False, guarantees=False,\n"
        "                    conditions=False, wind=False)\n"
        "except OSError as e:\n"
        "    print(e)\n"
        "    sys.exit(7)\n")
    run = subprocess.run([sys.executable, "-c", script, str(out)], capture_output=True, text=True)
    assert run.returncode == 7, run.stdout + run.stderr
    assert "File too large" in run.stdout
    assert str(out) + "/" in run.stdout and ".slung-stage" not in run.stdout
    assert _tree(tmp_path) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml", "out"]
    # Committed: the old table replaced, runs/ replaced whole.
    slung.reproduce(["p2p-0.5"], out=out, design=False, guarantees=False, conditions=False,
                    wind=False)
    assert (out / "table3.csv").read_text() != "old table\n"
    assert not (out / "runs" / "old.csv").exists()
    assert sorted(p.name for p in (out / "runs").iterdir()) == [
        "p2p-0.5-smc.csv", "p2p-0.5-var_param.csv"]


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


def test_disturbance_design_returns_its_designed_rates(tmp_path):
    """A disturbance-adaptive design with only the horizontal rate free: the rate is the
    decision vector, and the result carries the estimator gains that go with the schedule."""
    scenario = tmp_path / "short.yaml"
    scenario.write_text(SHORT_P2P)
    config = tmp_path / "design.yaml"
    fixed = ", ".join(f"{k}: {{fixed: {v}}}" for k, v in
                      (("kpq_xy", 1), ("kpq_z", 6), ("kdq_xy", 3), ("kdq_z", 7), ("kpl", 2),
                       ("kdl", 1.5)))
    config.write_text("name: rate\nparametrisation:\n  controller: disturbance_adaptive\n"
                      f"  gains: {{{fixed}}}\n"
                      f"objective: {{scenarios: [{scenario}], masses: [0.5]}}\n"
                      "start: initial\nsmooth_stage: {enabled: false}\n"
                      "local_stage: {max_evaluations: 3}\n")
    result = slung.design(config, jobs=1)
    assert result["feasible"] and result["controller"] == "disturbance_adaptive"
    assert result["x_names"] == ["rate_xy"]
    rate = result["disturbance"].rate
    assert rate[0] == rate[1] == pytest.approx(np.exp(result["x"][0]), rel=1e-12)
    assert rate[2] == 0.0 and list(result["disturbance"].leakage) == [0.0, 0.0, 1.0]
    assert slung.design(_tiny_design(tmp_path))["disturbance"] is None
