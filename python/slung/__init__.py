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
import pathlib

from . import _slung
from ._slung import *  # noqa: F401,F403  (the C++ classes and functions)
from ._slung import BuilderError, ConfigError, SimulationError

__all__ = [name for name in dir(_slung) if not name.startswith("_")] + [
    "Scenario", "SimulationResult", "load_scenario", "simulate", "certify", "design",
    "reproduce", "capacity"]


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
              "CertificateOptions", "LinearizationOptions", "SlidingModeGains",
              "SlidingModeDesign", "ShaperImpulses", "DisturbanceCompensation",
              "DisturbanceEstimatorParameters"):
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


def design(config, jobs=0):
    """The gain-schedule design of `slung design CONFIG` (docs/design.md), as a dict:
    "feasible", "evaluations", "start" and "designed" ({objective, max_abscissa, max_thrust,
    feasible}), the stages' statuses, "x"/"x_names" (the decision vector), "schedule" (a
    KnotGainSchedule) and "schedule_yaml", the bytes `slung design --out` writes (None when no
    feasible schedule was found: the CLI then writes nothing and exits 3), "controller" and,
    for a disturbance_adaptive design, "disturbance" (the designed
    DisturbanceEstimatorParameters; else None). Deterministic
    whatever `jobs` (threads per evaluation, 0: one per core). Raises ConfigError for a bad
    file."""
    return _slung._design(os.fspath(config), jobs)


def reproduce(cases=(), jobs=0, out=None, figures=False, design=True, designed_schedule=None,
              guarantees=True, conditions=True, condition_files=(), wind=True):
    """The paper's comparison of `slung reproduce` (docs/report.md): both controllers on the
    Table 3 cases named in `cases` (as --cases; empty: all four). Returns "cases" (per case
    eta, paper_eta, same_side_as_paper and each controller's IAE), "table3_csv" (the text of
    table3.csv) and "agreement" (cells on the same side of 1 as the paper, cells).

    With `out` (a directory), also writes the whole report there, the same files as
    `slung reproduce --out` with the same options, all or nothing (on an error `out` is left
    as it was), and returns their paths as "files". The keywords are the CLI's options:
    figures=False is --no-figures, design=False --no-design, designed_schedule
    --designed-schedule, guarantees=False --no-guarantees, conditions=False --no-conditions,
    condition_files --conditions, wind=False --no-wind. The default inputs (examples/) are
    looked for in the working directory, then in the source tree of a build-tree module.
    Raises ConfigError for a bad schedule or scenario, ValueError for an unknown case or
    contradictory options, OSError if a file cannot be written."""
    options = _slung.ReproductionJobOptions()
    options.cases = list(cases)
    options.jobs = jobs
    options.figures = figures
    options.design = design
    options.designed_schedule = os.fspath(designed_schedule) if designed_schedule else ""
    options.guarantees = guarantees
    options.conditions = conditions
    options.condition_files = [os.fspath(f) for f in condition_files]
    options.wind = wind
    # As the CLI's SOURCE/build*/bin/slung: this file is SOURCE/build*/python/slung/__init__.py.
    here = pathlib.Path(__file__).resolve().parents
    options.search_roots = ["."] + ([os.fspath(here[3])] if len(here) > 3 else [])
    return _slung._reproduce(options, os.fspath(out) if out else "")


def capacity(scenario, controllers=("var_param", "smc"), mass_min=0.05, mass_max=None,
             tolerance=0.01, check_points=3, max_error_growth=1.0, final_error=0.1,
             max_snatch_load=float("inf"), jobs=0, **overrides):
    """The payload capacity of `slung capacity SCENARIO` (docs/capacity.md): the largest
    payload mass each controller still carries through the scenario, by bisection. The
    keywords are the CLI's options (mass_min is --min, mass_max --max: None for the static
    hover bound); dotted overrides as in simulate(). Returns capacity.json's object (without
    its "slung" build stamp) plus "markdown" (capacity.md without its last line) and "table"
    (what the CLI prints). Raises ConfigError with the CLI's message for bad input."""
    scenario = load_scenario(scenario)
    if overrides:
        scenario = scenario.with_overrides(**overrides)
    options = _slung.CapacityOptions()
    options.controllers = list(controllers)
    options.mass_min = mass_min
    options.mass_max = float("nan") if mass_max is None else mass_max
    options.tolerance = tolerance
    options.check_points = check_points
    criteria = _slung.CapacityCriteria()
    criteria.max_error_growth = max_error_growth
    criteria.max_final_error = final_error
    criteria.max_peak_tension = max_snatch_load
    options.criteria = criteria
    options.jobs = jobs
    return _slung._capacity(scenario._handle, options)
