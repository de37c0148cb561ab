"""tethys: multibody tethered satellite systems in orbit, from Python.

The same scenarios, overrides, errors, results and figures as the ``tethys`` command line
(docs/scenario.md), on numpy and pandas::

    import tethys
    scenario = tethys.load("scenarios/stss-3body-stationkeeping.yaml",
                           overrides={"simulation.duration_s": 600,
                                      "links.*.tether.damping": 0.01})
    result = tethys.simulate(scenario)
    result.timeseries["tether.pitch_deg"].abs().max()
    result.summary["energy_drift_rel"]
    result.plot("out/study")

Override paths are those of ``tethys run --set``: links by name (``links.tether.tether.ea_n``),
by index from 0 (``links[2].rigid.mass_kg``) or all that have a section (``links.*.tether.damping``).
Bad input raises :class:`ScenarioError` with the file, line, column and key, before any work.
Studies over many runs: :mod:`tethys.sweep` (Dask).
"""
from __future__ import annotations

import datetime
import json
import math
import os
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy as np

from . import _core

__all__ = ["ScenarioError", "WriteError", "Scenario", "Model", "Result", "RunState", "load",
           "from_dict", "simulate", "__version__"]
__version__ = _core.__version__

#: A scenario's error: ``location`` ("file:line:column" or "--set PATH=VALUE"), ``file``,
#: ``line`` and ``column`` (0 when the location has none), ``key`` (the dotted key path) and
#: ``message``. A subclass of ValueError.
ScenarioError = _core.ScenarioError
#: The results could not be written (a full disk, a removed directory). A subclass of OSError.
WriteError = _core.WriteError

OverridesLike = Optional[Mapping[str, Any]]
PathLike = Union[str, "os.PathLike[str]"]


#: The most values (numbers, strings, lists, mappings) a scenario's data or an override holds:
#: data that shares its lists (an alias bomb built in Python) is refused before it is expanded.
MAX_VALUES = 1_000_000


def _value_text(what: str, value: Any) -> str:
    """A value (an override's, or a whole scenario's) as the YAML (JSON) text the scenario reader
    takes; ``what`` names it in errors."""
    return json.dumps(_plain(value, what, budget=[MAX_VALUES]), allow_nan=False)


def _override_strings(overrides: OverridesLike) -> list[str]:
    if overrides is None:
        return []
    if not isinstance(overrides, Mapping):
        raise TypeError("overrides: expected a mapping {path: value}, e.g. "
                        "{'simulation.duration_s': 600}")
    out = []
    for path, value in overrides.items():
        if not isinstance(path, str) or not path or "=" in path or "\n" in path:
            raise ValueError(f"override path {path!r}: expected a dotted path such as "
                             "'links.tether.tether.damping' (no '=' or newline)")
        out.append(path + "=" + _value_text(f"override {path!r}", value))
    return out


class Scenario:
    """A scenario: a file (or a dict) and the overrides applied to it. Immutable: ``with_overrides``
    gives a new one. Read and checked when made (ScenarioError on bad input)."""

    def __init__(self, _source: tuple, overrides: OverridesLike = None):
        strings = _override_strings(overrides)
        self._source = _source  # ("file", path) or ("text", yaml_text, label)
        self._overrides = dict(overrides or {})
        if _source[0] == "file":
            self._core = _core.load(_source[1], strings)
        else:
            self._core = _core.parse(_source[1], _source[2], strings)
        # every check of the system now (ScenarioError), not at the run; compile() reuses it
        self._compiled = _core.Model(self._core)

    @property
    def name(self) -> str:
        """The scenario's name (its output directory is out/<name>)."""
        return self._core.name

    @property
    def source(self) -> str:
        """The file the scenario was read from (or "<dict>")."""
        return self._core.source

    @property
    def overrides(self) -> dict:
        """The overrides applied, {path: value}."""
        return dict(self._overrides)

    @property
    def duration_s(self) -> float:
        """The simulated duration [s]."""
        return self._core.duration_s

    def with_overrides(self, overrides: Mapping[str, Any]) -> "Scenario":
        """The same scenario with more overrides (later ones win)."""
        merged = dict(self._overrides)
        merged.update(overrides)
        return Scenario(self._source, merged)

    def compile(self) -> "Model":
        """The compiled model (ScenarioError if the system is not valid)."""
        return Model(self)

    def __repr__(self) -> str:
        return f"tethys.Scenario({self.name!r} from {self.source!r}, overrides={self._overrides!r})"


def load(path: PathLike, overrides: OverridesLike = None) -> Scenario:
    """Reads a scenario file (docs/scenario.md) with overrides {path: value}, as
    ``tethys run FILE --set PATH=VALUE``. Raises ScenarioError (file:line:column and key)."""
    return Scenario(("file", _path_argument(path, "load: path")), overrides)


def _path_argument(path: PathLike, what: str) -> str:
    """A file or directory name from the caller: str or os.PathLike, non-empty, no NUL (which
    the C++ side would cut the name at)."""
    path = os.fspath(path)
    if not isinstance(path, str):
        raise TypeError(f"{what}: a str or os.PathLike, not bytes")
    if not path or "\0" in path:
        raise ValueError(f"{what}: {path!r} is not a usable path (empty, or a NUL in it)")
    return path


def from_dict(spec: Mapping[str, Any], overrides: OverridesLike = None,
              source: str = "<dict>") -> Scenario:
    """A scenario from Python data with the schema of a scenario file (docs/scenario.md):
    {"orbit": {...}, "links": [...], "simulation": {...}}. Errors name ``source`` and the key."""
    if not isinstance(spec, Mapping):
        raise TypeError("from_dict: expected a mapping with orbit, links and simulation")
    if not isinstance(source, str) or "\n" in source or "\0" in source:
        raise ValueError("from_dict: source is a one-line label")
    text = _value_text(f"from_dict({source!r})", spec)
    return Scenario(("text", text, source), overrides)


def _utc_text(when: Union[datetime.date, datetime.datetime]) -> str:
    """A date or a date and time as the epoch's ISO 8601 UTC text (naive times are UTC, as a
    YAML timestamp without a zone is)."""
    if not isinstance(when, datetime.datetime):
        return f"{when.isoformat()}T00:00:00Z"
    if when.tzinfo is not None:
        when = when.astimezone(datetime.timezone.utc).replace(tzinfo=None)
    fraction = f".{when.microsecond:06d}" if when.microsecond else ""
    return when.strftime("%Y-%m-%dT%H:%M:%S") + fraction + "Z"


def _plain(value: Any, what: str = "value", path: str = "", budget: Optional[list] = None) -> Any:
    """A spec or a value as plain JSON data: numpy scalars and arrays as Python numbers and lists,
    dates and datetimes (PyYAML's reading of an unquoted epoch) as ISO 8601 UTC text. Anything
    else is refused, naming ``what`` and the path inside it, and so is data of more than
    budget[0] values."""
    where = f"{what}" + (f" at {path!r}" if path else "")
    if budget is None:
        budget = [MAX_VALUES]
    budget[0] -= 1
    if budget[0] < 0:
        raise ValueError(f"{what}: more than {MAX_VALUES} values (a scenario has at most a "
                         "megabyte of text)")
    if isinstance(value, Mapping):
        if not all(isinstance(k, str) for k in value):
            raise ValueError(f"{where}: keys are strings, got {list(value)!r}")
        return {k: _plain(v, what, f"{path}.{k}" if path else k, budget)
                for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v, what, f"{path}[{i}]", budget) for i, v in enumerate(value)]
    if isinstance(value, np.ndarray):
        if value.size > MAX_VALUES:
            raise ValueError(f"{where}: more than {MAX_VALUES} values")
        return _plain(value.tolist(), what, path, budget)
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, (datetime.date, datetime.datetime)):
        return _utc_text(value)
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"{where}: {value!r} is not a finite number")
    if value is None or isinstance(value, (str, bool, int, float)):
        return value
    raise ValueError(f"{where}: the value {value!r} is not a number, a string, a bool, a date, "
                     f"or a list or mapping of those")


class Model:
    """A compiled scenario: its state layout, the state derivative on numpy arrays, and what
    ``tethys check`` reports."""

    def __init__(self, scenario: Scenario):
        self.scenario = scenario
        self._core = scenario._compiled

    name = property(lambda self: self._core.name, doc="The system's name.")
    state_size = property(lambda self: self._core.state_size, doc="Length of the state vector.")
    dof = property(lambda self: self._core.dof, doc="Degrees of freedom (generalized speeds).")
    orbit_period_s = property(lambda self: self._core.orbit_period_s,
                              doc="Period of the reference orbit [s].")
    columns = property(lambda self: list(self._core.columns),
                       doc="The output columns (those of timeseries.csv), in order.")
    units = property(lambda self: list(self._core.units), doc="Each column's unit.")
    link_names = property(lambda self: list(self._core.link_names), doc="The links, root first.")

    def initial_state(self) -> np.ndarray:
        """The scenario's initial state y(0) (a new float64 array of state_size)."""
        return self._core.initial_state()

    def derivative(self, t: float, y: Sequence[float], out: Optional[np.ndarray] = None
                   ) -> np.ndarray:
        """dy/dt at (t [s], y): the C++ evaluation. ``out``, a contiguous float64 array of
        state_size, receives it without an allocation (returned). ValueError if y is not
        finite or has the wrong size."""
        return self._core.derivative(float(t), y, out)

    def output_row(self, t: float, y: Sequence[float]) -> np.ndarray:
        """The output columns at (t, y): one row of timeseries.csv."""
        return self._core.output_row(float(t), y)

    def modes(self, t: float = 0.0, y: Optional[Sequence[float]] = None) -> dict:
        """The state derivative linearized at (t, y) (default: the initial state) in coordinates
        relative to the local orbital frame, and its natural modes (docs/theory.md 12; what
        ``tethys modes`` prints): {"A": the Jacobian (numpy), "names": the coordinates, "nq",
        "na", "rates": dz/dt at the state (zero at a relative equilibrium), "modes": [{
        "eigenvalue", "frequency_rad_s", "growth_rate_1_s", "damping_ratio", "participation",
        "dominant", "shape"}] sorted by frequency}."""
        state = self.initial_state() if y is None else y
        return self._core.linearize(float(t), state)

    def equilibria(self, starts: int = 200, seed: int = 1, t: float = 0.0,
                   y: Optional[Sequence[float]] = None) -> dict:
        """The relative equilibria in the local orbital frame found from y (default: the
        initial state) and ``starts`` random starts (docs/theory.md 12.4): the document
        ``tethys equilibria -o`` writes to equilibria.json, {"equilibria": [{"configuration":
        {"station.pitch_deg": ..., "tether.long1_m": ...}, "starts", "residual_over_n2",
        "largest_residual_coordinate", "iterations", "neutral_directions", "unstable_modes",
        "stable", "max_growth_rate_1_s", "run_with": the --set arguments of a run there}],
        stable first, "starts", "seed", "not_converged", ...}, each equilibrium with "y", its
        state (numpy)."""
        if isinstance(starts, bool) or not isinstance(starts, int):
            raise TypeError("starts must be an int")
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0 or seed >= 2**64:
            raise ValueError("seed must be an int in [0, 2**64)")
        state = self.initial_state() if y is None else y
        return self._core.equilibria(float(t), state, starts, seed)

    def check(self) -> dict:
        """What ``tethys check`` prints, as a dict: orbit, links with their masses and
        coordinates, degrees of freedom, static equilibrium and time-scale estimates, and the
        simulation settings."""
        return self._core.check()

    def __repr__(self) -> str:
        return f"tethys.Model({self.name!r}, {len(self.link_names)} links, dof={self.dof})"


class RunState:
    """Where a completed run stands (its state.json, docs/scenario.md "Continuing a run"): give it
    to ``simulate(..., initial_state=...)`` to continue the run to a later end time (to the bit
    with the explicit methods). ``t_s`` is the time it reached, ``state`` the state vector there
    and ``names`` its entries' names; ``text`` is the file's content, ``save(path)`` writes it
    and ``RunState.load(path)`` reads one (a ``tethys run`` folder's state.json too)."""

    def __init__(self, text: str):
        if not isinstance(text, str):
            raise TypeError("RunState: the text of a state.json")
        self.text = text
        data = json.loads(text)
        if not isinstance(data, dict) or data.get("format") != "tethys state":
            raise ValueError("RunState: not a tethys state file")
        self.t_s = float(data["t_s"])
        self.state = np.asarray(data["state"], dtype=float)
        self.names = list(data["state_names"])

    @classmethod
    def load(cls, path: PathLike) -> "RunState":
        p = _path_argument(path, "RunState.load: path")
        if os.path.isdir(p):
            p = os.path.join(p, "state.json")
        with open(p, encoding="utf-8") as f:
            if os.fstat(f.fileno()).st_size > _MAX_STATE_FILE_BYTES:
                raise ValueError(f"RunState.load: {p} is larger than 256 MiB: not a state file")
            return cls(f.read())

    def save(self, path: PathLike) -> None:
        with open(_path_argument(path, "RunState.save: path"), "w", encoding="utf-8") as f:
            f.write(self.text)

    def __repr__(self) -> str:
        return f"tethys.RunState(t = {self.t_s} s, {len(self.state)} entries)"


#: The largest state file read (as the program's kMaxStateFileBytes).
_MAX_STATE_FILE_BYTES = 256 << 20


class Result:
    """One run: ``timeseries`` (pandas DataFrame, the columns of timeseries.csv), ``summary``
    (the dict of summary.json), ``ok`` and ``error`` (why the run stopped part way), ``out_dir``
    where it was written (or None), and ``final_state`` (a :class:`RunState` to continue it
    from, or None unless it reached its end)."""

    def __init__(self, raw: dict, out_dir: Optional[str]):
        import pandas as pd
        self.timeseries = pd.DataFrame(raw["data"], columns=list(raw["columns"]))
        self.summary = json.loads(raw["summary"])
        self.ok = bool(raw["ok"])
        self.error = raw["error"]
        self.out_dir = out_dir
        self.final_state = RunState(raw["state_json"]) if raw["state_json"] is not None else None

    def plot(self, out_dir: Optional[PathLike] = None) -> list[str]:
        """Writes the figures of ``tethys plot`` (attitude, vibration, tension, invariants, and
        control and environment where they apply) into out_dir (default: where the run was
        written); returns their paths."""
        from . import _plot_run
        target = os.fspath(out_dir) if out_dir is not None else self.out_dir
        if target is None:
            raise ValueError("plot: give a directory (the run was not written to one)")
        os.makedirs(target, exist_ok=True)
        header = list(self.timeseries.columns)
        columns = {name: self.timeseries[name].to_numpy() for name in header}
        files = _plot_run.plot_all(target, header, columns, self.summary)
        return [os.path.join(target, f) for f in files]

    def geometry(self):
        """The run's geometry.bin (docs/scenario.md "Geometry") as :class:`tethys.geometry.Geometry`;
        the run must have been written to a directory (``out_dir``)."""
        from . import geometry
        if self.out_dir is None:
            raise ValueError("geometry: the run was not written to a directory (give out_dir)")
        return geometry.read(self.out_dir)

    def __repr__(self) -> str:
        status = self.summary.get("status")
        return (f"tethys.Result({self.summary.get('name')!r}, {status}, "
                f"{len(self.timeseries)} rows to t = {self.summary.get('t_end_s')} s)")


LinkStates = list  # of dicts, one per link (see simulate)


def simulate(scenario: Union[Scenario, Model, PathLike], *, overrides: OverridesLike = None,
             duration_s: Optional[float] = None, out_dir: Optional[PathLike] = None,
             loads: Optional[Callable[[float, LinkStates], Optional[dict]]] = None,
             control: Optional[Callable[[float, LinkStates], Optional[dict]]] = None,
             time_limit_s: Optional[float] = None,
             initial_state: Optional[RunState] = None) -> Result:
    """Runs a scenario (a Scenario, a compiled Model, or a file path) and returns its Result.

    overrides, duration_s: applied to the scenario first (as ``--set``; duration_s is
        ``simulation.duration_s``).
    out_dir: also write timeseries.csv, geometry.bin and summary.json there, as ``tethys run``
        does (the directory is created; files of an earlier run there are replaced);
        ``result.geometry()`` then reads the geometry.
    loads(t, links) -> {link name: {"force_n": [3], "point_B_m": [3], "torque_B_nm": [3],
        "distributed_n_m": [3]}}: the user's loads (P axes unless _B), added to the scenario's.
    control(t, links) -> {link name: {"reel_rate_m_s", "reel_force_n", "reel_wraps",
        "offset_B_m", "current_a", "thrust_n", "attitude_deg"}}: commands for the scenario's
        controlled reels (a capstan brake's are its wraps), attachments, currents, thrusters
        ({thruster name: N}) and attitude holds ([pitch, roll, yaw] in the hold's frame)
        (docs/theory.md 5, 11.5); keys left out keep the scenario's law or profile.
    time_limit_s: a wall-clock limit [s]: past it the run stops at its next step, with the
        rows up to then (``result.ok`` False, ``result.error`` says so). A callback that never
        returns is not stopped by it.
    initial_state: a completed run's ``result.final_state`` (or ``RunState.load(DIR)``): the
        run continues from it to the scenario's end time, counted from t = 0 (docs/scenario.md
        "Continuing a run"); the first row is the saved run's last. ValueError if it does not
        fit (another model or structure, settings, events, a duration not after its end).
    ``links`` is a list with a dict per link: name, kind, mass_kg, attitude (body to P),
    origin_m, origin_rel_m, velocity_m_s, velocity_rel_m_s, angular_velocity_B_rad_s, and for a
    tether length_m, length_rate_m_s, pitch_rad, roll_rad and their rates; a tether with a
    current in a magnetic field has also emf_v (its motional EMF, root to tip) and
    magnetic_field_t (the mean field along it, P axes), known before the current acts
    (docs/theory.md 11.5).

    Python callbacks run at every evaluation of the state derivative, with the interpreter's
    lock: some microseconds an evaluation (docs/performance/python.md); a law written in C++
    (``ControlFunction``, docs/theory.md 5) runs at full speed. An exception raised in a
    callback stops the run and is raised here. Ctrl-C stops the run at its next step
    (KeyboardInterrupt; with out_dir, summary.json says "interrupted").

    A run that stops part way (a slack tether without a tension-only model, an integrator
    failure) is not an exception: ``result.ok`` is False and ``result.error`` says why, with
    the rows up to then.
    """
    extra = dict(overrides or {})
    if duration_s is not None:
        extra["simulation.duration_s"] = duration_s
    if isinstance(scenario, Model):
        model = scenario if not extra else scenario.scenario.with_overrides(extra).compile()
    elif isinstance(scenario, Scenario):
        model = (scenario.with_overrides(extra) if extra else scenario).compile()
    else:
        model = load(scenario, extra).compile()
    for name, fn in (("loads", loads), ("control", control)):
        if fn is not None and not callable(fn):
            raise TypeError(f"simulate: {name} must be callable (t, links) -> dict")
    target = None if out_dir is None else _path_argument(out_dir, "simulate: out_dir")
    limit = 0.0
    if time_limit_s is not None:
        if (isinstance(time_limit_s, bool) or not isinstance(time_limit_s, (int, float))
                or not 0 < time_limit_s < math.inf):
            raise ValueError("simulate: time_limit_s must be a positive number of seconds")
        limit = float(time_limit_s)
    if initial_state is not None and not isinstance(initial_state, RunState):
        raise TypeError("simulate: initial_state must be a tethys.RunState (result.final_state)")
    raw = _core.simulate(model._core, target, loads, control, model.scenario.source, limit,
                         None if initial_state is None else initial_state.text)
    return Result(raw, target)
