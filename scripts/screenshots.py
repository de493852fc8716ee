"""Take the panel's pictures for the README and docs/panel.md, in a real headless Chromium.

The humanoid on the ball field, paused with the ball in view and a state directed
(``docs/img/panel.png``), the Learned-tree tab after a short demonstration in the toy world
(``docs/img/panel-tree.png``), and MiniGrid DoorKey drawn from its views
(``docs/img/panel-doorkey.png``). The test suite never writes into the checkout; this command does,
on purpose:

    python scripts/screenshots.py [--out docs/img]
"""

from __future__ import annotations

import argparse
import re
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _panel_process import CHROMIUM_ARGS, start_panel, stop_panel  # noqa: E402


def _page(browser, url: str):
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    page.set_default_timeout(120_000)
    page.goto(url)
    page.locator("svg[data-active]").wait_for()
    return page


def _quiet(page) -> None:
    for close in page.locator(".mantine-Notification-closeButton").all():
        close.click()  # the browser's "software WebGL" notice is not part of the panel


def _paused_directing(browser, url: str, out: Path, *, ready, key: str, state: str, picture: str) -> None:
    """Wait for ``ready`` on the page, pause, direct ``state`` (its ``key``) while paused, and take ``picture``."""
    page = _page(browser, url)
    page.get_by_text(ready).first.wait_for()
    page.keyboard.press("P")
    page.get_by_text(re.compile(r"· paused")).wait_for()
    page.keyboard.press(key)
    page.get_by_text(f"latest states: start → {state}").wait_for()
    _quiet(page)
    time.sleep(1.0)
    page.screenshot(path=str(out / picture))


def _humanoid(browser, url: str, out: Path) -> None:
    _paused_directing(browser, url, out, ready=re.compile(r"left camera \(master\): ball boxed"), key="3", state="forwardL",
                      picture="panel.png")


def _toy_tree(browser, url: str, out: Path) -> None:
    page = _page(browser, url)
    page.get_by_role("button", name="left (1)", exact=True).click()
    page.locator('svg[data-active="left"]').wait_for()
    time.sleep(2.0)
    page.get_by_role("button", name="forwardR (4)", exact=True).click()
    page.locator('svg[data-active="forwardR"]').wait_for()
    page.keyboard.press("R")
    page.keyboard.press("T")
    page.get_by_text("latest states: start → left").wait_for()
    page.keyboard.press("P")
    page.get_by_role("tab", name="Learned tree").click()
    page.get_by_text(re.compile(r"Tree of \w+")).first.wait_for()
    _quiet(page)
    page.screenshot(path=str(out / "panel-tree.png"))


def _doorkey(browser, url: str, out: Path) -> None:
    _paused_directing(browser, url, out, ready="↑ grid", key="3", state="forward", picture="panel-doorkey.png")


SHOTS = (("humanoid", _humanoid, 8093, "panel.png"), ("toy", _toy_tree, 8094, "panel-tree.png"),
         ("hfa/DoorKey-v0", _doorkey, 8095, "panel-doorkey.png"))


def main(out: Path) -> int:
    from playwright.sync_api import sync_playwright

    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path="/usr/bin/chromium", args=CHROMIUM_ARGS)
        for world, shoot, port, picture in SHOTS:
            stem = world.replace("/", "-")
            proc, url, _ = start_panel(world=world, port=port, library=Path(tmp) / f"{stem}.json",
                                       journal=Path(tmp) / f"{stem}.jsonl", log=Path(tmp) / f"{stem}.log")
            try:
                shoot(browser, url, out)
                print(f"wrote {out}/{picture}", file=sys.stderr)
            finally:
                stop_panel(proc)
        browser.close()
    return 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "docs" / "img")
    sys.exit(main(parser.parse_args().out))
