"""Flights in one call: the same numbers as the CLI, errors with file/key/time, threads."""
import json
import math
import threading

import numpy as np
import pytest

import slung
from conftest import ROOT, SCENARIOS

HELIX = SCENARIOS / "paper-helix-1kg.yaml"


def _read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def _without(d, *keys):
    return {k: v for k, v in d.items() if k not in keys}


def test_summary_and_log_equal_the_cli(cli, tmp_path):
    out = tmp_path / "cli"
    run = cli("simulate", HELIX, "--out", out, "--no-timing", "-q", "--set", "payload.mass=0.8")
    assert run.returncode == 0, run.stderr
    expected = json.loads((out / "summary.json").read_text())
    result = slung.simulate(HELIX, **{"payload.mass": 0.8})
    # Every number bit for bit (only the wall-clock time differs between two runs).
    assert _without(result.summary, "wall_time") == expected
    assert result.summary["scenario"]["payload"]["mass"] == 0.8
    header, rows = _read_csv(out / "trajectory.csv")
    assert result.columns == header
    assert len(result.log["t"]) == rows.shape[0]
    for i, name in enumerate(header):  # the CSV holds 10 significant digits
        col = result.log[name]
        np.testing.assert_array_equal([float(f"{v:.10g}") for v in col], rows[:, i])


def test_log_columns_are_views_of_the_flight():
    result = slung.simulate(HELIX, **{"simulation.duration": 1.0})
    x = result.log["x"]
    assert x.base is not None and not x.flags.owndata  # a view, not a copy
    assert not x.flags.writeable
    assert x.strides[0] == 8 * (len(result.columns) - 1)  # one row of channels apart
    table = result.table()
    np.testing.assert_array_equal(table[:, result.columns.index("x")], x)
    del result  # the views keep the flight alive
    assert math.isfinite(float(x.sum()))


def test_dict_scenario_and_double_underscore_overrides():
    text = {"name": "from-dict", "payload": {"mass": 0.7},
            "trajectory": {"type": "set_point", "position": [1, 1, 1]},
            "simulation": {"duration": 2}}
    scenario = slung.load_scenario(text)
    assert scenario.name == "from-dict" and scenario.duration == 2
    a = slung.simulate(scenario, payload__mass=0.9)
    b = slung.simulate(scenario, **{"payload.mass": 0.9})
    assert a.summary["scenario"]["payload"]["mass"] == 0.9
    assert _without(a.summary, "wall_time") == _without(b.summary, "wall_time")


def test_config_error_names_file_key_and_range():
    with pytest.raises(slung.ConfigError) as error:
        slung.simulate(HELIX, **{"payload.mass": -1})
    assert isinstance(error.value, ValueError)
    message = str(error.value)
    assert str(HELIX) in message and "payload.mass" in message and "--set" in message
    with pytest.raises(slung.ConfigError, match="payload.mass"):
        slung.load_scenario({"payload": {"mass": "heavy"}})
    with pytest.raises(slung.ConfigError, match="<dict>"):
        slung.load_scenario({"payload": {"mas": 1}})
    with pytest.raises(slung.ConfigError, match="no_such.yaml"):
        slung.load_scenario(ROOT / "no_such.yaml")


def test_simulation_error_carries_time_and_cause():
    # A step budget far too small for the flight: CVODE gives up (CV_TOO_MUCH_WORK).
    with pytest.raises(slung.SimulationError) as error:
        slung.simulate(HELIX, **{"simulation.max_steps": 1, "simulation.duration": 2})
    assert error.value.time >= 0.0 and error.value.time < 2.0
    assert error.value.cause and error.value.cause in str(error.value)
    assert f"{error.value.time:g}" in str(error.value) or "t =" in str(error.value)


def test_parallel_threads_give_identical_results():
    masses = [0.5, 0.75, 1.0, 0.5]
    results = [None] * len(masses)

    def fly(i):
        results[i] = slung.simulate(HELIX, **{"payload.mass": masses[i],
                                               "simulation.duration": 5})

    threads = [threading.Thread(target=fly, args=(i,)) for i in range(len(masses))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i, m in enumerate(masses):
        alone = slung.simulate(HELIX, **{"payload.mass": m, "simulation.duration": 5})
        assert _without(results[i].summary, "wall_time") == _without(alone.summary, "wall_time")
        for c in alone.columns:
            np.testing.assert_array_equal(results[i].log[c], alone.log[c])
    assert results[0].summary["iae"] == results[3].summary["iae"]
    assert results[0].summary["iae"] != results[2].summary["iae"]
