"""The hostile-input harness: run a jerklib command on bad input and check the contract.

A case is one line: ``Hostile(id, argv, case=..., expect=..., message=...)``. ``argv`` may name
``{case}`` (the case file written from ``case``) and ``{out}`` (a fresh output folder).
``case`` is TOML text, or a dict of changes to the paper's case (``{"limits.jerk": [...]}``, a
value ``DELETE`` removes the key). ``run`` executes the command in this process and asserts the
contract of the README:

- the documented exit status (``expect``, or any of a set), and ``message`` on stderr;
- at most three lines on stderr, no traceback, no line longer than 400 characters;
- every JSON file written is strict JSON;
- the output folder is consistent: absent, or exactly the files its ``.jerklib-run.json``
  lists; a failed run (status 2) writes nothing; no staging folder is left beside it.

To add a case, add one line to a list in ``test_hostile_inputs.py``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from helpers import paper_dict

RUN_FILE = ".jerklib-run.json"
DELETE = object()


@dataclass(frozen=True)
class Hostile:
    id: str
    argv: tuple
    case: str | dict | None = None
    expect: int | frozenset = 2
    message: str = ""
    files: tuple = field(default=())  # output files that must exist on success


def toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{json.dumps(k)} = {toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def to_toml(data: dict) -> str:
    """A small TOML writer for case dicts (top-level scalars, then one table per section)."""
    lines = [f"{json.dumps(k)} = {toml_value(v)}" for k, v in data.items()
             if not isinstance(v, dict)]
    for key, table in data.items():
        if isinstance(table, dict):
            lines.append(f"[{json.dumps(key)}]")
            lines += [f"{json.dumps(k)} = {toml_value(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


def mutated(changes: dict, data: dict | None = None) -> dict:
    """``data`` (default the paper's case) with ``changes`` (``{"robot.tip": ...}``; ``DELETE``
    removes a key), in place."""
    data = paper_dict() if data is None else data
    for dotted, value in changes.items():
        node = data
        *parents, last = dotted.split(".")
        for key in parents:
            node = node.setdefault(key, {})
        if value is DELETE:
            node.pop(last, None)
        else:
            node[last] = value
    return data


def strict_json(path: Path):
    def reject(token):
        raise ValueError(f"{path.name}: non-strict JSON token {token}")

    return json.loads(path.read_text(encoding="utf-8"), parse_constant=reject)


def snapshot(out: Path) -> dict | None:
    return {p.name: p.read_bytes() for p in out.iterdir()} if out.is_dir() else None


def check_folder(out: Path, status: int, before: dict | None = None) -> None:
    """The output folder holds one consistent set, or nothing; nothing is left beside it.
    Bad input (status 2) leaves the folder as it was (``before``: its earlier content)."""
    leftovers = [p.name for p in out.parent.iterdir() if ".staging-" in p.name]
    assert not leftovers, f"staging left beside the output folder: {leftovers}"
    if status == 2:
        assert snapshot(out) == before, "bad input must not change the output folder"
    if not out.exists():
        return
    names = {p.name for p in out.iterdir()}
    assert RUN_FILE in names, f"output folder without {RUN_FILE}: {sorted(names)}"
    record = strict_json(out / RUN_FILE)
    assert names == {*record["files"], RUN_FILE}, (sorted(names), record["files"])
    for p in out.glob("*.json"):
        strict_json(p)
    for p in out.iterdir():
        assert p.stat().st_size > 0, f"{p.name} is empty"


def write_case(h: Hostile, folder: Path) -> Path | None:
    if h.case is None:
        return None
    text = h.case if isinstance(h.case, str) else to_toml(mutated(h.case))
    path = folder / "case.toml"
    path.write_text(text, encoding="utf-8")
    return path


def run(h: Hostile, folder: Path, capsys) -> tuple[int, str]:
    """Run ``h`` in-process and check the contract; returns (status, stderr)."""
    from jerklib.cli import main

    case = write_case(h, folder)
    out = folder / "out"
    argv = [a.format(case=case, out=out) for a in h.argv]
    before = snapshot(out)
    capsys.readouterr()
    status = main(argv)
    captured = capsys.readouterr()
    err = captured.err
    long = [line for line in captured.out.splitlines() + err.splitlines() if len(line) > 400]
    assert not long, f"a line of {len(long[0])} characters: {long[0][:120]}..."
    expect = h.expect if isinstance(h.expect, frozenset) else frozenset({h.expect})
    assert status in expect, f"exit {status}, expected {sorted(expect)}; stderr: {err}"
    assert "Traceback" not in err, err
    lines = err.strip().splitlines()
    assert len(lines) <= 3, f"{len(lines)} stderr lines: {err}"
    assert h.message in err, f"{h.message!r} not in stderr: {err}"
    check_folder(out, status, before)
    if status in (0, 3):
        for name in h.files:
            assert (out / name).is_file(), name
    return status, err
