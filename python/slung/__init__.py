"""slung: a quadrotor carrying a cable-suspended payload of unknown mass, from Python.

Flights in one call::

    import slung
    scenario = slung.load_scenario("examples/scenarios/paper-helix-1kg.yaml")
    result = slung.simulate(scenario, **{"payload.mass": 0.8})
    result.log["x"], result.summary["iae"]["x"]

and the C++ framework underneath (DiagramBuilder, the blocks, Simulator, LeafSystem
subclasses in Python, linearisation, certificates). docs/python.md is the guide.
"""

import functools
import json
import os

from . import _slung
from ._slung import *  # noqa: F401,F403  (the C++ classes and functions)
from ._slung import ConfigError, SimulationError

__all__ = [name for name in dir(_slung) if not name.startswith("_")] + [
    "Scenario", "SimulationResult", "load_scenario", "simulate", "certify"]


def _keyword_init(cls):
    """Lets a parameter struct take its fields as keywords: HelixParameters(radius=2.0)."""
    plain = cls.__init__

    def __init__(self, **fields):
        plain(self)
        for key, value in fields.items():
            if not hasattr(self, key):
                raise TypeError(f"{cls.__name__} has no field '{key}'")
            setattr(self, key, value)

    __init__.__doc__ = plain.__doc__
    cls.__init__ = __init__
    return cls


for _name in ("SlungLoadParameters", "ControllerModel", "PositionGains", "AttitudeGains",
              "GeometricAttitudeControllerOptions", "MassEstimatorOptions", "DragParameters",
              "HelixParameters", "Waypoint", "DrydenParameters", "Gust", "StateSensorParameters",
              "SwingKalmanFilterParameters", "RotorConfiguration", "SimulatorConfig",
              "CertificateOptions", "LinearizationOptions"):
    _keyword_init(getattr(_slung, _name))


def _yaml_value(value):
    """A Python value as YAML text (JSON is YAML): numbers keep every digit."""
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        value = value.tolist()
    return json.dumps(value)


def _dotted(overrides):
    """Keyword overrides as (dotted key, YAML text): payload__mass=1 is "payload.mass"."""
    return [(key.replace("__", "."), _yaml_value(value)) for key, value in overrides.items()]


class Scenario:
    """A scenario read and checked, as `slung simulate` reads it (docs/scenarios.md)."""

    def __init__(self, handle):
        self._handle = handle

    @property
    def name(self):
        return self._handle.name

    @property
    def duration(self):
        return self._handle.duration

    @property
    def source(self):
        """The file (or "<dict>") and the overrides, as error messages name them."""
        return self._handle.source

    @property
    def overrides(self):
        return dict(self._handle.overrides)

    def resolved(self):
        """Every parameter the flight uses, as summary.json's "scenario" object."""
        return self._handle.resolved()

    def with_overrides(self, **overrides):
        """A new scenario with dotted keys set over this one (like --set KEY=VALUE)."""
        return Scenario(_slung._with_overrides(self._handle, _dotted(overrides)))

    def __repr__(self):
        return f"<slung.Scenario '{self.name}' from {self.source}>"


def load_scenario(source, base_directory="."):
    """Reads a scenario from a YAML file path or from a dict of the same keys.

    Raises ConfigError (a ValueError) naming the file (or "<dict>"), the key and the expected
    range. Relative paths in a dict (gain_schedule) resolve against `base_directory`.
    """
    if isinstance(source, Scenario):
        return source
    if isinstance(source, dict):
        text = json.dumps(source, default=lambda v: v.tolist() if hasattr(v, "tolist") else v)
        return Scenario(_slung._parse_scenario_text(text, "<dict>", str(base_directory)))
    return Scenario(_slung._load_scenario_file(os.fspath(source)))


class SimulationResult:
    """One flight: `log` (numpy arrays keyed by the trajectory.csv columns, "t" first) and
    `summary` (summary.json as a dict, with its numbers bit for bit)."""

    def __init__(self, flight, scenario):
        self._flight = flight
        self.scenario = scenario

    @functools.cached_property
    def log(self):
        return self._flight.log()

    @functools.cached_property
    def summary(self):
        return self._flight.summary()

    @property
    def columns(self):
        return self._flight.columns()

    @property
    def warnings(self):
        return list(self._flight.warnings)

    @property
    def wall_time(self):
        return self._flight.wall_time

    def table(self, columns=None):
        """The log as one 2-D array (a copy), columns in trajectory.csv order or as given."""
        import numpy
        names = columns or self.columns
        return numpy.column_stack([self.log[c] for c in names])

    def summary_json(self):
        return self._flight.summary_json()

    def __repr__(self):
        return (f"<slung.SimulationResult '{self.scenario.name}': "
                f"{len(self.log['t'])} samples, {len(self.columns)} columns>")


def simulate(scenario, **overrides):
    """Flies a scenario (a Scenario, a path or a dict) as `slung simulate` does.

    Overrides are dotted keys like the CLI's --set: simulate(s, **{"payload.mass": 1.2}) or
    simulate(s, payload__mass=1.2). The GIL is released while the flight integrates, so Python
    threads fly in parallel. Raises ConfigError for bad input and SimulationError (with
    `.time` and `.cause`) for a numerical failure.
    """
    scenario = load_scenario(scenario)
    if overrides:
        scenario = scenario.with_overrides(**overrides)
    return SimulationResult(_slung._fly(scenario._handle), scenario)


def certify(schedule, masses, **options):
    """The stability certificate of `slung verify` (A2 of eq. 70 at each payload mass): a dict
    with "pass", "masses" (eigenvalues, spectral abscissa, Routh-Hurwitz conditions, Lyapunov
    solution) and "text" (verify's report). `masses` is a list or a range "a:b:step"."""
    if isinstance(schedule, (str, os.PathLike)):
        schedule = _slung.LoadGainSchedule(os.fspath(schedule))
    if isinstance(masses, str):
        masses = _slung.ParseMassRange(masses)
    return _slung._certify(schedule, list(masses), _slung.CertificateOptions(**options))
