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
WAIT_MS = 120_000  # a software-rendered page on 2 shared cores can take a minute to answer

pytestmark = pytest.mark.skipif(not CHROMIUM.exists(), reason="needs the distribution's chromium at /usr/bin/chromium")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class PanelProcess:
    """``python -m teleop.panel`` in a subprocess, serving on a free loopback port."""

    def __init__(self, tmp: Path, *, world: str, extra: tuple[str, ...] = ()) -> None:
        self.port = _free_port()
        self.library, self.journal = tmp / "library.json", tmp / "journal.jsonl"
        self.log = open(tmp / f"panel-{self.port}.log", "w")
        env = {**os.environ, "PYTHONPATH": str(ROOT)}
        cmd = [sys.executable, "-m", "teleop.panel", "--world", world, "--port", str(self.port),
               "--library", str(self.library), "--journal", str(self.journal), *extra]
        self.proc = subprocess.Popen(cmd, cwd=tmp, env=env, stdout=self.log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:  # the panel prints the address to open once it serves
            if self.proc.poll() is not None:
                raise RuntimeError(f"the panel exited with {self.proc.returncode}: {Path(self.log.name).read_text()}")
            printed = re.search(r"hfa panel: open (\S+)", Path(self.log.name).read_text())
            if printed:
                self.url = printed.group(1)
                assert self.url.startswith(f"http://127.0.0.1:{self.port}/?token=")
                urllib.request.urlopen(self.url.replace("/?", "/hfa-alive?"), timeout=10).close()
                return
            time.sleep(0.2)
        raise RuntimeError("the panel did not start listening within 60 s")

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


@pytest.fixture
def context(browser):
    """A browser context per test: every page a test opens is closed after it, passed or not (an open
    page keeps rendering in software and slows every later test)."""
    ctx = browser.new_context(viewport={"width": 1000, "height": 800})
    yield ctx
    ctx.close()


def _open(context, panel: PanelProcess):
    page = context.new_page()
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


def _tab(page, name: str) -> None:
    page.get_by_role("tab", name=name).click()


def _status(page) -> str:
    return page.get_by_text(re.compile(r"session clock")).first.locator("xpath=ancestor::div[1]").inner_text()


def _train_to_the_ball(page) -> None:
    """Start pose 1 of the toy world: the ball is 20 degrees left (x ~ 203 px); turn left until it is right of centre, walk."""
    _press(page, "left (1)")
    _wait_active(page, "left", "training")
    deadline = time.monotonic() + 60
    while _feature(page, "ball_x") < 360 and time.monotonic() < deadline:
        time.sleep(0.05)
    _press(page, "forwardR (4)")
    _wait_active(page, "forwardR", "training")


def _speed(page, factor: str) -> None:
    box = page.get_by_role("textbox", name="Speed (× real time)")
    box.fill(factor)
    box.press("Enter")
    box.blur()  # keys typed into a text field are text, not hotkeys
    page.get_by_text(re.compile(rf"· ({re.escape(factor)}× real time|paused)")).first.wait_for()


def _steer_to_the_ball(page, timeout_s: float = 240.0) -> None:
    """Direct the toy robot to the ball as the paper's protocol does: turn toward it when it is off centre, else walk."""
    deadline, current = time.monotonic() + timeout_s, "start"
    while time.monotonic() < deadline and not page.get_by_text(re.compile(r"success after|failure after")).count():
        x = _feature(page, "ball_x")
        if x < 0:  # not in view: keep turning, or turn left
            want = current if current in ("left (1)", "right (2)") else "left (1)"
        else:
            want = "left (1)" if x < 220 else "right (2)" if x > 420 else "forwardL (3)"
        if want != current:
            _press(page, want)
            current = want
        time.sleep(0.1)


def test_train_test_save_and_refuse_a_bad_library(context, toy_panel, tmp_path):
    page = _open(context, toy_panel)
    _train_to_the_ball(page)
    page.get_by_text(re.compile(r"4 examples")).first.wait_for()

    other = _open(context, toy_panel)  # a second tab sees the same session
    _wait_active(other, "forwardR", "training")
    other.close()

    page.keyboard.press("R")  # the hotkeys of "Reset" and of the train/test switch
    _wait_active(page, "start", "training")
    page.keyboard.press("T")
    _wait_active(page, "forwardR", "testing")
    page.get_by_text("latest states: start → left → forwardR").wait_for()

    _tab(page, "Library")
    page.get_by_role("button", name="Save 'ball_servo' to the library").click()
    page.get_by_text(re.compile("saved ball_servo")).wait_for()
    entry = json.loads(toy_panel.library.read_text())["automata"]["ball_servo"]
    assert len(entry["examples"]) == 4 and set(entry["states"]) == {"left", "forwardR"} and entry["trees"] is not None
    page.get_by_role("textbox", name="Save as (name)").fill("ball_servo_v2")
    page.get_by_role("button", name="Save under this name").click()
    page.get_by_text(re.compile("saved ball_servo_v2")).wait_for()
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


def test_killed_server_resumes_from_its_journal_and_the_page_says_it_stopped(context, toy_panel, tmp_path):
    page = _open(context, toy_panel)
    _press(page, "forwardL (3)")
    _wait_active(page, "forwardL", "training")
    _press(page, "left (1)")
    page.get_by_text(re.compile(r"4 examples")).first.wait_for()
    toy_panel.stop(signal.SIGKILL)
    page.get_by_role("alert").filter(has_text="The panel server has stopped").wait_for()
    page.close()

    again = PanelProcess(tmp_path, world="toy")
    try:
        page = context.new_page()
        page.set_default_timeout(WAIT_MS)
        page.goto(again.url)
        page.get_by_role("button", name="Resume it").click()
        _wait_active(page, "left", "training")
        page.get_by_text(re.compile(r"4 examples")).first.wait_for()
        page.get_by_text(re.compile(r"resumed 2 records")).wait_for()
        page.close()
    finally:
        again.stop()


def test_problem1_no_value_typed_in_a_numeric_field_ends_the_server(context, toy_panel):
    page = _open(context, toy_panel)
    speed = page.get_by_role("textbox", name="Speed (× real time)")
    for typed in ("0", "-3", "1e308", "abc", ""):  # each keystroke goes to the server, 0 included
        speed.fill("")
        speed.press_sequentially(typed)
        speed.press("Enter")
        page.get_by_text(re.compile(r"· (0\.25|[1-4])× real time")).wait_for()
        assert toy_panel.proc.poll() is None, f"the server ended after {typed!r} in Speed"
    speed.fill("")
    speed.press_sequentially("0.5")  # passes through 0, which ended the server
    speed.press("Enter")
    page.get_by_text(re.compile(r"0\.5× real time")).wait_for()

    _tab(page, "New automaton")
    for label in ("Pruning: examples per leaf at least", "Pruning: cost-complexity α"):
        box = page.get_by_role("textbox", name=label)
        for typed in ("0", "-1", "1e308", "abc", ""):
            box.fill(typed)
            box.press("Enter")
            page.get_by_role("button", name="Create", exact=True).click()
            page.get_by_role("button", name="Yes: close this session and create").click()
            page.get_by_text(re.compile(r"create (refused|failed)|created ball_servo")).first.wait_for()
            assert toy_panel.proc.poll() is None, f"the server ended after {typed!r} in {label}"
        box.fill("1" if "leaf" in label else "0")
        box.press("Enter")
    _press(page, "left (1)")  # the loop still drives the robot
    _wait_active(page, "left", "training")
    page.close()


def test_problem2_an_episode_that_reaches_the_ball_pauses_and_agrees_with_hfa_eval(context, toy_panel):
    from teleop.evaluation import evaluate

    page = _open(context, toy_panel)
    _speed(page, "0.25")  # a slow clock, so that a page read late still steers in time
    _steer_to_the_ball(page)
    reached = page.get_by_text(re.compile(r"success after [\d.]+ s"))
    reached.wait_for()
    first = _status(page)
    time.sleep(1.5)
    assert "paused" in _status(page) and _status(page) == first, "the clock ran on after the ball was reached"
    _tab(page, "Library")
    page.get_by_role("button", name="Save 'ball_servo' to the library").click()
    page.get_by_text(re.compile("saved ball_servo")).wait_for()
    _speed(page, "4")
    page.keyboard.press("T")  # test from the start of the next episode, as hfa eval does
    page.get_by_role("button", name="Test ✓").wait_for()
    figures = evaluate(str(toy_panel.library), "ball_servo", world={"id": "hfa/Toy-v0", "params": {}}, starts=[1], trials=1, seed=1,
                       time_limit_s=60, n_jobs=1, progress=False)
    trial = figures["trials"][0]  # what was taught depends on how late the helper read the page: judge agreement
    page.get_by_role("button", name="1", exact=True).click()  # reset to pose 1: episode 1, seed 1
    page.get_by_text(re.compile(r"episode 1 ")).wait_for()
    if trial["success"]:
        reached.wait_for()
        shown_s = float(re.search(r"success after ([\d.]+) s", _status(page)).group(1))
        assert abs(trial["time_s"] - shown_s) < 0.051, (trial, shown_s)
    else:
        page.get_by_text(re.compile(r"t = (6\d|[7-9]\d|\d{3})\.\d s · episode 1")).wait_for()  # past the trial's 60 s
        assert "success after" not in _status(page), (trial, _status(page))
    page.close()


def test_problem3_hotkeys_work_whatever_has_the_focus_but_a_text_field(context, toy_panel):
    page = _open(context, toy_panel)
    page.get_by_role("button", name="2", exact=True).click()  # the start pose: a button, then R resets to it
    page.get_by_text(re.compile(r"episode 1 ")).wait_for()
    page.keyboard.press("R")
    page.get_by_text(re.compile(r"episode 2 ")).wait_for()
    _tab(page, "New automaton")
    page.get_by_role("combobox", name="Decision").click()
    page.get_by_role("option", name="sample").click()
    page.keyboard.press("T")  # the dropdown has the focus
    _wait_active(page, "start", "testing")
    page.get_by_role("slider", name="Speed (× real time)").focus()
    page.keyboard.press("P")
    page.get_by_text(re.compile(r"episode 2 · paused")).wait_for()
    name = page.get_by_role("textbox", name="Name", exact=True)
    name.fill("")
    name.press_sequentially("Twp")  # typing in a text field: no hotkey fires
    assert name.input_value() == "Twp"
    time.sleep(0.5)
    assert page.locator('svg[data-mode="testing"]').count() == 1 and "paused" in _status(page)
    page.close()


def _blue_pixels_in_view(page) -> int:
    """Pixels of the toy robot's blue in the 3D view (the canvas, which no panel covers)."""
    import io

    import numpy as np
    from PIL import Image

    box = page.locator("canvas").first.bounding_box()
    shot = np.asarray(Image.open(io.BytesIO(page.screenshot(clip=box))).convert("RGB")).astype(int)
    r, g, b = shot[..., 0], shot[..., 1], shot[..., 2]
    return int(((b > 120) & (b > r + 60) & (b > g + 40)).sum())


def test_problem4_the_follow_camera_keeps_the_robot_in_view_after_a_reset(context, toy_panel):
    page = _open(context, toy_panel)
    page.set_viewport_size({"width": 1400, "height": 1000})
    for pose in ("2", "3", "1", "2"):
        page.get_by_role("button", name=pose, exact=True).click()
        page.keyboard.press("P")
        page.get_by_text(re.compile(r"· paused")).wait_for()
        time.sleep(1.5)  # the camera move and the browser's report of it
        assert _blue_pixels_in_view(page) > 200, f"the robot is not in view after a reset to pose {pose}"
    page.close()


def test_problem5_answers_beside_the_control_mode_highlighted_layout_still(context, toy_panel):
    page = _open(context, toy_panel)
    button = page.get_by_role("button", name="left (1)")
    before = button.bounding_box()
    for label in ("left (1)", "forwardL (3)", "right (2)", "forwardR (4)", "left (1)", "forwardL (3)"):
        _press(page, label)
        page.locator(f'svg[data-active="{label.split()[0]}"]').wait_for()
    page.keyboard.press("T")
    page.get_by_role("button", name="Test ✓").wait_for()
    page.get_by_role("button", name="Train", exact=True).wait_for()
    page.keyboard.press("T")
    page.get_by_role("button", name="Train ✓").wait_for()
    assert button.bounding_box()["y"] == before["y"], "the Drive buttons moved while the status line grew"
    page.keyboard.press("U")
    note = page.get_by_text(re.compile(r"undid the last directive \(2 examples removed\)"))
    undo = page.get_by_role("button", name="Undo last directive (U)").bounding_box()
    assert 0 <= note.bounding_box()["y"] - undo["y"] < 120
    _tab(page, "Library")
    page.get_by_role("button", name="Save 'ball_servo' to the library").click()
    saved = page.get_by_text(re.compile("saved ball_servo"))
    save = page.get_by_role("button", name="Save under this name").bounding_box()
    box = saved.bounding_box()
    assert 0 <= box["y"] - save["y"] < 120 and abs(box["x"] - save["x"]) < 60, "the Save answer is not beside Save"
    page.close()


def test_problem6_undo_after_drop_brings_the_dropped_examples_back(context, toy_panel):
    page = _open(context, toy_panel)
    _train_to_the_ball(page)
    page.keyboard.press("R")
    page.get_by_text(re.compile(r"episode 1 ")).wait_for()
    page.keyboard.press("T")
    page.get_by_text("latest states: start → left").wait_for()
    page.keyboard.press("W")
    blame = page.get_by_text(re.compile(r"Wrong: start → left"))
    blame.wait_for()
    text = blame.locator("xpath=ancestor::div[1]").inner_text()
    assert "in episode 0, at t = " in text and "done=" not in text and "failed=" not in text, text
    drop = page.get_by_role("button", name=re.compile(r"^Drop (this example|these \d+ examples)$"))
    n = 1 if drop.inner_text() == "Drop this example" else int(re.search(r"\d+", drop.inner_text()).group())
    drop.click()
    page.get_by_text(f"dropped {n} example" + ("" if n == 1 else "s") + " (U brings them back)").wait_for()
    assert not blame.is_visible()
    page.keyboard.press("U")
    page.get_by_text(f"brought back the {n} dropped example" + ("" if n == 1 else "s")).wait_for()
    assert page.locator('svg[data-mode="testing"]').count() == 1
    page.get_by_text(re.compile(r"· 4 examples · ")).wait_for()
    page.close()


def test_problem7_and_the_hierarchy_built_by_clicks(context, toy_panel):
    page = _open(context, toy_panel)
    _train_to_the_ball(page)
    _tab(page, "Library")
    page.get_by_role("button", name="Save 'ball_servo' to the library").click()
    page.get_by_text(re.compile("saved ball_servo")).wait_for()
    _tab(page, "New automaton")
    states = page.get_by_role("textbox", name=re.compile(r"^States"))
    assert states.evaluate("e => e.tagName") == "TEXTAREA" and "forwardR=walk_forward" in states.input_value()
    assert states.evaluate("e => e.scrollHeight <= e.clientHeight + 2"), "the states field cuts its default off"
    page.get_by_role("textbox", name="Name", exact=True).fill("approach")
    states.fill("")
    page.get_by_role("combobox", name="Behaviour").click()
    page.get_by_role("option", name="automaton:ball_servo").click()
    page.get_by_text(re.compile(r"ball_servo \(library automaton\): states left \(turn_left\)")).wait_for()
    page.get_by_role("button", name="Add this state").click()
    page.get_by_text("added state ball_servo (automaton:ball_servo)").first.wait_for()
    page.get_by_role("combobox", name="Behaviour").click()
    page.get_by_role("option", name="stop", exact=True).click()
    page.get_by_role("button", name="Add this state").click()
    page.get_by_text("added state stop (stop)").wait_for()
    assert states.input_value() == "ball_servo=automaton:ball_servo,\nstop=stop"
    page.get_by_role("button", name="Create", exact=True).click()
    page.get_by_text(re.compile(r"This closes ball_servo \(4 examples")).wait_for()
    assert page.locator('svg[data-active]').get_attribute("data-active") == "forwardR"  # not replaced yet
    page.get_by_role("button", name="Yes: close this session and create").click()
    page.get_by_text("created approach: ball_servo, stop").wait_for()
    _press(page, "ball_servo (1)")
    _wait_active(page, "ball_servo", "training")
    time.sleep(1)
    _press(page, "stop (2)")
    _wait_active(page, "stop", "training")
    _tab(page, "Library")
    page.get_by_role("button", name="Save 'approach' to the library").click()
    page.get_by_text(re.compile("saved approach")).wait_for()
    entry = json.loads(toy_panel.library.read_text())["automata"]["approach"]
    assert {s: ref["behavior"] for s, ref in entry["states"].items()} == {"ball_servo": {"automaton": "ball_servo"}, "stop": {"atomic": "stop"}}
    assert len(entry["examples"]) == 4
    page.close()


def _magenta_pixels(page, image) -> int:
    return image.evaluate("""img => { const c = document.createElement('canvas'); c.width = img.naturalWidth; c.height = img.naturalHeight;
        const g = c.getContext('2d'); g.drawImage(img, 0, 0); const d = g.getImageData(0, 0, c.width, c.height).data; let n = 0;
        for (let i = 0; i < d.length; i += 4) if (d[i] > 180 && d[i + 1] < 80 && d[i + 2] > 180) n++; return n; }""")


def test_problem8_each_camera_caption_says_what_its_image_shows(context, tmp_path):
    panel = PanelProcess(tmp_path, world="humanoid")
    try:
        page = _open(context, panel)
        page.set_viewport_size({"width": 1400, "height": 1000})
        page.get_by_text(re.compile(r"left camera \(master\): ball boxed")).wait_for()
        page.keyboard.press("P")
        page.get_by_text(re.compile(r"· paused")).wait_for()
        time.sleep(1.0)
        images = page.locator("img").filter(has_not=page.locator("svg"))
        for name in ("left", "right"):
            caption = page.get_by_text(re.compile(rf"↑ {name} camera"))
            image = caption.locator("xpath=preceding::img[1]")
            boxed = "ball boxed" in caption.inner_text()
            assert (_magenta_pixels(page, image) > 4) == boxed, f"the {name} caption says {caption.inner_text()!r}"
        assert images.count() >= 2
        page.close()
    finally:
        panel.stop()


@pytest.mark.parametrize("world, name, first, second, start", [
    ("hfa/DoorKey-v0", "doorkey", "left (1)", "forward (3)", "door"),
    ("shaping/Chase-v0", "chase", "turn_left (2)", "walk_forward (1)", "random"),
])
def test_any_registered_world_is_trained_in_the_panel_from_its_views(context, tmp_path, world, name, first, second, start):
    """The panel knows no simulator: DoorKey (a Gymnasium environment) and an AutonoMouse world are drawn from their views and trained."""
    panel = PanelProcess(tmp_path, world=world)
    try:
        page = _open(context, panel)
        page.get_by_role("button", name=start, exact=True).click()  # the world's own starts
        page.get_by_text(re.compile(r"episode 1 ")).wait_for()
        _press(page, first)
        _wait_active(page, first.split()[0], "training")
        time.sleep(1.0)
        _press(page, second)
        _wait_active(page, second.split()[0], "training")
        page.get_by_text(re.compile(r"· 4 examples · ")).wait_for()
        page.keyboard.press("T")
        page.get_by_role("button", name="Test ✓").wait_for()
        assert _scene_pixels(page) > 500, "the 3D view shows nothing of the world's scene"
        if world == "hfa/DoorKey-v0":
            page.get_by_text("↑ grid").wait_for()  # MiniGrid's own top view, from the world's frames
        _tab(page, "Library")
        page.get_by_role("button", name=f"Save '{name}' to the library").click()
        page.get_by_text(re.compile(f"saved {name}")).wait_for()
        entry = json.loads(panel.library.read_text())["automata"][name]
        assert len(entry["examples"]) == 4 and {first.split()[0], second.split()[0]} <= set(entry["states"])
        page.close()
    finally:
        panel.stop()


def _scene_pixels(page) -> int:
    """Pixels of the 3D view that differ from its background (the corner's colour)."""
    import io

    import numpy as np
    from PIL import Image

    box = page.locator("canvas").first.bounding_box()
    shot = np.asarray(Image.open(io.BytesIO(page.screenshot(clip=box))).convert("RGB")).astype(int)
    return int((np.abs(shot - shot[2, 2]).sum(axis=2) > 60).sum())


def test_doorkeys_top_automaton_is_built_by_clicks_from_a_saved_go_to_with_bindings(context, tmp_path):
    """go_to(key), pickup, go_to(door), toggle, go_to(goal): one saved go_to(target), bound three times in the form."""
    from teleop import demonstration
    from teleop.evaluation import evaluate

    demo = demonstration.load(ROOT / "demos" / "doorkey.json")
    demonstration.replay({**demo, "phases": demo["phases"][:1]}, library=tmp_path / "library.json")  # go_to(target), saved
    panel = PanelProcess(tmp_path, world="hfa/DoorKey-v0")
    try:
        page = _open(context, panel)
        _tab(page, "New automaton")
        page.get_by_role("textbox", name="Name", exact=True).fill("doorkey")
        page.get_by_role("textbox", name=re.compile(r"^States")).fill("")
        name, bindings = page.get_by_role("textbox", name="State name"), page.get_by_role("textbox", name="Bindings (parameter=target)")

        def add(behaviour: str, state: str = "", bound: str = "", answer: str | None = None) -> None:
            page.get_by_role("combobox", name="Behaviour").click()
            page.get_by_role("option", name=behaviour, exact=True).click()
            name.fill(state)
            bindings.fill(bound)
            page.get_by_role("button", name="Add this state").click()
            page.get_by_text(answer or f"added state {state or behaviour} ").first.wait_for()

        add("automaton:go_to", "go_key", "target=ball",
            answer="add_state refused: state 'go_key': target='ball': the world has no target 'ball'; its targets: ['key', 'door', 'goal']")
        page.get_by_text(re.compile(r"parameters target: bind each to one of the world's targets \(key, door, goal\)")).wait_for()
        add("automaton:go_to", "go_key", "target=key")
        add("pickup")
        add("automaton:go_to", "go_door", "target=door")
        add("toggle")
        add("automaton:go_to", "go_goal", "target=goal")
        add("forward")
        states = page.get_by_role("textbox", name=re.compile(r"^States")).input_value()
        assert states.splitlines()[0] == "go_key=automaton:go_to(target=key)," and "go_goal=automaton:go_to(target=goal)" in states
        page.get_by_role("checkbox", name="visible(key)").check()
        page.get_by_role("checkbox", name="door_open").uncheck()
        page.get_by_role("button", name="Create", exact=True).click()
        page.get_by_role("button", name="Yes: close this session and create").click()
        page.get_by_text("created doorkey: go_key, pickup, go_door, toggle, go_goal, forward").wait_for()
        _tab(page, "Live")
        _press(page, "go_key (1)")
        for state, then, shows in (("go_key", "pickup (2)", "ahead = empty"), ("go_door", "toggle (4)", "door_open = True"),
                                   ("go_goal", "forward (6)", None)):
            page.get_by_text(f"{state} finished (done): paused").wait_for()  # go_to faced its target and raised done
            _press(page, then)
            _wait_active(page, then.split()[0], "training")
            if shows is None:
                page.keyboard.press("P")
                break
            page.keyboard.press("S")  # pickup and toggle: one step (a second toggle would close the door again)
            page.get_by_text(re.compile(shows)).first.wait_for()
            _press(page, {"go_key": "go_door (3)", "go_door": "go_goal (5)"}[state])
            page.keyboard.press("P")
        page.get_by_text(re.compile(r"success after [\d.]+ s")).wait_for()
        _tab(page, "Library")
        page.get_by_role("button", name="Save 'doorkey' to the library").click()
        page.get_by_text(re.compile("saved doorkey")).wait_for()
        entry = json.loads(panel.library.read_text())["automata"]["doorkey"]
        assert {s: ref["bindings"] for s, ref in entry["states"].items() if ref["bindings"]} == {
            "go_key": {"target": "key"}, "go_door": {"target": "door"}, "go_goal": {"target": "goal"}}
        figures = evaluate(str(panel.library), "doorkey", world={"id": "hfa/DoorKey-v0", "params": {}}, starts=["key"], trials=1,
                           seed=0, time_limit_s=40, n_jobs=1, progress=False)
        assert figures["trials"][0]["success"], figures["trials"]  # the layout it was taught on (episode 0, seed 0)
        page.close()
    finally:
        panel.stop()
