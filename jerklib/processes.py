"""A process pool whose workers end with the process that started them.

A worker of a ``ProcessPoolExecutor`` outlives a parent killed by a signal it cannot catch
(SIGKILL, a crash): nothing tells it to stop. ``exit_with_parent`` (a pool initializer) makes
each worker watch its parent and exit as soon as it is gone; ``worker_pool`` is a pool whose
workers do so (the experiment runner's local pool).
"""

from __future__ import annotations

import os
import threading
import time
from concurrent.futures import ProcessPoolExecutor

__all__ = ["PARENT_POLL_S", "exit_with_parent", "worker_pool"]

PARENT_POLL_S = 1.0
"""How often a worker checks that its parent is alive, seconds."""


def exit_with_parent(interval: float = PARENT_POLL_S) -> None:
    """Pool initializer: end this worker as soon as its parent process is gone.

    A daemon thread compares ``os.getppid()`` with the parent seen at start-up; an orphan is
    re-parented (to init or a subreaper), so a change means the parent died, however it died.
    """
    parent = os.getppid()

    def watch() -> None:
        while True:
            time.sleep(interval)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


def worker_pool(max_workers: int, initializer=exit_with_parent) -> ProcessPoolExecutor:
    """A process pool of ``max_workers`` whose workers end with the process that created it
    (``initializer`` must call ``exit_with_parent``)."""
    return ProcessPoolExecutor(max_workers=max_workers, initializer=initializer)
