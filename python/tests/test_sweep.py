"""Sweeps and Monte Carlo on Dask: the rows of a study are the runs done one by one; samples
depend on the seed and the run index only; failures are rows; an interrupted study resumes; a
worker killed mid-study loses nothing; bad studies are refused before any run."""
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pandas as pd
import pytest
import xarray as xr

import tethys
from tethys import sweep
from conftest import SOURCE_DIR

DEPLOYMENT = str(SOURCE_DIR / "scenarios" / "stss-3body-deployment.yaml")
METRICS = {"max_pitch_deg": {"column": "tether.pitch_deg", "reduce": "absmax"},
           "min_tension_n": {"column": "tether.tension_base_n", "reduce": "min"},
           "slack_s": {"column": "tether.slack", "reduce": "time_nonzero"},
           "final_length_m": {"column": "tether.length_m", "reduce": "final"}}
RESULT_COLUMNS = ["run", "status", "error", "t_end_s"] + list(METRICS)  # (not the wall time)


def grid_study(duration_s=600.0):
    return {"scenario": DEPLOYMENT, "overrides": {"simulation.duration_s": duration_s},
            "grid": {"links.subsatellite.rigid.mass_kg": [250.0, 500.0, -1.0],
                     "links.*.tether.damping": [0.0, 0.02]},
            "metrics": METRICS}


def by_hand(overrides):
    """The metrics of one run done directly, reduced with pandas (not with the sweep's code)."""
    ts = tethys.simulate(DEPLOYMENT, overrides=overrides).timeseries
    dt = ts["time_s"].diff().to_numpy()[1:]
    return {"max_pitch_deg": ts["tether.pitch_deg"].abs().max(),
            "min_tension_n": ts["tether.tension_base_n"].min(),
            "slack_s": float(np.sum(dt * (ts["tether.slack"].to_numpy()[:-1] != 0))),
            "final_length_m": ts["tether.length_m"].iloc[-1]}


def test_grid_on_two_workers_is_the_runs_one_by_one(tmp_path):
    table = sweep.run(grid_study(), tmp_path / "grid", workers=2, progress=False)
    assert list(table["run"]) == list(range(6))
    assert table.attrs["runs_executed"] == 6
    for _, row in table.iterrows():
        overrides = {"simulation.duration_s": 600.0,
                     "links.subsatellite.rigid.mass_kg": row["links.subsatellite.rigid.mass_kg"],
                     "links.*.tether.damping": row["links.*.tether.damping"]}
        if row["links.subsatellite.rigid.mass_kg"] < 0:  # a refused value: a row with its error
            assert row["status"] == "error"
            assert "mass must be in (0, 1e+12], got -1" in row["error"]
            assert all(math.isnan(row[m]) for m in METRICS)
            continue
        assert row["status"] == "completed" and row["error"] == ""
        expected = by_hand(overrides)
        for m in METRICS:
            assert row[m] == expected[m], m  # bit for bit
    # the grid's order: the last path varies fastest
    assert list(table["links.*.tether.damping"]) == [0.0, 0.02] * 3
    # the files: CSV as the table, and NetCDF with units and the study
    csv = pd.read_csv(tmp_path / "grid" / "results.csv", keep_default_na=False, na_values=["nan"])
    pd.testing.assert_frame_equal(csv[RESULT_COLUMNS], table[RESULT_COLUMNS], check_dtype=False)
    ds = xr.open_dataset(tmp_path / "grid" / "results.nc")
    assert ds["max_pitch_deg"].attrs["units"] == "deg"
    assert ds["min_tension_n"].attrs["long_name"] == "min of tether.tension_base_n"
    np.testing.assert_array_equal(ds["final_length_m"].values, table["final_length_m"].values)
    assert json.loads(ds.attrs["study"])["grid"]["links.*.tether.damping"] == [0.0, 0.02]
    ds.close()


def monte_carlo_study(samples):
    return {"scenario": DEPLOYMENT, "overrides": {"simulation.duration_s": 400.0},
            "monte_carlo": {"samples": samples, "seed": 11, "dispersions": {
                "links.subsatellite.rigid.mass_kg": {"normal": {"mean": 500.0, "std": 50.0}},
                "links.tether.tether.damping": {"uniform": {"low": 0.0, "high": 0.05}}}},
            "metrics": METRICS}


def test_monte_carlo_is_reproducible_with_one_and_two_workers():
    one = sweep.run(monte_carlo_study(6), workers=1, progress=False)
    two = sweep.run(monte_carlo_study(6), workers=2, progress=False)
    columns = RESULT_COLUMNS + ["links.subsatellite.rigid.mass_kg", "links.tether.tether.damping"]
    pd.testing.assert_frame_equal(one[columns], two[columns])
    assert (one["status"] == "completed").all()
    masses = one["links.subsatellite.rigid.mass_kg"]
    assert masses.nunique() == 6 and abs(masses.mean() - 500.0) < 100.0
    # run i's sample does not depend on how many runs there are
    first = sweep.monte_carlo_runs(sweep.Study(monte_carlo_study(3)).dispersions, 3, 11)
    assert [r["links.subsatellite.rigid.mass_kg"] for r in first] == list(masses[:3])


def test_an_interrupted_study_resumes_without_redoing_finished_runs(tmp_path):
    out = tmp_path / "study"
    full = sweep.run(grid_study(), out, workers=1, progress=False)
    lines = (out / "results.csv").read_text().splitlines()
    kept = [lines[0]] + [l for l in lines[1:] if not l.startswith(("2,", "5,"))]
    (out / "results.csv").write_text("\n".join(kept) + "\n")  # as if stopped before 2 and 5
    resumed = sweep.run(grid_study(), out, workers=1, progress=False)
    assert resumed.attrs["runs_executed"] == 2
    pd.testing.assert_frame_equal(resumed[RESULT_COLUMNS], full[RESULT_COLUMNS],
                                  check_dtype=False)
    with pytest.raises(sweep.StudyError, match="another study"):
        sweep.run(grid_study(duration_s=500.0), out, workers=1, progress=False)
    again = sweep.run(grid_study(duration_s=500.0), out, workers=1, progress=False, restart=True)
    assert again.attrs["runs_executed"] == 6


def start(cmd, env):
    return subprocess.Popen(cmd, env=env, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)


def test_a_worker_killed_mid_study_loses_nothing(tmp_path):
    """A scheduler and two worker processes on this machine; one worker (with its nanny) is
    killed once the first rows are in: every run still gets its row, as without the kill."""
    scheduler_file = str(tmp_path / "scheduler.json")
    env = dict(os.environ)
    processes = [start(["dask-scheduler", "--scheduler-file", scheduler_file, "--port", "0",
                        "--dashboard-address", ":0"], env)]
    try:
        for _ in range(200):
            if os.path.exists(scheduler_file):
                break
            time.sleep(0.05)
        workers = [start(["dask-worker", "--scheduler-file", scheduler_file, "--nthreads", "1",
                          "--nworkers", "1", "--dashboard-address", ":0"], env) for _ in range(2)]
        processes += workers
        from distributed import Client
        client = Client(scheduler_file=scheduler_file, timeout=30)
        client.wait_for_workers(2, timeout=60)
        study = grid_study(duration_s=2500.0)
        study["grid"]["links.subsatellite.rigid.mass_kg"] = [300.0, 400.0, 500.0, 600.0, 700.0]
        out = tmp_path / "killed"
        result = {}
        thread = threading.Thread(target=lambda: result.update(
            table=sweep.run(study, out, client=client, progress=False)))
        thread.start()
        csv = out / "results.csv"
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if csv.exists() and len(csv.read_text().splitlines()) >= 3:  # header and 2 rows
                break
            time.sleep(0.01)
        os.killpg(workers[0].pid, signal.SIGKILL)
        assert len(csv.read_text().splitlines()) < 11  # (runs were left to do: a real test)
        thread.join(timeout=300)
        assert not thread.is_alive()
        table = result["table"]
        assert len(table) == 10 and (table["status"] == "completed").all()
        assert table.attrs["runs_executed"] == 10
        client.close()
    finally:
        for p in processes:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            p.wait()
    reference = sweep.run(study, workers=2, progress=False)
    pd.testing.assert_frame_equal(table[RESULT_COLUMNS], reference[RESULT_COLUMNS])


@pytest.mark.parametrize("change, message", [
    ({"grid": {"links.tether.tether.nope": [1, 2]}}, "refused with every value tried"),
    ({"grid": {"links.tehter.tether.damping": [0.1]}}, "unknown link 'tehter'"),
    ({"grid": {"links.*.tether.damping": []}}, "a non-empty list of values"),
    ({"grid": None, "monte_carlo": {"samples": 4, "seed": 1, "dispersions": {
        "links.tether.tether.damping": {"normal": {"mean": 0.01}}}}}, "needs exactly mean and std"),
    ({"grid": None, "monte_carlo": {"samples": 4, "seed": 1, "dispersions": {
        "links.tether.tether.damping": {"lognormal": {"mean": 0.01}}}}}, "one distribution"),
    ({"grid": None, "monte_carlo": {"samples": 0, "seed": 1, "dispersions": {}}}, "samples"),
    ({"metrics": {"pitch": {"column": "tether.pitch", "reduce": "max"}}}, "no column 'tether.pitch'"),
    ({"metrics": {"pitch": {"column": "tether.pitch_deg", "reduce": "median"}}}, "not one of"),
    ({"monte_carlo": {"samples": 2, "seed": 1, "dispersions": {}}}, "give one of"),
    ({"scenario": "nowhere.yaml"}, "nowhere.yaml"),
    ({"colour": "blue"}, "unknown key"),
    ({"metrics": {"a,b\n": {"column": "tether.pitch_deg", "reduce": "max"}}}, "a metric's name"),
    ({"metrics": {"status": {"column": "tether.pitch_deg", "reduce": "max"}}}, "a metric's name"),
])
def test_bad_studies_are_refused_before_any_run(tmp_path, change, message):
    study = grid_study()
    study.update(change)
    study = {k: v for k, v in study.items() if v is not None}
    out = tmp_path / "never"
    with pytest.raises((sweep.StudyError, tethys.ScenarioError), match=message):
        sweep.run(study, out, workers=1, progress=False)
    assert not out.exists()


def test_a_python_metric_and_its_failure():
    study = grid_study()
    study["metrics"] = {"rows": lambda result: len(result.timeseries),
                        "length_m": {"column": "tether.length_m", "reduce": "final"}}
    table = sweep.run(study, workers=1, progress=False)
    assert list(table["rows"][:2]) == [61.0, 61.0]  # 600 s at 10 s outputs
    study["metrics"] = {"fails": lambda result: 1 / 0}
    table = sweep.run(study, workers=1, progress=False)
    assert (table["status"] == "error").all()
    assert table["error"][0] == "ZeroDivisionError: division by zero"


RETRIEVAL = str(SOURCE_DIR / "scenarios" / "stss-3body-controlled-retrieval.yaml")


def test_a_study_over_a_python_control_law():
    """control= (and loads=) run on the workers, as a function or by its import name: every row
    equals the same run made with tethys.simulate directly; a name that cannot be imported is
    refused before any run."""
    import sweep_laws
    study = {"scenario": RETRIEVAL, "overrides": {"simulation.duration_s": 600},
             "grid": {"links.tether.tether.damping": [0.0, 0.01]},
             "metrics": {"final_length_m": {"column": "tether.length_m", "reduce": "final"}}}
    for law in (sweep_laws.retrieve, "sweep_laws:retrieve",
                lambda t, links: {"tether": {"reel_rate_m_s": -0.01}}):
        table = sweep.run(dict(study, control=law), workers=1, progress=False)
        assert (table["status"] == "completed").all(), table["error"].tolist()
        for damping, length in zip(table["links.tether.tether.damping"], table["final_length_m"]):
            by_hand = tethys.simulate(RETRIEVAL, overrides={"simulation.duration_s": 600,
                                                             "links.tether.tether.damping": damping},
                                      control=sweep_laws.retrieve)
            assert length == by_hand.timeseries["tether.length_m"].iloc[-1]
    free = sweep.run(study, workers=1, progress=False)  # the scenario's own law
    assert (free["final_length_m"] != table["final_length_m"]).all()
    with pytest.raises(sweep.StudyError, match="cannot import 'sweep_laws:nothing'"):
        sweep.Study(dict(study, control="sweep_laws:nothing"))
    with pytest.raises(sweep.StudyError, match="not a function or a 'module:function'"):
        sweep.Study(dict(study, loads=5))


def test_a_stopped_run_has_no_metrics():
    """A run that stops part way (the uncontrolled retrieval goes slack) is a row with NaN
    metrics and the time it covered, not a reduction over part of it."""
    study = {"scenario": str(SOURCE_DIR / "scenarios" / "stss-3body-retrieval.yaml"),
             "overrides": {"simulation.duration_orbits": 3.5},
             "grid": {"links.tether.tether.damping": [0.005]},
             "metrics": {"max_pitch_deg": {"column": "tether.pitch_deg", "reduce": "absmax"},
                         "rows": lambda result: len(result.timeseries)}}
    table = sweep.run(study, workers=1, progress=False)
    assert table["status"][0] == "stopped" and "slack" in table["error"][0]
    assert math.isnan(table["max_pitch_deg"][0]) and math.isnan(table["rows"][0])
    assert 0 < table["t_end_s"][0] < 3.5 * 5417.8


def test_a_script_without_the_main_guard_is_refused_within_seconds(tmp_path):
    """Dask's worker processes import the main script again: one that starts a study at its top
    level would start one in every worker, for ever. It is refused within seconds, with the
    remedy; read from standard input (which the workers cannot import) it is refused at once."""
    script = tmp_path / "study.py"
    script.write_text(
        "from tethys import sweep\n"
        f"sweep.run({{'scenario': {DEPLOYMENT!r}, 'overrides': {{'simulation.duration_s': 20}},\n"
        "           'grid': {'links.tether.tether.damping': [0.0, 0.01]}, 'metrics': {}},\n"
        "          workers=2, progress=False)\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    for args, stdin in (([str(script)], None), (["-"], script.read_text())):
        start = time.monotonic()
        done = subprocess.run([sys.executable] + args, input=stdin, env=env, cwd=tmp_path,
                              capture_output=True, text=True, timeout=300)
        elapsed = time.monotonic() - start
        assert done.returncode != 0
        assert "StudyError" in done.stderr and '__name__ == "__main__"' in done.stderr, \
            done.stderr[-2000:]
        assert elapsed < 60, elapsed


def test_a_scheduler_that_does_not_answer_is_refused(monkeypatch):
    monkeypatch.setattr(tethys._sweep_cluster, "CONNECT_TIMEOUT_S", 1.0)
    study = {"scenario": DEPLOYMENT, "grid": {"links.tether.tether.damping": [0.0]},
             "metrics": {}}
    with pytest.raises(sweep.StudyError, match="did not answer in 1 s"):
        sweep.run(study, scheduler="tcp://127.0.0.1:9", progress=False)


def test_the_command_line(tmp_path):
    study = tmp_path / "study.yaml"
    study.write_text(
        f"scenario: {os.path.relpath(DEPLOYMENT, tmp_path)}\n"
        "overrides: {simulation.duration_s: 300}\n"
        "grid: {links.subsatellite.rigid.mass_kg: [400, 600]}\n"
        "metrics: {max_pitch_deg: {column: tether.pitch_deg, reduce: absmax}}\n"
        "timeseries: true\n")
    out = tmp_path / "out"
    done = subprocess.run([sys.executable, "-m", "tethys.sweep", str(study), "-o", str(out),
                           "--workers", "1", "--quiet"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "2 runs (2 now), 0 not completed" in done.stdout
    table = pd.read_csv(out / "results.csv")
    assert list(table["links.subsatellite.rigid.mass_kg"]) == [400, 600]
    assert (out / "runs" / "run-00001" / "timeseries.csv").exists()
    study.write_text(study.read_text().replace("absmax", "median"))
    bad = subprocess.run([sys.executable, "-m", "tethys.sweep", str(study), "-o",
                          str(tmp_path / "bad"), "--quiet"], capture_output=True, text=True)
    assert bad.returncode == 2 and "not one of" in bad.stderr
    assert not (tmp_path / "bad").exists()
