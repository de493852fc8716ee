"""Train the ball-servo automaton through the panel, in a real browser, at real speed, and time it.

A stand-in for a newcomer who follows ``docs/panel.md``: it reads the page (the feature readout
and the highlighted state), decides with the paper's forwardL/forwardR protocol
(:class:`hfa.demonstrators.ForwardLRDemonstrator`) and presses the state keys, polling the page as
often as it can (a few times a second, about a person's reaction time). Training from start poses
1, 2 and 3, then testing from each with corrections when the robot keeps doing what the protocol
would not, then saving, then ``hfa eval`` of the saved automaton. Prints one JSON object: wall
seconds from the command to the first usable page and from the page to the saved automaton, per
episode, directives, examples, and the evaluation.

    python scripts/panel_walkthrough.py --library /tmp/walk/library.json
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import time
from pathlib import Path

from hfa.demonstrators import ForwardLRDemonstrator

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _panel_process import CHROMIUM_ARGS, start_panel, stop_panel  # noqa: E402

KEYS = {"left": "1", "right": "2", "forwardL": "3", "forwardR": "4"}
TURN_UNTIL_PX = 160
"""Stop turning once the ball is this near the centre: wider than the protocol's 60 px, as a person
glancing at the page a few times a second would (60 px is 0.4 s of a 30 deg/s turn)."""


_READ_JS = """() => {
  const svg = document.querySelector("svg[data-active]");
  const texts = [...document.querySelectorAll("p, div")].map(e => e.innerText);
  return [svg.dataset.active, svg.dataset.mode, texts.find(t => t.startsWith("ball_x = ")) || "",
          texts.filter(t => t.includes("session clock") && t.includes("latest states")).sort((a, b) => a.length - b.length)[0] || ""];
}"""


def _read(page) -> tuple[str, dict, str]:
    """The highlighted state, the features and the ground-truth line, in one round trip."""
    state, _, readout, status = page.evaluate(_READ_JS)
    x = float(re.search(r"ball_x = (-?[\d.]+)", readout).group(1))
    return state, {"ball_x": x, "ball_visible": "ball_visible = True" in readout}, status


def _press(page, key: str, state: str) -> None:
    """Press a state's key and wait until the page shows that state (a person looks before pressing again)."""
    page.keyboard.press(key)
    page.locator(f'svg[data-active="{state}"]').wait_for(timeout=30_000)


def _click(button) -> None:
    """Click; if the software-rendered page is never still enough for Playwright, click without waiting for it."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    try:
        button.click(timeout=15_000)
    except PlaywrightTimeout:
        button.click(force=True)


def _episode(page, start: int, *, testing: bool, limit_s: float, counts: dict) -> dict:
    if testing and page.locator('svg[data-mode="training"]').count():
        page.keyboard.press("T")
        page.locator('svg[data-mode="testing"]').wait_for()
    counts["episodes"] += 1
    _click(page.get_by_role("button", name=str(start), exact=True))  # reset to that start pose
    page.get_by_text(re.compile(rf"episode {counts['episodes']} ")).first.wait_for()
    demo, t0, disagree_since = ForwardLRDemonstrator(stop_turning_within_px=TURN_UNTIL_PX), time.monotonic(), None
    while time.monotonic() - t0 < limit_s:
        state, features, status = _read(page)
        if "success after" in status or "failure after" in status:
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
    reached = re.search(r"success after ([\d.]+) s", status)
    return {"start": start, "testing": testing, "wall_s": round(time.monotonic() - t0, 1),
            "reached_in_s": float(reached.group(1)) if reached else None, "fell": "failure after" in status}


def main(*, library: str, port: int, limit_s: float, world: str, trials: int) -> int:
    from playwright.sync_api import sync_playwright

    lib = Path(library)
    lib.parent.mkdir(parents=True, exist_ok=True)
    t_command = time.monotonic()
    proc, url, printed_s = start_panel(world=world, port=port, library=lib, journal=lib.with_suffix(".journal.jsonl"),
                                       log=lib.with_suffix(".panel.log"))
    try:
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path="/usr/bin/chromium", args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            page.set_default_timeout(60_000)
            page.goto(url)
            page.locator("svg[data-active]").wait_for()
            page.get_by_role("button", name="left (1)", exact=True).wait_for()
            usable_s = time.monotonic() - t_command
            print(json.dumps({"address_printed_s": round(printed_s, 1), "first_usable_page_s": round(usable_s, 1)}), file=sys.stderr)
            counts, episodes, t0 = {"directives": 0, "corrections": 0, "episodes": 0}, [], time.monotonic()
            for testing in (False, True):
                for start in (1, 2, 3):
                    episodes.append(_episode(page, start, testing=testing, limit_s=limit_s, counts=counts))
                    print(json.dumps(episodes[-1]), file=sys.stderr)
            page.get_by_role("tab", name="Library").click()
            page.get_by_role("button", name="Save 'ball_servo' to the library").click()
            page.get_by_text(re.compile("saved ball_servo")).wait_for()
            saved_s = time.monotonic() - t0
            browser.close()
    finally:
        stop_panel(proc)
    entry = json.loads(lib.read_text())["automata"]["ball_servo"]
    run = subprocess.run([sys.executable, "-m", "hfa.cli", "eval", "ball_servo", "--library", str(lib), "--world", world,
                          "--starts", "1,2,3", "--trials", str(trials), "--json"], capture_output=True, text=True, check=True)
    figures = json.loads(run.stdout)
    print(json.dumps({"world": world, "address_printed_s": round(printed_s, 1), "first_usable_page_s": round(usable_s, 1),
                      "page_to_saved_s": round(saved_s, 1), **counts, "n_examples": len(entry["examples"]), "episodes": episodes,
                      "eval": {"success_rate": figures["success_rate"], "median_time_s": figures["median_time_s"],
                               "per_start": {k: f"{v['n_success']}/{v['n_trials']}" for k, v in figures["per_start"].items()},
                               "n_fell": sum(v["n_fell"] for v in figures["per_start"].values())}}))
    return 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--library", required=True)
    parser.add_argument("--port", type=int, default=8091)
    parser.add_argument("--limit-s", type=float, default=90.0, help="wall seconds per episode at most")
    parser.add_argument("--world", choices=["humanoid", "toy"], default="humanoid")
    parser.add_argument("--trials", type=int, default=2, help="hfa eval trials per start pose of the saved automaton")
    a = parser.parse_args()
    sys.exit(main(library=a.library, port=a.port, limit_s=a.limit_s, world=a.world, trials=a.trials))
