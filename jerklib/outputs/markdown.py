"""Markdown text for the notebooks' displays.

``table(rows)`` renders rows of one set of keys as a markdown table. Notebook 05 shows its
Table 10, which changes with every slider move, so: ``mo.md`` of it draws in the page at once,
where ``mo.ui.table`` mounts a data-grid widget that then asks the kernel for its rows (a round
trip behind the re-plan's other cells) before it draws.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

__all__ = ["ALIGN", "table"]


def _cell(value) -> str:
    return str(value).replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")


ALIGN = {None: "---", "left": ":---", "right": "---:", "center": ":---:"}
"""``table``'s ``align`` -> the column's separator. marimo's tables right-align a column whose
separator says nothing (``None``); the notebooks give prose ``"left"`` (``|:---|``)."""


def table(rows: Sequence[Mapping], align: str | None = None) -> str:
    """A markdown table of ``rows``: the first row's keys are the header, in their order.

    Parameters
    ----------
    rows : sequence of mapping
        At least one; every row has the first row's keys (values are shown with ``str``; a
        ``|`` or a line break in a value is escaped).
    align : {None, "left", "right", "center"}
        Every column's alignment (``ALIGN``); None leaves it to the renderer.

    Returns
    -------
    str
        Header, separator and one line per row, ending in a newline.
    """
    if align not in ALIGN:
        raise ValueError(f"align must be one of {', '.join(map(repr, ALIGN))}, got {align!r}")
    if not rows:
        raise ValueError("rows is empty")
    keys = list(rows[0])
    for i, row in enumerate(rows):
        if list(row) != keys:
            raise ValueError(f"row {i} has keys {list(row)}; expected {keys} (the first row's)")
    lines = ["| " + " | ".join(_cell(k) for k in keys) + " |", "|" + f"{ALIGN[align]}|" * len(keys)]
    lines += ["| " + " | ".join(_cell(row[k]) for k in keys) + " |" for row in rows]
    return "\n".join(lines) + "\n"
