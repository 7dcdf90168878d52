"""Progress on stderr for long commands: a bar (``jerklib bench``) and a status line
(``jerklib plan``)."""

from __future__ import annotations

import sys
import time

__all__ = ["Progress", "Status"]


class Progress:
    """A progress bar on a stream (stderr); only a final line when not a TTY.

    Satisfies ``jerklib.experiments.runner.Progress`` (``step(what)`` after each pair).
    """

    def __init__(self, total: int, stream=None, label: str = "bench"):
        self.total, self.done, self.label = total, 0, label
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.t0 = time.perf_counter()

    def step(self, what: str = "") -> None:
        self.done += 1
        if self.tty:
            width = 30
            filled = int(width * self.done / self.total)
            elapsed = time.perf_counter() - self.t0
            eta = elapsed / self.done * (self.total - self.done)
            self.stream.write(
                f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] "
                f"{self.done}/{self.total} {elapsed:6.1f} s, eta {eta:5.1f} s {what:<14}"
            )
            self.stream.flush()

    def close(self) -> float:
        elapsed = time.perf_counter() - self.t0
        if self.tty:
            self.stream.write("\n")
        self.stream.write(f"{self.label}: {self.done}/{self.total} pairs in {elapsed:.1f} s\n")
        self.stream.flush()
        return elapsed


class Status:
    """One status line on a TTY stream (stderr) for a long command (``jerklib plan``).

    Nothing is shown for the first ``delay`` seconds, so quick runs print nothing; after that a
    background thread redraws ``label: <stage> <elapsed> s`` a few times a second, so a stage
    without its own progress (a baseline) still shows that it is working. On a stream that
    is not a TTY nothing is ever written (the CLI's contract allows at most three stderr
    lines there). ``close()`` erases the line. Use as a context manager.
    """

    def __init__(self, label: str, stream=None, delay: float = 2.0, interval: float = 0.25):
        import threading

        self.label, self.delay, self.interval = label, delay, interval
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.text, self.shown = "", False
        self.t0 = time.perf_counter()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True) if self.tty else None
        if self._thread is not None:
            self._thread.start()

    def update(self, text: str) -> None:
        """The current stage, e.g. ``"iwoa-pso 40/100, best 124.3"``."""
        self.text = text

    def optimizer_callback(self, algorithm: str, iterations: int):
        """A ``callback(iteration, best)`` for ``jerklib.optimizers.minimize``."""
        def callback(iteration: int, best: float) -> None:
            self.text = f"{algorithm} iteration {iteration}/{iterations}, best {best:.6g}"
        return callback

    def _run(self) -> None:
        if self._stop.wait(self.delay):
            return
        while not self._stop.is_set():
            elapsed = time.perf_counter() - self.t0
            line = f"{self.label}: {self.text} ({elapsed:.0f} s)"[:200]
            self.stream.write(f"\r\033[K{line}")
            self.stream.flush()
            self.shown = True
            self._stop.wait(self.interval)

    def close(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        if self.shown:
            self.stream.write("\r\033[K")
            self.stream.flush()

    def __enter__(self) -> Status:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
