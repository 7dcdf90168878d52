"""Command-line interface: ``jerklib evaluate | plan | bench | compare``.

Each subcommand lives in ``jerklib.cli.<name>`` and provides ``add_arguments(parser)`` and
``run(args) -> int``. Input errors (``ValueError``) become one line on stderr and exit status 2;
``InfeasibleError`` exits with status 3. No traceback reaches the user.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from jerklib.errors import InfeasibleError
from jerklib.memory import keep_freed_memory

COMMANDS = {
    "evaluate": "Evaluate a case at given interval times (exact limits check).",
    "plan": "Optimise the interval times of a case (Eq. 1) and write result, report, recording.",
    "bench": "Run the 23 benchmark functions x 7 algorithms experiment (Tables 4-6).",
    "compare": "Compare the seven optimizers on a case's trajectory problem over many seeds.",
}


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit status 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="jerklib", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, help_text in COMMANDS.items():
        try:
            module = importlib.import_module(f"jerklib.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"jerklib.cli.{name}":
                raise
            continue  # command not installed in this build
        p = sub.add_parser(name, help=help_text, description=help_text)
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    keep_freed_memory()  # see jerklib.memory: several times faster large batches on glibc
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: usage errors (2) and --help (0)
        return int(exc.code or 0)
    try:
        return int(args._run(args) or 0)
    except InfeasibleError as exc:
        print(f"jerklib {args.command}: infeasible: {exc}", file=sys.stderr)
        return 3
    except (ValueError, FileNotFoundError, IsADirectoryError, PermissionError) as exc:
        print(f"jerklib {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"jerklib {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
