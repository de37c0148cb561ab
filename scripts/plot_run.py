#!/usr/bin/env python3
"""Figures of one tethys run: attitude.png, vibration.png, tension.png, invariants.png,
control.png when the run has controlled reels or attachments (docs/theory.md 5.1-5.4),
environment.png when it has an environment (docs/theory.md 11), and deorbit.png when its drag or
Lorentz force does work (docs/theory.md 11.8).

Usage: plot_run.py RUN_DIR   (RUN_DIR holds timeseries.csv and summary.json from `tethys run`)
Laid out like the paper's figures: "a) Attitude response" (pitch, roll and a body's yaw of every
link against orbits) and "b) Vibration response" (each direction's modal coordinates, and the
transverse deflections at l/4, l/2 and 3l/4). Up to 6 links (3 tethers) a panel per link; beyond,
one panel per quantity with the links overlaid and a legend, so that a 21-link chain's figures
keep the width of a 3-link one. figures() gives the matplotlib figures without writing them.
"""
import io
import json
import os
import stat
import sys
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


try:  # (in the tethys package, this file is tethys._plot_run)
    from . import _output_files as output_files
except ImportError:  # (scripts/, beside this file)
    import output_files

#: [m] The equatorial radius (WGS-84) the mean altitude counts from.
EARTH_RADIUS_M = 6378137.0
#: The largest summary.json read [bytes]: tethys writes a few kB.
SUMMARY_LIMIT = 1 << 20
#: The columns of every time series `tethys run` writes that the figures read.
REQUIRED_COLUMNS = ("time_s", "orbits", "energy_rel_j", "energy_dev_j", "jacobi_dev_j",
                    "power_prescribed_w", "dissipation_w", "angmom_rel", "angmom_dev_x",
                    "angmom_dev_y", "angmom_dev_z")


class InputError(ValueError):
    """A file of the run folder that cannot be drawn: the message names it and says why."""


def load(run_dir):
    """(header, {column: values}, summary) of a run folder; InputError naming the file when
    timeseries.csv is not a time series tethys wrote (not a regular file, not text, no rows,
    rows of another width, a cell that is not a number, a column missing) or summary.json is not
    a JSON object."""
    path = os.path.join(run_dir, "timeseries.csv")
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}") from None
    with os.fdopen(fd, "rb") as f:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise InputError(f"{path} is not a regular file")
        try:
            first = f.readline(1 << 20).decode("utf-8")
            header = first.rstrip("\r\n").split(",")
            if not first.strip():
                raise ValueError("no header line")
            if len(set(header)) != len(header) or not all(header):
                raise ValueError("the header is not a list of distinct column names")
            missing = [n for n in REQUIRED_COLUMNS if n not in header]
            if missing:
                raise ValueError(f"no column {missing[0]!r}")
            text = io.TextIOWrapper(f, encoding="utf-8", errors="strict")
            with warnings.catch_warnings():  # (no rows: said below, not warned)
                warnings.simplefilter("ignore")
                data = np.loadtxt(text, delimiter=",", ndmin=2, dtype=float)
        except (UnicodeDecodeError, ValueError) as e:
            raise InputError(f"{path} is not a tethys time series: {e}") from None
    if data.shape[0] == 0:
        raise InputError(f"{path} has no rows (the run wrote none)")
    if data.shape[1] != len(header):
        raise InputError(f"{path}: rows of {data.shape[1]} values under {len(header)} columns")
    cols = {name: data[:, i] for i, name in enumerate(header)}
    summary = {}
    spath = os.path.join(run_dir, "summary.json")
    if os.path.lexists(spath):
        try:
            summary = json.loads(output_files.read_regular(spath, SUMMARY_LIMIT).decode("utf-8"))
        except (OSError, ValueError) as e:  # (JSONDecodeError and UnicodeDecodeError among them)
            raise InputError(f"{spath} is not a run's summary ({e})") from None
        if not isinstance(summary, dict):
            raise InputError(f"{spath} is not a run's summary (not a JSON object)")
    return header, cols, summary


def links(header):
    names = []
    for h in header:
        if h.endswith(".pitch_deg"):
            names.append(h[: -len(".pitch_deg")])
    tethers = [n for n in names if n + ".length_m" in header]
    return names, tethers


#: More links than this (attitude) or tethers than half of it (vibration, tension): one panel per
#: quantity with the links overlaid and a legend, instead of a panel per link.
OVERLAY_LINKS = 6
FIG_WIDTH = 11.0  # [in] at 120 dpi: 1320 px, whatever the chain


def title(fig, summary, what):
    name = summary.get("name", "")
    scen = summary.get("scenario", "")
    status = "" if summary.get("ok", True) else "\n(run stopped early: " + str(summary.get("error")) + ")"
    # (the user's text is drawn as it is, never as math: a '$' in a path is a '$')
    fig.suptitle(f"{name}: {what}\n{scen}{status}", fontsize=10, parse_math=False)


def finish(fig, axes, summary, what):
    """The time axis under the bottom row, and the title."""
    for ax in axes[-1]:
        ax.set_xlabel("time [orbits]")
    title(fig, summary, what)
    return fig


def figure(rows, cols, row_height, sharex=True):
    """A figure of rows x cols panels, FIG_WIDTH wide, laid out by matplotlib's constrained
    layout (the title above the panels, not over the first one)."""
    return plt.subplots(rows, cols, figsize=(FIG_WIDTH, row_height * rows + 1.3), sharex=sharex,
                        squeeze=False, layout="constrained")


def overlay(ax, x, series, names, ylabel, legend):
    """Several links' series in one panel, coloured along the chain (the same link, the same
    colour in every panel of the group); the legend, outside on the right, where asked."""
    cmap = plt.get_cmap("viridis")
    for k, (y, n) in enumerate(zip(series, names)):
        ax.plot(x, y, lw=0.7, color=cmap(k / max(len(names) - 1, 1)), label=n)
    ax.set_ylabel(ylabel, fontsize=8)
    if legend:
        ax.legend(fontsize=6, ncol=max(1, (len(names) + 24) // 25), loc="upper left",
                  bbox_to_anchor=(1.0, 1.0), borderaxespad=0.2)


def grid_of(panels, row_height):
    """A figure for a list of panels: one column up to 4 panels, else two, filled row by row;
    the unused last one hidden. Returns (fig, axes as a 2-D array, the panels' axes in order)."""
    cols = 1 if len(panels) <= 4 else 2
    rows = (len(panels) + cols - 1) // cols
    fig, axes = figure(rows, cols, row_height)
    flat = list(axes.flat)
    for ax in flat[len(panels):]:
        ax.set_axis_off()
        # (the panel above it carries the column's time axis)
        flat[flat.index(ax) - cols].xaxis.set_tick_params(labelbottom=True)
        flat[flat.index(ax) - cols].set_xlabel("time [orbits]")
    return fig, axes, flat[:len(panels)]


def continuous(angle):
    """An angle continuous through +-180 deg (the CSV keeps 3-2-1 angles)."""
    return np.degrees(np.unwrap(np.radians(angle)))


ANGLES = [("pitch", r"pitch $\alpha$"), ("roll", r"roll $\beta$"), ("yaw", r"yaw $\gamma$")]


def attitude(header, c, summary):
    """Pitch, roll and (bodies) yaw of every link relative to the local orbital frame."""
    names, tethers = links(header)
    bodies = [n for n in names if n not in tethers]
    x = c["orbits"]
    if len(names) > OVERLAY_LINKS:
        quantities = [(b, q, lab) for b in ("bodies", "tethers") for q, lab in ANGLES
                      if not (b == "tethers" and q == "yaw")]
        quantities = [(b, q, lab) for b, q, lab in quantities if (bodies if b == "bodies" else tethers)]
        fig, axes = figure(len(quantities), 1, 1.9)
        for i, (ax, (kind, q, lab)) in enumerate(zip(axes[:, 0], quantities)):
            group = bodies if kind == "bodies" else tethers
            series = [continuous(c[f"{n}.{q}_deg"]) if q != "roll" else c[f"{n}.{q}_deg"] for n in group]
            first = i == 0 or quantities[i - 1][0] != kind  # the group's first panel
            overlay(ax, x, series, group, f"{kind}\n{lab} [deg]", legend=first)
            ax.grid(alpha=0.3)
    else:
        fig, axes = figure(len(names), 3, 1.7)
        for i, n in enumerate(names):
            for j, (q, lab) in enumerate(ANGLES):
                ax = axes[i][j]
                ax.grid(alpha=0.3)
                if q == "yaw" and n in tethers:  # (docs/theory.md 3.3: a tether's spin is a gauge)
                    ax.text(0.5, 0.5, "a tether has no yaw\n(its spin is in its transverse modes)",
                            ha="center", va="center", fontsize=7, transform=ax.transAxes)
                    ax.set_ylabel(f"{n}\n{lab}", fontsize=8)
                    ax.set_yticks([])
                    continue
                angle = c[f"{n}.{q}_deg"]
                ax.plot(x, angle if q == "roll" else continuous(angle), lw=0.8,
                        color="C1" if n in tethers else "C0")
                ax.set_ylabel(f"{n}\n{lab} [deg]", fontsize=8)
    return finish(fig, axes, summary, "a) Attitude response (relative to the local orbital frame)")


def modal_columns(header, n, what):
    """The tether's modal coordinates of one direction, in mode order (long1_m, long2_m, ...)."""
    cols = []
    k = 1
    while f"{n}.{what}{k}_m" in header:
        cols.append(f"{n}.{what}{k}_m")
        k += 1
    return cols


DIRECTIONS = [("long", "longitudinal"), ("inplane", "in-plane"), ("outplane", "out-of-plane")]
POINTS = [("quarter_m", "l/4"), ("mid_m", "l/2"), ("3quarter_m", "3l/4")]


def vibration(header, c, summary):
    """Mode-resolved vibration: each direction's modal coordinates, and the in-plane and
    out-of-plane deflections at the quarter points and the middle (a second transverse mode,
    zero at l/2, shows at l/4). None without tethers."""
    _, tethers = links(header)
    if not tethers:
        return None
    x = c["orbits"]
    if len(tethers) > OVERLAY_LINKS // 2:
        panels = []  # (label, series): modal coordinates by direction (3 modes at most), then points
        for what, lab in DIRECTIONS:
            modes = max(len(modal_columns(header, n, what)) for n in tethers)
            for m in range(min(modes, 3)):  # (further modes: in the time series)
                panels.append((f"{lab} mode {m + 1} [m]",
                               [c.get(f"{n}.{what}{m + 1}_m", np.full_like(x, np.nan)) for n in tethers]))
        for plane, lab in (("inplane", "in-plane v"), ("outplane", "out-of-plane w")):
            for suffix, at in POINTS:
                panels.append((f"{lab}({at}) [m]", [c[f"{n}.{plane}_{suffix}"] for n in tethers]))
        fig, axes, order = grid_of(panels, 1.7)
        for k, (ax, (lab, series)) in enumerate(zip(order, panels)):
            overlay(ax, x, series, tethers, lab, legend=k == (1 if len(order) > 4 else 0))
            ax.grid(alpha=0.3)
    else:
        fig, axes = figure(5, len(tethers), 1.6)
        for j, n in enumerate(tethers):
            for i, (what, lab) in enumerate(DIRECTIONS):
                ax = axes[i][j]
                ax.grid(alpha=0.3)
                cols = modal_columns(header, n, what)
                for k, col in enumerate(cols):
                    ax.plot(x, c[col], lw=0.6, label=f"mode {k + 1}")
                if not cols:
                    ax.text(0.5, 0.5, f"no {lab} modes", ha="center", va="center", fontsize=7,
                            transform=ax.transAxes)
                elif len(cols) > 1:
                    ax.legend(fontsize=6, ncol=min(len(cols), 5))
                ax.set_ylabel(f"{lab}\nmodal coordinates [m]", fontsize=8)
                if i == 0:
                    ax.set_title(n, fontsize=9)
            for i, (plane, lab) in enumerate((("inplane", "in-plane v"), ("outplane", "out-of-plane w"))):
                ax = axes[3 + i][j]
                for suffix, at in POINTS:
                    ax.plot(x, c[f"{n}.{plane}_{suffix}"], lw=0.6, label=f"at {at}")
                ax.legend(fontsize=6, ncol=3)
                ax.set_ylabel(f"{lab} [m]", fontsize=8)
                ax.grid(alpha=0.3)
    return finish(fig, axes, summary, "b) Vibration response (modal coordinates; deflections at l/4, l/2, 3l/4)")


def tension(header, c, summary):
    """Tension at both ends, reel force and length of every tether. None without tethers."""
    _, tethers = links(header)
    if not tethers:
        return None
    x = c["orbits"]
    if len(tethers) > OVERLAY_LINKS // 2:
        fig, axes = figure(4, 1, 2.0)
        quantities = [("tension_base_n", "tension at the root [N]"), ("tension_tip_n", "tension at the tip [N]"),
                      ("reel_force_n", "reel force [N]"), ("length_m", "length [m]")]
        for i, (ax, (q, lab)) in enumerate(zip(axes[:, 0], quantities)):
            overlay(ax, x, [c[f"{n}.{q}"] for n in tethers], tethers, lab, legend=i == 0)
            ax.grid(alpha=0.3)
        slack = np.array([c[f"{n}.slack"] > 0.5 for n in tethers])
        if slack.any():
            rows = np.nonzero(slack.any(axis=1))[0]
            axes[0][0].plot(x[slack.any(axis=0)], np.zeros(slack.any(axis=0).sum()), "r.", ms=2)
            axes[0][0].set_title("slack somewhere (red): " + ", ".join(tethers[r] for r in rows[:8]),
                                 fontsize=8)
        axes[0][0].axhline(0.0, color="k", lw=0.5)
    else:
        fig, axes = figure(2, len(tethers), 2.6)
        for j, n in enumerate(tethers):
            ax = axes[0][j]
            ax.plot(x, c[f"{n}.tension_base_n"], lw=0.6, label="at the root (attachment, deployer exit)")
            ax.plot(x, c[f"{n}.tension_tip_n"], lw=0.6, label="at the tip")
            slack = c[f"{n}.slack"] > 0.5
            if slack.any():
                ax.plot(x[slack], np.zeros(slack.sum()), "r.", ms=2, label="slack somewhere")
            ax.axhline(0.0, color="k", lw=0.5)
            ax.set_ylabel("tension [N]")
            ax.set_title(n, fontsize=9)
            ax.legend(fontsize=7)
            ax.grid(alpha=0.3)
            ax = axes[1][j]
            ax.plot(x, c[f"{n}.reel_force_n"], lw=0.6, color="C2")
            ax.set_ylabel("reel force [N]")
            ax2 = ax.twinx()
            ax2.plot(x, c[f"{n}.length_m"] / 1e3, lw=1.0, color="C3", ls="--")
            ax2.set_ylabel("length [km] (dashed)", color="C3")
            ax.grid(alpha=0.3)
    return finish(fig, axes, summary, "Tether tension, reel force and length")


def invariants(header, c, summary):
    """The energy statement that applies (summary.json's energy_drift_measure) and the angular
    momentum where it is conserved; where nothing is, says so instead of plotting a change."""
    x = c["orbits"]
    t = c["time_s"]
    measure = summary.get("energy_drift_measure") or ""
    pinned = summary.get("first_link", "pinned") == "pinned"
    fig, axes = figure(2, 1, 2.6)
    ax = axes[0][0]
    if summary and summary.get("energy_drift_rel") is None:
        # A first link pinned to an elliptic orbit, or pinned under the environment's forces: the
        # prescribed motion does work on the system (docs/theory.md 8); no energy statement holds.
        ax.plot(x, c["energy_rel_j"], lw=0.8, color="C7", label="E_rel, energy relative to the centre of mass")
        ax.set_title("nothing is conserved (" + str(measure).replace("none applies: ", "") +
                     ")\nno drift is measured; the energy is shown as it is", fontsize=8, wrap=True,
                     parse_math=False)
        ax.set_ylabel("energy [J]")
        ax.legend(fontsize=8)
    else:
        erel0 = max(abs(c["energy_rel_j"][0]), 1e-300)
        e = c["jacobi_dev_j"] if pinned else c["energy_dev_j"]
        label = "Jacobi integral E - n H_z" if pinned else "total energy E"
        balance = c["power_prescribed_w"] - 2.0 * c["dissipation_w"]
        if "power_environment_w" in c:
            balance = balance + c["power_environment_w"]
        work = np.concatenate([[0.0], np.cumsum(0.5 * (balance[1:] + balance[:-1]) * np.diff(t))])
        if np.max(np.abs(balance)) == 0.0:
            ax.plot(x, (e - e[0]) / erel0, lw=0.8, label=f"change of the {label}")
            ax.set_ylabel("change / |E_rel(0)| [-]")
        else:
            ax.plot(x, e - e[0], lw=1.2, label=f"change of the {label}")
            ax.plot(x, work, lw=0.8, ls="--",
                    label="work of reels, drives and the environment - 2 int W dt (trapezoid)")
            ax.set_ylabel("energy [J]")
        ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax = axes[1][0]
    if pinned:
        ax.plot(x, c["angmom_rel"], lw=0.8, color="C7", label="|H_rel|, about the centre of mass")
        ax.set_title("angular momentum not conserved: the first link's orbit is prescribed (it exerts a torque);"
                     " shown as it is", fontsize=8)
        ax.set_ylabel("|H_rel| [kg m^2/s]")
        ax.legend(fontsize=8)
    else:
        hrel0 = max(c["angmom_rel"][0], 1e-300)
        h = np.stack([c["angmom_dev_x"], c["angmom_dev_y"], c["angmom_dev_z"]], axis=1)
        ax.plot(x, np.linalg.norm(h - h[0], axis=1) / hrel0, lw=0.8)
        ax.set_ylabel("|H - H(0)| / |H_rel(0)| [-]")
    ax.set_xlabel("time [orbits]")
    ax.grid(alpha=0.3)
    title(fig, summary, "Invariants and the energy balance")
    return fig


def control(header, c, summary):
    """Controlled reels (length, rate and its command, or the brake force against the reel force,
    and the reel's power) and controlled attachments (offset and its command, the drive's power).
    None when nothing is controlled."""
    reels = [h[: -len(".length_rate_m_s")] for h in header if h.endswith(".length_rate_m_s")]
    offsets = [h[: -len(".offset_power_w")] for h in header if h.endswith(".offset_power_w")]
    panels = [("reel", n) for n in reels] + [("offset", n) for n in offsets]
    if not panels:
        return None
    x = c["orbits"]
    fig, axes = figure(3, len(panels), 2.3)
    for j, (kind, n) in enumerate(panels):
        top, mid, low = axes[0][j], axes[1][j], axes[2][j]
        if kind == "reel":
            top.plot(x, c[f"{n}.length_m"] / 1e3, lw=1.0, color="C3")
            top.set_ylabel("length [km]")
            top.set_title(f"{n}: reel", fontsize=9)
            if f"{n}.reel_rate_cmd_m_s" in c:
                mid.plot(x, c[f"{n}.reel_rate_cmd_m_s"], lw=0.8, ls="--", label="commanded rate (after its limit)")
            mid.plot(x, c[f"{n}.length_rate_m_s"], lw=0.8, label="rate ldot")
            mid.set_ylabel("rate [m/s]")
            if f"{n}.reel_force_cmd_n" in c:
                ax2 = mid.twinx()
                ax2.plot(x, c[f"{n}.reel_force_cmd_n"], lw=0.8, color="C4", label="brake force command")
                ax2.plot(x, c[f"{n}.reel_force_n"], lw=0.6, color="C5", ls=":", label="reel force at the exit")
                ax2.set_ylabel("force [N]", color="C4")
                ax2.legend(fontsize=7, loc="lower right")
            mid.legend(fontsize=7, loc="upper right")
            low.plot(x, c[f"{n}.reel_power_w"], lw=0.8, color="C2")
            low.set_ylabel("reel power f_l ldot [W]")
        else:
            for i, axis in enumerate("xyz"):
                cmd = c[f"{n}.offset_cmd_{axis}_m"]
                pos = c[f"{n}.offset_{axis}_m"]
                if np.ptp(cmd) == 0.0 and np.ptp(pos) == 0.0:
                    continue
                top.plot(x, pos, lw=0.9, color=f"C{i}", label=f"offset {axis}")
                top.plot(x, cmd, lw=0.6, ls="--", color=f"C{i}", label=f"command {axis}")
            top.set_ylabel("attachment [m] (parent's axes)")
            top.set_title(f"{n}: attachment drive", fontsize=9)
            top.legend(fontsize=7)
            mid.plot(x, c[f"{n}.pitch_deg"], lw=0.8, label="tether pitch")
            mid.plot(x, c[f"{n}.roll_deg"], lw=0.8, label="tether roll")
            mid.set_ylabel("angle [deg]")
            mid.legend(fontsize=7)
            low.plot(x, c[f"{n}.offset_power_w"], lw=0.8, color="C2")
            low.set_ylabel("drive power [W]")
        for ax in (top, mid, low):
            ax.grid(alpha=0.3)
        low.set_xlabel("time [orbits]")
    title(fig, summary, "Controlled actuators")
    return fig


def environment(header, c, summary):
    """The orbit under the environment: the centre of mass's height, its osculating elements, the
    environment's power, and a current-carrying tether's current, EMF and Lorentz force. None
    without an environment."""
    if "cm_altitude_m" not in c:
        return None
    edt = [h[: -len(".current_a")] for h in header if h.endswith(".current_a")]
    rows = 3 if edt else 2
    x = c["orbits"]
    fig, axes = figure(rows, 2, 2.6)
    ax = axes[0][0]
    ax.plot(x, c["cm_altitude_m"] / 1e3, lw=0.6, color="C0", label="height of the centre of mass")
    ax.plot(x, (c["osc_semi_major_axis_m"] - EARTH_RADIUS_M) / 1e3, lw=0.5, color="C3",
            label="osculating a - R_E")
    ax.plot(x, c["mean_altitude_m"] / 1e3, lw=1.4, color="k", label="mean a - R_E (T 84)")
    ax.set_ylabel("[km]")
    ax.legend(fontsize=7)
    ax = axes[0][1]
    ax.plot(x, c["osc_eccentricity"], lw=0.8, color="C1")
    ax.set_ylabel("osculating eccentricity")
    ax = axes[1][0]
    for i, (col, lab) in enumerate((("osc_inclination_deg", "inclination"), ("osc_raan_deg", "RAAN"))):
        v = np.degrees(np.unwrap(np.radians(c[col])))
        ax.plot(x, v - v[0], lw=0.8, color=f"C{i}", label=f"{lab} - {v[0]:.3f} deg")
    ax.set_ylabel("change [deg]")
    ax.legend(fontsize=7)
    ax = axes[1][1]
    ax.plot(x, c["power_environment_w"], lw=0.5, color="C2")
    ax.set_ylabel("environment's power [W]\n(drag, Lorentz force)")
    for n in edt:
        ax = axes[2][0]
        ax.plot(x, c[f"{n}.current_a"], lw=0.6, label=f"{n}: current [A]")
        ax2 = ax.twinx()
        ax2.plot(x, c[f"{n}.emf_v"], lw=0.4, color="C5", alpha=0.7)
        ax2.set_ylabel("EMF [V]", color="C5")
        ax.set_ylabel("current [A]")
        ax = axes[2][1]
        ax.plot(x, c[f"{n}.lorentz_force_n"], lw=0.6, label=f"{n}: |Lorentz force|")
        ax.set_ylabel("Lorentz force [N]")
        ax.legend(fontsize=7)
    for row in axes:
        for ax in row:
            ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [orbits]")
    title(fig, summary, "The orbit in the environment")
    return fig


def windows(t, v, width):
    """(window centres, min, max, mean) of v over consecutive windows of `width` in t (the last
    one shorter); the envelope of a series too dense to draw row by row."""
    edges = np.arange(t[0], t[-1] + width, width)
    k = np.searchsorted(t, edges[1:], side="left")
    parts = [p for p in np.split(np.asarray(v), k) if len(p)]
    starts = np.split(np.asarray(t), k)
    centre = np.array([0.5 * (p[0] + p[-1]) for p in starts if len(p)])
    return (centre, np.array([p.min() for p in parts]), np.array([p.max() for p in parts]),
            np.array([p.mean() for p in parts]))


def time_axis(t):
    """(scale, label) for the deorbit curve's time axis: days for runs of more than 2 days,
    hours otherwise."""
    return (86400.0, "time [days]") if t[-1] - t[0] > 2 * 86400.0 else (3600.0, "time [hours]")


def deorbit(header, c, summary):
    """The deorbit curve (docs/theory.md 11.8): the mean altitude against time with the mean
    perigee and apogee (T 84), the lifetime or the mean decay rate in the title; each
    current-carrying tether's current and the environment's power as envelopes per orbit (min,
    max and mean); every tether's libration envelope (the largest |pitch| and |roll| of each
    orbit). Only where the orbit decays: an environment whose drag or Lorentz force does work
    (None otherwise)."""
    if "mean_altitude_m" not in c or not np.any(c["power_environment_w"] != 0.0):
        return None
    t = c["time_s"]
    if len(t) < 2:
        return None
    scale, xlabel = time_axis(t)
    period = float(summary.get("orbit_period_s") or (t[-1] - t[0]))
    edt = [h[: -len(".current_a")] for h in header if h.endswith(".current_a")]
    _, tethers = links(header)
    rows = 2 + (1 if tethers else 0)
    fig, axes = figure(rows, 1, 2.4)
    ax = axes[0][0]
    rp = c["mean_semi_major_axis_m"] * (1.0 - c["mean_eccentricity"]) - EARTH_RADIUS_M
    ra = c["mean_semi_major_axis_m"] * (1.0 + c["mean_eccentricity"]) - EARTH_RADIUS_M
    ax.fill_between(t / scale, rp / 1e3, ra / 1e3, color="C0", alpha=0.2, lw=0,
                    label="mean perigee to apogee")
    ax.plot(t / scale, c["mean_altitude_m"] / 1e3, lw=1.2, color="k", label="mean altitude a - R_E")
    life = summary.get("lifetime_s")
    if isinstance(life, (int, float)):
        ax.axvline(life / scale, color="C3", lw=1.0, ls="--", label="reentry")
    ax.set_ylabel("[km]")
    ax.legend(fontsize=7, loc="upper right")
    def envelope(ax, v, color, alpha, label):  # min to max of each orbit, and its mean
        centre, lo, hi, mean = windows(t, v, period)
        ax.fill_between(centre / scale, lo, hi, color=color, alpha=alpha, lw=0)
        ax.plot(centre / scale, mean, lw=1.0, color=color, label=label)

    ax = axes[1][0]
    envelope(ax, c["power_environment_w"], "C2", 0.25, "environment's power (per orbit)")
    ax.set_ylabel("power [W]", color="C2")
    if edt:
        cur = ax.twinx()
        for i, n in enumerate(edt):
            envelope(cur, c[f"{n}.current_a"], f"C{i}", 0.15, f"{n}: current")
        cur.set_ylabel("current [A]")
        cur.legend(fontsize=7, loc="lower right")
    ax.legend(fontsize=7, loc="lower left")
    if tethers:
        ax = axes[2][0]
        for i, n in enumerate(tethers):
            for what, ls in (("pitch", "-"), ("roll", ":")):
                centre, lo, hi, _ = windows(t, np.abs(c[f"{n}.{what}_deg"]), period)
                ax.plot(centre / scale, hi, lw=1.0, ls=ls, color=f"C{i}", label=f"{n}: |{what}|")
        ax.set_ylabel("libration, largest\nof each orbit [deg]")
        ax.legend(fontsize=7, ncol=2, loc="upper left")
    for row in axes:
        row[0].grid(alpha=0.3)
    axes[-1][0].set_xlabel(xlabel)
    if isinstance(life, (int, float)):
        what = f"Deorbit: reentry after {life / 86400.0:.2f} days"
    else:
        rate = summary.get("mean_decay_rate_m_per_day")
        what = "Deorbit: no reentry within the run" + (
            f"; mean decay {rate / 1e3:.3g} km/day" if isinstance(rate, (int, float)) else "")
    title(fig, summary, what)
    return fig


#: Every figure a run can have, and what draws it (None: it does not apply to this run).
FIGURES = [("attitude.png", attitude), ("vibration.png", vibration), ("tension.png", tension),
           ("invariants.png", invariants), ("control.png", control), ("environment.png", environment),
           ("deorbit.png", deorbit)]
DPI = 120


def figures(header, c, summary):
    """{file name: matplotlib figure} of the figures that apply to the run."""
    out = {}
    for name, draw in FIGURES:
        fig = draw(header, c, summary)
        if fig is not None:
            out[name] = fig
    return out


def plot_all(run_dir, header, c, summary):
    """Writes every figure of the run into run_dir, holding its lock (output_files.OutputBusy if
    a run is writing there); returns their file names. Each figure is written whole or not at
    all; a figure that does not apply to this run (no tether: no vibration.png) is removed if an
    earlier run left it."""
    files = []
    with output_files.folder_lock(run_dir):
        for name, fig in figures(header, c, summary).items():
            with output_files.new_file(run_dir, name) as tmp:
                fig.savefig(tmp, dpi=DPI, format="png")
            plt.close(fig)
            files.append(name)
        for name, _ in FIGURES:
            if name not in files and os.path.lexists(os.path.join(run_dir, name)):
                os.remove(os.path.join(run_dir, name))  # a figure of an earlier run in this folder
    return files


def main():
    """Exit codes as the command line's: 0 done, 2 a file that cannot be drawn (or the folder in
    use), 4 a figure that could not be written."""
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    run_dir = sys.argv[1]
    try:
        header, c, summary = load(run_dir)
        files = plot_all(run_dir, header, c, summary)
    except InputError as e:
        print(f"tethys plot: {e}", file=sys.stderr)
        return 2
    except KeyError as e:
        print(f"tethys plot: {os.path.join(run_dir, 'timeseries.csv')} is not a tethys time "
              f"series: no column {e}", file=sys.stderr)
        return 2
    except output_files.OutputBusy as e:
        print(f"tethys plot: {e.strerror} (no figure written)", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"tethys plot: a figure could not be written: {e} (no figure of this plot has its "
              "final name unless whole)", file=sys.stderr)
        return 4
    print("figures: " + ", ".join(os.path.join(run_dir, f) for f in files))
    return 0


if __name__ == "__main__":
    sys.exit(main())
