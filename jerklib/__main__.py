"""``python -m jerklib`` and the ``jerklib`` command.

The entry point imports the command line inside ``main`` so that Ctrl-C or SIGTERM while it
loads ends as one line and exit status 130 / 143, never a traceback.
"""

import signal
import sys


def main() -> int:
    def terminated(signum, frame):
        raise SystemExit(143)

    signal.signal(signal.SIGTERM, terminated)
    try:
        from jerklib.cli import main as cli_main
    except KeyboardInterrupt:
        print("jerklib: interrupted", file=sys.stderr)
        return 130
    return cli_main()


if __name__ == "__main__":
    sys.exit(main())
