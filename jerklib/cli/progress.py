"""Progress on stderr for long commands (tqdm): a bar for ``jerklib bench`` and a status line
for ``jerklib plan``, both shown on a terminal only."""

from __future__ import annotations

import math
import sys
import time

from tqdm import tqdm

__all__ = ["Progress", "Status"]


class Progress:
    """A progress bar of ``total`` steps on ``stream`` (default stderr); off a terminal, only
    ``close()``'s final line. What ``jerklib.experiments.runner.run_pairs`` reports to."""

    def __init__(self, total: int, stream=None, label: str = "bench"):
        self.stream = stream if stream is not None else sys.stderr
        self.label, self.total, self.done = label, total, 0
        self.start = time.perf_counter()  # a disabled bar (not a terminal) counts no time
        self.bar = tqdm(total=total, desc=label, file=self.stream, unit="pair",
                        disable=not self.stream.isatty(), leave=False)

    def step(self, what: str = "") -> None:
        """One more step done; ``what`` is shown beside the bar."""
        self.done += 1
        self.bar.set_postfix_str(what, refresh=False)
        self.bar.update()

    def close(self) -> float:
        """Remove the bar, write ``label: done/total pairs in S s``; returns S."""
        elapsed = time.perf_counter() - self.start
        self.bar.close()
        self.stream.write(f"{self.label}: {self.done}/{self.total} pairs in {elapsed:.1f} s\n")
        self.stream.flush()
        return elapsed


class Status:
    """One status line, ``label: <stage> [elapsed]``, on a terminal ``stream`` (default
    stderr): nothing for the first ``delay`` seconds (quick runs print nothing), then redrawn at
    each ``update`` (the optimizer's iterations at most every ``interval`` seconds); nothing
    ever on a stream that is not a terminal. A context manager: the line is erased at its end."""

    def __init__(self, label: str, stream=None, delay: float = 2.0, interval: float = 0.25):
        stream = stream if stream is not None else sys.stderr
        self.label, self.interval, self._last = label, interval, -math.inf
        self.bar = tqdm(desc=label, file=stream, delay=delay, mininterval=0,
                        bar_format="{desc} [{elapsed}]", leave=False,
                        disable=not stream.isatty())

    def update(self, text: str) -> None:
        """The current stage, e.g. ``"baselines"``."""
        self.bar.set_description_str(f"{self.label}: {text}", refresh=False)
        self.bar.update(0)  # redraws (once ``delay`` has passed)

    def optimizer_callback(self, algorithm: str, iterations: int):
        """A ``callback(iteration, best)`` for ``jerklib.optimizers.minimize``."""
        def callback(iteration: int, best: float) -> None:
            if time.monotonic() - self._last >= self.interval:  # at most every interval s
                self._last = time.monotonic()
                self.update(f"{algorithm} iteration {iteration}/{iterations}, best {best:.6g}")
        return callback

    def __enter__(self) -> Status:
        return self

    def __exit__(self, *exc) -> None:
        self.bar.close()
