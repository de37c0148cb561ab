#!/usr/bin/env python3
"""Table and log-log plot of the state-derivative benchmark (Google Benchmark JSON output).

Usage: /usr/bin/python3 scripts/bench_report.py build-bench/bench.json
Reads the median aggregates of BM_Derivative/N/modes (order N) and BM_DenseSolve/N/modes (the
same link terms, then the assembled dense system and Eigen's LLT), prints a Markdown table with
the per-link cost, the dense / order-N ratio and the log-log slope between N = 101 and 1001, and
writes docs/performance/cost_vs_links.{md,png}.
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import machine as machine_spec  # noqa: E402 (scripts/machine.py)

path = sys.argv[1] if len(sys.argv) > 1 else "build-bench/bench.json"
with open(path) as f:
    data = json.load(f)
ctx = data["context"]
median = {}  # (kind, links, modes) -> median real time [us]
reps = {}
steps = {}  # BM_Step: (links, modes, implicit) -> (median time of a run [us], steps, Newton iterations)
for b in data["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    if b["run_name"].startswith("BM_Step/"):
        links, modes, implicit = (int(v) for v in b["run_name"].split("/")[1:4])
        steps[(links, modes, implicit)] = (b["real_time"], b["steps"], b["newton_iterations"])
        continue
    kind, links, modes = b["run_name"].split("/")[:3]
    assert b["time_unit"] == "us", b["time_unit"]
    median[(kind, int(links), int(modes))] = b["real_time"]
    reps[(kind, int(links), int(modes))] = b["repetitions"]
if not median:
    sys.exit(f"{path}: no median aggregates (run with --benchmark_repetitions >= 2)")

# The table's rows and columns: the derivative's benchmarks (the others have other parameters).
sizes = sorted({k[1] for k in median if k[0] == "BM_Derivative"})
modes_list = sorted({k[2] for k in median if k[0] == "BM_Derivative"})


def get(kind, n, m):
    return median.get((kind, n, m))


def fmt(v):
    if v is None:
        return "not run"
    return f"{v:,.0f}" if v >= 100 else f"{v:.3g}"


head = "| links N |"
rule = "| --- |"
for m in modes_list:
    head += f" order-N, {m} mode/dir [us] | per link [ns] | dense, {m} mode/dir [us] | dense / order-N |"
    rule += " --- | --- | --- | --- |"
lines = [head, rule]
for n in sizes:
    row = f"| {n} |"
    for m in modes_list:
        o, d = get("BM_Derivative", n, m), get("BM_DenseSolve", n, m)
        row += f" {fmt(o)} | {1000 * o / n:.0f} |" if o else " not run | |"
        row += f" {fmt(d)} | {d / o:,.1f} |" if (d and o) else f" {fmt(d)} | |"
    lines.append(row)
summary = []
for m in modes_list:
    a, b = get("BM_Derivative", 101, m), get("BM_Derivative", 1001, m)
    if a and b:
        slope = math.log(b / a) / math.log(1001 / 101)
        summary.append(f"- {m} mode(s) per direction: log-log slope between N = 101 and 1001: "
                       f"ln({b:.0f} / {a:.1f}) / ln(1001 / 101) = {slope:.3f}; per link "
                       f"{1000 * a / 101:.0f} ns at N = 101, {1000 * b / 1001:.0f} ns at N = 1001.")
    cross = [n for n in sizes if get("BM_DenseSolve", n, m) and get("BM_Derivative", n, m)
             and get("BM_DenseSolve", n, m) > get("BM_Derivative", n, m)]
    if cross:
        n = cross[0]
        summary.append(f"  Order-N is faster than the dense solve from N = {n} on "
                       f"({get('BM_DenseSolve', n, m) / get('BM_Derivative', n, m):.1f}x there); "
                       f"at N = 101 by {get('BM_DenseSolve', 101, m) / get('BM_Derivative', 101, m):,.0f}x.")
# The linearization (BM_Linearize/N/1): per column of A against one derivative evaluation.
lin_sizes = [n for n in sizes if get("BM_Linearize", n, 1) and get("BM_Derivative", n, 1)]
if lin_sizes:
    cols = {b["run_name"].split("/")[1]: b["columns"] for b in data["benchmarks"]
            if b["run_name"].startswith("BM_Linearize/") and b.get("aggregate_name") == "median"}
    parts = []
    for n in lin_sizes:
        per_column = get("BM_Linearize", n, 1) / cols[str(n)]
        parts.append(f"N = {n}: {cols[str(n)]:.0f} columns, {per_column:.3g} us per column = "
                     f"{per_column / get('BM_Derivative', n, 1):.2f} derivative evaluations")
    a, b = lin_sizes[0], lin_sizes[-1]
    slope = math.log(get("BM_Linearize", b, 1) / get("BM_Linearize", a, 1)) / math.log(b / a)
    summary.append("- Linearization (theory.md 12.2, 1 mode per direction): " + "; ".join(parts)
                   + f". The whole A: log-log slope {slope:.2f} from N = {a} to {b} (O(N) columns "
                   "of O(N) each).")
# A step of each method (BM_Step: 10 s runs from the initial state at rtol = atol = 1e-6).
for m in sorted({k[1] for k in steps}):
    parts = []
    for implicit, name in ((0, "explicit"), (1, "implicit")):
        ns = sorted(n for (n, mm, i) in steps if mm == m and i == implicit)
        if not ns:
            continue
        per_step = {n: steps[(n, m, implicit)][0] / steps[(n, m, implicit)][1] for n in ns}
        desc = ", ".join(f"N = {n}: {per_step[n]:.3g} us ({steps[(n, m, implicit)][1]:.0f} steps"
                         + (f", {steps[(n, m, implicit)][2] / steps[(n, m, implicit)][1]:.2f} Newton "
                            "iterations each" if implicit else "") + ")" for n in ns)
        slope = math.log(per_step[ns[-1]] / per_step[ns[0]]) / math.log(ns[-1] / ns[0])
        parts.append(f"{name} {desc}; log-log slope of the cost per step from N = {ns[0]} to {ns[-1]}: "
                     f"{slope:.3f}")
    summary.append(f"- One step, {m} mode(s) per direction (BM_Step): " + "; ".join(parts) + ".")
nrep = max(reps.values())
caches = ", ".join(f"L{c['level']}{c['type'][0]} {c['size'] // 1024} KiB" for c in ctx["caches"])
machine = (f"{machine_spec.describe()} at {ctx['mhz_per_cpu']} MHz, "
           + (f"caches {caches}" if caches else "caches not reported"))
text = (f"Medians of {nrep} repetitions (interleaved at random), `make bench` "
        f"(`build-bench/bench/tethys_bench`, results in `{path}`), on {machine}.\n\n"
        + "\n".join(lines) + "\n\n" + "\n".join(summary) + "\n")
print(text)
os.makedirs("docs/performance", exist_ok=True)
with open("docs/performance/cost_vs_links.md", "w") as f:
    f.write(text)

fig, ax = plt.subplots(figsize=(7, 5))
styles = {1: "o", 3: "s"}
for m in modes_list:
    xs = [n for n in sizes if get("BM_Derivative", n, m)]
    ax.loglog(xs, [get("BM_Derivative", n, m) for n in xs], styles.get(m, "^") + "-", color="C0",
              label=f"order N, {m} mode(s)/direction")
    xd = [n for n in sizes if get("BM_DenseSolve", n, m)]
    ax.loglog(xd, [get("BM_DenseSolve", n, m) for n in xd], styles.get(m, "^") + "--", color="C3",
              label=f"dense LLT, {m} mode(s)/direction")
n0, t0 = 3, get("BM_Derivative", 3, 1)
if t0:
    ax.loglog([3, 1001], [t0, t0 * 1001 / 3], ":", color="gray", label="slope 1")
    ax.loglog([3, 301], [t0, t0 * (301 / 3) ** 3], "-.", color="gray", label="slope 3")
ax.set_xlabel("links N (rigid bodies and tethers alternating)")
ax.set_ylabel("one state-derivative evaluation [us]")
ax.set_title("Cost against the number of links (medians)")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig("docs/performance/cost_vs_links.png", dpi=120)
print("wrote docs/performance/cost_vs_links.md and docs/performance/cost_vs_links.png")
