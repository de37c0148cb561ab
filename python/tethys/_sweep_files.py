"""A study's folder (tethys.sweep): study.json, results.csv (a row appended and synced as each run
ends) and, at the end, results.csv sorted and results.nc. The folder is held by its lock for the
study's length (a second driver into it is refused); every file is made new beside its name and
renamed (never through a symlink planted there); a resume keeps only the rows that are whole and
are this study's, read back to the bit, and does the others again."""
from __future__ import annotations

import csv
import io
import json
import math
import os
from typing import Any

from . import _output_files
from ._sweep_cluster import StudyError

RESULTS_CSV, RESULTS_NC, STUDY_JSON = "results.csv", "results.nc", "study.json"
FIXED_COLUMNS = ("run", "status", "error", "t_end_s", "wall_time_s")
STATUSES = ("completed", "reentered", "stopped", "error")
#: The statuses of a run that ended as it should (the rest failed).
SUCCESSES = ("completed", "reentered")
#: [bytes] The largest study.json read back (a study's definition is bounded as a file is).
STUDY_JSON_LIMIT = 8 << 20


def results_columns(study) -> list[str]:
    return ["run"] + study.parameters + list(study.metrics) + list(FIXED_COLUMNS[1:])


def check_folder(output: str):
    """Refuses (StudyError) an output that is a file, or under one, before any work."""
    path = os.path.abspath(output)
    while path and not os.path.exists(path):
        path = os.path.dirname(path)
    if path and not os.path.isdir(path):
        raise StudyError(f"{output}: {path} is not a directory (the study's output is a folder)")


def _number(text: str) -> float:
    """A float written by csv_field, read back to the bit (repr round-trips; "nan")."""
    value = float(text)
    if not math.isfinite(value) and text != "nan":
        raise ValueError(text)
    return value


def _row_of(fields: list[str], columns: list[str], study) -> dict:
    """A row read back, or ValueError if it is not one this study wrote whole: its width, its
    run index, its status and its numbers are checked; the overrides are the study's own."""
    if len(fields) != len(columns):
        raise ValueError("width")
    raw = dict(zip(columns, fields))
    i = int(raw["run"])
    if not 0 <= i < len(study.runs) or str(i) != raw["run"]:
        raise ValueError("run")
    if raw["status"] not in STATUSES:
        raise ValueError("status")
    row: dict[str, Any] = {"run": i, **study.runs[i], "status": raw["status"],
                           "error": raw["error"]}
    for name in list(study.metrics) + ["t_end_s", "wall_time_s"]:
        row[name] = _number(raw[name])
    return row


def read_rows(path: str, study) -> tuple[dict, int]:
    """The whole rows of this study in results.csv {run: row}, and how many lines were dropped
    (a line cut by a full disk or a kill, a line of another layout, a run given twice)."""
    columns = results_columns(study)
    with open(path, "rb") as f:
        lines = f.read().decode("utf-8", errors="replace").split("\n")
    if not lines or next(csv.reader([lines[0]]), []) != columns:
        raise StudyError(f"{path}: its columns are not this study's: use a new directory or "
                         "restart")
    done, dropped = {}, 0
    # (the text after the last newline is a line cut short, or nothing)
    dropped += bool(lines[-1])
    for line in lines[1:-1]:
        try:
            row = _row_of(next(csv.reader([line])), columns, study)
            if row["run"] in done:
                raise ValueError("twice")
            done[row["run"]] = row
        except (ValueError, StopIteration, csv.Error):
            dropped += 1
    return done, dropped


def csv_field(value: Any) -> str:
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else "nan"
    text = str(value)
    if any(c in text for c in ',"\n\r'):
        return '"' + text.replace('"', '""').replace("\n", " ").replace("\r", " ") + '"'
    return text


def csv_line(row: dict, columns: list[str]) -> str:
    return ",".join(csv_field(row[c]) for c in columns) + "\n"


def open_output(study, output: str, restart: bool) -> tuple[dict, int]:
    """Under the folder's lock: the folder new, or holding this study's earlier rows (resume).
    Returns the runs already done {index: row} and the lines dropped; results.csv is rewritten
    with those rows alone, so that new rows follow whole ones."""
    study_file = os.path.join(output, STUDY_JSON)
    results = os.path.join(output, RESULTS_CSV)
    fingerprint = study.fingerprint()
    done, dropped = {}, 0
    if os.path.lexists(study_file) and not restart:
        try:
            earlier = json.loads(_output_files.read_regular(study_file, STUDY_JSON_LIMIT))
        except ValueError as e:
            raise StudyError(f"{study_file} is not a study's ({e}): use a new directory or "
                             "restart") from None
        if not isinstance(earlier, dict) or earlier.get("fingerprint") != fingerprint:
            raise StudyError(f"{output}: holds the results of another study (a different "
                             "scenario, runs or metrics): use a new directory, or restart=True "
                             "(--restart) to replace them")
        if os.path.lexists(results):
            done, dropped = read_rows(results, study)
    elif os.path.lexists(results) and not restart:
        raise StudyError(f"{output}: has a {RESULTS_CSV} of no known study: use a new directory "
                         "or restart")
    definition = study.definition()
    definition["fingerprint"] = fingerprint
    _output_files.write_text(output, STUDY_JSON, json.dumps(definition, indent=2) + "\n")
    columns = results_columns(study)
    _output_files.write_text(output, RESULTS_CSV, ",".join(columns) + "\n" + "".join(
        csv_line(done[i], columns) for i in sorted(done)))
    return done, dropped


def append_rows(output: str):
    """results.csv opened to append (never through a symlink)."""
    return _output_files.open_for_append(os.path.join(output, RESULTS_CSV))


def append_row(f, row: dict, study):
    """One row appended and synced: a kill or a full disk loses at most this line."""
    f.write(csv_line(row, results_columns(study)))
    f.flush()
    os.fsync(f.fileno())


def write_table(study, table, output: str):
    """results.csv sorted and results.nc (NetCDF through xarray: each column a variable along
    run, with its unit and the study's definition as attributes), each made whole or not at
    all."""
    import xarray as xr
    text = io.StringIO()
    text.write(",".join(table.columns) + "\n")
    for row in table.astype(object).itertuples(index=False):
        text.write(",".join(csv_field(v) for v in row) + "\n")
    _output_files.write_text(output, RESULTS_CSV, text.getvalue())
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
    # Made in memory (NetCDF-3, 64-bit offsets, by xarray's scipy engine) and written as bytes:
    # a failed write is an OSError like any other file's, and nothing of it stays open (a
    # NetCDF-4 file whose write failed stays open in HDF5, which crashes the interpreter at its
    # end).
    data = ds.to_netcdf(engine="scipy")
    with _output_files.new_file(output, RESULTS_NC) as tmp:
        with open(tmp, "wb") as f:
            f.write(data)
