#!/usr/bin/env python3
"""Work-precision of the integrators on a non-stiff and a stiff case.

Usage: /usr/bin/python3 scripts/work_precision.py [build/tethys] [nonstiff|stiff|both]
- nonstiff: the station-keeping case (Fig. 5), 4 orbits, one output at the end; the error is the
  largest difference of eight outputs at t_end from a run at rtol = atol = 1e-13 (explicit8),
  angles in deg and modal coordinates in m, each relative to max(1, |value|).
- stiff: bench/scenarios/chain-21-3modes.yaml (21 links, 3 modes per direction), one orbit, an
  output every 10 s; the error is the largest difference of every body's and tether's pitch, roll
  and yaw [deg] over all outputs from a run at rtol = atol = 1e-12 (explicit8).
Runs `tethys run` for each method and rtol (atol = rtol), and writes
docs/performance/work_precision{,_stiff}.{png,md}.
"""
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

exe = sys.argv[1] if len(sys.argv) > 1 else "build/tethys"
which = sys.argv[2] if len(sys.argv) > 2 else "both"
work = "build/work_precision"
STATION_COLS = ["station.pitch_deg", "station.roll_deg", "tether.pitch_deg", "tether.roll_deg",
                "tether.long1_m", "tether.inplane1_m", "tether.outplane1_m", "subsatellite.pitch_deg"]


def station_error(table, ref):
    last, ref_last = table.iloc[-1], ref.iloc[-1]
    return max(abs(last[c] - ref_last[c]) / max(1.0, abs(ref_last[c])) for c in STATION_COLS)


def libration_error(table, ref):
    cols = [c for c in table.columns if c.endswith(("pitch_deg", "roll_deg", "yaw_deg"))]
    return float(np.max(np.abs(table[cols].to_numpy() - ref[cols].to_numpy())))


CASES = {
    "nonstiff": dict(
        scenario="scenarios/stss-3body-stationkeeping.yaml",
        sets=["simulation.output_interval_s=21671.0543", "simulation.geometry_points=0"],
        reference=("explicit8", 1e-13), error=station_error,
        runs={"explicit": [1e-6, 1e-8, 1e-9, 1e-10, 1e-12], "explicit8": [1e-6, 1e-8, 1e-9, 1e-10, 1e-12],
              "implicit": [1e-6, 1e-8, 1e-9, 1e-10, 1e-12], "auto": [1e-6, 1e-9]},
        title="stss-3body-stationkeeping (4 orbits), reference explicit8 at 1e-13",
        ylabel="error at t_end (max over 8 outputs, deg or m)", suffix=""),
    "stiff": dict(
        scenario="bench/scenarios/chain-21-3modes.yaml", sets=[],
        reference=("explicit8", 1e-12), error=libration_error,
        runs={"explicit": [1e-5, 1e-6, 1e-8, 1e-9, 1e-10], "implicit": [1e-4, 1e-5, 3e-6, 1e-6, 1e-7, 1e-8, 1e-9],
              "auto": [1e-5, 1e-6, 1e-9]},
        title="chain-21-3modes (21 links, 3 modes per direction, 1 orbit), reference explicit8 at 1e-12",
        ylabel="max libration and attitude angle error over the orbit [deg]", suffix="_stiff"),
}


def run(case, method, rtol):
    d = os.path.join(work, f"{case}-{method}-{rtol:g}")
    args = [exe, "run", CASES[case]["scenario"], "-o", d, "--quiet",
            "--set", f"simulation.integrator.method={method}", "--set", f"simulation.integrator.rtol={rtol}",
            "--set", f"simulation.integrator.atol={rtol}"]
    for s in CASES[case]["sets"]:
        args += ["--set", s]
    subprocess.run(args, check=True)
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    return summary, pd.read_csv(os.path.join(d, "timeseries.csv"))


def measure(case):
    c = CASES[case]
    _, ref = run(case, *c["reference"])
    results = {}
    for method, tolerances in c["runs"].items():
        for rtol in tolerances:
            s, table = run(case, method, rtol)
            results.setdefault(method, []).append(
                (rtol, c["error"](table, ref), s["wall_time_s"], s["rhs_evaluations"], s["steps"],
                 s["newton_iterations"], s["energy_drift_rel"], s["implicit_from_s"]))
    os.makedirs("docs/performance", exist_ok=True)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    for method, rows in results.items():
        r = np.array([row[:4] for row in rows], dtype=float)
        ax[0].loglog(r[:, 2], r[:, 1], "o-", label=method)
        ax[1].loglog(r[:, 3], r[:, 1], "o-", label=method)
        for rt, e, w, *_ in rows:
            ax[0].annotate(f"{rt:g}", (w, e), fontsize=7)
    ax[0].set_xlabel("wall time [s]")
    ax[1].set_xlabel("right-hand-side evaluations")
    for a in ax:
        a.set_ylabel(c["ylabel"], fontsize=8)
        a.grid(alpha=0.3, which="both")
        a.legend()
    fig.suptitle(f"Work-precision, {c['title']}\n{c['scenario']}; labels: rtol = atol", fontsize=9)
    fig.tight_layout()
    fig.savefig(f"docs/performance/work_precision{c['suffix']}.png", dpi=120)
    path = f"docs/performance/work_precision{c['suffix']}.md"
    with open(path, "w") as f:
        f.write("| method | rtol = atol | error | wall [s] | RHS evaluations | steps | Newton iterations "
                "| energy balance | implicit from [s] |\n")
        f.write("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n")
        for method, rows in results.items():
            for rt, e, w, n, st, ni, drift, switch in rows:
                drift_text = "-" if drift is None else f"{drift:.1e}"
                switch_text = "-" if switch is None else f"{switch:.0f}"
                f.write(f"| {method} | {rt:g} | {e:.2e} | {w:.3f} | {n} | {st} | {ni} | {drift_text} | "
                        f"{switch_text} |\n")
    print(open(path).read())


for case in (["nonstiff", "stiff"] if which == "both" else [which]):
    measure(case)
