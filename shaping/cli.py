"""``hfa shaping ...``: run the book's experiments on the classifier system from the command line.

Plugged into the ``hfa`` command through the ``hfa.commands`` entry point ``shaping``.
"""

from __future__ import annotations

import argparse
import json
import sys

from rich.console import Console
from rich.progress import Progress
from rich.table import Table

from shaping.experiments import table_4_2
from shaping.reproductions import add_run_parser


def _table_4_2(args: argparse.Namespace) -> int:
    total = args.runs * 2 * len(args.lengths)
    with Progress(console=Console(stderr=True), transient=True, disable=args.json) as bar:
        task = bar.add_task("table-4.2 runs", total=total)
        result = table_4_2(n_runs=args.runs, seed=args.seed, message_list_lengths=tuple(args.lengths),
                           n_learning_cycles=args.learning_cycles, n_test_cycles=args.test_cycles,
                           progress=lambda: bar.advance(task))
    if args.json:
        print(json.dumps(result))
        return 0
    table = Table(title=f"Table 4.2 — Chase, {args.runs} runs, {args.learning_cycles} learning + "
                        f"{args.test_cycles} test cycles (book in brackets)")
    for column in ("ML", "rewards & punishments", "only rewards", "Mann-Whitney p"):
        table.add_column(column)
    for row in result["rows"]:
        book = row["book"] or {}
        rp, ro = book.get("rewards_and_punishments"), book.get("only_rewards")
        table.add_row(str(row["message_list_length"]),
                      f"{row['rewards_and_punishments_mean']:.3f} ± {row['rewards_and_punishments_sd']:.3f}"
                      + (f" [{rp[0]:.3f} ± {rp[1]:.3f}]" if rp else ""),
                      f"{row['only_rewards_mean']:.3f} ± {row['only_rewards_sd']:.3f}"
                      + (f" [{ro[0]:.3f} ± {ro[1]:.3f}]" if ro else ""),
                      f"{row['mann_whitney_p']:.2g}")
    Console().print(table)
    return 0


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Add ``shaping`` and its experiments to the ``hfa`` command."""
    parser = subparsers.add_parser("shaping", help="Robot Shaping experiments on the learning classifier system")
    experiments = parser.add_subparsers(dest="experiment", required=True)
    table = experiments.add_parser("table-4.2", help="Chase: rewards and punishments vs rewards only, by ML length")
    table.add_argument("--runs", type=int, default=20, help="runs per condition (book: 20)")
    table.add_argument("--seed", type=int, default=0, help="seed of the first run; run i uses seed + i")
    table.add_argument("--lengths", type=int, nargs="+", default=[1, 2, 4, 8], help="message-list lengths")
    table.add_argument("--learning-cycles", type=int, default=1000, help="learning cycles per run (book: 1000)")
    table.add_argument("--test-cycles", type=int, default=1000, help="test cycles per run (book: 1000)")
    table.add_argument("--json", action="store_true", help="print one JSON object")
    table.set_defaults(func=_table_4_2)
    add_run_parser(experiments)


def main(argv: list[str] | None = None) -> int:
    """Run ``shaping`` alone (``python -m shaping.cli table-4.2``)."""
    parser = argparse.ArgumentParser(prog="shaping")
    add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["shaping", *(sys.argv[1:] if argv is None else argv)])
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
