#!/usr/bin/env python3
"""Work-precision of the integrators on the station-keeping case (Fig. 5), 4 orbits.

Usage: /usr/bin/python3 scripts/work_precision.py [build/tethys]
Runs `tethys run` for each method and rtol (atol = rtol) with one output at the end, measures the
error at t_end against a run at rtol = atol = 1e-13 (explicit8), and writes
docs/performance/work_precision.png and docs/performance/work_precision.md.
"""
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

exe = sys.argv[1] if len(sys.argv) > 1 else "build/tethys"
scen = "scenarios/stss-3body-stationkeeping.yaml"
work = "build/work_precision"
cols = ["station.pitch_deg", "station.roll_deg", "tether.pitch_deg", "tether.roll_deg", "tether.long1_m",
        "tether.inplane1_m", "tether.outplane1_m", "subsatellite.pitch_deg"]


def run(method, rtol):
    d = os.path.join(work, f"{method}-{rtol:g}")
    args = [exe, "run", scen, "-o", d, "--quiet", "--set", "simulation.output_interval_s=21671.0543",
            "--set", f"simulation.integrator.method={method}", "--set", f"simulation.integrator.rtol={rtol}",
            "--set", f"simulation.integrator.atol={rtol}"]
    subprocess.run(args, check=True)
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    with open(os.path.join(d, "timeseries.csv")) as f:
        header = f.readline().strip().split(",")
        last = [float(v) for v in f.readlines()[-1].split(",")]
    row = dict(zip(header, last))
    return s, np.array([row[c] for c in cols])


ref_s, ref = run("explicit8", 1e-13)
results = {}
for method in ("explicit", "explicit8", "implicit"):
    for rtol in (1e-6, 1e-8, 1e-9, 1e-10, 1e-12):
        if method == "implicit" and rtol < 1e-10:
            continue  # the DIRK method is far slower at tight tolerances (see the table)
        s, v = run(method, rtol)
        err = np.max(np.abs(v - ref) / np.maximum(1.0, np.abs(ref)))
        results.setdefault(method, []).append((rtol, err, s["wall_time_s"], s["rhs_evaluations"], s["steps"]))
os.makedirs("docs/performance", exist_ok=True)
fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
for method, rows in results.items():
    r = np.array(rows)
    ax[0].loglog(r[:, 2], r[:, 1], "o-", label=method)
    ax[1].loglog(r[:, 3], r[:, 1], "o-", label=method)
    for rt, e, w, n, _ in rows:
        ax[0].annotate(f"{rt:g}", (w, e), fontsize=7)
ax[0].set_xlabel("wall time [s]")
ax[1].set_xlabel("right-hand-side evaluations")
for a in ax:
    a.set_ylabel("error at t_end (max over 8 outputs, deg or m)")
    a.grid(alpha=0.3, which="both")
    a.legend()
fig.suptitle("Work-precision, stss-3body-stationkeeping (4 orbits), reference rtol 1e-13 (explicit8)\n"
             "scenarios/stss-3body-stationkeeping.yaml; labels: rtol = atol", fontsize=9)
fig.tight_layout()
fig.savefig("docs/performance/work_precision.png", dpi=120)
with open("docs/performance/work_precision.md", "w") as f:
    f.write("| method | rtol = atol | error at t_end | wall [s] | RHS evaluations | steps |\n")
    f.write("| --- | --- | --- | --- | --- | --- |\n")
    for method, rows in results.items():
        for rt, e, w, n, st in rows:
            f.write(f"| {method} | {rt:g} | {e:.2e} | {w:.3f} | {n} | {st} |\n")
print(open("docs/performance/work_precision.md").read())
