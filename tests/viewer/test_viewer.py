"""`tethys view` in a real browser: every shipped scenario's page loads without a console error;
the bodies and the tethers are drawn where the geometry file says (its positions projected with
the page's own camera, the pixels there not background); the slider moves the time; a run that
stopped part way, or whose geometry was cut short, is shown with what it has; a 1001-link chain
plays at 30 frames per second or more on the software renderer."""
import io
import json
import os

import numpy as np
import pytest

import tethys.geometry
from chain_scenario import chain_yaml
from conftest import SCENARIOS, open_page, run_tethys

BACKGROUND = np.array([16, 19, 26])  # the scene's background, 0x10131a (viewer/src/main.js)


def make_run(tmp_path, scenario, *sets):
    out = tmp_path / "run"
    p = run_tethys("run", scenario, "-o", out, "--quiet",
                   *[a for s in sets for a in ("--set", s)], check=False)
    assert p.returncode in (0, 3), p.stderr  # 3: stopped part way, results kept
    run_tethys("view", out)
    return out


def screenshot(browser):
    from PIL import Image
    browser.execute_script(
        "document.querySelectorAll('.panel, .axis-label').forEach(e => e.style.visibility = 'hidden')")
    browser.execute_script("window.tethysView.draw()")
    return np.asarray(Image.open(io.BytesIO(browser.get_screenshot_as_png())).convert("RGB"),
                      dtype=int)


def project(camera, points):
    """Pixel coordinates of points (n x 3, orbital axes from the centre of mass) through the
    page's camera (three.js matrices are column-major)."""
    P = np.array(camera["projection"]).reshape(4, 4).T
    V = np.array(camera["view"]).reshape(4, 4).T
    h = np.c_[points, np.ones(len(points))] @ (P @ V).T
    ndc = h[:, :3] / h[:, 3:4]
    return np.c_[(ndc[:, 0] + 1) / 2 * camera["width"], (1 - ndc[:, 1]) / 2 * camera["height"]]


def drawn_at(image, xy, radius=3):
    """Whether a pixel within radius of xy is not background."""
    x, y = int(round(xy[0])), int(round(xy[1]))
    patch = image[max(y - radius, 0):y + radius + 1, max(x - radius, 0):x + radius + 1]
    return bool((np.abs(patch - BACKGROUND).max(axis=2) > 24).any())


def visible(camera, xy, margin=6):
    w, h = camera["width"], camera["height"]
    in_inset = xy[0] > w - 250 and xy[1] > h - 250  # the Earth inset, bottom right
    return margin <= xy[0] < w - margin and margin <= xy[1] < h - margin and not in_inset


@pytest.mark.parametrize("scenario", SCENARIOS, ids=[s.stem for s in SCENARIOS])
def test_every_shipped_scenario_loads_without_console_errors(browser, tmp_path, scenario):
    out = make_run(tmp_path, scenario, "simulation.duration_s=120",
                   "simulation.output_interval_s=10")
    errors = open_page(browser, out / "view.html")
    assert errors == [], errors
    g = tethys.geometry.read(out)
    assert browser.execute_script("return window.tethysView.count") == len(g)
    assert browser.execute_script("return window.tethysView.times[window.tethysView.count - 1]") \
        == g.time_s[-1]


def check_frame_is_drawn_where_the_geometry_says(browser, g, frame, record=None):
    """Page frame `frame` against the geometry's record (the same unless the page shows every
    k-th record)."""
    record = frame if record is None else record
    browser.execute_script(f"window.tethysView.setFrame({frame})")
    assert browser.execute_script("return window.tethysView.times[window.tethysView.frame]") \
        == g.time_s[record]
    camera = browser.execute_script("return window.tethysView.cameraMatrices()")
    image = screenshot(browser)
    assert image.shape[:2] == (camera["height"], camera["width"])
    bodies = g["body_position_m"][record]
    points = g["tether_points_m"][record]  # (tethers, points, 3)
    n = points.shape[1]
    along = points[:, [n // 4, n // 2, (3 * n) // 4], :].reshape(-1, 3)
    checked = 0
    for kind, xyz in (("body", bodies), ("tether point", along)):
        for p, xy in zip(xyz, project(camera, xyz)):
            if not visible(camera, xy):
                continue
            assert drawn_at(image, xy), f"frame {frame}: nothing drawn at the {kind} {p} ({xy})"
            checked += 1
    assert checked >= len(bodies)
    # The chain is thin: most of the picture is background (it is not painted over).
    w, h = camera["width"], camera["height"]
    main = image[:h - 250, :w - 250]
    assert (np.abs(main - BACKGROUND).max(axis=2) <= 24).mean() > 0.8


@pytest.mark.parametrize("links", [1, 3, 21])
def test_first_and_mid_frames_are_drawn_where_the_geometry_says(browser, tmp_path, links):
    if links == 3:
        out = make_run(tmp_path, SCENARIOS[0].parent / "stss-3body-stationkeeping.yaml",
                       "simulation.duration_s=600")
    else:
        scenario = tmp_path / "chain.yaml"
        scenario.write_text(chain_yaml(links, 600, 10))
        out = make_run(tmp_path, scenario)
    assert open_page(browser, out / "view.html") == []
    g = tethys.geometry.read(out)
    for frame in (0, len(g) // 2):
        check_frame_is_drawn_where_the_geometry_says(browser, g, frame)


def test_the_slider_moves_the_time(browser, tmp_path):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    out = make_run(tmp_path, SCENARIOS[0].parent / "stss-3body-stationkeeping.yaml",
                   "simulation.duration_s=1000")
    assert open_page(browser, out / "view.html") == []
    count = browser.execute_script("return window.tethysView.count")
    readout = browser.find_element(By.ID, "readout").text
    assert readout.startswith("t = 0")
    slider = browser.find_element(By.ID, "time")
    # A click at three quarters of the slider's width (from its centre: + a quarter).
    ActionChains(browser).move_to_element_with_offset(slider, slider.size["width"] // 4, 0) \
        .click().perform()
    frame = browser.execute_script("return window.tethysView.frame")
    assert abs(frame - 0.75 * (count - 1)) <= 0.06 * count, (frame, count)
    t = browser.execute_script("return window.tethysView.times[window.tethysView.frame]")
    readout = browser.find_element(By.ID, "readout").text
    assert readout.startswith(f"t = {t:.6g}"[:7])
    # The tether's angles are the geometry file's at that frame (to the HUD's 0.1 deg).
    g = tethys.geometry.read(out)
    i = int(np.argmin(np.abs(g.time_s - t)))
    # (as the page holds them, 32-bit; + 0.0 writes -0 as JavaScript's toFixed does: 0.0)
    vertical, pitch, roll = (float(np.float32(a)) + 0.0 for a in g["tether_angles_deg"][i, 0])
    assert (f"{vertical:.1f}° from vertical (in plane {pitch:.1f}°, out of plane {roll:.1f}°)"
            in readout), readout


def test_a_run_that_stopped_or_was_cut_short_is_shown_with_what_it_has(browser, tmp_path):
    # Stopped part way (exit 3): the retrieval's tether goes slack without a slack model.
    out = make_run(tmp_path, SCENARIOS[0].parent / "stss-3body-stationkeeping.yaml",
                   "simulation.duration_s=400", "links.tether.initial.longitudinal_m=[-30]")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "stopped"
    assert open_page(browser, out / "view.html") == []
    status = browser.execute_script("return window.tethysView.meta.status")
    assert status.startswith("stopped"), status
    # Killed: no summary, geometry.bin.partial ending in half a record.
    killed = tmp_path / "killed"
    full = make_run(tmp_path / "full", SCENARIOS[0].parent / "stss-3body-stationkeeping.yaml",
                    "simulation.duration_s=600")
    killed.mkdir()
    g = tethys.geometry.read(full)
    data = (full / "geometry.bin").read_bytes()
    record = 8 * g.header["record_doubles"]
    (killed / "geometry.bin.partial").write_bytes(data[:len(data) - 10 * record - record // 2])
    run_tethys("view", killed)
    assert open_page(browser, killed / "view.html") == []
    assert browser.execute_script("return window.tethysView.count") == len(g) - 11
    status = browser.execute_script("return window.tethysView.meta.status")
    assert status.startswith("incomplete"), status


def test_view_refuses_what_is_not_a_run(tmp_path):
    p = run_tethys("view", tmp_path, check=False)
    assert p.returncode == 2 and "no geometry.bin" in p.stderr
    (tmp_path / "geometry.bin").write_bytes(b"tethys-geometry\n" + b"\xff" * 8)
    p = run_tethys("view", tmp_path, check=False)
    assert p.returncode == 2 and "exceeds the file" in p.stderr
    assert not (tmp_path / "view.html").exists()


def test_a_1001_link_chain_plays_at_30_frames_per_second(browser, tmp_path):
    """The level of detail for long chains (tethers as lines, one instanced mesh of boxes)
    on SwiftShader, 1200 x 800. This test runs alone (ctest RUN_SERIAL): the rate is the
    machine's, and another test's load on the 2 cores would halve it. The rate's bound is a
    timed check, so only the timed run (make validate, TETHYS_FPS_SECONDS=10) holds it; make
    test checks that the page plays (on the AMD EPYC 2.1 GHz VM it measured 27.2 frames per
    second in a 4 s window of one CI run and 36.0 in a later one, 38.5 in the timed run; 36-41
    on the Intel Xeon 2.6 GHz VM before)."""
    scenario = tmp_path / "chain.yaml"
    scenario.write_text(chain_yaml(1001, 2.0, 0.25, tether_m=10, ea_n=2000, mass_kg=10))
    out = make_run(tmp_path, scenario)
    assert open_page(browser, out / "view.html") == []
    assert browser.execute_script("return window.tethysView.tubes") is False
    timed = "TETHYS_FPS_SECONDS" in os.environ  # make validate: 10
    seconds = float(os.environ.get("TETHYS_FPS_SECONDS", "4"))
    fps = browser.execute_async_script(
        "const done = arguments[arguments.length - 1];"
        f"window.tethysView.measureFps({seconds}).then(done);")
    print(f"1001 links: {fps:.1f} frames per second")
    assert fps > 0, "the 1001-link chain does not play"
    if timed:
        assert fps >= 30, (f"{fps:.1f} frames per second: below 30 on this machine's software "
                           "renderer (SwiftShader)")


def test_max_frames_keeps_every_kth_record_and_the_last(browser, tmp_path):
    out = make_run(tmp_path, SCENARIOS[0].parent / "stss-3body-stationkeeping.yaml",
                   "simulation.duration_s=600")  # 61 records
    run_tethys("view", out, "--max-frames", 5)
    assert open_page(browser, out / "view.html") == []
    g = tethys.geometry.read(out)
    times = browser.execute_script("return Array.from(window.tethysView.times)")
    assert times == list(g.time_s[::13]) + [g.time_s[-1]]  # stride ceil(61 / 5) = 13
    assert "1 record in 13 shown (6)" in browser.execute_script("return window.tethysView.meta.status")
