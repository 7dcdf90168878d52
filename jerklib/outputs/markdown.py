"""Markdown tables: the one table writer of jerklib (``tables.md``, the paper checks, the
notebooks' displays and the scripts in ``benchmarks/``).

``table(rows)`` renders a whole table; ``header`` and ``row`` render its lines one at a time,
for a script that prints each row as soon as it is measured. Notebook 05 shows its Table 10,
which changes with every slider move, as ``mo.md(table(...))``: that draws in the page at once,
where ``mo.ui.table`` mounts a data-grid widget that first asks the kernel for its rows.
"""

from collections.abc import Mapping, Sequence

__all__ = ["ALIGN", "header", "row", "table"]

# An alignment -> the column's separator. marimo's tables right-align a column whose separator
# says nothing (None); the notebooks give prose "left" (|:---|).
ALIGN = {None: "---", "left": ":---", "right": "---:", "center": ":---:"}


def _cell(value) -> str:
    return str(value).replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")


def row(cells: Sequence) -> str:
    """One line ``| a | b |`` (values shown with ``str``; ``|``, ``\\`` and line breaks
    escaped), without its newline."""
    return "| " + " | ".join(map(_cell, cells)) + " |"


def header(names: Sequence, align: str | None | Sequence[str | None] = None) -> str:
    """The header line and the separator line, without the final newline.

    Parameters
    ----------
    names : sequence
        The column titles.
    align : {None, "left", "right", "center"} or sequence of them
        Every column's alignment (``ALIGN``), or one per column; None leaves it to the renderer.
    """
    aligns = [align] * len(names) if align is None or isinstance(align, str) else list(align)
    bad = [a for a in aligns if a not in ALIGN]
    if bad or len(aligns) != len(names):
        raise ValueError(f"align must be one of {', '.join(map(repr, ALIGN))} (or one per "
                         f"column of {len(names)}), got {align!r}")
    return row(names) + "\n|" + "".join(ALIGN[a] + "|" for a in aligns)


def table(rows: Sequence[Mapping | Sequence], align: str | None | Sequence = None,
          columns: Sequence | None = None) -> str:
    """A markdown table: header, separator and one line per row, ending in a newline.

    Parameters
    ----------
    rows : sequence of mapping, or of sequence with `columns`
        Mappings: the first row's keys are the header, in their order, and every row has them.
        With `columns`: each row is a sequence of ``len(columns)`` cells.
    align : see `header`
    columns : sequence, optional
        The column titles of sequence rows.

    Raises
    ------
    ValueError
        No rows (mappings), a row with other keys or another length, or an unknown alignment.
    """
    if columns is None:
        if not rows:
            raise ValueError("rows is empty")
        columns = list(rows[0])
        for i, r in enumerate(rows):
            if list(r) != columns:
                raise ValueError(f"row {i} has keys {list(r)}; expected {columns} (the first "
                                 "row's)")
        rows = [[r[k] for k in columns] for r in rows]
    for i, r in enumerate(rows):
        if len(r) != len(columns):
            raise ValueError(f"row {i} has {len(r)} cells; expected {len(columns)}")
    return "\n".join([header(columns, align), *map(row, rows)]) + "\n"
