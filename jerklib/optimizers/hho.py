"""Harris hawks optimization (Heidari et al. 2019), after the authors' MATLAB code.

Source: A. A. Heidari, S. Mirjalili, H. Faris, I. Aljarah, M. Mafarja, H. Chen, "Harris hawks
optimization: Algorithm and applications", Future Gener. Comput. Syst. 97 (2019) 849-872, and its
reference code ``HHO.m``. Choices:

- As in ``HHO.m``: E = 2 (1 - t/t_max) (2 rand - 1) per hawk; exploration (|E| >= 1) with
  q < 0.5 ``X_rand - r1 |X_rand - 2 r2 X|``, else ``(X_rabbit - mean X) - r3 (lb + r4 (ub - lb))``
  (scalar r3, r4 per hawk); soft / hard besiege; jump strength J = 2 (1 - rand); the Levy flight
  ``Levy(dim)`` of ``HHO.m`` without the paper's 0.01 factor (Mantegna, beta = 1.5).
- Progressive rapid dives (r < 0.5, |E| < 1): ``HHO.m`` evaluates Y, keeps it if better, else
  evaluates Z = Y + S * LF and keeps it if better, within the same iteration. Here an iteration
  is two ask/tell steps (`steps_per_iteration` = 2): the first evaluates every hawk's move (a
  diving hawk's Y), the second the Z of the hawks whose Y was not better (the other hawks
  re-submit their position, an evaluation that changes nothing; ``nfev`` counts it, so it is
  ``pop * (2 iters + 1)``, above ``HHO.m``'s pop plus two to four per diving hawk).
  ``budget="evaluations"`` keeps one step per iteration instead: a hawk whose Y failed proposes
  its Z in the next iteration in place of a new move (jerklib's only behaviour before; its
  distribution differs from ``HHO.m``'s on F1 and F21, rank-sum p < 0.001).
- Y and Z are clipped to the box before they are evaluated (``HHO.m`` evaluates them unclipped).
- The rabbit is the best position so far; X_rand and mean X are from the positions at the start
  of the iteration (``HHO.m`` updates hawks in sequence).

Departures, measured against a loop-per-hawk transcription of ``HHO.m`` (github.com/
aliasgharheidaricom/Harris-Hawks-Optimization-Algorithm-and-Applications;
``tests/test_optimizer_oracles.py``, 20 seeds): the same distribution on F1, F9, F10, F12; on
F21 ``HHO.m`` converges tighter inside the same Shekel basins (-5.055 to four decimals against
two here, p = 6e-6), because its hawks use mean(X) over the hawks already moved in the
iteration. With the mean from the start of the iteration the transcription gives this
module's distribution.
"""

from __future__ import annotations

import numpy as np

from jerklib.optimizers.base import Strategy, levy


class HHO(Strategy):
    """Harris hawks optimization; see the module docstring for the choices."""

    name = "hho"
    steps_per_iteration = 2  # the moves, then the Z of the hawks whose dive Y failed
    defaults = {}

    def _setup(self, X, F):
        self._pending = np.zeros(F.shape, dtype=bool)  # hawks whose Z is due
        self._Z = np.zeros_like(X)
        self._greedy = np.zeros(F.shape, dtype=bool)

    def _propose(self, t):
        if self.budget == "evaluations":
            return self._move(t, self.iters, deferred=True)
        if t % 2 == 0:
            return self._move(t // 2, self.iters, deferred=False)
        # second step of the iteration: the hawks whose Y failed try Z, the others stay put
        due = self._pending[..., None]
        self._greedy = self._pending.copy()
        self._dove = np.zeros_like(self._pending)
        self._next_Z = self._Z
        return np.where(due, self._Z, self._X)

    def _move(self, t, T, deferred):
        """The moves of iteration `t` of `T`; with `deferred`, hawks with a pending Z take it."""
        m, d = self.pop, self.dim
        u = self._random(m, 9)
        S = self._random(m, d)
        nrm = self._normal(2, m, d)
        idx = self._integers(m, m)
        X = self._X
        rab = self._best_x[:, None, :]
        E = (2 * (1 - t / T) * (2 * u[..., 0] - 1))[..., None]
        q, r = u[..., 1:2], u[..., 2:3]
        J = 2 * (1 - u[..., 3:4])
        r1, r2, r3, r4 = (u[..., k:k + 1] for k in range(4, 8))
        Xm = X.mean(axis=1, keepdims=True)
        Xr = np.take_along_axis(X, idx[..., None], axis=1)
        aE = np.abs(E)
        # exploration
        explore = np.where(q < 0.5, Xr - r1 * np.abs(Xr - 2 * r2 * X),
                           (rab - Xm) - r3 * (self.lower + r4 * (self.upper - self.lower)))
        # besiege without dives
        hard = rab - E * np.abs(rab - X)
        soft = (rab - X) - E * np.abs(J * rab - X)
        # progressive rapid dives: Y, and Z = Y + S * LF
        Y = rab - E * np.abs(J * rab - np.where(aE < 0.5, Xm, X))
        Z = Y + S * levy(nrm)
        dive = (aE < 1) & (r < 0.5)
        new = np.where(aE >= 1, explore,
                       np.where(r >= 0.5, np.where(aE < 0.5, hard, soft), Y))
        due = (self._pending if deferred else np.zeros_like(self._pending))[..., None]
        cand = np.where(due, self._Z, new)
        self._greedy = due[..., 0] | dive[..., 0]
        self._next_Z = np.where(dive & ~due, Z, self._Z)
        self._dove = dive[..., 0] & ~due[..., 0]
        return cand

    def _accept(self, X, F):
        g = self._greedy
        keep = g & ~(F < self._F)  # greedy hawks keep their position unless improved
        self._X = np.where(keep[..., None], self._X, X)
        self._F = np.where(keep, self._F, F)
        # a hawk whose Y failed proposes its Z next iteration
        self._pending = self._dove & keep
        self._Z = self._next_Z
