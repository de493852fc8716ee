"""The panel in a real headless Chromium: buttons reach the session, the page shows what it does.

Each test starts ``python -m teleop.panel`` on a free loopback port with a temporary library and
journal, and drives the page with Playwright as a person would. Skipped only when
``/usr/bin/chromium`` is absent (CI installs it).
"""

from __future__ import annotations

import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

CHROMIUM = Path("/usr/bin/chromium")
ROOT = Path(__file__).resolve().parents[2]
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
        "--disable-sync", "--no-first-run"]
WAIT_MS = 60_000

pytestmark = pytest.mark.skipif(not CHROMIUM.exists(), reason="needs the distribution's chromium at /usr/bin/chromium")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class PanelProcess:
    """``python -m teleop.panel`` in a subprocess, serving on a free loopback port."""

    def __init__(self, tmp: Path, *, world: str) -> None:
        self.port = _free_port()
        self.library, self.journal = tmp / "library.json", tmp / "journal.jsonl"
        self.log = open(tmp / f"panel-{self.port}.log", "w")
        env = {**os.environ, "PYTHONPATH": str(ROOT)}
        cmd = [sys.executable, "-m", "teleop.panel", "--world", world, "--port", str(self.port),
               "--library", str(self.library), "--journal", str(self.journal)]
        self.proc = subprocess.Popen(cmd, cwd=tmp, env=env, stdout=self.log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"the panel exited with {self.proc.returncode}: {Path(self.log.name).read_text()}")
            try:  # an HTTP request, as a bare connection makes viser log a failed handshake
                urllib.request.urlopen(self.url, timeout=1).close()
                return
            except OSError:
                time.sleep(0.2)
        raise RuntimeError("the panel did not start listening within 60 s")

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def stop(self, sig: int = signal.SIGTERM) -> None:
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
            self.proc.wait(timeout=30)
        self.log.close()


@pytest.fixture(scope="module")
def browser():
    sync_api = pytest.importorskip("playwright.sync_api")
    with sync_api.sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        yield b
        b.close()


@pytest.fixture
def toy_panel(tmp_path):
    panel = PanelProcess(tmp_path, world="toy")
    yield panel
    panel.stop()


def _open(browser, panel: PanelProcess):
    page = browser.new_page(viewport={"width": 1000, "height": 800})
    page.set_default_timeout(WAIT_MS)
    page.goto(panel.url)
    page.locator("svg[data-active]").wait_for()
    return page


def _press(page, label: str) -> None:
    page.get_by_role("button", name=label, exact=True).click()


def _feature(page, name: str) -> float:
    text = page.get_by_text(re.compile(rf"{name} = ")).first.inner_text()
    return float(re.search(rf"{name} = (-?[\d.]+)", text).group(1))


def _wait_active(page, state: str, mode: str) -> None:
    page.locator(f'svg[data-active="{state}"][data-mode="{mode}"]').wait_for()


def test_train_test_save_and_refuse_a_bad_library(browser, toy_panel, tmp_path):
    page = _open(browser, toy_panel)
    # Start pose 1: the ball is 20 degrees left, at x ~ 203 px. Turn left until it is right of centre.
    _press(page, "left (1)")
    _wait_active(page, "left", "training")
    deadline = time.monotonic() + 60
    while _feature(page, "ball_x") < 360 and time.monotonic() < deadline:
        time.sleep(0.05)
    _press(page, "forwardR (4)")
    _wait_active(page, "forwardR", "training")
    page.get_by_text(re.compile(r"4 examples")).first.wait_for()

    # A second tab sees the same session.
    other = _open(browser, toy_panel)
    _wait_active(other, "forwardR", "training")
    other.close()

    # Test from start pose 1: the automaton leaves start for left, then walks once the ball is right of centre.
    page.keyboard.press("R")  # the hotkeys of "Reset to start pose" and of the train/test switch
    _wait_active(page, "start", "training")
    page.keyboard.press("T")
    _wait_active(page, "forwardR", "testing")
    page.get_by_text("latest states: start → left → forwardR").wait_for()

    page.get_by_role("tab", name="Library").click()
    page.get_by_role("button", name="Save 'ball_servo' to the library").click()
    page.get_by_text(re.compile("saved 'ball_servo'")).wait_for()
    entry = json.loads(toy_panel.library.read_text())["automata"]["ball_servo"]
    assert len(entry["examples"]) == 4
    assert set(entry["states"]) == {"left", "forwardR"}
    assert entry["trees"] is not None
    # viser's label does not point at its input (the ids differ), so find the input beside it
    page.locator("xpath=//label[text()='Save as (name)']/ancestor::div[contains(@class, 'mantine-Flex-root')][1]//input").fill(
        "ball_servo_v2")
    page.get_by_role("button", name="Save under this name").click()
    page.get_by_text(re.compile("saved 'ball_servo_v2'")).wait_for()
    page.get_by_role("button", name="Save 'ball_servo_v2' to the library").wait_for()
    assert list(json.loads(toy_panel.library.read_text())["automata"]) == ["ball_servo", "ball_servo_v2"]

    bad = tmp_path / "bad.json"
    bad.write_text('{"format_version": 1, "automata": {"x": {"states": 3}}}')
    with page.expect_file_chooser() as chooser:
        page.get_by_role("button", name="Upload library file").click()
    chooser.value.set_files(str(bad))
    page.get_by_text(re.compile(r"Upload refused: bad.json: automata.x: states: must be an object")).wait_for()
    assert list(json.loads(toy_panel.library.read_text())["automata"]) == ["ball_servo", "ball_servo_v2"]
    page.close()


def test_killed_server_resumes_from_its_journal(browser, toy_panel, tmp_path):
    page = _open(browser, toy_panel)
    _press(page, "forwardL (3)")
    _wait_active(page, "forwardL", "training")
    _press(page, "left (1)")
    page.get_by_text(re.compile(r"4 examples")).first.wait_for()
    page.close()
    toy_panel.stop(signal.SIGKILL)

    again = PanelProcess(tmp_path, world="toy")
    try:
        page = browser.new_page()
        page.set_default_timeout(WAIT_MS)
        page.goto(again.url)
        page.get_by_role("button", name="Resume it").click()
        _wait_active(page, "left", "training")
        page.get_by_text(re.compile(r"4 examples")).first.wait_for()
        page.get_by_text(re.compile(r"resumed 2 records")).wait_for()
        page.close()
    finally:
        again.stop()


def test_humanoid_panel_shows_both_cameras(browser, tmp_path):
    panel = PanelProcess(tmp_path, world="humanoid")
    try:
        page = _open(browser, panel)
        page.set_viewport_size({"width": 1400, "height": 1000})
        page.get_by_text(re.compile(r"right camera \(slave\)")).wait_for()
        page.get_by_text(re.compile(r"left camera \(master, used\): sees the ball")).wait_for()
        page.keyboard.press("P")  # pause, so that the picture shows the ball in view, boxed
        page.get_by_text(re.compile(r"examples · paused")).wait_for()
        page.keyboard.press("3")  # the hotkey of forwardL, the third state: directed while paused
        page.get_by_text("latest states: start → forwardL").wait_for()
        page.get_by_text(re.compile(r"left camera \(master, used\): sees the ball")).wait_for()
        for close in page.locator(".mantine-Notification-closeButton").all():
            close.click()  # the browser's "software WebGL" notice is not part of the panel
        out = ROOT / "docs" / "img" / "panel.png"
        out.parent.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(out))
        page.close()
    finally:
        panel.stop()
