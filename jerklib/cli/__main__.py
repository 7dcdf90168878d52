"""``python -m jerklib.cli``: the same as the ``jerklib`` command."""

import sys

from jerklib.cli import main

sys.exit(main())
