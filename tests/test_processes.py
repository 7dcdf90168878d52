"""jerklib.processes: pool workers end with the process that started them."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from jerklib import processes

PARENT = textwrap.dedent("""
    import os, sys, time
    from jerklib import processes

    pool = processes.worker_pool(2)
    pids = set()
    while len(pids) < 2:  # both workers up
        pids |= {f.result() for f in [pool.submit(os.getpid) for _ in range(8)]}
    for _ in range(2):
        pool.submit(time.sleep, 600)
    print(" ".join(map(str, sorted(pids))), flush=True)
    time.sleep(600)
""")


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"  # a zombie is dead
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_workers_die_with_their_parent():
    proc = subprocess.Popen([sys.executable, "-c", PARENT], stdout=subprocess.PIPE, text=True)
    pids = []
    try:
        pids = [int(p) for p in proc.stdout.readline().split()]
        assert len(pids) == 2 and all(_alive(p) for p in pids)
        os.kill(proc.pid, signal.SIGKILL)  # no clean-up code runs in the parent
        proc.wait(timeout=10)
        deadline = time.monotonic() + 10 * processes.PARENT_POLL_S
        while any(_alive(p) for p in pids) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(_alive(p) for p in pids)
    finally:  # whatever happened, leave nothing behind
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        for p in pids:
            if _alive(p):
                os.kill(p, signal.SIGKILL)


def _large(n: int):
    import numpy as np

    return np.ones(n)


def _pid() -> int:
    return os.getpid()


def test_worker_runs_calls_in_order_and_reports_failures():
    worker = processes.Worker()
    try:
        first, second = worker.submit(_pid), worker.submit(divmod, 7, 2)
        bad = worker.submit(divmod, 1, 0)
        unpicklable = worker.submit(_pid, lambda: 0)
        assert second() == (True, (3, 1))
        ok, pid = first()
        assert ok and pid != os.getpid()
        assert bad() == (False, None)
        assert unpicklable() == (False, None)
    finally:
        worker.close()


def _touch(path: str) -> int:
    with open(path, "w"):
        pass
    return 0


def test_a_large_outcome_nobody_reads_yet_does_not_hold_up_the_next_call(tmp_path):
    """An outcome larger than the pipe holds waits to be read while the worker goes on with the
    next call (the report's joint figures, then a chain of the Pareto front, in ``jerklib
    plan``)."""
    worker = processes.Worker()
    try:
        big = worker.submit(_large, 2_000_000)  # 16 MB
        marker = tmp_path / "second call ran"
        second = worker.submit(_touch, str(marker))
        deadline = time.time() + 30
        while not marker.exists() and time.time() < deadline:
            time.sleep(0.05)
        assert marker.exists(), "the second call waited for the first outcome to be read"
        assert second() == (True, 0)
        ok, value = big()
        assert ok and value.shape == (2_000_000,)
    finally:
        worker.close()


def test_worker_killed_while_it_sends_a_large_result():
    """Killed with a result half sent (the pipe is full, nobody reads yet), the reader then
    sees the end of the file, not a wait for the rest of the message for ever (what a
    ProcessPoolExecutor's manager thread does), and close() returns at once."""
    import threading

    worker = processes.Worker()
    wait = worker.submit(_large, 20_000_000)  # 160 MB: it blocks on the full pipe
    time.sleep(2.0)
    os.kill(worker._process.pid, signal.SIGKILL)
    outcome = []
    reader = threading.Thread(target=lambda: outcome.append(wait()), daemon=True)
    reader.start()
    reader.join(20)
    assert not reader.is_alive(), "the reader waits for the rest of the message"
    assert outcome == [(False, None)]
    t0 = time.perf_counter()
    worker.close()
    assert time.perf_counter() - t0 < 10
