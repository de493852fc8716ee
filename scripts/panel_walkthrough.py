"""Train the ball-servo automaton through the panel, in a real browser, at real speed, and time it.

A stand-in for a newcomer who follows ``docs/panel.md``: it reads the page (the feature readout
and the highlighted state), decides with the paper's forwardL/forwardR protocol
(:class:`hfa.demonstrators.ForwardLRDemonstrator`) and presses the state keys, polling the page as
often as it can (a few times a second, about a person's reaction time). Training from start poses
1, 2 and 3, then testing from each with corrections when the robot keeps doing what the protocol
would not, then saving. Prints one JSON object: wall seconds per phase, directives, examples.

    python scripts/panel_walkthrough.py --library /tmp/walk/library.json
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

from hfa.demonstrators import ForwardLRDemonstrator

KEYS = {"left": "1", "right": "2", "forwardL": "3", "forwardR": "4"}
TURN_UNTIL_PX = 160
"""Stop turning once the ball is this near the centre: wider than the protocol's 60 px, as a person
glancing at the page a few times a second would (60 px is 0.4 s of a 30 deg/s turn)."""
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run"]


_READ_JS = """() => {
  const svg = document.querySelector("svg[data-active]");
  const texts = [...document.querySelectorAll("p, div")].map(e => e.innerText);
  return [svg.dataset.active, svg.dataset.mode, texts.find(t => t.startsWith("ball_x = ")) || "",
          texts.find(t => t.includes("(ground truth)") && t.length < 200) || ""];
}"""


def _read(page) -> tuple[str, dict, str]:
    """The highlighted state, the features and the ground-truth line, in one round trip."""
    state, _, readout, status = page.evaluate(_READ_JS)
    x = float(re.search(r"ball_x = (-?[\d.]+)", readout).group(1))
    return state, {"ball_x": x, "ball_visible": "ball_visible = True" in readout}, status


def _press(page, key: str, state: str) -> None:
    """Press a state's key and wait until the page shows that state (a person looks before pressing again)."""
    page.keyboard.press(key)
    page.locator(f'svg[data-active="{state}"]').wait_for(timeout=5_000)


def _episode(page, start: int, *, testing: bool, limit_s: float, counts: dict) -> dict:
    _choose_start(page, start)
    if testing and page.locator('svg[data-mode="training"]').count():
        page.keyboard.press("T")
        page.locator('svg[data-mode="testing"]').wait_for()
    counts["episodes"] += 1
    page.keyboard.press("R")
    page.get_by_text(re.compile(rf"episode {counts['episodes']} ")).first.wait_for()
    demo, t0, disagree_since = ForwardLRDemonstrator(stop_turning_within_px=TURN_UNTIL_PX), time.monotonic(), None
    while time.monotonic() - t0 < limit_s:
        state, features, status = _read(page)
        if "reached the ball" in status or "fallen" in status:
            break
        want = demo.choose(state if state in KEYS else "start", features)
        if want == state:
            disagree_since = None
            continue
        if testing:  # let the automaton drive; correct it only when it keeps disagreeing for a second
            disagree_since = disagree_since or time.monotonic()
            if time.monotonic() - disagree_since < 1.0:
                continue
            counts["corrections"] += 1
            _press(page, KEYS[want], want)
            page.keyboard.press("T")
            page.locator('svg[data-mode="testing"]').wait_for()
            disagree_since = None
        else:
            counts["directives"] += 1
            _press(page, KEYS[want], want)
    return {"start": start, "testing": testing, "wall_s": round(time.monotonic() - t0, 1),
            "reached": "reached the ball" in status, "fell": "fallen" in status}


def _choose_start(page, start: int) -> None:
    page.get_by_role("combobox", name="Start pose").click()
    page.get_by_role("option", name=str(start), exact=True).click()
    page.evaluate("document.activeElement.blur()")  # keys go to the hotkeys, not the dropdown


def _wait_http(url: str, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            urllib.request.urlopen(url, timeout=1).close()
            return
        except OSError:
            time.sleep(0.2)
    raise RuntimeError(f"{url} did not answer within {timeout_s} s")


def main(*, library: str, port: int, limit_s: float, world: str) -> int:
    from playwright.sync_api import sync_playwright

    lib = Path(library)
    lib.parent.mkdir(parents=True, exist_ok=True)
    journal = lib.with_suffix(".journal.jsonl")
    log = open(lib.with_suffix(".panel.log"), "w")
    proc = subprocess.Popen([sys.executable, "-m", "teleop.panel", "--world", world, "--port", str(port), "--library", str(lib),
                             "--journal", str(journal)], stdout=log, stderr=subprocess.STDOUT)
    try:
        _wait_http(f"http://127.0.0.1:{port}")
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path="/usr/bin/chromium", args=ARGS)
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            page.set_default_timeout(60_000)
            page.goto(f"http://127.0.0.1:{port}")
            page.locator("svg[data-active]").wait_for()
            counts, episodes, t0 = {"directives": 0, "corrections": 0, "episodes": 0}, [], time.monotonic()
            for testing in (False, True):
                for start in (1, 2, 3):
                    episodes.append(_episode(page, start, testing=testing, limit_s=limit_s, counts=counts))
                    print(json.dumps(episodes[-1]), file=sys.stderr)
            page.get_by_role("tab", name="Library").click()
            page.get_by_role("button", name="Save 'ball_servo' to the library").click()
            page.get_by_text(re.compile("saved 'ball_servo'")).wait_for()
            total_s = time.monotonic() - t0
            browser.close()
        entry = json.loads(lib.read_text())["automata"]["ball_servo"]
        print(json.dumps({"world": world, "total_wall_s": round(total_s, 1), **counts, "n_examples": len(entry["examples"]), "episodes": episodes}))
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    return 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--library", required=True)
    parser.add_argument("--port", type=int, default=8091)
    parser.add_argument("--limit-s", type=float, default=90.0, help="wall seconds per episode at most")
    parser.add_argument("--world", choices=["humanoid", "toy"], default="humanoid")
    a = parser.parse_args()
    sys.exit(main(library=a.library, port=a.port, limit_s=a.limit_s, world=a.world))
