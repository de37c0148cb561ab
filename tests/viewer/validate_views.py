"""make validate's longer viewer check (scripts/validate.sh; not collected by make test): the page
of every full-length validation run in build/validation (TETHYS_VALIDATION_DIR) loads without a
console error, and its first, middle and last frames are drawn where its geometry says."""
import os
import pathlib

import pytest

import tethys.geometry
from conftest import open_page, run_tethys
from test_viewer import check_frame_is_drawn_where_the_geometry_says

RUNS = sorted(p.parent for p in pathlib.Path(
    os.environ.get("TETHYS_VALIDATION_DIR", "build/validation")).glob("*/geometry.bin"))


@pytest.mark.parametrize("run", RUNS, ids=[r.name for r in RUNS])
def test_validation_run_is_viewed(browser, run):
    run_tethys("view", run)
    assert open_page(browser, run / "view.html") == []
    g = tethys.geometry.read(run)
    count = browser.execute_script("return window.tethysView.count")
    stride = browser.execute_script("return window.tethysView.meta.frame_stride")
    for frame in (0, count // 2, count - 1):
        record = min(frame * stride, len(g) - 1)
        check_frame_is_drawn_where_the_geometry_says(browser, g, frame, record)


def test_there_are_runs():
    assert len(RUNS) >= 6, RUNS
