"""The Python package against the command line and the C++ evaluation: the same numbers, bit for
bit; the same located errors; callbacks that change nothing change nothing."""
import json
import math
import subprocess

import numpy as np
import pytest

import tethys
import tethys.geometry
from conftest import SCENARIOS, SOURCE_DIR

STATIONKEEPING = str(SOURCE_DIR / "scenarios" / "stss-3body-stationkeeping.yaml")
# summary.json fields that depend on the machine's clock, not on the results
CLOCK_FIELDS = {"wall_time_s", "real_time_factor"}


def test_every_shipped_scenario_is_tested():
    assert len(SCENARIOS) == 19  # (scenario_test's count: a new scenario joins both)


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_first_300_s_identical_to_the_cli(path, tethys_cli, tmp_path):
    """timeseries.csv byte for byte, the DataFrame's doubles printed as the CLI prints them, and
    every summary field but the wall-clock ones."""
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    subprocess.run([tethys_cli, "run", str(path), "-o", str(cli_dir), "--quiet", "--set",
                    "simulation.duration_s=300"], check=True)
    result = tethys.simulate(tethys.load(str(path)), duration_s=300, out_dir=py_dir)
    cli_csv = (cli_dir / "timeseries.csv").read_bytes()
    assert (py_dir / "timeseries.csv").read_bytes() == cli_csv
    lines = cli_csv.decode().splitlines()
    assert lines[0].split(",") == list(result.timeseries.columns)
    assert len(lines) - 1 == len(result.timeseries)
    for line, row in zip(lines[1:], result.timeseries.itertuples(index=False)):
        assert line.split(",") == ["%.12g" % v for v in row]
    cli_summary = json.loads((cli_dir / "summary.json").read_text())
    py_summary = json.loads((py_dir / "summary.json").read_text())
    assert py_summary == result.summary
    assert cli_summary.keys() == py_summary.keys()
    for key in cli_summary.keys() - CLOCK_FIELDS:
        assert py_summary[key] == cli_summary[key], key
    assert result.ok and result.summary["status"] == "completed"
    # geometry.bin: the same records (the headers differ in the scenario's label only).
    cli_g, py_g = tethys.geometry.read(cli_dir), tethys.geometry.read(py_dir)
    assert cli_g.header["fields"] == py_g.header["fields"]
    for name in cli_g.fields:
        assert np.array_equal(cli_g[name], py_g[name]), name


def test_geometry_is_the_time_series(tmp_path):
    """geometry.bin's attitudes are the time series' angles (to 1e-12 deg, from the in-memory
    doubles) and its tether lengths and slack flags the same values."""
    path = SOURCE_DIR / "scenarios" / "stss-5body-deployment.yaml"
    result = tethys.simulate(tethys.load(str(path)), duration_s=600, out_dir=tmp_path)
    g = result.geometry()
    assert g.path == str(tmp_path / "geometry.bin")
    ts = result.timeseries
    assert np.array_equal(g.time_s, ts["time_s"].to_numpy())
    w, x, y, z = np.moveaxis(g["body_quat"], -1, 0)  # (records, bodies) each
    r00, r10 = 1 - 2 * (y * y + z * z), 2 * (x * y + w * z)
    r20, r21, r22 = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
    angles = {"pitch": np.degrees(np.arctan2(r10, r00)), "roll": np.degrees(np.arcsin(-r20)),
              "yaw": np.degrees(np.arctan2(r21, r22))}
    for b, body in enumerate(g.header["bodies"]):
        for angle, values in angles.items():
            expected = ts[f"{body['name']}.{angle}_deg"].to_numpy()
            assert np.abs(values[:, b] - expected).max() < 1e-12, (body["name"], angle)
    for t, tether in enumerate(g.header["tethers"]):
        assert np.array_equal(g["tether_length_m"][:, t], ts[f"{tether['name']}.length_m"])
        assert np.array_equal(g["tether_slack"][:, t], ts[f"{tether['name']}.slack"])
    assert len(g.header["bodies"]) == 3 and g["tether_points_m"].shape == (len(ts), 2, 17, 3)


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_derivative_equals_the_cpp_evaluation(path, derivative_dump):
    out = subprocess.run([derivative_dump, str(path), "12.5"], check=True, capture_output=True,
                         text=True).stdout.split("\n")
    y = np.array([float(v.split()[1]) for v in out if v.startswith("y ")])
    ydot_cpp = np.array([float(v.split()[1]) for v in out if v.startswith("ydot ")])
    model = tethys.load(str(path)).compile()
    y0 = model.initial_state()
    assert np.array_equal(y0, y)
    ydot = model.derivative(12.5, y0)
    assert np.array_equal(ydot, ydot_cpp)
    # into a caller's array, without an allocation
    buffer = np.empty(model.state_size)
    assert model.derivative(12.5, y0, out=buffer) is buffer
    assert np.array_equal(buffer, ydot_cpp)


def test_derivative_refuses_bad_states():
    model = tethys.load(STATIONKEEPING).compile()
    y = model.initial_state()
    with pytest.raises(ValueError, match=f"vector of {model.state_size} numbers"):
        model.derivative(0.0, y[:-1])
    bad = y.copy()
    bad[3] = math.nan
    with pytest.raises(ValueError, match="not finite"):
        model.derivative(0.0, bad)
    with pytest.raises(ValueError, match="writable contiguous float64"):
        model.derivative(0.0, y, out=np.empty(model.state_size, dtype=np.float32))
    with pytest.raises(ValueError, match="writable contiguous float64"):
        model.derivative(0.0, y, out=np.empty(2 * model.state_size)[::2])


def test_errors_carry_file_line_column_and_key(tmp_path):
    text = (SOURCE_DIR / "scenarios" / "stss-3body-stationkeeping.yaml").read_text()
    assert "ea_n: 61645" in text
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("ea_n: 61645", "ea_n: -61645"))
    line = 1 + text[: text.index("ea_n: 61645")].count("\n")
    with pytest.raises(tethys.ScenarioError) as e:
        tethys.load(bad)
    assert e.value.file == str(bad)
    assert e.value.line == line and e.value.column > 0
    assert e.value.key.endswith("tether.ea_n")
    assert "EA" in e.value.message
    assert isinstance(e.value, ValueError)
    # an override's error is located at the override
    with pytest.raises(tethys.ScenarioError) as e:
        tethys.load(STATIONKEEPING, overrides={"links.*.tether.ea_n": -5})
    assert e.value.location == "--set links.*.tether.ea_n=-5"
    with pytest.raises(tethys.ScenarioError) as e:  # a key the file does not have
        tethys.load(STATIONKEEPING, overrides={"links.tether.tether.ea_N": 5})
    assert e.value.location == "--set links.tether.tether.ea_N=5"
    assert "did you mean 'ea_n'" in e.value.message
    with pytest.raises(tethys.ScenarioError, match="unknown link 'tehter'"):
        tethys.load(STATIONKEEPING, overrides={"links.tehter.tether.damping": 0})
    with pytest.raises(tethys.ScenarioError, match="the list has 3 elements"):
        tethys.load(STATIONKEEPING, overrides={"links[3].rigid.mass_kg": 1})


def test_hostile_override_values_are_refused_before_any_work():
    for value in (math.nan, math.inf, object(), {1, 2}):
        with pytest.raises(ValueError, match="override 'simulation.duration_s'"):
            tethys.load(STATIONKEEPING, overrides={"simulation.duration_s": value})
    for path in ("", "a=b", "x\ny", 5):
        with pytest.raises(ValueError, match="override path"):
            tethys.load(STATIONKEEPING, overrides={path: 1})
    with pytest.raises(TypeError, match="mapping"):
        tethys.load(STATIONKEEPING, overrides=["simulation.duration_s=5"])
    with pytest.raises(ValueError, match="not a usable path"):
        tethys.load(STATIONKEEPING + "\0.txt")
    with pytest.raises(ValueError, match="not a usable path"):
        tethys.simulate(STATIONKEEPING, duration_s=10, out_dir="out\0/x")
    with pytest.raises(TypeError, match="not bytes"):
        tethys.load(STATIONKEEPING.encode())
    with pytest.raises(tethys.ScenarioError, match="rows"):  # 38 GB of output
        tethys.load(STATIONKEEPING, overrides={"simulation.output_interval_s": 1e-9})


def test_overrides_with_wildcards_and_numpy_values():
    base = tethys.load(STATIONKEEPING)
    s = base.with_overrides({"links.*.tether.damping": np.float64(0.25),
                             "links[0].rigid.mass_kg": np.int64(80000)})
    assert s.overrides == {"links.*.tether.damping": 0.25, "links[0].rigid.mass_kg": 80000}
    assert base.overrides == {}
    m = s.compile()
    assert m.check()["links"][0]["mass_kg"] == 80000.0
    assert s.duration_s == base.duration_s


def test_from_dict_is_the_file_as_data():
    spec = {
        "name": "dumbbell",
        "orbit": {"altitude_km": 400.0, "first_link": "pinned"},
        "links": [
            {"name": "mother", "rigid": {"mass_kg": 1000.0, "inertia_kgm2": [500, 500, 500]}},
            {"name": "tether", "tether": {"ea_n": 1.0e5, "density_kg_per_m": 0.01,
                                          "length": {"profile": "constant", "length_m": 1000.0}},
             "initial": {"pitch_deg": 3.0, "longitudinal_m": "equilibrium"}},
            {"name": "daughter", "rigid": {"mass_kg": np.float64(100.0),
                                           "inertia_kgm2": np.array([10.0, 10.0, 10.0])}},
        ],
        "simulation": {"duration_s": 200.0},
    }
    result = tethys.simulate(tethys.from_dict(spec))
    assert result.ok and len(result.timeseries) > 1
    assert "tether.pitch_deg" in result.timeseries.columns
    spec["links"][1]["tether"]["ea_n"] = -1.0
    with pytest.raises(tethys.ScenarioError) as e:
        tethys.from_dict(spec)
    assert e.value.file == "<dict>" and e.value.key == "links.tether.tether.ea_n"


def test_a_bead_tether_runs_from_python():
    """A light line of beads (docs/theory.md 15) from a dict: check() says what it is, the run
    (auto: the implicit method from the start) has the tether's columns, its pitch starts at the
    given 10 deg and the line ends taut."""
    spec = {
        "name": "light-line",
        "orbit": {"altitude_km": 400.0, "first_link": "pinned"},
        "links": [
            {"name": "cubesat", "rigid": {"mass_kg": 4.0, "inertia_kgm2": [0.02, 0.02, 0.02]}},
            {"name": "line", "tether": {"model": "beads", "beads": 8, "ea_n": 2.0e4,
                                        "density_kg_per_m": 1.9e-4, "damping": 0.1,
                                        "length": 1000.0},
             "initial": {"pitch_deg": 10.0}},
            {"name": "tip", "rigid": {"mass_kg": 1.0, "inertia_kgm2": [1e-3, 1e-3, 1e-3]}},
        ],
        "simulation": {"duration_s": 600.0, "output_interval_s": 60.0},
    }
    scenario = tethys.from_dict(spec)
    assert scenario.compile().check()["links"][1]["beads"] == 8
    result = tethys.simulate(scenario)
    assert result.ok
    ts = result.timeseries
    assert abs(ts["line.pitch_deg"].iloc[0] - 10.0) < 1e-9
    assert ts["line.tension_base_n"].iloc[-1] > 0.0 and ts["line.slack"].iloc[-1] == 0.0
    spec["links"][1]["tether"]["beads"] = 0
    with pytest.raises(tethys.ScenarioError) as e:
        tethys.from_dict(spec)
    assert e.value.key == "links.line.tether.beads"


def test_from_dict_takes_yaml_s_unquoted_epoch():
    """PyYAML reads an unquoted epoch as a datetime (a date alone as a date): from_dict takes both
    as the UTC epoch they name, the same scenario as the quoted text; other values that are not
    data are refused with their path."""
    yaml = pytest.importorskip("yaml")
    with open(STATIONKEEPING) as f:
        text = f.read().replace("simulation:\n", "environment: {epoch: 2026-03-20T12:30:00Z}\n"
                                "simulation:\n", 1)
    spec = yaml.safe_load(text)
    assert not isinstance(spec["environment"]["epoch"], str)
    del spec["simulation"]["duration_orbits"]
    spec["simulation"]["duration_s"] = 20
    unquoted = tethys.simulate(tethys.from_dict(spec)).timeseries
    spec["environment"]["epoch"] = "2026-03-20T12:30:00Z"
    quoted = tethys.simulate(tethys.from_dict(spec)).timeseries
    assert (unquoted["cm_longitude_deg"] == quoted["cm_longitude_deg"]).all()
    spec["environment"]["epoch"] = yaml.safe_load("d: 2026-03-20")["d"]  # a date: midnight
    midnight = tethys.simulate(tethys.from_dict(spec)).timeseries
    assert abs(midnight["cm_longitude_deg"][0] - quoted["cm_longitude_deg"][0]) > 1.0
    spec["environment"]["epoch"] = {1, 2}
    with pytest.raises(ValueError, match="from_dict.*at 'environment.epoch'"):
        tethys.from_dict(spec)


def test_check_reports_what_tethys_check_prints(tethys_cli):
    report = tethys.load(STATIONKEEPING).compile().check()
    printed = subprocess.run([tethys_cli, "check", STATIONKEEPING], check=True,
                             capture_output=True, text=True).stdout
    assert f"degrees of freedom: {report['dof']} (state size {report['state_size']})" in printed
    assert [l["name"] for l in report["links"]] == ["station", "tether", "subsatellite"]
    t = report["static_equilibrium"][0]
    assert f"static equilibrium stretch {t['stretch_tip_m']:.6g} m" in printed
    assert report["time_scales"] == sorted(report["time_scales"], key=lambda s: s["period_s"])
    assert f"{report['time_scales'][0]['period_s']:12.3f} s" in printed


def test_a_load_function_of_zero_changes_nothing_and_a_real_one_does_work():
    scenario = tethys.load(STATIONKEEPING, overrides={"simulation.duration_s": 200})
    plain = tethys.simulate(scenario)
    seen = []

    def zero(t, links):
        seen.append(t)
        assert [l["name"] for l in links] == ["station", "tether", "subsatellite"]
        return {"subsatellite": {"force_n": [0.0, 0.0, 0.0]}}

    same = tethys.simulate(scenario, loads=zero)
    assert len(seen) > 10
    assert same.timeseries.equals(plain.timeseries)
    pushed = tethys.simulate(scenario, loads=lambda t, links: {
        "subsatellite": {"force_n": [0.0, 0.5, 0.0]}})
    assert not pushed.timeseries.equals(plain.timeseries)


def test_a_callback_error_stops_the_run_and_is_raised():
    scenario = tethys.load(STATIONKEEPING, overrides={"simulation.duration_s": 200})

    def broken(t, links):
        if t > 50:
            raise RuntimeError("the user's law broke")
        return None

    with pytest.raises(RuntimeError, match="the user's law broke"):
        tethys.simulate(scenario, loads=broken)
    with pytest.raises(KeyError, match="no link named 'nope'"):
        tethys.simulate(scenario, loads=lambda t, links: {"nope": {"force_n": [0, 0, 0]}})
    with pytest.raises(KeyError, match="unknown"):
        tethys.simulate(scenario, loads=lambda t, links: {"station": {"force": [0, 0, 0]}})
    with pytest.raises(TypeError, match="callable"):
        tethys.simulate(scenario, loads=5)


def test_a_python_control_law_sets_the_current_like_the_profile():
    """edt-deorbit's tape with a constant 0.4 A profile, and the same tape whose current a Python
    law commands at 0.4 A (theory.md 11.5: a law's current replaces the profile's): equal."""
    path = str(SOURCE_DIR / "scenarios" / "edt-deorbit.yaml")
    tape = "tape"
    assert tape in tethys.load(path).compile().link_names
    base = {"simulation.duration_s": 600, f"links.{tape}.tether.current": 0.4}
    profile = tethys.simulate(path, overrides=base)
    base[f"links.{tape}.tether.current"] = 0.0
    law = tethys.simulate(path, overrides=base,
                          control=lambda t, links: {tape: {"current_a": 0.4}})
    assert profile.timeseries[f"{tape}.current_a"].iloc[-1] == 0.4
    assert law.timeseries.equals(profile.timeseries)


def test_a_python_control_law_reads_the_emf_and_the_field():
    """A law that closes edt-deorbit's tape through 2 kohm from the EMF it reads (emf_v, the
    motional EMF of theory.md T 45, known before the forces): every row's current is that row's
    EMF / 2000 to the bit, and the mean field it sees (magnetic_field_t, P axes) is of the
    geomagnetic field's size at 700 km (20 to 50 uT)."""
    path = str(SOURCE_DIR / "scenarios" / "edt-deorbit.yaml")
    tape, fields = "tape", []

    def law(t, links):
        link = next(l for l in links if l["name"] == tape)
        fields.append(float(np.linalg.norm(link["magnetic_field_t"])))
        return {tape: {"current_a": link["emf_v"] / 2000.0}}

    r = tethys.simulate(path, overrides={"simulation.duration_s": 600,
                                         f"links.{tape}.tether.current": 0.0}, control=law)
    assert r.ok, r.error
    ts = r.timeseries
    assert (ts[f"{tape}.current_a"] == ts[f"{tape}.emf_v"] / 2000.0).all()
    assert ts[f"{tape}.emf_v"].abs().max() > 100.0
    assert 2e-5 < min(fields) and max(fields) < 5e-5


def test_a_switched_libration_limit_turns_the_current_off_and_on_at_its_thresholds():
    """edt-libration-control's tape under a switched limit (theory.md T 83a) of 22 and 25 deg
    over two days: the run's own events current_off and current_on alternate, each where the
    libration's amplitude crosses its threshold (to 1e-6 deg, the events' bisection), the
    current is zero between an off and the next on and whole outside, and the amplitude stays
    within 2 deg of the off threshold (its measure swings by about 4 deg an orbit)."""
    path = str(SOURCE_DIR / "scenarios" / "edt-libration-control.yaml")
    tape = "tape"
    r = tethys.simulate(path, overrides={
        "simulation.duration_s": 172800,
        f"links.{tape}.tether.current.libration_limit": {
            "on_below_deg": 22, "off_above_deg": 25, "switch": True}})
    assert r.ok, r.error
    events = [e for e in r.summary["events"] if e["name"].startswith(tape + ".current_")]
    assert len(events) >= 3
    for i, e in enumerate(events):
        assert e["name"] == (f"{tape}.current_off" if i % 2 == 0 else f"{tape}.current_on")
        assert abs(e["value"] - (25.0 if i % 2 == 0 else 22.0)) < 1e-6
    ts = r.timeseries
    scale = ts[f"{tape}.current_scale"]
    assert set(scale.unique()) == {0.0, 1.0}
    times = [e["time_s"] for e in events] + [math.inf]
    for off, on in zip(times[0::2], times[1::2]):
        inside = (ts["time_s"] > off) & (ts["time_s"] < on)
        assert (scale[inside] == 0.0).all() and (ts[f"{tape}.current_a"][inside] == 0.0).all()
    assert (scale[ts["time_s"] < times[0]] == 1.0).all()
    assert ts[f"{tape}.libration_amplitude_deg"].max() < 27.0
    # Continued from the middle of the first off phase (39000 s): the rows after it are the
    # unsplit run's, to the bit (the switch's state replayed from the saved run's events).
    assert times[0] < 39000.0 < times[1]
    limit = {f"links.{tape}.tether.current.libration_limit": {
        "on_below_deg": 22, "off_above_deg": 25, "switch": True}}
    first = tethys.simulate(path, overrides={**limit, "simulation.duration_s": 39000})
    rest = tethys.simulate(path, overrides={**limit, "simulation.duration_s": 172800},
                           initial_state=first.final_state)
    joined = np.vstack([first.timeseries.to_numpy(), rest.timeseries.to_numpy()[1:]])
    assert np.array_equal(joined, ts.to_numpy(), equal_nan=True)


def test_a_python_control_law_sets_a_capstans_wraps_like_the_schedule():
    """stationary-spool-deployment's capstan with its wraps set to 1.5 from the start, and the
    same capstan whose wraps a Python law commands at 1.5 (theory.md 5.7): equal; a brake force
    for a capstan is refused."""
    path = str(SOURCE_DIR / "scenarios" / "stationary-spool-deployment.yaml")
    base = {"simulation.duration_s": 600, "events": [],
            "links.tether.tether.reel.capstan.wraps": 1.5}
    schedule = tethys.simulate(path, overrides=base)
    base["links.tether.tether.reel.capstan.wraps"] = 0.0
    law = tethys.simulate(path, overrides=base,
                          control=lambda t, links: {"tether": {"reel_wraps": 1.5}})
    assert schedule.timeseries["tether.reel_wraps"].iloc[-1] == 1.5
    assert law.timeseries.equals(schedule.timeseries)
    with pytest.raises(Exception, match="not a capstan"):
        tethys.simulate(path, overrides=base,
                        control=lambda t, links: {"tether": {"reel_force_n": 1.0}})


def test_plot_writes_the_figures(tmp_path):
    result = tethys.simulate(STATIONKEEPING, duration_s=300)
    files = result.plot(tmp_path / "figures")
    assert [f.rsplit("/", 1)[1] for f in files] == ["attitude.png", "vibration.png",
                                                    "tension.png", "invariants.png"]
    for f in files:
        with open(f, "rb") as png:
            assert png.read(8) == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="give a directory"):
        result.plot()


def test_help_is_useful():
    doc = tethys.simulate.__doc__
    for word in ("overrides", "out_dir", "loads", "control", "Ctrl-C", "result.ok"):
        assert word in doc
    assert "links.*.tether.damping" in tethys.__doc__


def test_modes_are_the_cli_s():
    """Model.modes against `tethys modes`: the same frequencies (the closed forms are checked in
    the C++ modes_test)."""
    model = tethys.load(STATIONKEEPING).compile()
    lin = model.modes()
    assert lin["A"].shape == (2 * lin["nq"] + lin["na"],) * 2
    assert lin["names"][: lin["nq"]][:3] == ["station.rot_x", "station.rot_y", "station.rot_z"]
    pitch = [m for m in lin["modes"] if m["dominant"] == "tether.pitch"]
    assert len(pitch) == 1
    n = 2 * math.pi / model.orbit_period_s
    assert abs(pitch[0]["frequency_rad_s"] / n - 1.723) < 0.001
    # modes.json's fields, and no actuator limit (there is no actuator)
    assert pitch[0]["frequency_over_n"] == pytest.approx(pitch[0]["frequency_rad_s"] / n, 1e-12)
    assert pitch[0]["period_s"] == pytest.approx(2 * math.pi / pitch[0]["frequency_rad_s"])
    assert lin["active_limits"] == [] and lin["steps_across_limits"] == []
    assert max(abs(r) for r in lin["rates"][lin["nq"]:]) > 0  # (not an equilibrium)
    with pytest.raises(ValueError, match=f"vector of {model.state_size} numbers"):
        model.modes(0.0, [0.0])


def test_equilibria_are_the_cli_s():
    """Model.equilibria against `tethys equilibria`: Fig. 5's stable equilibrium with the
    tether up (station pitch 43.36 deg; the C++ equilibrium_test checks the closed forms), the
    equilibrium states at rest in the orbital frame, and refused arguments."""
    model = tethys.load(STATIONKEEPING).compile()
    found = model.equilibria(starts=200, seed=1)
    assert found["starts"] == 201
    tried = 201 + found["recombined_starts"]
    assert len(found["equilibria"]) + found["not_converged"] <= tried
    # every taut one first (the C++ equilibrium_test checks that Fig. 5 has 32)
    taut = [e["taut"] for e in found["equilibria"]]
    assert found["taut_equilibria"] == sum(taut) == 32
    assert taut == sorted(taut, reverse=True)
    stable_up = [
        e for e in found["equilibria"]
        if e["stable"] and abs(e["configuration"]["tether.pitch_deg"]) < 1e-3
    ]
    assert stable_up  # (and its mirror image, station pitch -43.36 deg, where found)
    for e in stable_up:
        assert abs(abs(e["configuration"]["station.pitch_deg"]) - 43.360) < 0.001
    assert found["equilibria"][0]["stable"]  # (stable first, as the CLI lists them)
    assert found["equilibria"][0]["run_with"][0] == "initial=equilibrium"
    lin = model.modes(0.0, stable_up[0]["y"])
    n2 = (2 * math.pi / model.orbit_period_s) ** 2
    assert max(abs(r) for r in lin["rates"][lin["nq"]:]) < 1e-6 * n2
    for bad in (-1, 100001):
        with pytest.raises(ValueError, match="starts must be 0 to 100000"):
            model.equilibria(starts=bad)
    with pytest.raises(TypeError):
        model.equilibria(starts=2.5)
    with pytest.raises(ValueError, match="seed"):
        model.equilibria(seed=-1)


def test_a_new_phase_starts_from_a_saved_state(tmp_path):
    """A deployment saved at 1234.5 s goes on as a new phase on a 20 s grid: its first row is the
    saved state's, its summary says where it started, and its rows follow the unsplit run's to
    the integration's error (cli_test's bounds: twice the differences measured)."""
    deployment = tethys.load(str(SOURCE_DIR / "scenarios" / "stss-3body-deployment.yaml"))
    whole = tethys.simulate(deployment, duration_s=2000)
    first = tethys.simulate(deployment, duration_s=1234.5)
    first.final_state.save(tmp_path / "state.json")
    phase = tethys.simulate(deployment, duration_s=2000, overrides={
        "initial": {"state_file": str(tmp_path / "state.json")},
        "simulation.output_interval_s": 20})
    assert phase.summary["start_time_s"] == 1234.5
    a, b, c = whole.timeseries, first.timeseries, phase.timeseries
    assert np.array_equal(c.iloc[0].to_numpy(), b.iloc[-1].to_numpy())
    later = c.iloc[1:].set_index("time_s")
    same = a.set_index("time_s").loc[later.index]
    for column, bound in (("tether.pitch_deg", 2e-10), ("tether.tension_base_n", 6e-7),
                          ("subsatellite.pitch_deg", 6e-7)):
        assert (later[column] - same[column]).abs().max() <= bound, column
    with pytest.raises(ValueError, match="give one of them"):
        tethys.simulate(deployment, duration_s=2000, initial_state=first.final_state,
                        overrides={"initial": {"state_file": str(tmp_path / "state.json")}})


def test_a_release_splits_the_run_into_parts_and_continues():
    """A capsule let go from its swinging tether (docs/theory.md 7.4): the event lists the parts'
    orbits, the time series has each part's columns (NaN before the release), the whole's
    energy deviation goes on through it, and a run continued after the release from
    result.final_state equals the unsplit run to the bit."""
    release = tethys.load(str(SOURCE_DIR / "scenarios" / "momentum-exchange-release.yaml"))
    whole = tethys.simulate(release, duration_s=1500)
    event = whole.summary["events"][0]
    assert event["actions"] == [{"release": "capsule"}]
    roots = [p["root"] for p in event["parts"]]
    assert roots == ["platform", "capsule"]
    capsule = event["parts"][1]
    assert capsule["perigee_radius_m"] < capsule["apogee_radius_m"]
    ts = whole.timeseries
    before = ts["time_s"] < event["time_s"]
    assert ts.loc[before, "capsule.part_mass_kg"].isna().all()
    assert (ts.loc[~before, "capsule.part_mass_kg"] == 30.0).all()
    assert np.allclose(ts.loc[~before, "capsule.part_perigee_radius_m"],
                       capsule["perigee_radius_m"], rtol=1e-9)
    # Each part's own angular momentum is kept from the release on, to the rounding of the
    # orbital one whose offsets the parts share by mass, M sqrt(mu r) = 3e14 kg m^2/s (measured:
    # 0.008 kg m^2/s, 3e-17 of it); energy has no statement of its own here (a damped tether).
    drifts = {p["root"]: p for p in whole.summary["part_drifts"]}
    assert set(drifts) == {"platform", "capsule"}
    mass = sum(p["mass_kg"] for p in event["parts"])
    orbital = mass * np.sqrt(3.986004418e14 * (6378137.0 + 400e3))
    assert all(p["angmom_drift"] < 1e-16 * orbital and p["energy_drift_j"] is None
               for p in drifts.values())
    first = tethys.simulate(release, duration_s=1000)
    assert "capsule.root_deviation_x" in first.final_state.names
    rest = tethys.simulate(release, duration_s=1500, initial_state=first.final_state)
    joined = np.vstack([first.timeseries.to_numpy(), rest.timeseries.to_numpy()[1:]])
    assert np.array_equal(joined, ts.to_numpy(), equal_nan=True)


def test_a_new_phase_after_a_release_goes_on_in_parts(tmp_path):
    """A new phase from a state saved after the release: the parts fly on (the scenario's model
    separated as the saved run's was), its own release event is refused on them, and its rows
    follow the unsplit run's to the integration's error (cli_test's bounds)."""
    release = tethys.load(str(SOURCE_DIR / "scenarios" / "momentum-exchange-release.yaml"))
    whole = tethys.simulate(release, duration_s=1500)
    tethys.simulate(release, duration_s=1000).final_state.save(tmp_path / "state.json")
    start = {"initial": {"state_file": str(tmp_path / "state.json")}}
    with pytest.raises(ValueError, match="flies free already"):
        tethys.simulate(release, duration_s=1500, overrides=start)
    phase = tethys.simulate(release, duration_s=1500, overrides={
        **start, "events": [], "simulation.output_interval_s": 20})
    assert phase.summary["start_time_s"] == 1000.0
    later = phase.timeseries.iloc[1:].set_index("time_s")
    same = whole.timeseries.set_index("time_s").loc[later.index]
    for column, bound in (("tether.pitch_deg", 1.1e-6), ("tether.tension_base_n", 4.2e-3),
                          ("platform.part_apogee_radius_m", 2e-5),
                          ("capsule.part_perigee_radius_m", 1e-5)):
        assert (later[column] - same[column]).abs().max() <= bound, column


def test_a_cut_within_a_tether_adds_its_piece_and_continues():
    """The broken tether of tether-break cut at its middle instead (docs/theory.md 7.4): the
    tip side is a new link with its own columns (NaN before the cut) and part, both pieces hold
    half the length at the cut, the fit's changes are reported, and a run continued after the
    cut from result.final_state (which holds the piece's states) equals the unsplit run to the
    bit."""
    path = str(SOURCE_DIR / "scenarios" / "tether-break.yaml")
    halved = tethys.load(path, overrides={
        "events[0].actions": [{"cut": {"tether": "tether", "at_xi": 0.5}}]})
    whole = tethys.simulate(halved, duration_s=19000)
    event = whole.summary["events"][0]
    assert [p["root"] for p in event["parts"]] == ["orbiter", "tether_tip_piece"]
    assert np.isfinite(event["energy_change_j"]) and event["angular_momentum_change"] >= 0.0
    ts = whole.timeseries
    before = ts["time_s"] < event["time_s"]
    assert ts.loc[before, "tether_tip_piece.length_m"].isna().all()
    half = 0.5 * event["value"]  # (the condition's quantity: the length at the cut)
    for piece in ("tether", "tether_tip_piece"):
        assert np.allclose(ts.loc[~before, piece + ".length_m"], half, rtol=1e-15)
    first = tethys.simulate(halved, duration_s=18800)
    assert "tether_tip_piece.root_deviation_x" in first.final_state.names
    rest = tethys.simulate(halved, duration_s=19000, initial_state=first.final_state)
    joined = np.vstack([first.timeseries.to_numpy(), rest.timeseries.to_numpy()[1:]])
    assert np.array_equal(joined, ts.to_numpy(), equal_nan=True)


def test_a_run_continues_from_its_final_state_to_the_bit(tethys_cli, tmp_path):
    """A 2000 s deployment run whole, and as 1234.5 s continued from result.final_state (and from
    the command line's state.json): the same rows to the bit; the continuation's first row is
    the saved run's last (1234.5 s is not an output time). What does not fit is refused."""
    deployment = tethys.load(str(SOURCE_DIR / "scenarios" / "stss-3body-deployment.yaml"))
    whole = tethys.simulate(deployment, duration_s=2000)
    first = tethys.simulate(deployment, duration_s=1234.5)
    assert isinstance(first.final_state, tethys.RunState) and first.final_state.t_s == 1234.5
    second = tethys.simulate(deployment, duration_s=2000, initial_state=first.final_state)
    assert second.summary["continued_from_s"] == 1234.5
    a, b, c = (r.timeseries.to_numpy() for r in (whole, first, second))
    assert np.array_equal(c[0], b[-1])
    assert np.array_equal(np.vstack([b[:-1], c[1:]]), a)
    path = str(SOURCE_DIR / "scenarios" / "stss-3body-deployment.yaml")
    subprocess.run([tethys_cli, "run", path, "-o", str(tmp_path / "cli"), "--quiet",
                    "--set", "simulation.duration_s=1234.5"], check=True)
    from_cli = tethys.simulate(deployment, duration_s=2000,
                               initial_state=tethys.RunState.load(tmp_path / "cli"))
    assert np.array_equal(from_cli.timeseries.to_numpy(), c)
    with pytest.raises(ValueError, match="another structure"):
        tethys.simulate(deployment, duration_s=2000, initial_state=first.final_state,
                        overrides={"links.tether.tether.modes.in_plane": 2})
    with pytest.raises(ValueError, match="must be after it"):
        tethys.simulate(deployment, duration_s=1000, initial_state=first.final_state)
    with pytest.raises(TypeError, match="RunState"):
        tethys.simulate(deployment, duration_s=2000, initial_state=first.final_state.text)
    stopped = tethys.simulate(deployment, duration_s=2000,
                              overrides={"events": [{"name": "end", "time_s": 10,
                                                     "actions": ["stop"]}]})
    assert stopped.final_state is None and not stopped.summary["continuable"]


def test_a_python_control_law_fires_thrusters_and_turns_a_hold_like_the_scenario():
    """thruster-assisted-deployment's thruster at 2 N and the orbiter's hold at 1 deg of pitch
    from the scenario, and the same commanded by a Python law (thrust_n by thruster name,
    attitude_deg; theory.md 5.8): equal; a thruster the body does not have is refused."""
    path = str(SOURCE_DIR / "scenarios" / "thruster-assisted-deployment.yaml")
    base = {"simulation.duration_s": 300, "events": [],
            "links.orbiter.rigid.attitude_hold.attitude_deg": [1, 0, 0]}
    scenario = tethys.simulate(path, overrides=base)
    base["links.orbiter.rigid.attitude_hold.attitude_deg"] = [0, 0, 0]
    base["links.satellite.rigid.thrusters"] = [
        {"name": "inline", "point_m": [1, 0, 0], "direction": [1, 0, 0], "thrust": 0}]
    law = tethys.simulate(path, overrides=base, control=lambda t, links: {
        "satellite": {"thrust_n": {"inline": 2.0}}, "orbiter": {"attitude_deg": [1, 0, 0]}})
    assert scenario.timeseries["satellite.thrust_inline_n"].iloc[-1] == 2.0
    assert law.timeseries.equals(scenario.timeseries)
    with pytest.raises(Exception, match="no thruster 'aft'"):
        tethys.simulate(path, overrides=base,
                        control=lambda t, links: {"satellite": {"thrust_n": {"aft": 1.0}}})
