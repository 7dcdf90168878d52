"""``python -m jerklib`` and the ``jerklib`` command.

The entry point imports the command line inside ``main`` so that Ctrl-C or SIGTERM while it
loads ends as one line and exit status 130 / 143, never a traceback; once the command has
returned, both signals are ignored for the rest of the interpreter's teardown.
"""

import signal
import sys


def main() -> int:
    def terminated(signum, frame):
        raise SystemExit(143)

    signal.signal(signal.SIGTERM, terminated)
    try:
        from jerklib.cli import main as cli_main

        return cli_main()
    except KeyboardInterrupt:
        print("jerklib: interrupted", file=sys.stderr)
        return 130
    finally:
        # The command is over (its files committed or not): a signal during the interpreter's
        # teardown (native libraries flushing, threads joining) must not kill it with no word.
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)


if __name__ == "__main__":
    sys.exit(main())
