"""Studies when things go wrong: a row cut short by a full disk or a kill is dropped on resume
and its run done again, to the bit of an undisturbed study; a full disk is a message and exit 4;
a second driver into a study's folder is refused; runs and studies have wall-clock limits; what
cannot be a study (an output that is a file, overrides that are not a mapping, a YAML alias
bomb, an oversized file) is refused with exit 2 and no traceback."""
import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from tethys import sweep
from conftest import SOURCE_DIR
from test_sweep import RESULT_COLUMNS, grid_study

DEPLOYMENT = str(SOURCE_DIR / "scenarios" / "stss-3body-deployment.yaml")
STATIONKEEPING = str(SOURCE_DIR / "scenarios" / "stss-3body-stationkeeping.yaml")


def _cli(args, **kw):
    return subprocess.run([sys.executable, "-m", "tethys.sweep", *args], capture_output=True,
                          text=True, timeout=300, **kw)


def _bits(table):
    """The table without the wall time, every float as its bits (an exact comparison)."""
    t = table[RESULT_COLUMNS].copy()
    for c in t.columns:
        if t[c].dtype == float:
            t[c] = t[c].to_numpy().view(np.int64)
    return t


def test_a_row_cut_short_is_dropped_and_its_run_done_again_to_the_bit(tmp_path):
    """The review's resume kept `46,2500,2.028...,43.406...,c` as a finished run (status "c",
    no t_end_s) and read the others through pandas' float parser, which loses the last bit."""
    undisturbed = sweep.run(grid_study(), tmp_path / "undisturbed", workers=1, progress=False)
    out = tmp_path / "cut"
    sweep.run(grid_study(), out, workers=1, progress=False)
    lines = (out / "results.csv").read_text().splitlines()
    header, rows = lines[0], lines[1:]
    assert all(r.split(",")[0] != "" for r in rows)
    # Runs 0..3 whole, run 4 cut after its status's first letter, run 5 never written.
    four = rows[4]
    cut = four[:four.index(",completed") + 2] if ",completed" in four else four[:len(four) // 2]
    (out / "results.csv").write_text("\n".join([header] + rows[:4] + [cut]))
    (out / "results.nc").unlink()
    resumed = sweep.run(grid_study(), out, workers=1, progress=False)
    assert resumed.attrs["runs_executed"] == 2
    pd.testing.assert_frame_equal(_bits(resumed), _bits(undisturbed), check_dtype=False)
    written = pd.read_csv(out / "results.csv", keep_default_na=False, na_values=["nan"],
                          float_precision="round_trip")
    pd.testing.assert_frame_equal(_bits(written), _bits(undisturbed), check_dtype=False)


def test_a_full_disk_is_a_message_and_exit_4_and_a_resume_finishes(tmp_path):
    study = tmp_path / "study.yaml"
    study.write_text(f"scenario: {DEPLOYMENT}\noverrides: {{simulation.duration_s: 300}}\n"
                     "grid: {links.subsatellite.rigid.mass_kg: [250, 300, 350, 400, 450, 500]}\n"
                     "metrics: {final_length_m: {column: tether.length_m, reduce: final}}\n")
    out = tmp_path / "out"

    def limit():  # (ulimit -f: study.json and a few rows fit, not all six)
        import resource
        resource.setrlimit(resource.RLIMIT_FSIZE, (1400, 1400))

    r = _cli([str(study), "-o", str(out), "--workers", "1", "--quiet"], preexec_fn=limit)
    assert r.returncode == 4, r.stderr
    assert "could not be written" in r.stderr and "Traceback" not in r.stderr, r.stderr
    r = _cli([str(study), "-o", str(out), "--workers", "1", "--quiet"])
    assert r.returncode == 0, r.stderr
    table = pd.read_csv(out / "results.csv")
    assert list(table["run"]) == list(range(6)) and (table["status"] == "completed").all()


def test_a_second_driver_into_a_study_s_folder_is_refused(tmp_path):
    from tethys import _output_files
    out = tmp_path / "busy"
    with _output_files.folder_lock(str(out)):  # (as a driver running there holds it)
        with pytest.raises(sweep.StudyError, match="is in use"):
            sweep.run(grid_study(), out, workers=1, progress=False)
    assert not (out / "results.csv").exists()


def test_runs_and_studies_have_wall_clock_limits(tmp_path):
    long_runs = {"scenario": STATIONKEEPING, "overrides": {"simulation.duration_orbits": 2000},
                 "grid": {"links.*.tether.damping": [0.0, 0.01, 0.02]},
                 "metrics": {"final_length_m": {"column": "tether.length_m", "reduce": "final"}}}
    table = sweep.run(dict(long_runs, run_time_limit_s=0.2), workers=1, progress=False)
    assert (table["status"] == "stopped").all()
    assert table["error"].str.contains("wall-clock limit of 0.2 s passed").all()
    assert (table["t_end_s"] < 2000 * 5430).all()
    out = tmp_path / "limited"
    first = sweep.run(dict(long_runs, run_time_limit_s=0.5), out, workers=1, progress=False,
                      time_limit_s=0.7)
    assert first.attrs["runs_not_done"] >= 1
    assert len(first) + first.attrs["runs_not_done"] == 3
    rest = sweep.run(dict(long_runs, run_time_limit_s=0.5), out, workers=1, progress=False)
    assert list(rest["run"]) == [0, 1, 2] and rest.attrs["runs_not_done"] == 0
    assert rest.attrs["runs_executed"] == first.attrs["runs_not_done"]


@pytest.mark.parametrize("case", ["output_a_file", "output_under_a_file", "overrides_a_list",
                                  "alias_bomb", "oversized", "limit_text"])
def test_what_cannot_be_a_study_is_refused_with_exit_2(tmp_path, case):
    study = tmp_path / "study.yaml"
    out = tmp_path / "out"
    body = (f"scenario: {DEPLOYMENT}\n"
            "grid: {links.subsatellite.rigid.mass_kg: [250]}\n")
    if case == "output_a_file":
        out.write_text("x")
    elif case == "output_under_a_file":
        (tmp_path / "file").write_text("x")
        out = tmp_path / "file" / "out"
    elif case == "overrides_a_list":
        body += "overrides: [1]\n"
    elif case == "alias_bomb":  # (nine levels of nine: 387 million strings once expanded)
        body += "overrides:\n  l0: &a0 [x, x, x, x, x, x, x, x, x]\n"
        for k in range(1, 10):
            body += f"  l{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * 9) + "]\n"
    elif case == "oversized":
        body += "# " + "x" * (1 << 20) + "\n"
    elif case == "limit_text":
        body += "run_time_limit_s: soon\n"
    study.write_text(body)
    r = _cli([str(study), "-o", str(out), "--workers", "1", "--quiet"])
    assert r.returncode == 2, (case, r.stderr)
    assert "Traceback" not in r.stderr, r.stderr
    says = {"output_a_file": "is not a directory", "output_under_a_file": "is not a directory",
            "overrides_a_list": "'overrides': a mapping", "alias_bomb": "a YAML alias",
            "oversized": "allowed", "limit_text": "'run_time_limit_s'"}[case]
    assert says in r.stderr, r.stderr
    if case not in ("output_a_file", "output_under_a_file"):
        assert not os.path.exists(out)


def test_symlinks_in_a_study_s_folder_are_replaced_not_written_through(tmp_path):
    """The review overwrote a file through study.json.partial planted as a symlink."""
    out, victims = tmp_path / "out", tmp_path / "victims"
    out.mkdir()
    victims.mkdir()
    names = ["study.json", "study.json.partial", "results.csv", "results.csv.partial",
             "results.nc", "results.nc.partial"]
    for name in names:
        (victims / name).write_text("precious")
        (out / name).symlink_to(victims / name)
    # (study.json, a link to what is not a study, is refused for a resume; replaced on restart)
    with pytest.raises(sweep.StudyError, match="is not a study's"):
        sweep.run(grid_study(), out, workers=1, progress=False)
    table = sweep.run(grid_study(), out, workers=1, progress=False, restart=True)
    assert len(table) == 6
    for name in names:
        assert (victims / name).read_text() == "precious", name
    for name in ("study.json", "results.csv", "results.nc"):
        assert (out / name).is_file() and not (out / name).is_symlink(), name
