"""Worker processes that end with the process that started them.

A worker of a ``ProcessPoolExecutor`` outlives a parent killed by a signal it cannot catch
(SIGKILL, a crash): nothing tells it to stop. ``exit_with_parent`` (a pool initializer) makes
each worker watch its parent and exit as soon as it is gone; ``worker_pool`` is a pool whose
workers do so (the experiment runner's local pool). ``Worker`` is one such process without a
pool's manager thread, which can be stopped at any moment (``jerklib plan``'s background
baselines).
"""

from __future__ import annotations

import multiprocessing
import os
import pickle
import queue
import threading
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor

__all__ = ["PARENT_POLL_S", "Worker", "exit_with_parent", "worker_pool"]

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


class Worker:
    """One worker process that runs calls one after another, in the order they are submitted.

    On Linux it is a fork of this process, so it starts with the modules imported here.
    ``initializer`` (default ``exit_with_parent``) runs in it first. ``submit(fn, *args)``
    returns a callable that waits for the call's outcome, ``(True, result)``, or ``(False,
    None)`` where the call raised, its arguments or result did not pickle, or the worker is
    gone. ``close()`` stops the worker at once and waits for it to end.

    Why not a one-worker ``ProcessPoolExecutor``: a pool whose worker is terminated while it
    sends a result (several MB for a sampled motion) leaves the pool's manager thread waiting
    for the rest of that message for ever, so its shutdown, or the interpreter's exit, hangs.
    Here results are read by the caller's thread, on an end of the pipe that only the worker
    holds open for writing, so a worker that dies mid-message gives an end of file. The
    arguments go out through a daemon thread, so ``submit`` does not wait while the worker is
    busy.
    """

    def __init__(self, initializer: Callable[[], None] = exit_with_parent):
        methods = multiprocessing.get_all_start_methods()
        ctx = multiprocessing.get_context("fork" if "fork" in methods else None)
        task_reader, self._task_writer = ctx.Pipe(duplex=False)
        self._result_reader, result_writer = ctx.Pipe(duplex=False)
        self._process = ctx.Process(
            target=_serve, daemon=True, name="jerklib-worker",
            args=(task_reader, result_writer, initializer,
                  (self._task_writer, self._result_reader)))
        self._process.start()
        task_reader.close()  # only the worker holds these ends open now
        result_writer.close()
        self._submitted, self._outcomes, self._gone = 0, {}, False
        self._outbox: queue.SimpleQueue = queue.SimpleQueue()
        threading.Thread(target=self._send, name="jerklib-worker-send", daemon=True).start()

    def _send(self) -> None:
        # the only user of the task pipe's end here, so the one to close it (at close())
        try:
            _forward(self._outbox, self._task_writer)
        finally:
            self._task_writer.close()

    def submit(self, fn: Callable, *args) -> Callable[[], tuple]:
        try:
            message = pickle.dumps((self._submitted, fn, args), pickle.HIGHEST_PROTOCOL)
        except Exception:
            return lambda: (False, None)
        k = self._submitted
        self._submitted += 1
        self._outbox.put(message)
        return lambda: self._wait(k)

    def _wait(self, k: int) -> tuple:
        while k not in self._outcomes and not self._gone:
            try:
                j, ok, payload = pickle.loads(self._result_reader.recv_bytes())
            except (EOFError, OSError):
                self._gone = True
                break
            try:
                self._outcomes[j] = (True, pickle.loads(payload)) if ok else (False, None)
            except Exception:
                self._outcomes[j] = (False, None)
        return self._outcomes.pop(k, (False, None))

    def close(self) -> None:
        self._outbox.put(None)
        if self._process.is_alive():
            self._process.terminate()
        self._process.join(5.0)
        if self._process.is_alive():
            self._process.kill()
            self._process.join()
        self._result_reader.close()


def _serve(tasks, results, initializer, parent_ends) -> None:
    """``Worker``'s process: run each call received on ``tasks``, send its outcome on
    ``results``; end at the end of ``tasks`` (the parent closed it, or died). Outcomes go out
    through a thread of their own, so that a large one the parent does not read yet (a full
    pipe) does not hold up the next call."""
    for end in parent_ends:  # the fork's copies of the parent's ends
        end.close()
    initializer()
    outbox: queue.SimpleQueue = queue.SimpleQueue()
    sender = threading.Thread(target=_forward, args=(outbox, results),
                              name="jerklib-worker-results", daemon=True)
    sender.start()
    try:
        while True:
            try:
                k, fn, args = pickle.loads(tasks.recv_bytes())
            except (EOFError, OSError):
                return
            try:
                payload, ok = pickle.dumps(fn(*args), pickle.HIGHEST_PROTOCOL), True
            except Exception:
                payload, ok = b"", False
            outbox.put(pickle.dumps((k, ok, payload), pickle.HIGHEST_PROTOCOL))
    finally:
        outbox.put(None)
        sender.join()


def _forward(outbox: queue.SimpleQueue, connection) -> None:
    """Send each message put in ``outbox`` on ``connection`` until a None, or until the other
    end is gone."""
    try:
        while (message := outbox.get()) is not None:
            connection.send_bytes(message)
    except OSError:
        pass
