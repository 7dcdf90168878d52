"""Command-line interface: jerklib evaluate | plan | compare | bench | export.

Each subcommand lives in ``jerklib.cli.<name>`` and provides ``add_arguments(parser)`` and
``run(args) -> int``. Every failure ends as one line on stderr and the exit status of
``EXIT_STATUS``; no traceback reaches the user.
"""

import argparse
import difflib
import importlib
import shlex
import signal
import sys

import jerklib
from jerklib.errors import InfeasibleError, JerklibError
from jerklib.memory import keep_freed_memory

COMMANDS = {
    "evaluate": "Evaluate a case at given interval times (exact limits check).",
    "plan": "Optimise the interval times of a case (Eq. 1) and write result, report, recording.",
    "bench": "Run the 23 benchmark functions x 7 algorithms experiment (Tables 4-6).",
    "compare": "Compare the seven optimizers on a case's trajectory problem over many seeds.",
    "export": "Export a plan's trajectory (result.json) for ROS 2: JointTrajectory YAML and MCAP.",
}

EXIT_STATUS = {  # the exit statuses of every subcommand (docs/cli.md's table)
    "done": 0,
    "bad input": 2,  # InputError, argparse usage errors, unreadable case files
    "infeasible": 3,  # InfeasibleError: result.json is written, marked infeasible
    "environment": 4,  # the machine failed us: disk full, no permission, out of memory
    "interrupted": 130,  # SIGINT (Ctrl-C)
    "terminated": 143,  # SIGTERM
}


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit status 2
        self.exit(EXIT_STATUS["bad input"], f"{self.prog}: error: {message}\n")

    def parse_known_args(self, args=None, namespace=None):
        """As argparse's; a subcommand itself refuses a flag it does not know ("jerklib plan:
        error: unrecognized arguments: --itres 5 (did you mean --iters?)")."""
        namespace, extra = super().parse_known_args(args, namespace)
        if extra and self._subparsers is None:
            flags = [s for action in self._actions for s in action.option_strings]
            words = [x.split("=")[0] for x in extra if x.startswith("-")]
            # a flag a word begins with (--population: --pop), else the closest
            close = [f for x in words for f in flags if f.startswith("--") and x.startswith(f)] \
                + [m for x in words for m in difflib.get_close_matches(x, flags, n=1)]
            hint = f" (did you mean {close[0]}?)" if close else ""
            self.error(f"unrecognized arguments: {' '.join(extra)}{hint}")
        return namespace, extra


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="jerklib", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"jerklib {jerklib.__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, help_text in COMMANDS.items():
        module = importlib.import_module(f"jerklib.cli.{name}")
        p = sub.add_parser(name, help=help_text, description=help_text)
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


class Terminated(BaseException):
    """SIGTERM, raised in the main thread so that every cleanup runs."""


_SIGNALS: list[int] = []  # signals received during this command, newest last


def _raise(signum, frame):
    _SIGNALS.append(signum)
    raise Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()


# How a command's exception ends it, the first row that matches:
# (exception types, the stderr line after "jerklib CMD: ", EXIT_STATUS key).
FAILURES = (
    (Terminated, "terminated", "terminated"),
    (KeyboardInterrupt, "interrupted", "interrupted"),
    (InfeasibleError, "infeasible: {exc}", "infeasible"),
    ((argparse.ArgumentTypeError, JerklibError, ValueError), "error: {exc}", "bad input"),
    (BrokenPipeError, None, "done"),  # stdout closed by the reader: the files are written
    (MemoryError, "error: out of memory", "environment"),
    (OSError, "error: {os_error}", "environment"),
)


def _failure(prefix: str, exc: BaseException) -> int:
    """Say on stderr how ``exc`` ended the command (``prefix: line``) and return its exit
    status; re-raise ``exc`` where it is neither a signal nor in ``FAILURES``. A signal raised
    inside a C extension's import or callback can come out as another exception (an
    ImportError "initialization failed"): it is still that signal."""
    if _SIGNALS and not isinstance(exc, Terminated | KeyboardInterrupt):
        exc = Terminated() if _SIGNALS[-1] == signal.SIGTERM else KeyboardInterrupt()
    line, key = next(((line, key) for types, line, key in FAILURES
                      if isinstance(exc, types)), (None, None))
    if key is None:
        raise exc
    where = f" ({exc.filename})" if getattr(exc, "filename", None) else ""
    os_error = f"{getattr(exc, 'strerror', None) or exc}{where}"
    if line:
        print(f"{prefix}: {line.format(exc=exc, os_error=os_error)}", file=sys.stderr)
    return EXIT_STATUS[key]


def main(argv: list[str] | None = None) -> int:
    _SIGNALS.clear()
    previous = signal.signal(signal.SIGTERM, _raise)
    previous_int = signal.getsignal(signal.SIGINT)
    if previous_int is signal.default_int_handler:  # not when SIGINT is ignored (nohup, &)
        signal.signal(signal.SIGINT, _raise)
    prefix = "jerklib"  # "jerklib CMD" once the command is known
    try:
        keep_freed_memory()  # see jerklib.memory: several times faster large batches on glibc
        try:
            args = build_parser().parse_args(argv)
        except SystemExit as exc:  # argparse: usage errors (2) and --help / --version (0)
            return int(exc.code or 0)
        args.command_line = shlex.join(["jerklib", *(sys.argv[1:] if argv is None else argv)])
        prefix = f"jerklib {args.command}"
        return int(args._run(args) or 0)
    except BaseException as exc:
        try:
            return _failure(prefix, exc)
        except (Terminated, KeyboardInterrupt) as signalled:  # a signal while saying why
            return _failure(prefix, signalled)
    finally:  # the streams are flushed by jerklib.__main__, which ends the process
        signal.signal(signal.SIGTERM, previous)
        signal.signal(signal.SIGINT, previous_int)


if __name__ == "__main__":
    sys.exit(main())
