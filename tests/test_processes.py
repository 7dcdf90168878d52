"""``jerklib bench``'s local pool: its workers end with the process that started them, even when
that process is killed (SIGKILL: no clean-up code runs in it)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest
from helpers import children

BENCH = ["bench", "--functions", "F1,F5,F9,F10,F12,F13", "--runs", "20", "--iters", "2000",
         "--jobs", "2", "--out", "b"]


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"  # a zombie is dead
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_workers_die_with_their_parent(tmp_path):
    proc = subprocess.Popen([sys.executable, "-m", "jerklib", *BENCH], cwd=tmp_path,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    pids = []
    try:
        deadline = time.monotonic() + 60
        while len(pids) < 2 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
            pids = children(proc.pid, b"python")
        assert len(pids) >= 2, "the pool's workers did not start"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
        deadline = time.monotonic() + 15
        while any(_alive(p) for p in pids) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(_alive(p) for p in pids), "a worker outlived its parent"
    finally:  # whatever happened, leave nothing behind
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        for p in pids:
            if _alive(p):
                os.kill(p, signal.SIGKILL)


def test_workers_leave_signals_to_their_parent():
    """A worker forked while the CLI's SIGTERM handler is installed must not run it: the
    parent stops its workers with SIGTERM, and an idle worker raising there prints a traceback."""
    from concurrent.futures import ProcessPoolExecutor

    from jerklib.experiments.runner import _exit_with_parent

    previous = signal.signal(signal.SIGTERM, lambda *_: None)
    try:
        with ProcessPoolExecutor(1, initializer=_exit_with_parent) as pool:
            handlers = [pool.submit(signal.getsignal, s).result()
                        for s in (signal.SIGTERM, signal.SIGINT)]
    finally:
        signal.signal(signal.SIGTERM, previous)
    assert handlers == [signal.SIG_DFL, signal.SIG_IGN]
