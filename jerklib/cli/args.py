"""Argument types shared by the subcommands: each parses one flag or says, in one line, why not.

argparse reports a type error as ``jerklib CMD: error: argument --flag: <message>`` and exit
status 2, so the messages here need not repeat the flag.
"""

import argparse
import math

from jerklib.case import EXAMPLES, Case, example_case, load_case

__all__ = ["add_case_argument", "case_from_args", "names", "positive_float", "positive_int",
           "rate", "seed", "unit_float"]


def _number(kind: type, ok, what: str):
    """An argparse type: ``kind(text)`` when it is finite and ``ok``; else the one-line
    ``must be {what}``."""
    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            value = math.nan
        if not (-math.inf < value < math.inf and ok(value)):  # NaN fails; a huge int is exact
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
        return value
    return parse


unit_float = _number(float, lambda v: 0 <= v <= 1, "a number in [0, 1]")
positive_float = _number(float, lambda v: v > 0, "a positive number")
rate = _number(float, lambda v: v > 0, "a positive number of Hz")  # a sampling rate
positive_int = _number(int, lambda v: v >= 1, "a positive integer")  # decimal digits only
seed = _number(int, lambda v: v >= 0, "a non-negative integer")


def names(text: str) -> tuple[str, ...]:
    """A comma-separated list of names (``--algorithms``, ``--functions``), the one rule of
    every subcommand: names are exact and case-sensitive (``woa``, ``F1``), spaces around them
    and empty entries are dropped, and the library rejects an empty list, unknown names (with
    the valid ones) and repeats (``jerklib.experiments.config.check_names``)."""
    return tuple(x.strip() for x in text.split(",") if x.strip())


def add_case_argument(p: argparse.ArgumentParser) -> None:
    """``CASE.toml`` or ``--example NAME`` (a case shipped with the package)."""
    p.add_argument("case", nargs="?", help="case file (.toml)")
    p.add_argument("--example", choices=sorted(EXAMPLES),
                   help="use a case shipped with jerklib instead of a file: "
                        + "; ".join(f"{k}: {v}" for k, v in EXAMPLES.items()))


def case_from_args(args: argparse.Namespace) -> Case:
    """The case named by ``args.case`` or ``args.example`` (exactly one)."""
    if (args.case is None) == (args.example is None):
        raise argparse.ArgumentTypeError("give a case file or --example NAME (one of them)")
    return example_case(args.example) if args.example else load_case(args.case)
