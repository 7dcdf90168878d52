"""Helpers shared by the tests: the paper's case as a file, a table and a dict; Rerun recordings
read back (their transforms composed) and verified by the rerun CLI."""

import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from jerklib import paper

ROOT = Path(__file__).resolve().parents[1]
PAPER_CASE = ROOT / "data" / "paper_case.toml"
TABLE8 = paper.TABLE8  # Table 8 of the paper: via points P0..P5 (degrees), six joints


def paper_dict() -> dict:
    """The paper's case file as parsed TOML (a new dict each call)."""
    with PAPER_CASE.open("rb") as fh:
        return tomllib.load(fh)


def children(pid: int, word: bytes) -> list[int]:
    """The live processes whose parent is ``pid`` and whose command line holds ``word`` (Linux:
    read from /proc)."""
    out = []
    for proc in Path("/proc").iterdir():
        try:
            if proc.name.isdigit() and (proc / "stat").read_text().rsplit(")", 1)[1].split()[1] \
                    == str(pid) and word in (proc / "cmdline").read_bytes():
                out.append(int(proc.name))
        except OSError:
            continue
    return out


def verify_rrd(path) -> None:
    """``rerun rrd verify`` accepts the file (the test is skipped without the rerun binary)."""
    local = Path(sys.executable).with_name("rerun")
    exe = str(local) if local.exists() else shutil.which("rerun")
    if exe is None:
        pytest.skip("the rerun command-line binary is not installed")
    proc = subprocess.run([exe, "rrd", "verify", str(path)], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "verified without error" in proc.stdout + proc.stderr


def rrd_batches(path) -> dict:
    """Every chunk of an .rrd file as a pyarrow record batch, by entity path."""
    import rerun as rr

    out = {}
    for c in rr.chunk.RrdReader(path).stream():
        out.setdefault(c.entity_path, []).append(c.to_record_batch())
    return out


def transform_column(batch, name: str) -> list:
    """The ``Transform3D:{name}`` column of a record batch (None per row when absent)."""
    key = f"Transform3D:{name}"
    return batch.column(key).to_pylist() if key in batch.schema.names else [None] * batch.num_rows


def matrix(translation=None, quaternion=None, mat3x3=None, scale=None) -> np.ndarray:
    """A Transform3D row's fields as a 4x4 matrix (Rerun stores ``mat3x3`` column-major)."""
    T = np.eye(4)
    if quaternion is not None:
        T[:3, :3] = Rotation.from_quat(quaternion).as_matrix()
    if mat3x3 is not None:
        T[:3, :3] = np.reshape(mat3x3, (3, 3)).T
    if scale is not None:
        T[:3, :3] = T[:3, :3] @ np.diag(scale)
    if translation is not None:
        T[:3, 3] = translation
    return T


def urdf_frames(batches: dict, prefix: str, k: int) -> dict:
    """Child frame -> (parent frame, 4x4) of a URDF logged under ``/{prefix}``
    (``jerklib.outputs.urdf_recording``): its static transforms and its joints at row ``k``."""
    rows = [(b, None) for b in batches[f"/{prefix}/tf_static"]]
    rows += [(b, k) for p in batches if p.startswith(f"/{prefix}/joints/") for b in batches[p]]
    edges = {}
    for b, row in rows:
        cols = [transform_column(b, key) for key in ("child_frame", "parent_frame", "translation",
                                                     "quaternion")]
        picked = zip(*cols, strict=True) if row is None else [[c[row] for c in cols]]
        for child, parent, tr, qu in picked:
            edges[child[0]] = (parent[0], matrix(tr[0], qu[0] if qu else None))
    return edges


def compose(edges: dict, frame: str) -> tuple[np.ndarray, str]:
    """The pose of ``frame`` in the top frame of its chain in ``edges``, and that frame."""
    T = np.eye(4)
    while frame in edges:
        frame, step = edges[frame]
        T = step @ T
    return T, frame
