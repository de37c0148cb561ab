"""The viewer's checks (tests/viewer): runs made with the tethys program, their pages written by
`tethys view`, loaded in Debian's chromium (headless, its software renderer SwiftShader) driven
by selenium. Set by ctest: TETHYS_SOURCE_DIR, TETHYS_BUILD_DIR, PYTHONPATH (the package's
geometry reader)."""
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("TETHYS_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
BUILD_DIR = pathlib.Path(os.environ.get("TETHYS_BUILD_DIR", SOURCE_DIR / "build"))
SCENARIOS = sorted((SOURCE_DIR / "scenarios").glob("*.yaml"))
WINDOW = (1200, 800)


def run_tethys(*args, check=True):
    """The program with an argument vector (no shell); its completed process."""
    exe = BUILD_DIR / "tethys"
    if not exe.exists():
        pytest.fail(f"{exe} is missing: build first (make build)")
    p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        pytest.fail(f"tethys {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
    return p


@pytest.fixture(scope="session")
def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    options = Options()
    for a in ("--headless=new", "--no-sandbox", "--use-angle=swiftshader",
              "--enable-unsafe-swiftshader", f"--window-size={WINDOW[0]},{WINDOW[1]}",
              "--disable-background-timer-throttling", "--disable-renderer-backgrounding"):
        options.add_argument(a)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    driver.set_script_timeout(60)
    yield driver
    driver.quit()


def open_page(browser, html):
    """Loads a page; returns the console's errors (SEVERE) while loading."""
    browser.get_log("browser")  # (drop what an earlier page left)
    browser.get(pathlib.Path(html).resolve().as_uri())
    browser.execute_async_script(
        "const done = arguments[arguments.length - 1];"
        "requestAnimationFrame(() => requestAnimationFrame(() => done(0)));")
    return [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
