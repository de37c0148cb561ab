"""The run figures (scripts/plot_run.py, `tethys plot`, Result.plot) for a 3-link and a 21-link
chain: each kind has the same width whatever the chain, a bounded height, a label on every
panel, a time axis under every column, the title clear of the panels, and the 21-link chain's
links overlaid with a legend naming them all; the invariants figure says so when nothing is
conserved; a rerun into a folder leaves no figure of the earlier run."""
import subprocess
import sys

import matplotlib
import matplotlib.pyplot
import pytest

import tethys
from conftest import SOURCE_DIR

matplotlib.use("Agg")
sys.path.insert(0, str(SOURCE_DIR / "tests" / "support"))
from chain_scenario import chain_yaml  # noqa: E402
from tethys import _plot_run  # noqa: E402

SCENARIOS = SOURCE_DIR / "scenarios"
#: The time axes a figure may have: orbits, or hours and days on a deorbit's.
TIME_AXES = ("time [orbits]", "time [hours]", "time [days]")


def figures_of(result):
    header = list(result.timeseries.columns)
    columns = {n: result.timeseries[n].to_numpy() for n in header}
    return _plot_run.figures(header, columns, result.summary)


@pytest.fixture(autouse=True)
def close_figures():
    yield
    matplotlib.pyplot.close("all")


def check_layout(name, fig):
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    width, height = fig.canvas.get_width_height()
    dpi_scale = _plot_run.DPI / fig.dpi
    assert round(width * dpi_scale) == round(_plot_run.FIG_WIDTH * _plot_run.DPI), name
    assert height * dpi_scale <= 2000, f"{name}: {height * dpi_scale:.0f} px tall"
    title = fig._suptitle.get_window_extent(renderer)
    shown = [ax for ax in fig.axes if ax.get_visible() and ax.axison]
    assert shown, name
    columns = {}
    for ax in shown:
        label = ax.get_ylabel()
        assert label.strip(), f"{name}: a panel without a y label"
        assert ax.get_tightbbox(renderer).y1 <= title.y0 + 1, f"{name}: the title covers {label!r}"
        x0 = round(ax.get_position().x0, 3)
        columns.setdefault(x0, []).append(ax)
    for x0, axes in columns.items():
        low = min(round(a.get_position().y0, 3) for a in axes)
        bottom = [a for a in axes if round(a.get_position().y0, 3) == low]  # (with its twins)
        assert any(a.get_xlabel() in TIME_AXES for a in bottom), \
            f"{name}: no time axis under a column"


def legend_names(fig):
    names = set()
    for ax in fig.axes:
        legend = ax.get_legend()
        if legend is not None:
            names |= {t.get_text() for t in legend.get_texts()}
    return names


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("chains")
    out = {}
    for links in (3, 21):
        path = d / f"chain{links}.yaml"
        path.write_text(chain_yaml(links, 300, 10))
        out[links] = tethys.simulate(tethys.load(str(path)))
    out["control"] = tethys.simulate(tethys.load(str(SCENARIOS / "stss-3body-controlled-retrieval.yaml")),
                                     duration_s=600)
    out["environment"] = tethys.simulate(tethys.load(str(SCENARIOS / "stss-3body-drag.yaml")),
                                         duration_s=600)
    return out


def test_every_figure_kind_for_3_and_21_links(runs):
    for links in (3, 21):
        figs = figures_of(runs[links])
        assert sorted(figs) == ["attitude.png", "invariants.png", "tension.png", "vibration.png"]
        for name, fig in figs.items():
            check_layout(f"{links} links, {name}", fig)
    for kind in ("control", "environment"):
        figs = figures_of(runs[kind])
        assert f"{kind}.png" in figs
        check_layout(kind, figs[f"{kind}.png"])


def test_a_long_chain_is_overlaid_with_a_legend(runs):
    ts = runs[21].timeseries
    bodies = [c[:-len(".yaw_deg")] for c in ts.columns if c.endswith(".yaw_deg")]
    tethers = [c[:-len(".length_m")] for c in ts.columns if c.endswith(".length_m")]
    assert len(bodies) == 11 and len(tethers) == 10
    figs = figures_of(runs[21])
    attitude = [ax for ax in figs["attitude.png"].axes if ax.axison]
    assert len(attitude) == 5  # bodies' pitch, roll, yaw; tethers' pitch, roll
    assert set(bodies) | set(tethers) <= legend_names(figs["attitude.png"])
    for name in ("vibration.png", "tension.png"):
        assert set(tethers) <= legend_names(figs[name]), name
    # The 3-link chain: a panel per link (3 rows of pitch, roll, yaw), the yaw of a body plotted.
    small = figures_of(runs[3])["attitude.png"]
    assert len(small.axes) == 9
    assert any(ax.get_ylabel().startswith("body0\nyaw") and ax.lines for ax in small.axes)


def test_vibration_shows_a_second_mode_zero_at_mid_span():
    """A tether started in its second in-plane mode only (1 m): at t = 0, V_2 = sqrt(2) sin(2 pi xi)
    gives v(l/2) = 0 and v(l/4) = -v(3l/4) = sqrt(2) m, which the mid-span alone would not show
    (the libration then drives the first mode too: v(l/2) grows to 0.13 m in 200 s)."""
    scenario = tethys.load(str(SCENARIOS / "stss-3body-stationkeeping.yaml"), overrides={
        "links.tether.tether.modes.in_plane": 2, "links.tether.initial.in_plane_m": [0, 1.0],
        "links.tether.initial.out_of_plane_m": [0]})
    result = tethys.simulate(scenario, duration_s=200)
    ts = result.timeseries
    assert abs(ts["tether.inplane_mid_m"][0]) < 1e-12
    assert ts["tether.inplane_quarter_m"][0] == pytest.approx(2 ** 0.5, abs=1e-12)
    assert ts["tether.inplane_3quarter_m"][0] == pytest.approx(-(2 ** 0.5), abs=1e-12)
    fig = figures_of(result)["vibration.png"]
    quarter = [ax for ax in fig.axes if ax.get_ylabel().startswith("in-plane v")][0]
    assert [line.get_label() for line in quarter.lines] == ["at l/4", "at l/2", "at 3l/4"]
    assert max(abs(quarter.lines[0].get_ydata())) > 0.5


def test_invariants_say_when_nothing_is_conserved():
    pinned_elliptic = tethys.simulate(tethys.load(
        str(SCENARIOS / "stss-3body-stationkeeping.yaml"),
        overrides={"orbit.semi_major_axis_km": 6900,
                   "orbit.eccentricity": 0.05}), duration_s=300)
    assert pinned_elliptic.summary["energy_drift_rel"] is None
    fig = figures_of(pinned_elliptic)["invariants.png"]
    check_layout("pinned elliptic, invariants.png", fig)
    energy, momentum = [ax for ax in fig.axes if ax.axison]
    assert "nothing is conserved" in energy.get_title()
    assert not any("change" in line.get_label() for line in energy.lines)
    assert "not conserved" in momentum.get_title()
    # A free system: the drifts are plotted.
    free = tethys.simulate(tethys.load(str(SCENARIOS / "stss-3body-stationkeeping.yaml"),
                                       overrides={"orbit.first_link": "free"}), duration_s=300)
    energy, momentum = [ax for ax in figures_of(free)["invariants.png"].axes if ax.axison]
    assert any("change" in line.get_label() for line in energy.lines)
    assert momentum.get_ylabel().startswith("|H - H(0)|")


def test_a_deorbit_draws_its_mean_altitude_current_and_libration_envelope():
    """deorbit.png (docs/theory.md 11.8) of three days of edt-deorbit: in days, the mean altitude
    as the time series has it, the current's envelope per orbit on its own axis, the tether's
    libration envelope, and the mean decay rate in the title (no reentry yet); none for a run
    whose orbit nothing drags (no environment)."""
    result = tethys.simulate(str(SCENARIOS / "edt-deorbit.yaml"), duration_s=3 * 86400)
    s = result.summary
    assert s["lifetime_s"] is None
    ts = result.timeseries
    days = (ts["time_s"].iloc[-1] - ts["time_s"].iloc[0]) / 86400
    rate = (ts["mean_altitude_m"].iloc[0] - ts["mean_altitude_m"].iloc[-1]) / days
    assert s["mean_decay_rate_m_per_day"] == pytest.approx(rate, rel=1e-12)
    assert s["mean_altitude_start_m"] == ts["mean_altitude_m"].iloc[0]
    assert 5e3 < rate < 2e4  # (several km a day: docs/validation.md's edt-deorbit)
    fig = figures_of(result)["deorbit.png"]
    check_layout("edt-deorbit, deorbit.png", fig)
    assert "no reentry within the run; mean decay" in fig._suptitle.get_text()
    shown = [ax for ax in fig.axes if ax.axison]
    altitude = [ax for ax in shown if ax.get_ylabel() == "[km]"][0]
    mean = [ln for ln in altitude.lines if ln.get_label().startswith("mean altitude")][0]
    assert mean.get_ydata() == pytest.approx(ts["mean_altitude_m"].to_numpy() / 1e3)
    assert any(ax.get_xlabel() == "time [days]" for ax in shown)
    assert any(ax.get_ylabel() == "current [A]" for ax in shown)
    libration = [ax for ax in shown if ax.get_ylabel().startswith("libration")][0]
    assert {ln.get_label() for ln in libration.lines} == {"tape: |pitch|", "tape: |roll|"}
    assert len(libration.lines[0].get_xdata()) == pytest.approx(3 * 86400 / s["orbit_period_s"],
                                                               abs=1)
    plain = tethys.simulate(str(SCENARIOS / "stss-3body-stationkeeping.yaml"), duration_s=100)
    assert "deorbit.png" not in figures_of(plain)


def test_a_rerun_leaves_no_figure_of_the_earlier_run(tmp_path, tethys_cli):
    out = tmp_path / "run"
    controlled = SCENARIOS / "stss-3body-controlled-retrieval.yaml"
    plain = SCENARIOS / "stss-3body-stationkeeping.yaml"
    for scenario in (controlled, plain):
        subprocess.run([tethys_cli, "run", str(scenario), "-o", str(out), "--quiet", "--set",
                        "simulation.duration_s=200"], check=True)
        if scenario == controlled:
            subprocess.run([tethys_cli, "plot", str(out)], check=True, capture_output=True)
            subprocess.run([tethys_cli, "view", str(out)], check=True, capture_output=True)
            assert (out / "control.png").exists() and (out / "view.html").exists()
    # (and the folder's lock file, which a run leaves: removing it would race with the next run)
    assert sorted(p.name for p in out.iterdir()) == [".tethys.lock", "geometry.bin", "state.json",
                                                     "summary.json", "timeseries.csv"]
    subprocess.run([tethys_cli, "plot", str(out)], check=True, capture_output=True)
    assert not (out / "control.png").exists()
    assert (out / "attitude.png").exists()


@pytest.fixture(scope="module")
def short_run(tmp_path_factory, tethys_cli):
    """A short run's folder, to copy and break."""
    out = tmp_path_factory.mktemp("plot_inputs") / "run"
    subprocess.run([tethys_cli, "run", str(SCENARIOS / "stss-3body-stationkeeping.yaml"), "-o",
                    str(out), "--quiet", "--set", "simulation.duration_s=60"], check=True)
    return out


def _broken_copy(short_run, tmp_path, name, timeseries=None, summary=None):
    import os
    import shutil
    d = tmp_path / name
    shutil.copytree(short_run, d)
    for file, content in (("timeseries.csv", timeseries), ("summary.json", summary)):
        if content is None:
            continue
        os.remove(d / file)
        if content == "fifo":
            os.mkfifo(d / file)
        else:
            (d / file).write_bytes(content)
    return d


def test_plot_refuses_what_it_cannot_draw_with_exit_2_and_a_reason(short_run, tmp_path,
                                                                    tethys_cli):
    header = (short_run / "timeseries.csv").read_bytes().split(b"\n")[0]
    row = (short_run / "timeseries.csv").read_bytes().split(b"\n")[1]
    cases = {  # name: (timeseries.csv, summary.json, what the message says)
        "empty": (b"", None, "not a tethys time series"),
        "header_only": (header + b"\n", None, "has no rows"),
        "no_orbits": (header.replace(b",orbits,", b",turns,") + b"\n" + row + b"\n", None,
                      "no column 'orbits'"),
        "text_cell": (header + b"\n" + row.replace(b",", b",abc,", 1)[:len(row) + 4] + b"\n",
                      None, "not a tethys time series"),
        "binary": (bytes(range(256)) * 8, None, "not a tethys time series"),
        "short_row": (header + b"\n" + b"1,2,3\n", None, "rows of 3 values under"),
        "summary_text": (None, b"this is not json", "not a run's summary"),
        "summary_list": (None, b"[1, 2]", "not a run's summary"),
        "summary_fifo": (None, "fifo", "not a regular file"),
        "timeseries_fifo": ("fifo", None, "not a regular file"),
    }
    for name, (timeseries, summary, says) in cases.items():
        d = _broken_copy(short_run, tmp_path, name, timeseries, summary)
        r = subprocess.run([tethys_cli, "plot", str(d)], capture_output=True, text=True,
                           timeout=60)
        assert r.returncode == 2, (name, r.stderr)
        assert says in r.stderr, (name, r.stderr)
        assert "Traceback" not in r.stderr, (name, r.stderr)
        assert not (d / "attitude.png").exists(), name


def test_plot_draws_user_text_as_text_never_as_math(short_run, tmp_path, tethys_cli):
    import json
    import shutil
    # A scenario path with '$' (a legitimate run) and TeX in the summary's text fields.
    d = tmp_path / "price $5 and $x^2$"
    shutil.copytree(short_run, d)
    s = json.loads((d / "summary.json").read_text())
    s.update(scenario="runs/$\\frac{a}{b}$/x.yaml", name="$\\alpha$", ok=False,
             error="stopped at $\\sqrt{2}$ \\\\ \\begin{x}",
             energy_drift_measure="none applies: $\\int$")
    (d / "summary.json").write_text(json.dumps(s))
    r = subprocess.run([tethys_cli, "plot", str(d)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert (d / "attitude.png").stat().st_size > 10000
    header = (d / "timeseries.csv").read_text().split("\n")[0].split(",")
    import numpy as np
    data = np.loadtxt(d / "timeseries.csv", delimiter=",", skiprows=1, ndmin=2)
    columns = {n: data[:, i] for i, n in enumerate(header)}
    fig = _plot_run.figures(header, columns, s)["attitude.png"]
    assert "$\\frac{a}{b}$" in fig._suptitle.get_text()
    assert not fig._suptitle.get_parse_math()


def test_plot_on_a_full_disk_exits_4_and_leaves_no_figure(short_run, tmp_path, tethys_cli):
    import resource
    import shutil
    d = tmp_path / "full"
    shutil.copytree(short_run, d)

    def limit_file_size():  # (ulimit -f: writes past 20 kB fail as on a full disk)
        resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000))

    r = subprocess.run([tethys_cli, "plot", str(d)], capture_output=True, text=True, timeout=120,
                       preexec_fn=limit_file_size)
    assert r.returncode == 4, r.stderr
    assert "could not be written" in r.stderr and "Traceback" not in r.stderr
    assert not [p.name for p in d.iterdir() if p.name.endswith(".png") or ".partial" in p.name]
