"""Helpers shared by the tests: Rerun recordings read back and verified by the rerun CLI."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest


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
