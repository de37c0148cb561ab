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
(completed, reentered: the run ended at its reentry altitude, stopped, or error), ``error`` (why, or empty), ``t_end_s`` and ``wall_time_s``. A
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
from typing import Any, Mapping, Optional, Union

import numpy as np

import tethys

from . import _output_files, _sweep_cluster, _sweep_files
from ._sweep_cluster import StudyError  # (one class for the three modules)
from ._sweep_files import FIXED_COLUMNS, RESULTS_CSV, RESULTS_NC

__all__ = ["StudyError", "Study", "run", "grid_runs", "monte_carlo_runs", "main"]

REDUCTIONS = ("max", "min", "mean", "absmax", "initial", "final", "integral", "time_nonzero")
MAX_RUNS = 1_000_000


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
                 "loads", "control", "run_time_limit_s", "time_limit_s"}
        for key in definition:
            if key not in known:
                _fail(f"{label}: {key!r}", f"unknown key (valid keys: {', '.join(sorted(known))})")
        self.label = label
        path = definition.get("scenario")
        if not isinstance(path, str) or not path:
            _fail(f"{label}: 'scenario'", "the path of a scenario file")
        self.scenario_path = path if os.path.isabs(path) else os.path.join(base_dir, path)
        overrides = definition.get("overrides") or {}
        if not isinstance(overrides, Mapping):
            _fail(f"{label}: 'overrides'", "a mapping {override path: value}")
        self.overrides = dict(overrides)
        # Wall-clock limits (not part of what identifies the study: a resume may change them).
        self.run_time_limit_s = _limit(definition.get("run_time_limit_s"),
                                       f"{label}: 'run_time_limit_s'")
        self.time_limit_s = _limit(definition.get("time_limit_s"), f"{label}: 'time_limit_s'")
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
            metrics: dict, run_dir: Optional[str], callbacks: Optional[dict] = None,
            time_limit_s: Optional[float] = None) -> dict:
    """One run of a study, as its row (what a Dask worker executes). Never raises for the run's
    own failures: they are the row's status and error."""
    row: dict = {"status": "error", "error": "", "t_end_s": math.nan, "wall_time_s": math.nan}
    start = time.perf_counter()
    try:
        merged = dict(overrides)
        merged.update(run_overrides)
        scenario = tethys.Scenario(("text", scenario_text, scenario_label), merged)
        laws = {k: _resolve_callback(v, k) for k, v in (callbacks or {}).items()}
        result = tethys.simulate(scenario, out_dir=run_dir, time_limit_s=time_limit_s, **laws)
        ts = result.timeseries
        t = ts["time_s"].to_numpy()
        # A run that stopped part way has no metrics (NaN, below): a reduction over part of it
        # is not the run's (t_end_s says how far it got).
        for name, m in (metrics.items() if result.ok else ()):
            row[name] = (float(m(result)) if callable(m)
                         else reduce_column(t, ts[m["column"]].to_numpy(), m["reduce"]))
        row["status"] = ("stopped" if not result.ok
                         else "reentered" if result.summary.get("status") == "reentered"
                         else "completed")
        row["error"] = result.error
        row["t_end_s"] = float(result.summary["t_end_s"])
    except Exception as e:  # (the run's own failure, or the user's metric function's)
        row["error"] = f"{type(e).__name__}: {e}"
    for name in metrics:
        row.setdefault(name, math.nan)
    row["wall_time_s"] = time.perf_counter() - start
    return row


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


def _limit(value, where: str) -> Optional[float]:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or \
            not 0 < value < math.inf:
        _fail(where, "a wall-clock time in seconds, more than 0")
    return float(value)


def run(study: Union[Study, Mapping[str, Any], str], output: Optional[str] = None, *,
        client=None, scheduler: Optional[str] = None, workers: Optional[int] = None,
        progress: Optional[bool] = None, restart: bool = False,
        run_time_limit_s: Optional[float] = None, time_limit_s: Optional[float] = None):
    """Runs a study (a Study, a dict, or a study file's path) and returns its table (pandas,
    one row per run, sorted by run; ``table.attrs["runs_executed"]`` says how many ran now and
    ``table.attrs["runs_not_done"]`` how many the study's time limit left for a resume).

    output: the directory of results.csv, results.nc and study.json (and runs/ with
        timeseries), held by its lock while the study runs (another driver into it is
        refused); a directory holding this study's earlier rows resumes it (finished runs are
        not redone; a row cut short, by a full disk or a kill, is dropped and its run done
        again). None: nothing written (timeseries must then be false).
    client / scheduler / workers: an existing dask.distributed Client; or a scheduler's
        address ("tcp://host:8786"); or the size of the LocalCluster started (default: the
        machine's cores, one thread each).
    progress: a progress bar on stderr (default: when stderr is a terminal).
    restart: replace the results in output instead of resuming.
    run_time_limit_s, time_limit_s: wall-clock limits [s] of each run (past it the run stops,
        a row with that error) and of the whole study (past it the runs not finished are
        cancelled and left for a resume); they replace the study's own keys of those names.
    """
    _sweep_cluster.refuse_in_worker_import()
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
    per_run = _limit(run_time_limit_s, "run_time_limit_s") or study.run_time_limit_s
    whole = _limit(time_limit_s, "time_limit_s") or study.time_limit_s
    if output is None:
        return _run_rows(study, None, {}, client, scheduler, workers, progress, per_run, whole)
    output = os.fspath(output)
    _sweep_files.check_folder(output)
    try:
        with _output_files.folder_lock(output):
            done, dropped = _sweep_files.open_output(study, output, restart)
            if dropped:
                print(f"tethys.sweep: {output}/{RESULTS_CSV}: {dropped} line(s) cut short or not "
                      "this study's were dropped; their runs are done again", file=sys.stderr)
            return _run_rows(study, output, done, client, scheduler, workers, progress, per_run,
                             whole)
    except _output_files.OutputBusy as e:
        raise StudyError(e.strerror) from None


def _run_rows(study: Study, output: Optional[str], done: dict, client, scheduler, workers,
              progress, run_time_limit_s, time_limit_s):
    """The runs not in done, on Dask, each row appended to output's results.csv as it comes;
    the table of all of them (written, sorted, to results.csv and results.nc)."""
    import pandas as pd
    todo = [i for i in range(len(study.runs)) if i not in done]
    rows = dict(done)
    show = sys.stderr.isatty() if progress is None else progress
    bar = _Progress(len(study.runs), len(done), show)
    failed = sum(1 for r in done.values() if r["status"] not in _sweep_files.SUCCESSES)
    not_done = 0
    if todo:
        from distributed import wait
        dask_client, cluster = _sweep_cluster.client_for(client, scheduler, workers)
        deadline = None if time_limit_s is None else time.monotonic() + time_limit_s
        try:
            fingerprint = study.fingerprint()
            futures = {}
            for i in todo:
                run_dir = (os.path.join(output, "runs", f"run-{i:05d}") if study.timeseries
                           else None)
                f = dask_client.submit(run_one, study.scenario_text, study.scenario_path,
                                       study.overrides, study.runs[i], study.metrics, run_dir,
                                       study.callbacks, run_time_limit_s,
                                       key=f"tethys-{fingerprint}-{i}", pure=False, retries=2)
                futures[f] = i
            results = _sweep_files.append_rows(output) if output is not None else None
            try:
                pending = set(futures)
                while pending:
                    remaining = None if deadline is None else deadline - time.monotonic()
                    try:
                        if remaining is not None and remaining <= 0:
                            raise TimeoutError
                        finished, pending = wait(pending, timeout=remaining,
                                                 return_when="FIRST_COMPLETED")
                    except TimeoutError:  # (the study's limit: the rest is left for a resume)
                        not_done = len(pending)
                        dask_client.cancel(list(pending))
                        break
                    for f in finished:
                        i = futures[f]
                        row = dict(f.result(), run=i, **study.runs[i])
                        rows[i] = row
                        if results is not None:
                            _sweep_files.append_row(results, row, study)
                        bar.count += 1
                        failed += row["status"] not in _sweep_files.SUCCESSES
                        bar.update(failed)
            finally:
                if results is not None:
                    results.close()
        finally:
            bar.close()
            if cluster is not None:
                dask_client.close()
                cluster.close()
    table = pd.DataFrame([rows[i] for i in sorted(rows)], columns=_sweep_files.results_columns(study))
    table["error"] = table["error"].fillna("").astype(str)
    if output is not None:
        _sweep_files.write_table(study, table, output)
    table.attrs["runs_executed"] = len(rows) - len(done)
    table.attrs["runs_not_done"] = not_done
    return table


#: [bytes] The largest study file read: as a scenario file is bounded.
STUDY_FILE_LIMIT = 1 << 20


def load_study(path: str) -> Study:
    """A study file (YAML, the keys of the module's documentation); paths in it are relative to
    its directory. At most STUDY_FILE_LIMIT bytes, a regular file, and no YAML aliases (an alias
    bomb, a few lines that expand to gigabytes, is refused before it is built)."""
    import yaml
    try:
        text = _output_files.read_regular(path, STUDY_FILE_LIMIT).decode("utf-8")
    except OSError as e:
        _fail(path, f"cannot read the study: {e.strerror}")
    except (ValueError, UnicodeDecodeError) as e:
        _fail(path, f"cannot read the study: {e}")
    try:
        for event in yaml.parse(text, Loader=yaml.SafeLoader):
            if isinstance(event, yaml.AliasEvent):
                mark = event.start_mark
                _fail(f"{path}:{mark.line + 1}:{mark.column + 1}",
                      "a YAML alias (*name): a study is written out, without aliases")
        definition = yaml.safe_load(text)
    except yaml.YAMLError as e:
        _fail(path, f"YAML syntax error: {e}")
    return Study(definition, base_dir=os.path.dirname(os.path.abspath(path)), label=path)


def main(argv=None) -> int:
    """Exit codes: 0 done; 2 the study refused (nothing run); 3 the study's time limit left runs
    for a resume; 4 the results could not be written (a full disk)."""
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
    parser.add_argument("--run-time-limit", type=float, metavar="S",
                        help="each run's wall-clock limit in seconds (the study's "
                             "run_time_limit_s)")
    parser.add_argument("--time-limit", type=float, metavar="S",
                        help="the whole study's wall-clock limit in seconds (time_limit_s)")
    args = parser.parse_args(argv)
    try:
        study = load_study(args.study)
        table = run(study, args.output, scheduler=args.scheduler, workers=args.workers,
                    progress=None if not args.quiet else False, restart=args.restart,
                    run_time_limit_s=args.run_time_limit, time_limit_s=args.time_limit)
    except (StudyError, tethys.ScenarioError, ValueError, TypeError) as e:
        print(f"tethys.sweep: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # (tethys.WriteError among them: a full disk, a removed folder)
        print(f"tethys.sweep: the results could not be written: {e} (the rows written before "
              "are whole: run the same command again to resume)", file=sys.stderr)
        return 4
    failed = int((~table["status"].isin(_sweep_files.SUCCESSES)).sum())
    print(f"tethys.sweep: {len(table)} runs ({table.attrs['runs_executed']} now), {failed} not "
          f"completed or reentered; {os.path.join(args.output, RESULTS_CSV)}, "
          f"{os.path.join(args.output, RESULTS_NC)}")
    if table.attrs["runs_not_done"]:
        print(f"tethys.sweep: the study's time limit passed with {table.attrs['runs_not_done']} "
              "runs not done: run the same command again to resume", file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
