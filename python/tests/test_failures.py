"""The package when things go wrong: a callback that raises (at once, later, or with Ctrl-C)
leaves a summary that names it; out= that is y; writes that fail raise WriteError (a file where
the folder should be, a full disk, a folder another run is writing); a geometry file that is not
one raises ValueError, whatever is wrong with it."""
import json
import os
import struct
import subprocess
import sys

import numpy as np
import pytest

import tethys
import tethys.geometry
from conftest import SOURCE_DIR

STATIONKEEPING = str(SOURCE_DIR / "scenarios" / "stss-3body-stationkeeping.yaml")
CONTROLLED = str(SOURCE_DIR / "scenarios" / "stss-3body-controlled-retrieval.yaml")


def _summary(folder):
    return json.loads((folder / "summary.json").read_text())


@pytest.mark.parametrize("when", [0.0, 50.0])
def test_a_callback_that_raises_is_named_in_the_summary(tmp_path, when):
    """The review's summary said completed and ok after a raise at the first evaluation, and
    "integrator failed (ARKODE flag -11)" after a later one."""
    def broken(t, links):
        if t >= when:
            raise ValueError("the user's law broke")

    # (a control law is called when the scenario has something to control)
    for kind, path in (("loads", STATIONKEEPING), ("control", CONTROLLED)):
        scenario = tethys.load(path, overrides={"simulation.duration_s": 200})
        out = tmp_path / f"{kind}_{when:g}"
        with pytest.raises(ValueError, match="the user's law broke"):
            tethys.simulate(scenario, out_dir=out, **{kind: broken})
        s = _summary(out)
        assert s["status"] == "stopped" and s["ok"] is False, s
        assert s["error"] == f"the Python {kind} callback raised ValueError: the user's law broke"
        assert s["interrupted_by"] is None
        rows = (out / "timeseries.csv").read_text().count("\n") - 1
        assert s["t_end_s"] < when + 1.0 and rows >= 1, (s["t_end_s"], rows)


def test_a_keyboard_interrupt_in_a_callback_is_an_interruption(tmp_path):
    scenario = tethys.load(STATIONKEEPING, overrides={"simulation.duration_s": 200})

    def interrupted(t, links):
        if t > 30:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        tethys.simulate(scenario, out_dir=tmp_path, loads=interrupted)
    s = _summary(tmp_path)
    assert s["status"] == "interrupted" and s["interrupted_by"] == "SIGINT" and s["error"] is None
    # (the rows up to the last output before the evaluation that raised: outputs every 10 s)
    assert 20.0 <= s["t_end_s"] <= 30.0


def test_derivative_into_its_own_state_is_the_derivative():
    """out=y (and out overlapping y): the review's answer differed by 1.0 relative."""
    model = tethys.load(STATIONKEEPING).compile()
    y = model.initial_state()
    y[3] += 0.01  # (a state off equilibrium: every entry of dy/dt moves)
    expected = model.derivative(10.0, y)
    same = y.copy()
    assert model.derivative(10.0, same, out=same) is same
    np.testing.assert_array_equal(same, expected)
    n = model.state_size
    big = np.zeros(n + 1)
    big[:n] = y
    model.derivative(10.0, big[:n], out=big[1:])
    np.testing.assert_array_equal(big[1:], expected)


def test_a_file_where_the_folder_should_be_raises_write_error(tmp_path):
    scenario = tethys.load(STATIONKEEPING, overrides={"simulation.duration_s": 10})
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    for target in (blocker, blocker / "under"):
        with pytest.raises(tethys.WriteError, match="cannot create the output directory"):
            tethys.simulate(scenario, out_dir=target)
    assert blocker.read_text() == "x"


def test_a_full_disk_raises_write_error_and_leaves_nothing_complete(tmp_path):
    # (in a child under ulimit -f: writes past 100 kB fail as on a full disk)
    code = (f"import tethys\ntry:\n    tethys.simulate({STATIONKEEPING!r}, duration_s=3000, "
            f"out_dir={str(tmp_path)!r})\nexcept tethys.WriteError as e:\n    print('WriteError', "
            "e)\n    raise SystemExit(4)\n")

    def limit():
        import resource
        resource.setrlimit(resource.RLIMIT_FSIZE, (100000, 100000))

    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       preexec_fn=limit, timeout=120)
    assert r.returncode == 4, r.stdout + r.stderr
    assert "File too large" in r.stdout
    assert not (tmp_path / "summary.json").exists()
    assert not (tmp_path / "timeseries.csv").exists()


def test_a_folder_another_run_is_writing_raises_write_error(tmp_path, tethys_cli):
    run = subprocess.Popen([tethys_cli, "run", STATIONKEEPING, "-o", str(tmp_path), "--quiet",
                            "--set", "simulation.duration_orbits=1000"])
    try:
        partial = tmp_path / "timeseries.csv.partial"
        for _ in range(400):
            if partial.exists() and partial.stat().st_size > 10000:
                break
            subprocess.run(["sleep", "0.05"])
        with pytest.raises(tethys.WriteError, match="is in use"):
            tethys.simulate(STATIONKEEPING, duration_s=10, out_dir=tmp_path)
    finally:
        run.terminate()
        run.wait()
    assert _summary(tmp_path)["status"] == "interrupted"


def _geometry_file(path, header, records=b""):
    text = json.dumps(header).encode()
    path.write_bytes(tethys.geometry.MAGIC + struct.pack("<Q", len(text)) + text + records)
    return path


def test_a_geometry_file_that_is_not_one_raises_value_error(tmp_path):
    """The review's malformed headers raised TypeError; a FIFO must not hang the reader."""
    good = {"format": "tethys-geometry", "version": tethys.geometry.FORMAT_VERSION,
            "record_doubles": 2,
            "fields": [{"name": "time_s", "shape": [], "offset": 0},
                       {"name": "x", "shape": [1], "offset": 1}]}
    g = tethys.geometry.read(_geometry_file(tmp_path / "good.bin", good,
                                            struct.pack("<4d", 0.0, 1.0, 2.0, 3.0)))
    np.testing.assert_array_equal(g.time_s, [0.0, 2.0])
    np.testing.assert_array_equal(g["x"][:, 0], [1.0, 3.0])
    bad_headers = {
        "fields_a_number": dict(good, fields=5),
        "field_a_number": dict(good, fields=[5]),
        "field_without_name": dict(good, fields=[{"shape": [], "offset": 0}]),
        "name_a_number": dict(good, fields=[{"name": 3, "shape": [], "offset": 0}]),
        "shape_a_number": dict(good, fields=[{"name": "time_s", "shape": 2, "offset": 0}]),
        "offset_text": dict(good, fields=[{"name": "time_s", "shape": [], "offset": "0"}]),
        "outside": dict(good, fields=[{"name": "time_s", "shape": [3], "offset": 0}]),
        "twice": dict(good, fields=[good["fields"][0], good["fields"][0]]),
        "no_time": dict(good, fields=[good["fields"][1]]),
        "record_text": dict(good, record_doubles="2"),
        "a_list": [1, 2],
    }
    for name, header in bad_headers.items():
        with pytest.raises(ValueError):
            tethys.geometry.read(_geometry_file(tmp_path / f"{name}.bin", header))
    os.mkfifo(tmp_path / "fifo.bin")
    with pytest.raises(ValueError, match="not a regular file"):
        tethys.geometry.read(tmp_path / "fifo.bin")


def test_commands_and_loads_that_would_be_dropped_are_refused():
    """A command for an actuator the link does not have, a rigid body's load on a tether (or a
    tether's on a body), a control law for a scenario with nothing to control: the review found
    them silently ignored."""
    controlled = tethys.load(CONTROLLED, overrides={"simulation.duration_s": 20})
    plain = tethys.load(STATIONKEEPING, overrides={"simulation.duration_s": 20})
    refused = [
        (controlled, "control", {"station": {"reel_rate_m_s": 0.1}}, "no reel under rate"),
        (controlled, "control", {"tether": {"reel_force_n": 1.0}}, "reel under tension control"),
        (controlled, "control", {"tether": {"offset_B_m": [0, 0, 0]}}, "controlled attachment"),
        (controlled, "control", {"tether": {"current_a": 1.0}}, "current given as a profile"),
        (plain, "loads", {"tether": {"point_B_m": [0, 0, 1]}}, "a tether's force acts at its tip"),
        (plain, "loads", {"tether": {"torque_B_nm": [0, 0, 1]}}, "a tether takes no torque"),
        (plain, "loads", {"station": {"distributed_n_m": [0, 0, 1]}}, "per unit length"),
    ]
    for scenario, kind, returned, says in refused:
        with pytest.raises(ValueError, match=says):
            tethys.simulate(scenario, **{kind: lambda t, links, r=returned: r})
    with pytest.raises(ValueError, match="nothing to control"):
        tethys.simulate(plain, control=lambda t, links: None)
    # (what the links do have is taken)
    assert tethys.simulate(controlled, control=lambda t, links: {
        "tether": {"reel_rate_m_s": -0.5}}).ok


def test_overrides_are_bounded_as_a_scenario_file_is():
    """The review's 100 MB description by override was accepted, and a list shared nine levels
    deep (387 million values once expanded) ran into a MemoryError after 98 s."""
    import time
    with pytest.raises(tethys.ScenarioError, match="at most 1048576 bytes together"):
        tethys.load(STATIONKEEPING, overrides={"description": "x" * (2 << 20)})
    bomb = ["x"] * 9
    for _ in range(9):
        bomb = [bomb] * 9
    start = time.monotonic()
    with pytest.raises(ValueError, match="more than 1000000 values"):
        tethys.load(STATIONKEEPING, overrides={"description": bomb})
    assert time.monotonic() - start < 10.0


def test_dense_analyses_past_their_limit_are_refused_up_front(tmp_path, tethys_cli):
    """A 401-link chain (a dense problem of size 3206): modes, equilibria and initial:
    equilibrium refused at once (the review's 2001-link modes ran out of memory after 69 s)."""
    import time
    sys.path.insert(0, str(SOURCE_DIR / "tests" / "support"))
    from chain_scenario import chain_yaml
    path = tmp_path / "chain401.yaml"
    path.write_text(chain_yaml(401, 100.0, 10.0, ea_n=2e6))  # (taut, strained 0.6 %)
    start = time.monotonic()
    for args, says in ((["modes", str(path)], "the linearization of this system is a dense"),
                       (["equilibria", str(path), "--starts", "1"], "the equilibrium of this"),
                       (["check", str(path), "--set", "initial=equilibrium"], "'initial'")):
        r = subprocess.run([tethys_cli, *args], capture_output=True, text=True, timeout=60)
        assert r.returncode == 2 and says in r.stderr and "at most 2000" in r.stderr, r.stderr
    model = tethys.load(str(path)).compile()
    with pytest.raises(ValueError, match="dense problem of size 3206"):
        model.modes()
    with pytest.raises(ValueError, match="dense problem of size 3206"):
        model.equilibria(starts=1)
    assert time.monotonic() - start < 30.0


def test_an_equilibrium_search_ends_at_a_signal(tethys_cli):
    """SIGINT between starts: exit 130 and nothing written (100000 starts would take minutes)."""
    import signal
    import time
    run = subprocess.Popen([tethys_cli, "equilibria", STATIONKEEPING, "--starts", "100000"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(1.5)
    run.send_signal(signal.SIGINT)
    _, err = run.communicate(timeout=30)
    assert run.returncode == 130 and "interrupted" in err, err
