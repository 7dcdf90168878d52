"""A hand-written progress bar for long commands (``jerklib bench``), on stderr."""

from __future__ import annotations

import sys
import time

__all__ = ["Progress"]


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
