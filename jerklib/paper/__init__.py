"""The paper: its printed numbers (``printed``) and every check of them (``checks``)."""

from pathlib import Path as _Path

from jerklib.paper.printed import *  # noqa: F403
from jerklib.paper.printed import __all__  # noqa: F401

# the paper's case (Tables 7-9, Section IV.B), shipped with the package; the repository's
# data/paper_case.toml is the same file, the one users copy and edit
CASE_FILE = _Path(__file__).parent.parent / "examples" / "paper.toml"
TABLES_FILE = _Path(__file__).with_name("paper_tables.csv")  # Tables 4-6, impossible cells flagged
