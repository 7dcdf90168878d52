"""Writing command outputs atomically: nothing half-written is left behind on failure."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

from jerklib.errors import InputError


def write_text_atomic(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` to ``path`` via a temporary file in the same folder and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)  # mkstemp creates 0600 files
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_json_atomic(path: str | os.PathLike, data) -> None:
    """Write ``data`` as indented JSON (atomic, see ``write_text_atomic``)."""
    write_text_atomic(path, json.dumps(data, indent=2, allow_nan=False) + "\n")


def write_outputs(out_dir: str | os.PathLike, files: dict) -> list[Path]:
    """Write several output files into ``out_dir`` so that none is left half-written.

    ``files`` maps a file name to its text (``str``), bytes, or the path of a finished temporary
    file to move in. Everything is staged in a temporary folder inside ``out_dir`` first, then
    renamed into place; on any error the staged files are removed.
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"output folder {out} exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(dir=out, prefix=".staging-"))
    try:
        staged = []
        for name, content in files.items():
            target = stage / name
            if isinstance(content, str):
                target.write_text(content, encoding="utf-8")
            elif isinstance(content, bytes):
                target.write_bytes(content)
            else:
                os.replace(content, target)
            staged.append(name)
        written = []
        for name in staged:
            os.replace(stage / name, out / name)
            written.append(out / name)
        return written
    finally:
        for leftover in stage.iterdir():
            leftover.unlink(missing_ok=True)
        stage.rmdir()
