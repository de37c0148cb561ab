#!/usr/bin/python3
"""The Python package's costs (make bench; docs/performance.md 7):

1. The per-run overhead of the Python path: tethys.simulate of the shipped 3-body station-keeping
   scenario for one orbit (load, compile, run, DataFrame and summary), against the integration's
   own wall time in the same call (summary.json's wall_time_s, what `tethys run` spends
   integrating); medians of REPS calls.
2. The cost of Python callbacks: the controlled retrieval (a rate reel, scenarios/
   stss-3body-controlled-retrieval.yaml) for one orbit without a callback, with a control law
   that returns nothing (the call alone), and with the exponential rate law written in Python
   (what the built-in law computes, from the links' dicts); each run's wall time and its
   evaluations (summary.json), medians of REPS; per evaluation, the time beyond the run without.
3. Sweep throughput: a 64-run grid (the STSS station keeping, 8 orbits each, about 0.4 s of
   integration a run, so that Dask's per-task cost of milliseconds does not count) on a Dask
   LocalCluster
   of 1 worker and of 2 workers (each cluster started before its timing), in one run of this
   script, alternated REPS_SWEEP times; the ratio of the medians.

Usage: PYTHONPATH=build/python bench/python_bench.py [--reps 15] [--sweep-reps 3]
Prints each result and writes them to docs/performance/python.md.
"""
import argparse
import logging
import math
import warnings
import os
import pathlib
import sys
import statistics
import time

import tethys
from tethys import sweep

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import machine  # noqa: E402 (scripts/machine.py)


def overhead(reps):
    path = str(ROOT / "scenarios" / "stss-3body-stationkeeping.yaml")
    ratios, totals, inner = [], [], []
    tethys.simulate(path, duration_s=10)  # (the first call imports pandas: not a run's cost)
    for _ in range(reps):
        start = time.perf_counter()
        result = tethys.simulate(path, overrides={"simulation.duration_orbits": 1})
        total = time.perf_counter() - start
        integration = result.summary["wall_time_s"]
        totals.append(total)
        inner.append(integration)
        ratios.append((total - integration) / integration)
    return (f"python path, 1-orbit 3-body station keeping, {reps} calls: median "
            f"{statistics.median(totals) * 1e3:.1f} ms a call, of which the integration "
            f"{statistics.median(inner) * 1e3:.1f} ms; overhead median "
            f"{100 * statistics.median(ratios):.2f} % (max {100 * max(ratios):.2f} %)")


def callbacks(reps):
    path = str(ROOT / "scenarios" / "stss-3body-controlled-retrieval.yaml")
    scenario = tethys.load(path, {"simulation.duration_orbits": 1})
    n = 2 * math.pi / scenario.compile().orbit_period_s

    def nothing(t, links):
        return None

    def exponential_rate(t, links):  # T 25 with the scenario's gains (c, l_f, k_p, k_d)
        tether = links[1]
        l, pitch, pitch_rate = tether["length_m"], tether["pitch_rad"], tether["pitch_rate_rad_s"]
        eps0 = -0.25 * (1.0 - 200.0 / l)
        pitch_ref = 0.5 * math.asin(max(-1.0, min(1.0, -4.0 * eps0 / 3.0)))
        rate = n * (-0.25 * (l - 200.0) + l * (0.5 * (pitch - pitch_ref) + pitch_rate / n))
        return {"tether": {"reel_rate_m_s": rate}}

    laws = {"none": None, "no-op": nothing, "exponential rate law": exponential_rate}
    wall = {k: [] for k in laws}
    evaluations = {}
    for _ in range(reps):  # (alternated, so that the machine's drift hits each alike)
        for name, law in laws.items():
            result = tethys.simulate(scenario, control=law)
            wall[name].append(result.summary["wall_time_s"])
            evaluations[name] = result.summary["rhs_evaluations"]
    base = statistics.median(wall["none"])
    lines = []
    for name in ("no-op", "exponential rate law"):
        t = statistics.median(wall[name])
        per = (t - base) / evaluations[name]
        lines.append(f"Python control law ({name}), 1 orbit of the controlled retrieval, "
                     f"medians of {reps}: {t:.3f} s against {base:.3f} s without, "
                     f"{t / base:.2f} times; {per * 1e6:.1f} us an evaluation beyond "
                     f"({evaluations[name]} evaluations)")
    return lines


def throughput(reps):
    from distributed import Client, LocalCluster
    study = {"scenario": str(ROOT / "scenarios" / "stss-3body-stationkeeping.yaml"),
             "overrides": {"simulation.duration_orbits": 8},
             "grid": {"links.subsatellite.rigid.mass_kg": [250.0 + 25.0 * i for i in range(16)],
                      "links.tether.tether.damping": [0.0, 0.005, 0.01, 0.02]},
             "metrics": {"max_pitch_deg": {"column": "tether.pitch_deg", "reduce": "absmax"}}}
    definition = sweep.Study(study)
    times = {1: [], 2: []}
    for _ in range(reps):
        for n in (1, 2):
            with LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                              dashboard_address=None, silence_logs=logging.ERROR) as cluster, \
                    Client(cluster) as client:
                client.wait_for_workers(n)
                client.run(lambda: __import__("tethys"))  # (imported before the timing)
                start = time.perf_counter()
                table = sweep.run(definition, client=client, progress=False)
                times[n].append(time.perf_counter() - start)
                assert len(table) == 64 and (table["status"] == "completed").all()
    one, two = statistics.median(times[1]), statistics.median(times[2])
    return (f"64-run sweep: 1 worker {one:.2f} s, 2 workers {two:.2f} s (medians of {reps}); "
            f"speed-up {one / two:.2f}x on {os.cpu_count()} cores")


def main():
    warnings.filterwarnings("ignore", category=DeprecationWarning)
    logging.getLogger("distributed").setLevel(logging.CRITICAL)
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reps", type=int, default=15)
    parser.add_argument("--sweep-reps", type=int, default=3)
    args = parser.parse_args()
    lines = [overhead(args.reps)] + callbacks(max(3, args.reps // 3)) + [throughput(args.sweep_reps)]
    for line in lines:
        print(line)
    with open(ROOT / "docs" / "performance" / "python.md", "w") as f:
        f.write("# The Python package's costs\n\nWritten by `bench/python_bench.py` (`make bench`) "
                f"on {machine.describe()}; one run, medians inside it.\n\n")
        f.write("".join(f"- {line}\n" for line in lines))


if __name__ == "__main__":
    main()
