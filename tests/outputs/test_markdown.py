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


def test_table_aligns_columns_as_asked():
    import marimo as mo

    rows = [{"interval": "total", "paper after, printed (s)": "19.85 (the column sums to 19.78)"}]
    assert "\n|:---|:---|\n" in table(rows, align="left")
    assert "\n|---:|---:|\n" in table(rows, align="right")
    html = mo.md(table(rows, align="left")).text
    assert html.count('style="text-align: left;"') == 4, html  # two headers, two cells
    with pytest.raises(ValueError, match="align must be one of"):
        table(rows, align="justify")


def test_table_refuses_empty_and_ragged_rows():
    with pytest.raises(ValueError, match="empty"):
        table([])
    with pytest.raises(ValueError, match="row 1 has keys"):
        table([{"a": 1}, {"b": 2}])
