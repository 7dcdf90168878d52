"""jerklib.outputs.markdown: markdown tables for the notebooks."""

import pytest

from jerklib.outputs.markdown import table


def test_table_header_rows_and_escapes():
    text = table([{"a": 1, "b": "x|y"}, {"a": 2.5, "b": "two\nlines"}])
    assert text == "| a | b |\n|---|---|\n| 1 | x\\|y |\n| 2.5 | two lines |\n"


def test_table_renders_as_a_table():
    import marimo as mo

    html = mo.md(table([{"interval": "t1", "ours (s)": "4.468"}])).text
    assert "<table" in html and "<th>ours (s)</th>" in html and "<td>4.468</td>" in html


def test_table_refuses_empty_and_ragged_rows():
    with pytest.raises(ValueError, match="empty"):
        table([])
    with pytest.raises(ValueError, match="row 1 has keys"):
        table([{"a": 1}, {"b": 2}])
