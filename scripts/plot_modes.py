#!/usr/bin/env python3
"""Figures of `tethys modes -o DIR`: modes.png (the shapes of the lowest modes, from modes.json)
and, after a length sweep, frequencies_vs_length.png (from modes_vs_length.csv).

Usage: plot_modes.py DIR
A mode's shape is its right eigenvector over the configuration coordinates (docs/theory.md 12),
each divided by the length that makes it an angle (a modal coordinate by its tether's length:
a deflection over the length), turned so that its largest entry is real and positive: a bar per coordinate for up to 40
coordinates, for longer chains a line per kind of coordinate (pitch, roll, rot_y, long1, ...)
along the chain.
"""
import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import output_files  # noqa: E402 (scripts/, beside this file)

MAX_MODES = 12


def save(fig, out_dir, name):
    """out_dir/name, written whole or not at all (output_files.new_file)."""
    with output_files.new_file(out_dir, name) as tmp:
        fig.savefig(tmp, dpi=110, format="png")


def kind(name):
    """A coordinate's kind: the part after the link name, mode numbers kept (tether.long1 ->
    long1)."""
    return name.split(".", 1)[1] if "." in name else name


def plot_shapes(out_dir, doc):
    modes = doc["modes"][:MAX_MODES]
    names = doc["coordinates"]
    if not modes or not names:
        return None
    cols = 3 if len(modes) > 4 else len(modes)
    rows = math.ceil(len(modes) / cols)
    tall = len(names) <= 40
    height = max(2.2, 0.18 * len(names) + 1.0) if tall else 2.6
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, height * rows), squeeze=False)
    for ax in axes.flat[len(modes):]:
        ax.axis("off")
    for i, (ax, m) in enumerate(zip(axes.flat, modes)):
        shape = np.array(m["shape"]["real"]) + 1j * np.array(m["shape"]["imag"])
        shape = shape / np.array(doc.get("coordinate_angle_length_m", [1.0] * len(shape)))
        big = np.argmax(np.abs(shape))
        if abs(shape[big]) > 0:
            shape = shape * np.conj(shape[big]) / abs(shape[big]) ** 2  # (largest entry 1)
        period = m["period_s"]
        lam = abs(complex(*m["eigenvalue"]))
        title = f"#{i + 1}: {m['frequency_over_n']:.4g} n"
        if lam <= 1e-4 * doc["mean_motion_rad_s"]:  # (zero to the differences: theory.md 12.4)
            title += ", neutral"
        elif not period:
            title += f", {'grows' if m['growth_rate_1_s'] > 0 else 'decays'} at "
            title += f"{abs(m['growth_rate_1_s']):.2e}/s"
        else:
            title += f", {period:.0f} s"
            if m["growth_rate_1_s"] > 1e-8 * lam:
                title += f", grows {m['growth_rate_1_s']:.1e}/s"
        ax.set_title(title, fontsize=9)
        if tall:
            y = np.arange(len(names))
            ax.barh(y, shape.real, color="tab:blue", label="in phase")
            if np.any(np.abs(shape.imag) > 1e-3):
                ax.barh(y, shape.imag, color="tab:orange", alpha=0.6, label="quadrature")
            ax.set_yticks(y)
            ax.set_yticklabels(names if i % cols == 0 else [], fontsize=7)
            ax.invert_yaxis()
            ax.axvline(0.0, color="k", lw=0.5)
            ax.set_xlim(-1.05, 1.05)
        else:
            groups = {}
            for j, n in enumerate(names):
                groups.setdefault(kind(n), []).append(shape[j].real)
            for k, v in groups.items():
                if np.max(np.abs(v)) > 0.05:
                    ax.plot(np.arange(len(v)), v, ".-", lw=0.8, ms=2, label=k)
            ax.set_xlabel("link of that kind, along the chain", fontsize=8)
            ax.set_ylim(-1.05, 1.05)
            ax.legend(fontsize=6, ncol=2)
        ax.set_xlabel(ax.get_xlabel() or "shape [rad-equivalent], largest 1", fontsize=8)
    fig.suptitle(f"{doc['name']}: natural modes at t = {doc['t_s']:.0f} s "
                 f"(n = {doc['mean_motion_rad_s']:.4e} rad/s)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    save(fig, out_dir, "modes.png")
    plt.close(fig)
    return "modes.png"


def plot_sweep(out_dir, path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    rows = [r for r in rows if r["frequency_over_n"] not in ("", "nan")]
    if not rows:
        return None
    fig, ax = plt.subplots(figsize=(9, 5.5))
    # A mode by the coordinate it is mostly in, mode numbers dropped: with the link's name for up
    # to 10 such (tether.long, subsatellite.rot_z), by kind alone for longer chains.
    full = {re.sub(r"\d+$", "", r["dominant"]) for r in rows}
    label = (lambda d: re.sub(r"\d+$", "", d)) if len(full) <= 10 else (
        lambda d: re.sub(r"\d+$", "", kind(d)))
    kinds = sorted({label(r["dominant"]) for r in rows})
    colors = dict(zip(kinds, plt.cm.tab10.colors * 3))
    markers = dict(zip(kinds, "osv^D<>phx+*" * 3))
    for k in kinds:
        pts = [(float(r["length_m"]), float(r["frequency_over_n"])) for r in rows
               if label(r["dominant"]) == k and float(r["frequency_over_n"]) > 0]
        if pts:
            x, y = zip(*pts)
            ax.plot(x, y, markers[k], ms=5, mfc="none", mew=1.0, color=colors[k], label=k)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"{rows[0]['link']} length [m] (frozen)")
    ax.set_ylabel("frequency / orbit rate n")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(title="mode mostly in", fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title("natural frequencies against tether length (a linearization at each length, "
                 "at its relative equilibrium)", fontsize=9)
    fig.tight_layout()
    save(fig, out_dir, "frequencies_vs_length.png")
    plt.close(fig)
    return "frequencies_vs_length.png"


def draw(out_dir):
    """The figures that apply to out_dir; returns their names."""
    files = []
    modes = os.path.join(out_dir, "modes.json")
    if os.path.exists(modes):
        with open(modes) as f:
            name = plot_shapes(out_dir, json.load(f))
        if name:
            files.append(name)
    sweep = os.path.join(out_dir, "modes_vs_length.csv")
    stale = os.path.join(out_dir, "frequencies_vs_length.png")
    if os.path.exists(sweep):
        name = plot_sweep(out_dir, sweep)
        if name:
            files.append(name)
    elif os.path.lexists(stale):
        os.remove(stale)  # (a figure of an earlier sweep in this folder)
    return files


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    out_dir = sys.argv[1]
    try:
        files = draw(out_dir)
    except OSError as e:
        print(f"tethys modes: a figure could not be written: {e}", file=sys.stderr)
        return 4
    if not files:
        print(f"plot_modes.py: nothing to plot in {out_dir}", file=sys.stderr)
        return 1
    print("figures: " + ", ".join(os.path.join(out_dir, f) for f in files))
    return 0


if __name__ == "__main__":
    sys.exit(main())
