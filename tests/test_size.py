"""The package stays small: its code lines, its longest function, no import cycle."""

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MAX_CODE_LINES = 8560
MAX_FUNCTION_LINES = 80

_spec = importlib.util.spec_from_file_location("code_size", ROOT / "benchmarks" / "code_size.py")
code_size = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(code_size)
PER_FOLDER, FUNCTIONS, CYCLES = code_size.measure(ROOT / "jerklib")


def test_code_lines_counted_without_blanks_comments_and_docstrings():
    source = '"""Doc\nstring."""\n\n# a comment\nx = (1,\n     2)  # trailing\n'
    assert code_size.code_lines(source) == 2


def test_package_within_its_code_lines():
    assert sum(PER_FOLDER.values()) <= MAX_CODE_LINES, PER_FOLDER


def test_no_function_longer_than_a_screen():
    assert [f for f in FUNCTIONS if f[0] > MAX_FUNCTION_LINES] == []


def test_a_cycle_is_found():
    assert code_size.cycles({"a": {"b"}, "b": {"a"}, "c": {"a"}}) == {("a", "b")}


def test_no_import_cycle():
    assert CYCLES == set()
