"""Take the panel's pictures for the README and docs/panel.md, in a real headless Chromium.

The humanoid on the ball field, paused with the ball in view and a state directed
(``docs/img/panel.png``), and the Learned-tree tab after a short demonstration in the toy world
(``docs/img/panel-tree.png``). The test suite never writes into the checkout; this command does,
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


def _humanoid(browser, url: str, out: Path) -> None:
    page = _page(browser, url)
    page.get_by_text(re.compile(r"left camera \(master\): ball boxed")).wait_for()
    page.keyboard.press("P")
    page.get_by_text(re.compile(r"· paused")).wait_for()
    page.keyboard.press("3")  # forwardL, directed while paused
    page.get_by_text("latest states: start → forwardL").wait_for()
    _quiet(page)
    time.sleep(1.0)
    page.screenshot(path=str(out / "panel.png"))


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
    page.get_by_text(re.compile(r"Tree of left")).wait_for()
    _quiet(page)
    page.screenshot(path=str(out / "panel-tree.png"))


def main(out: Path) -> int:
    from playwright.sync_api import sync_playwright

    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path="/usr/bin/chromium", args=CHROMIUM_ARGS)
        for world, shoot, port in (("humanoid", _humanoid, 8093), ("toy", _toy_tree, 8094)):
            proc, url, _ = start_panel(world=world, port=port, library=Path(tmp) / f"{world}.json",
                                       journal=Path(tmp) / f"{world}.jsonl", log=Path(tmp) / f"{world}.log")
            try:
                shoot(browser, url, out)
                print(f"wrote {out}/{'panel.png' if world == 'humanoid' else 'panel-tree.png'}", file=sys.stderr)
            finally:
                stop_panel(proc)
        browser.close()
    return 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "docs" / "img")
    sys.exit(main(parser.parse_args().out))
