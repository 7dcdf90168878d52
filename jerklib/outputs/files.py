"""Writing a command's outputs as one set: all of the last run's files, or none of them.

``OutputSet`` stages every file of a run in a hidden folder beside the output folder (so on the
same filesystem), then swaps the staged folder in as a unit: on Linux with one atomic
``renameat2(RENAME_EXCHANGE)``, elsewhere with two renames. Afterwards the output folder holds
exactly the files of the last run plus ``.jerklib-run.json``, the record of which run wrote
them (run id, command, time, files). Files of an earlier run that the new run does not write
are gone with the old folder. On any error or signal before the swap the staging folder is
removed and the previous set stays as it was; no temporary file is left anywhere (a staging
folder left by a killed process is removed by the next run into the same folder).

An output folder that holds anything other than jerklib's outputs is refused rather than
replaced, so ``--out`` never deletes a user's files. Every JSON file is written by
``dump_json``: strict JSON (``allow_nan=False``), a non-finite number is an error here.
"""

from __future__ import annotations

import ctypes
import datetime
import json
import math
import os
import re
import shutil
import tempfile
import uuid
from contextlib import contextmanager
from pathlib import Path

from jerklib.errors import InputError

__all__ = ["KNOWN_OUTPUTS", "RUN_FILE", "OutputSet", "dump_json", "write_json_atomic",
           "write_outputs", "write_text_atomic"]

RUN_FILE = ".jerklib-run.json"
KNOWN_OUTPUTS = frozenset({
    "result.json", "trajectory.csv", "baselines.json", "recording.rrd", "report.html",
    "compare.json", "compare.csv", "bench.json", "bench.csv", "tables.md", RUN_FILE,
    "trajectory.yaml", "goal.yaml", "trajectory.mcap",
    "ros2",  # jerklib export's default folder inside a plan's output folder
})
"""Every file name a jerklib command writes; a folder holding only these is jerklib's."""
_STAGE_RE = re.compile(r"^\.(?P<name>.+)\.staging-(?P<pid>\d+)-")


def _first_non_finite(data, path: str = ""):
    if isinstance(data, float):
        return None if math.isfinite(data) else (path or "value", data)
    items = data.items() if isinstance(data, dict) else enumerate(data) \
        if isinstance(data, (list, tuple)) else ()
    for key, value in items:
        found = _first_non_finite(value, f"{path}.{key}" if isinstance(key, str) and path
                                  else f"{path}[{key}]" if not isinstance(key, str) else key)
        if found:
            return found
    return None


def dump_json(data, name: str = "JSON") -> str:
    """Indented strict JSON text; a NaN or infinity anywhere is an error naming where."""
    try:
        return json.dumps(data, indent=2, allow_nan=False) + "\n"
    except ValueError:
        found = _first_non_finite(data)
        if found is None:
            raise
        raise ValueError(f"{name}: {found[0]} is not finite ({found[1]}); no file written "
                         "(please report this input)") from None


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically (Linux ``renameat2``); False where that is unavailable."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    if renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    errno = ctypes.get_errno()
    if errno in (22, 38, 95):  # EINVAL, ENOSYS, EOPNOTSUPP: not supported here
        return False
    raise OSError(errno, os.strerror(errno), str(b))


def check_output_folder(out_dir) -> Path:
    """The output folder as an absolute path, refused when it cannot be jerklib's.

    Raises ``InputError`` for an empty name, a file, the current folder or one of its
    parents, and a folder that holds files jerklib did not write.
    """
    if out_dir is None or str(out_dir).strip() == "":
        raise InputError("output folder must be a non-empty path")
    out = Path(out_dir).expanduser().absolute()
    if out.exists() and not out.is_dir():
        raise InputError(f"output folder {out_dir} exists and is not a directory")
    here = Path.cwd().resolve()
    if out.exists() and (out.resolve() == here or out.resolve() in here.parents):
        raise InputError(f"output folder {out_dir} is the current folder or one of its parents;"
                         " name a folder of its own")
    if out.is_dir():
        foreign = sorted(p.name for p in out.iterdir() if p.name not in KNOWN_OUTPUTS)
        if foreign:
            raise InputError(
                f"output folder {out_dir} holds files jerklib did not write (e.g. "
                f"{foreign[0]!r}); name an empty or new folder"
            )
    return out


class OutputSet:
    """Stage a run's files, then make them the output folder's whole content in one step.

    Use as a context manager::

        with OutputSet("out/paper", command="jerklib plan ...") as outputs:
            outputs.write_text("result.json", text)
            record(outputs.path("recording.rrd"), ...)   # any writer into the staging folder
            outputs.commit()

    Leaving the block without ``commit()`` (an error, SIGINT, SIGTERM turned into an exception)
    removes the staging folder and leaves the output folder as it was.
    """

    def __init__(self, out_dir, command: str = ""):
        self.out = check_output_folder(out_dir)
        self.command = command
        self.run_id = uuid.uuid4().hex
        self.started = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
        self.stage: Path | None = None
        self.committed = False

    def __enter__(self) -> OutputSet:
        parent = self.out.parent
        parent.mkdir(parents=True, exist_ok=True)
        self._remove_stale_stages(parent)
        self.stage = Path(tempfile.mkdtemp(dir=parent,
                                           prefix=f".{self.out.name}.staging-{os.getpid()}-"))
        os.chmod(self.stage, 0o755)  # mkdtemp makes 0700; the output folder is an ordinary one
        return self

    def __exit__(self, *exc) -> None:
        if self.stage is not None and self.stage.exists():
            shutil.rmtree(self.stage, ignore_errors=True)

    def _remove_stale_stages(self, parent: Path) -> None:
        for p in parent.glob(f".{self.out.name}.staging-*"):
            m = _STAGE_RE.match(p.name)
            if m and m["name"] == self.out.name and not _pid_alive(int(m["pid"])):
                shutil.rmtree(p, ignore_errors=True)

    def path(self, name: str) -> Path:
        """Where to write the file ``name`` (inside the staging folder)."""
        if name not in KNOWN_OUTPUTS or name == RUN_FILE:
            raise InputError(f"{name!r} is not a jerklib output file name")
        if self.stage is None:
            raise RuntimeError("OutputSet used outside its with-block")
        return self.stage / name

    def write_text(self, name: str, text: str) -> Path:
        path = self.path(name)
        with open(path, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
        return path

    def write_json(self, name: str, data) -> Path:
        return self.write_text(name, dump_json(data, name))

    @property
    def files(self) -> list[str]:
        return sorted(p.name for p in self.stage.iterdir() if p.name != RUN_FILE)

    def commit(self) -> list[Path]:
        """Record the run and swap the staged folder in; returns the written paths."""
        record = {"run_id": self.run_id, "command": self.command, "started": self.started,
                  "finished": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
                  "files": self.files}
        (self.stage / RUN_FILE).write_text(dump_json(record), encoding="utf-8")
        for p in self.stage.iterdir():
            os.chmod(p, 0o644)
        if not self.out.exists():
            os.rename(self.stage, self.out)
        elif _exchange(self.stage, self.out):
            shutil.rmtree(self.stage, ignore_errors=True)  # now the previous set
        else:
            old = Path(tempfile.mkdtemp(dir=self.out.parent,
                                        prefix=f".{self.out.name}.staging-{os.getpid()}-old-"))
            os.rename(self.out, old / "set")
            os.rename(self.stage, self.out)
            shutil.rmtree(old, ignore_errors=True)
        self.stage = None
        self.committed = True
        return [self.out / name for name in record["files"]]


def write_outputs(out_dir, files: dict, command: str = "") -> list[Path]:
    """Write ``{name: text | bytes | path of a finished file}`` as one set (``OutputSet``)."""
    with OutputSet(out_dir, command) as outputs:
        for name, content in files.items():
            target = outputs.path(name)
            if isinstance(content, str):
                target.write_text(content, encoding="utf-8")
            elif isinstance(content, bytes):
                target.write_bytes(content)
            else:
                shutil.move(os.fspath(content), target)
        return outputs.commit()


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
    """Write ``data`` as strict indented JSON (atomic, see ``write_text_atomic``)."""
    write_text_atomic(path, dump_json(data))


@contextmanager
def recording_file(path: str | os.PathLike, application_id: str,
                   recording_id: str | None = None, default_blueprint=None):
    """A Rerun ``RecordingStream`` saving into ``path`` atomically; yields the stream.

    The stream writes to a temporary sibling of ``path``, which is renamed to ``path`` once the
    block has completed and the stream is flushed and disconnected (which writes the RRD
    footer). On any exception or signal in the block the temporary file is removed and
    ``path`` is left as it was. Rerun's strict mode is on inside the block, so a logging
    error raises instead of warning and aborts the write. ``default_blueprint`` may be a
    function of no arguments returning the blueprint: it is then built in strict mode too.
    """
    import rerun as rr

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    os.chmod(tmp, 0o644)  # mkstemp creates 0600; a recording is an ordinary output file
    strict = rr.strict_mode()
    rr.set_strict_mode(True)
    rec = rr.RecordingStream(application_id, recording_id=recording_id)
    try:
        if callable(default_blueprint):
            default_blueprint = default_blueprint()
        rec.save(tmp, default_blueprint=default_blueprint)
        yield rec
        rec.flush()
        rec.disconnect()
        os.replace(tmp, path)
    except BaseException:
        rec.disconnect()
        Path(tmp).unlink(missing_ok=True)
        raise
    finally:
        rr.set_strict_mode(strict)
