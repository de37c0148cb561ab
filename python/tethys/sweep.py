"""Parameter sweeps and Monte Carlo studies of tethys runs, on Dask.

A study is a scenario, the overrides every run shares, the runs' own overrides (a grid over
override paths, or N samples of dispersions), and per-run metrics reduced from the time series.
It runs on a Dask LocalCluster sized to this machine unless given a client or a scheduler's
address, and writes its table as the runs finish, so that an interrupted study resumes where it
stopped::

    from tethys import sweep
    table = sweep.run({
        "scenario": "scenarios/stss-3body-deployment.yaml",
        "overrides": {"simulation.duration_s": 3000},
        "grid": {"links.subsatellite.rigid.mass_kg": [250, 500, 1000]},
        "metrics": {"max_pitch_deg": {"column": "tether.pitch_deg", "reduce": "absmax"}},
    }, output="out/mass-study")

or, for people who don't write Python, ``python3 -m tethys.sweep STUDY.yaml -o DIR``. The study
file's keys are those of the dict above (docs/python.md): ``scenario`` (a path, relative to the
study file), ``overrides``, ``grid`` {path: [values]} or ``monte_carlo`` {samples, seed,
dispersions {path: {normal: {mean, std}} or {uniform: {low, high}}}}, ``metrics`` {name:
{column, reduce}} with reduce one of max, min, mean, absmax, initial, final, integral (over
time), time_nonzero (the time a column is nonzero, e.g. a tether's slack flag), and
``timeseries`` (true: each run's timeseries.csv and summary.json in DIR/runs/run-NNNNN; the
workers must share the file system), and ``loads`` and ``control``: tethys.simulate's callbacks
for every run, as "module:function" (imported on each worker) or, in Python, a function (pickled
to the workers). In Python a metric may also be a function of the tethys.Result returning a
number. Where a LocalCluster is started, the script that calls run must keep it under
``if __name__ == "__main__":`` (the workers import the main script again: without the guard the
study is refused within seconds) and be a file (not standard input).

Each run is a row: ``run`` (its index), the overrides that made it, the metrics, ``status``
(completed, stopped, or error), ``error`` (why, or empty), ``t_end_s`` and ``wall_time_s``. A
run that fails (a slack tether, a parameter the scenario refuses) is a row with its error, not
a lost study; a run that stopped part way has NaN metrics (a reduction over part of the run is
not the run's), its t_end_s says how far it got; a worker that dies is replaced by Dask and its
run done again. The table goes to DIR/results.csv as rows arrive and, at the end, sorted, to DIR/results.csv and DIR/results.nc
(NetCDF through xarray: each column a variable along ``run``, with its unit and the study's
definition as attributes).
"""
from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import re
import sys
import time
from typing import Any, Callable, Mapping, Optional, Union

import numpy as np

import tethys

__all__ = ["StudyError", "Study", "run", "grid_runs", "monte_carlo_runs", "main"]

REDUCTIONS = ("max", "min", "mean", "absmax", "initial", "final", "integral", "time_nonzero")
FIXED_COLUMNS = ("run", "status", "error", "t_end_s", "wall_time_s")
RESULTS_CSV, RESULTS_NC, STUDY_JSON = "results.csv", "results.nc", "study.json"
MAX_RUNS = 1_000_000


class StudyError(ValueError):
    """A study that cannot start: what is wrong, and where (the study's key)."""


def _fail(where: str, message: str):
    raise StudyError(f"{where}: {message}")


class Study:
    """A checked study definition (see the module's documentation for the keys). Made from a
    dict or a study file; every problem is a StudyError (or the scenario's ScenarioError) here,
    before any run."""

    def __init__(self, definition: Mapping[str, Any], base_dir: str = ".", label: str = "study"):
        if not isinstance(definition, Mapping):
            _fail(label, "a study is a mapping with scenario, grid or monte_carlo, and metrics")
        known = {"scenario", "overrides", "grid", "monte_carlo", "metrics", "timeseries",
                 "loads", "control"}
        for key in definition:
            if key not in known:
                _fail(f"{label}: {key!r}", f"unknown key (valid keys: {', '.join(sorted(known))})")
        self.label = label
        path = definition.get("scenario")
        if not isinstance(path, str) or not path:
            _fail(f"{label}: 'scenario'", "the path of a scenario file")
        self.scenario_path = path if os.path.isabs(path) else os.path.join(base_dir, path)
        self.overrides = dict(definition.get("overrides") or {})
        base = tethys.load(self.scenario_path, self.overrides)  # ScenarioError, located
        with open(self.scenario_path, "rb") as f:
            self.scenario_text = f.read().decode("utf-8")
        # Python callbacks of every run (tethys.simulate's loads= and control=): a function
        # (pickled to the workers) or "module:function" (imported there).
        self.callbacks = {k: _check_callback(definition[k], f"{label}: {k!r}")
                          for k in ("loads", "control") if definition.get(k) is not None}
        self.timeseries = definition.get("timeseries", False)
        if not isinstance(self.timeseries, bool):
            _fail(f"{label}: 'timeseries'", "true or false")
        has_grid, has_mc = "grid" in definition, "monte_carlo" in definition
        if has_grid == has_mc:
            _fail(label, "give one of 'grid' (a table of values) and 'monte_carlo' (dispersions)")
        if has_grid:
            self.kind = "grid"
            self.grid = _check_grid(definition["grid"], f"{label}: 'grid'")
            self.runs = grid_runs(self.grid)
        else:
            self.kind = "monte_carlo"
            mc = definition["monte_carlo"]
            self.samples, self.seed, self.dispersions = _check_monte_carlo(
                mc, f"{label}: 'monte_carlo'")
            self.runs = monte_carlo_runs(self.dispersions, self.samples, self.seed)
        self.parameters = list(self.runs[0].keys()) if self.runs else []
        model = base.compile()
        self.metrics = _check_metrics(definition.get("metrics") or {}, model, f"{label}: 'metrics'")
        for name in self.metrics:
            if name in self.parameters:
                _fail(f"{label}: 'metrics': {name!r}", "has the name of one of the runs' overrides")
        self.units = dict(zip(model.columns, model.units))
        # Every override path, before any run: a path that does not exist is refused here. A
        # value may be refused in some runs (a row with its error), not in all of them.
        for path in self.parameters:
            values = self.grid[path] if self.kind == "grid" else [r[path] for r in self.runs[:20]]
            first_error = None
            for v in values:
                try:
                    base.with_overrides({path: v})
                    break
                except tethys.ScenarioError as e:
                    first_error = first_error or e
            else:
                _fail(f"{label}: {self.kind}: {path!r}",
                      f"refused with every value tried: {first_error}")

    def definition(self) -> dict:
        """The study as data (what study.json holds, and what identifies it on resume)."""
        d = {"scenario": self.scenario_path, "scenario_sha256":
             hashlib.sha256(self.scenario_text.encode()).hexdigest(),
             "overrides": self.overrides, "kind": self.kind, "parameters": self.parameters,
             "metrics": {k: (v if isinstance(v, dict) else f"python:{getattr(v, '__name__', v)}")
                         for k, v in self.metrics.items()},
             "timeseries": self.timeseries, "runs": len(self.runs), "version": tethys.__version__}
        if self.callbacks:  # (absent otherwise: the fingerprints of earlier studies hold)
            d["callbacks"] = {k: _callback_name(v) for k, v in self.callbacks.items()}
        if self.kind == "grid":
            d["grid"] = self.grid
        else:
            d["monte_carlo"] = {"samples": self.samples, "seed": self.seed,
                                "dispersions": self.dispersions}
        return json.loads(json.dumps(d))

    def fingerprint(self) -> str:
        d = self.definition()
        d.pop("version")
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16]


def _check_callback(value: Any, where: str):
    """A study's loads or control: a callable, or "module:function" resolved now (so that a
    wrong name is refused before any run) and again on each worker."""
    if not callable(value) and not (
            isinstance(value, str) and re.fullmatch(r"[A-Za-z_][\w.]*:[A-Za-z_]\w*", value)):
        _fail(where, f"{value!r} is not a function or a 'module:function' name")
    _resolve_callback(value, where)
    return value


def _resolve_callback(value, where: str = "callback"):
    import importlib
    if callable(value):
        return value
    module, _, name = value.partition(":")
    try:
        function = getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as e:
        _fail(where, f"cannot import {value!r}: {e}")
    if not callable(function):
        _fail(where, f"{value!r} is not a function")
    return function


def _callback_name(value) -> str:
    if isinstance(value, str):
        return value
    return f"python:{getattr(value, '__module__', '?')}.{getattr(value, '__qualname__', value)}"


def _check_path(path: Any, where: str) -> str:
    if not isinstance(path, str) or not path or "=" in path or "\n" in path:
        _fail(where, f"{path!r} is not an override path such as 'links.tether.tether.damping'")
    return path


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        _fail(where, f"{value!r} is not a number")
    if not math.isfinite(float(value)):
        _fail(where, f"{value!r} is not finite")
    return float(value)


def _check_grid(grid: Any, where: str) -> dict:
    if not isinstance(grid, Mapping) or not grid:
        _fail(where, "a mapping {override path: [values]}")
    out, total = {}, 1
    for path, values in grid.items():
        _check_path(path, where)
        if isinstance(values, (str, bytes)) or not hasattr(values, "__len__") or len(values) == 0:
            _fail(f"{where}: {path!r}", "a non-empty list of values")
        out[path] = [v.item() if isinstance(v, np.generic) else v for v in values]
        total *= len(values)
        if total > MAX_RUNS:
            _fail(where, f"more than {MAX_RUNS} runs")
    return out


def grid_runs(grid: Mapping[str, list]) -> list[dict]:
    """Every combination of the grid's values, the last path varying fastest."""
    runs = [{}]
    for path, values in grid.items():
        runs = [dict(r, **{path: v}) for r in runs for v in values]
    return runs


DISTRIBUTIONS = {"normal": ("mean", "std"), "uniform": ("low", "high")}


def _check_monte_carlo(mc: Any, where: str):
    if not isinstance(mc, Mapping):
        _fail(where, "a mapping with samples, seed and dispersions")
    for key in mc:
        if key not in ("samples", "seed", "dispersions"):
            _fail(f"{where}: {key!r}", "unknown key (valid keys: samples, seed, dispersions)")
    samples, seed = mc.get("samples"), mc.get("seed")
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or \
            not 1 <= samples <= MAX_RUNS:
        _fail(f"{where}: 'samples'", f"a whole number of runs in [1, {MAX_RUNS}]")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        _fail(f"{where}: 'seed'", "a whole number >= 0 (the samples depend on it and on the run "
                                  "index only)")
    dispersions = mc.get("dispersions")
    if not isinstance(dispersions, Mapping) or not dispersions:
        _fail(f"{where}: 'dispersions'", "a mapping {override path: {normal: {mean, std}}}")
    out = {}
    for path, d in dispersions.items():
        here = f"{where}: 'dispersions': {path!r}"
        _check_path(path, here)
        if not isinstance(d, Mapping) or len(d) != 1 or next(iter(d)) not in DISTRIBUTIONS:
            _fail(here, "one distribution: {normal: {mean, std}} or {uniform: {low, high}}")
        (name, params), = d.items()
        needed = DISTRIBUTIONS[name]
        if not isinstance(params, Mapping) or set(params) != set(needed):
            _fail(f"{here}: {name!r}", f"needs exactly {' and '.join(needed)}")
        p = {k: _number(params[k], f"{here}: {name}.{k}") for k in needed}
        if name == "normal" and p["std"] < 0:
            _fail(f"{here}: normal.std", "must be >= 0")
        if name == "uniform" and not p["low"] <= p["high"]:
            _fail(f"{here}: uniform", "needs low <= high")
        out[path] = {name: p}
    return int(samples), int(seed), out


def monte_carlo_runs(dispersions: Mapping[str, dict], samples: int, seed: int) -> list[dict]:
    """N samples: run i draws from its own generator, seeded by (seed, i), the paths in sorted
    order, so its sample depends on neither the number of runs nor the workers."""
    runs = []
    for i in range(samples):
        rng = np.random.default_rng([seed, i])
        r = {}
        for path in sorted(dispersions):
            (name, p), = dispersions[path].items()
            r[path] = float(rng.normal(p["mean"], p["std"]) if name == "normal"
                            else rng.uniform(p["low"], p["high"]))
        runs.append({path: r[path] for path in dispersions})
    return runs


def _check_metrics(metrics: Any, model: "tethys.Model", where: str) -> dict:
    if not isinstance(metrics, Mapping):
        _fail(where, "a mapping {name: {column, reduce}}")
    out = {}
    for name, m in metrics.items():
        here = f"{where}: {name!r}"
        if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z][A-Za-z0-9_.-]{0,63}", name) \
                or name in FIXED_COLUMNS:
            _fail(here, "a metric's name is 1 to 64 letters, digits, '_', '.' or '-' starting "
                        f"with a letter, other than {', '.join(FIXED_COLUMNS)}")
        if callable(m):
            out[name] = m
            continue
        if not isinstance(m, Mapping) or set(m) != {"column", "reduce"}:
            _fail(here, "{column: NAME, reduce: HOW} or (in Python) a function of the Result")
        if m["column"] not in model.columns:
            _fail(f"{here}: column", f"no column {m['column']!r} in the runs' time series "
                                     f"(e.g. {', '.join(model.columns[2:6])})")
        if m["reduce"] not in REDUCTIONS:
            _fail(f"{here}: reduce", f"{m['reduce']!r} is not one of {', '.join(REDUCTIONS)}")
        out[name] = {"column": m["column"], "reduce": m["reduce"]}
    return out


def reduce_column(t: np.ndarray, x: np.ndarray, how: str) -> float:
    """One number from a column x(t) (see REDUCTIONS); NaN for a run without rows."""
    if len(x) == 0:
        return math.nan
    if how == "max":
        return float(np.max(x))
    if how == "min":
        return float(np.min(x))
    if how == "mean":
        return float(np.mean(x))
    if how == "absmax":
        return float(np.max(np.abs(x)))
    if how == "initial":
        return float(x[0])
    if how == "final":
        return float(x[-1])
    if how == "integral":
        return float(np.sum(0.5 * (x[1:] + x[:-1]) * np.diff(t)))
    if how == "time_nonzero":  # each interval counted by its start's value
        return float(np.sum(np.diff(t) * (x[:-1] != 0)))
    raise ValueError(how)


def run_one(scenario_text: str, scenario_label: str, overrides: dict, run_overrides: dict,
            metrics: dict, run_dir: Optional[str], callbacks: Optional[dict] = None) -> dict:
    """One run of a study, as its row (what a Dask worker executes). Never raises for the run's
    own failures: they are the row's status and error."""
    row: dict = {"status": "error", "error": "", "t_end_s": math.nan, "wall_time_s": math.nan}
    start = time.perf_counter()
    try:
        merged = dict(overrides)
        merged.update(run_overrides)
        scenario = tethys.Scenario(("text", scenario_text, scenario_label), merged)
        laws = {k: _resolve_callback(v, k) for k, v in (callbacks or {}).items()}
        result = tethys.simulate(scenario, out_dir=run_dir, **laws)
        ts = result.timeseries
        t = ts["time_s"].to_numpy()
        # A run that stopped part way has no metrics (NaN, below): a reduction over part of it
        # is not the run's (t_end_s says how far it got).
        for name, m in (metrics.items() if result.ok else ()):
            row[name] = (float(m(result)) if callable(m)
                         else reduce_column(t, ts[m["column"]].to_numpy(), m["reduce"]))
        row["status"] = "completed" if result.ok else "stopped"
        row["error"] = result.error
        row["t_end_s"] = float(result.summary["t_end_s"])
    except Exception as e:  # (the run's own failure, or the user's metric function's)
        row["error"] = f"{type(e).__name__}: {e}"
    for name in metrics:
        row.setdefault(name, math.nan)
    row["wall_time_s"] = time.perf_counter() - start
    return row


def _results_columns(study: Study) -> list[str]:
    return ["run"] + study.parameters + list(study.metrics) + list(FIXED_COLUMNS[1:])


def _open_output(study: Study, output: str, restart: bool):
    """The output directory: new, or holding this study's earlier rows (resume). Returns the
    runs already done {index: row}."""
    import pandas as pd
    os.makedirs(output, exist_ok=True)
    study_file = os.path.join(output, STUDY_JSON)
    csv = os.path.join(output, RESULTS_CSV)
    fingerprint = study.fingerprint()
    done = {}
    if os.path.exists(study_file) and not restart:
        with open(study_file) as f:
            earlier = json.load(f)
        if earlier.get("fingerprint") != fingerprint:
            _fail(output, "holds the results of another study (a different scenario, runs or "
                          "metrics): use a new directory, or restart=True (--restart) to replace them")
        if os.path.exists(csv):
            table = pd.read_csv(csv, keep_default_na=False, na_values=["nan"])
            for record in table.to_dict("records"):
                done[int(record["run"])] = record
    elif os.path.exists(csv) and not os.path.exists(study_file) and not restart:
        _fail(output, f"has a {RESULTS_CSV} of no known study: use a new directory or restart")
    definition = study.definition()
    definition["fingerprint"] = fingerprint
    _write_atomic(study_file, json.dumps(definition, indent=2) + "\n")
    if restart or not done:
        _write_atomic(csv, ",".join(_results_columns(study)) + "\n")
    return done


def _write_atomic(path: str, text: str):
    tmp = path + ".partial"
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _csv_field(value: Any) -> str:
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else "nan"
    text = str(value)
    if any(c in text for c in ',"\n\r'):
        return '"' + text.replace('"', '""').replace("\n", " ").replace("\r", " ") + '"'
    return text


class _Progress:
    def __init__(self, total: int, done: int, enabled: bool):
        self.total, self.count, self.enabled = total, done, enabled
        self.start = time.monotonic()

    def update(self, failed: int):
        if not self.enabled:
            return
        frac = self.count / self.total if self.total else 1.0
        bar = "#" * int(30 * frac)
        sys.stderr.write(f"\r[{bar:<30}] {self.count}/{self.total} runs, {failed} failed, "
                         f"{time.monotonic() - self.start:.0f} s   ")
        sys.stderr.flush()

    def close(self):
        if self.enabled:
            sys.stderr.write("\n")


#: [s] How long a study waits for a scheduler to answer, for its first worker, and for a
#: LocalCluster's workers to start, before it gives up with a StudyError.
CONNECT_TIMEOUT_S, WORKERS_TIMEOUT_S = 30.0, 120.0
_SPAWN_MARKER = "TETHYS_SWEEP_SPAWN_MARKER"
_GUARD_REMEDY = ("put the study under `if __name__ == \"__main__\":` (Dask's worker processes "
                 "import the main script again, and without the guard each starts a study of its "
                 "own), or give sweep.run a client= or scheduler=")


def _refuse_in_worker_import():
    """In a LocalCluster's worker process that is importing the main script again (a script
    without the `__main__` guard): tell the parent why, through the file it named, and end this
    process (the parent then refuses the study within seconds instead of waiting)."""
    pid, _, marker = os.environ.get(_SPAWN_MARKER, "").partition(":")
    if not marker or pid == str(os.getpid()):
        return
    try:
        with open(marker, "w") as f:
            f.write("a worker process imported the study's script again and reached "
                    "sweep.run: " + _GUARD_REMEDY)
    finally:
        os._exit(3)


def _check_main_importable():
    """Refuses a study whose main script Dask's spawned workers cannot import: one read from
    standard input (`python3 - <<EOF`), whose __file__ names no file."""
    main = sys.modules.get("__main__")
    path = getattr(main, "__file__", None)
    if path is not None and not os.path.isfile(path):
        raise StudyError(f"the script running the study is {path!r}, not a file: Dask's worker "
                         "processes import the main script again and cannot import this one; "
                         "save it to a file (with the `if __name__ == \"__main__\":` guard), or "
                         "give sweep.run a client= or scheduler=")


def _local_cluster(n: int):
    """A LocalCluster of n worker processes, started within WORKERS_TIMEOUT_S, or a StudyError
    (within seconds when a worker re-imports a script without the `__main__` guard)."""
    import logging
    import tempfile
    import threading
    from distributed import LocalCluster
    _check_main_importable()
    fd, marker = tempfile.mkstemp(prefix="tethys-sweep-")
    os.close(fd)
    os.environ[_SPAWN_MARKER] = f"{os.getpid()}:{marker}"  # (the workers inherit it)
    made: dict = {}

    def start():  # (in a daemon thread: a start that never ends must not hold the exit)
        try:
            made["cluster"] = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=logging.ERROR)
        except BaseException as e:  # (re-raised in the caller's thread)
            made["error"] = e

    starter = threading.Thread(target=start, name="tethys-sweep-cluster", daemon=True)
    try:
        starter.start()
        deadline = time.monotonic() + WORKERS_TIMEOUT_S
        while starter.is_alive():
            starter.join(0.2)
            with open(marker) as f:
                reason = f.read()
            if reason:
                raise StudyError(reason)
            if time.monotonic() > deadline:
                raise StudyError(f"the LocalCluster's {n} worker process(es) did not start in "
                                 f"{WORKERS_TIMEOUT_S:.0f} s")
        if "error" in made:
            raise made["error"]
        return made["cluster"]
    finally:
        del os.environ[_SPAWN_MARKER]
        os.unlink(marker)


def _client(client, scheduler: Optional[str], workers: Optional[int]):
    """The Dask client to use and whether this call owns it (and its cluster)."""
    from distributed import Client
    if client is not None:
        return client, None
    if scheduler is not None:
        try:
            connected = Client(scheduler, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError) as e:
            raise StudyError(f"the scheduler {scheduler!r} did not answer in "
                             f"{CONNECT_TIMEOUT_S:.0f} s ({e})") from None
        try:
            connected.wait_for_workers(1, timeout=WORKERS_TIMEOUT_S)
        except TimeoutError:
            connected.close()
            raise StudyError(f"no worker joined the scheduler {scheduler!r} in "
                             f"{WORKERS_TIMEOUT_S:.0f} s") from None
        return connected, None
    cluster = _local_cluster(workers or os.cpu_count() or 1)
    return Client(cluster), cluster


def run(study: Union[Study, Mapping[str, Any], str], output: Optional[str] = None, *,
        client=None, scheduler: Optional[str] = None, workers: Optional[int] = None,
        progress: Optional[bool] = None, restart: bool = False):
    """Runs a study (a Study, a dict, or a study file's path) and returns its table (pandas,
    one row per run, sorted by run; ``table.attrs["runs_executed"]`` says how many ran now).

    output: the directory of results.csv, results.nc and study.json (and runs/ with
        timeseries); a directory holding this study's earlier rows resumes it (finished runs
        are not redone). None: nothing written (timeseries must then be false).
    client / scheduler / workers: an existing dask.distributed Client; or a scheduler's
        address ("tcp://host:8786"); or the size of the LocalCluster started (default: the
        machine's cores, one thread each).
    progress: a progress bar on stderr (default: when stderr is a terminal).
    restart: replace the results in output instead of resuming.
    """
    import pandas as pd
    _refuse_in_worker_import()
    if not isinstance(study, Study):
        if isinstance(study, str):
            study = load_study(study)
        else:
            study = Study(study)
    if study.timeseries and output is None:
        _fail(study.label, "timeseries: true needs an output directory")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or not 1 <= workers <= 1024):
        raise ValueError("workers: a whole number in [1, 1024]")
    done = _open_output(study, output, restart) if output is not None else {}
    todo = [i for i in range(len(study.runs)) if i not in done]
    rows = dict(done)
    show = sys.stderr.isatty() if progress is None else progress
    bar = _Progress(len(study.runs), len(done), show)
    failed = sum(1 for r in done.values() if r["status"] != "completed")
    if todo:
        from distributed import as_completed
        dask_client, cluster = _client(client, scheduler, workers)
        try:
            fingerprint = study.fingerprint()
            futures = {}
            for i in todo:
                run_dir = (os.path.join(output, "runs", f"run-{i:05d}") if study.timeseries
                           else None)
                f = dask_client.submit(run_one, study.scenario_text, study.scenario_path,
                                       study.overrides, study.runs[i], study.metrics, run_dir,
                                       study.callbacks, key=f"tethys-{fingerprint}-{i}",
                                       pure=False, retries=2)
                futures[f] = i
            csv = open(os.path.join(output, RESULTS_CSV), "a") if output is not None else None
            try:
                for f in as_completed(futures):
                    i = futures[f]
                    row = dict(f.result(), run=i, **study.runs[i])
                    rows[i] = row
                    if csv is not None:
                        csv.write(",".join(_csv_field(row[c]) for c in _results_columns(study))
                                  + "\n")
                        csv.flush()
                        os.fsync(csv.fileno())
                    bar.count += 1
                    failed += row["status"] != "completed"
                    bar.update(failed)
            finally:
                if csv is not None:
                    csv.close()
        finally:
            bar.close()
            if cluster is not None:
                dask_client.close()
                cluster.close()
    table = pd.DataFrame([rows[i] for i in sorted(rows)], columns=_results_columns(study))
    table["error"] = table["error"].fillna("").astype(str)
    if output is not None:
        _write_table(study, table, output)
    table.attrs["runs_executed"] = len(todo)
    return table


def _write_table(study: Study, table, output: str):
    import xarray as xr
    csv = os.path.join(output, RESULTS_CSV)
    text = ",".join(table.columns) + "\n" + "".join(
        ",".join(_csv_field(v) for v in row) + "\n" for row in
        table.astype(object).itertuples(index=False))
    _write_atomic(csv, text)
    frame = table.set_index("run")
    for name in frame.columns:  # (text for NetCDF: strings, and values that are lists)
        if frame[name].dtype == object:
            frame[name] = [v if isinstance(v, str) else json.dumps(v) for v in frame[name]]
    ds = xr.Dataset.from_dataframe(frame)
    for name, m in study.metrics.items():
        if isinstance(m, dict):
            ds[name].attrs["units"] = study.units.get(m["column"], "")
            ds[name].attrs["long_name"] = f"{m['reduce']} of {m['column']}"
        else:
            ds[name].attrs["long_name"] = f"python:{getattr(m, '__name__', 'function')}"
    for p in study.parameters:
        ds[p].attrs["long_name"] = f"override {p}"
    ds.attrs["study"] = json.dumps(study.definition())
    ds.attrs["title"] = f"tethys {study.kind} study of {study.scenario_path}"
    tmp = os.path.join(output, RESULTS_NC + ".partial")
    ds.to_netcdf(tmp)
    os.replace(tmp, os.path.join(output, RESULTS_NC))


def load_study(path: str) -> Study:
    """A study file (YAML, the keys of the module's documentation); paths in it are relative to
    its directory."""
    import yaml
    try:
        with open(path) as f:
            definition = yaml.safe_load(f)
    except OSError as e:
        _fail(path, f"cannot read the study: {e.strerror}")
    except yaml.YAMLError as e:
        _fail(path, f"YAML syntax error: {e}")
    return Study(definition, base_dir=os.path.dirname(os.path.abspath(path)), label=path)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="python3 -m tethys.sweep",
        description="Runs a tethys study (a grid or a Monte Carlo over overrides) on Dask.")
    parser.add_argument("study", help="the study file (YAML; docs/python.md)")
    parser.add_argument("-o", "--output", required=True,
                        help="directory for results.csv, results.nc, study.json (resumed if it "
                             "holds this study)")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler")
    parser.add_argument("--workers", type=int, help="LocalCluster workers (default: the cores)")
    parser.add_argument("--restart", action="store_true", help="replace earlier results")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        study = load_study(args.study)
        table = run(study, args.output, scheduler=args.scheduler, workers=args.workers,
                    progress=None if not args.quiet else False, restart=args.restart)
    except (StudyError, tethys.ScenarioError, ValueError) as e:
        print(f"tethys.sweep: {e}", file=sys.stderr)
        return 2
    failed = int((table["status"] != "completed").sum())
    print(f"tethys.sweep: {len(table)} runs ({table.attrs['runs_executed']} now), {failed} not "
          f"completed; {os.path.join(args.output, RESULTS_CSV)}, "
          f"{os.path.join(args.output, RESULTS_NC)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
