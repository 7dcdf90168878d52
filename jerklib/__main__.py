"""``python -m jerklib`` and the ``jerklib`` command.

The entry point imports the command line inside ``main`` so that Ctrl-C or SIGTERM while it
loads ends as one line and exit status 130 / 143, never a traceback; once the command has
returned, both signals are ignored and the process ends with the command's exit status at once
(``os._exit`` after flushing), without the interpreter's teardown.
"""

import contextlib
import os
import signal
import sys

# Set to 1 unless the environment sets them: jerklib's matrices are small (SLSQP's subproblems,
# the spline's banded systems) and BLAS threads only contend (2 cores: plan 1.5-2.5x slower).
BLAS_THREADS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def main() -> int:
    def terminated(signum, frame):
        raise SystemExit(143)

    for name in BLAS_THREADS:  # before numpy loads its BLAS
        os.environ.setdefault(name, "1")
    signal.signal(signal.SIGTERM, terminated)
    try:
        from jerklib.cli import main as cli_main

        status = cli_main()
    except KeyboardInterrupt:
        print("jerklib: interrupted", file=sys.stderr)
        status = 130
    except SystemExit as exc:
        status = exc.code if isinstance(exc.code, int) else 1
    finally:
        # The command is over, its files committed or not: a signal now must not change the
        # outcome, and the interpreter's teardown (native libraries, threads) is skipped, so
        # the exit status is the command's.
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(OSError, ValueError):
                stream.flush()
    os._exit(status)


if __name__ == "__main__":
    sys.exit(main())
