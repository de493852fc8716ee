"""The ``hfa`` command. Subcommands are plugged in through entry points, so ``hfa`` imports none of
the other packages: ``hfa.commands`` entries are ``add_parser(subparsers)`` functions, and
``hfa.benchmarks`` entries are ``run(*, repeats) -> dict`` functions behind ``hfa bench NAME``.
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from importlib.metadata import entry_points

from hfa.errors import Error, FormatMigrated


MAX_MESSAGE = 2000
"""The longest error line the command prints; the head names the file and the place."""


def printable(text: str, *, limit: int | None = None) -> str:
    """``text`` safe to print on any terminal: lone surrogates (``"\\ud800"``, valid in JSON) escaped, cut to ``limit``."""
    if limit is not None and len(text) > limit:
        text = f"{text[:limit]}... ({len(text)} characters)"
    return text.encode("utf-8", "backslashreplace").decode("utf-8")


def _bench(args: argparse.Namespace) -> int:
    benches = {ep.name: ep for ep in entry_points(group="hfa.benchmarks")}
    if args.name not in benches:
        print(f"hfa bench: unknown benchmark {args.name!r}; known: {sorted(benches)}", file=sys.stderr)
        return 2
    figures = benches[args.name].load()(repeats=args.repeats, progress=not args.json)
    if args.json:
        print(json.dumps(figures))
    else:
        width = max(len(k) for k in figures)
        for key, value in figures.items():
            print(f"{key:<{width}}  {value}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The full parser, with every installed subcommand."""
    parser = argparse.ArgumentParser(prog="hfa", description="Teach robots behaviours by demonstration.")
    sub = parser.add_subparsers(dest="command", required=True)
    bench = sub.add_parser("bench", help="measure speed; prints figures (one JSON object with --json)")
    bench.add_argument("name", help="which benchmark: " + ", ".join(sorted(ep.name for ep in entry_points(group="hfa.benchmarks"))))
    bench.add_argument("--repeats", type=int, default=5, help="runs per figure; the median is reported")
    bench.add_argument("--json", action="store_true", help="print one JSON object")
    bench.set_defaults(func=_bench)
    for ep in sorted(entry_points(group="hfa.commands"), key=lambda e: e.name):
        try:
            add_parser = ep.load()
        except Exception as exc:  # one broken plugin must not take every other command down
            print(f"hfa: skipping command {ep.name!r} ({ep.value}): {type(exc).__name__}: {exc}", file=sys.stderr)
            continue
        add_parser(sub)
    return parser


def main(argv: list[str] | None = None, *, parser: argparse.ArgumentParser | None = None) -> int:
    """Entry point of the ``hfa`` command; errors of the toolkit print one line, no traceback.

    ``parser`` reuses one from :func:`build_parser` (building one loads every plugin: slow in a loop).
    """
    args = (parser or build_parser()).parse_args(argv)
    shown = warnings.showwarning

    def notice(message, category, *rest, **kwargs) -> None:  # a migrated file: one line, not a source listing
        if issubclass(category, FormatMigrated):
            print(printable(f"hfa {args.command}: notice: {message}", limit=MAX_MESSAGE), file=sys.stderr)
        else:
            shown(message, category, *rest, **kwargs)

    try:
        with warnings.catch_warnings():
            warnings.showwarning = notice
            return int(args.func(args) or 0)
    except Error as exc:
        print(printable(f"hfa {args.command}: {exc}", limit=MAX_MESSAGE), file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
