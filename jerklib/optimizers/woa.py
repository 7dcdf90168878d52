"""Whale optimization algorithm (Mirjalili & Lewis 2016), after the authors' MATLAB code.

Source: S. Mirjalili, A. Lewis, "The Whale Optimization Algorithm", Adv. Eng. Softw. 95 (2016)
51-67, and its reference code ``WOA.m``; the paper's Eqs. (9)-(17). Choices:

- As in ``WOA.m``: r1, r2 (hence A, C), p and l are drawn once per whale per iteration, not per
  dimension; b = 1; a = 2 - 2t/t_max; a2 = -1 - t/t_max and l = (a2 - 1) rand + 1, so
  l lies in [a2, 1]; the random whale X_rand is drawn anew for every dimension (``WOA.m`` draws
  ``rand_leader_index`` inside its loop over j).
- The leader X* is the best position evaluated so far.
- All whales move at once from the positions at the start of the iteration (``WOA.m`` updates
  whales in sequence, so its X_rand may already have moved this iteration).
- Positions leaving the box are clipped to it, as ``WOA.m`` does before evaluating.

Departures: the whole-population update above, and a, a2 computed as 2 - 2t/t_max and
-1 - t/t_max (``WOA.m``: 2 - t (2 / Max_iter), rounding only). Against a loop-per-whale
transcription of ``WOA.m`` (github.com/alimirjalili/WOA; ``tests/test_optimizer_oracles.py``)
the final values agree in distribution on F1, F9, F10, F12, F21 (20 seeds, rank-sum p >= 0.16).
"""

import numpy as np

from jerklib.optimizers.base import Strategy


def whale_step(X, leader, a, a2, r, idx, threshold=0.5, w=1.0, b=1.0, w_ref=False):
    """One (I)WOA move of a group of whales, Eqs. (9)-(17) and (20).

    Parameters
    ----------
    X : ndarray, shape (R, m, dim)
        Positions of the whales that move (and from which X_rand is drawn).
    leader : ndarray, shape (R, dim)
        Best position so far, X*.
    a, a2 : float
        ``a`` of Eq. (13) and ``a2`` of ``WOA.m`` (l is uniform in [a2, 1]).
    r : ndarray, shape (R, m, 4)
        Uniform [0, 1) numbers per whale: r1, r2, p and the draw for l.
    idx : ndarray of int, shape (R, m, dim)
        Random whale index per whale and dimension, in [0, m).
    threshold : float
        p < threshold: encircling (|A| < 1) or random search (|A| >= 1); else spiral.
        0.5 in WOA, p' of Eq. (18) in IWOA.
    w : float
        Inertia weight of Eq. (20) (1 in WOA).
    b : float
        Logarithmic-spiral constant.
    w_ref : bool
        False: Eq. (20) as printed, w scales the steps (``X* - w A D``, ``w D' e^{bl}
        cos(2 pi l) + X*``). True: w multiplies the reference whale's position instead
        (``w X* - A D``, ``w X_rand - A D``, ``D' e^{bl} cos(2 pi l) + w X*``), the
        inertia-weight WOA of the literature (see `jerklib.optimizers.iwoa`).

    Returns
    -------
    ndarray, shape (R, m, dim)
        New positions (not yet clipped).
    """
    A, C = (2 * a * r[..., 0] - a)[..., None], (2 * r[..., 1])[..., None]
    p = r[..., 2][..., None]
    l = ((a2 - 1) * r[..., 3] + 1)[..., None]
    L, Xr = leader[:, None, :], np.take_along_axis(X, idx, axis=1)
    target = np.where(np.abs(A) >= 1, Xr, L)  # random search or encircling
    # Eq. (20): X_ref - w A D and w D' e^{bl} cos(2 pi l) + X*; w_ref: w on X_ref and X*
    w_pos, w_step = (w, 1.0) if w_ref else (1.0, w)
    shrink = w_pos * target - w_step * A * np.abs(C * target - X)
    spiral = w_step * np.abs(L - X) * np.exp(b * l) * np.cos(2 * np.pi * l) + w_pos * L
    return np.where(p < threshold, shrink, spiral)


class WOA(Strategy):
    """Whale optimization algorithm; see the module docstring for the choices."""

    name = "woa"
    defaults = {"b": 1.0}  # Eq. (14) logarithmic-spiral constant
    ranges = {"b": (0, 10, True)}

    def _rule(self, t: int) -> tuple[float, float, bool]:
        """``threshold``, ``w`` and ``w_ref`` of `whale_step` at iteration `t`."""
        return 0.5, 1.0, False

    def _whales(self, t: int, X: np.ndarray) -> np.ndarray:
        """Iteration `t`'s move of the whales X (R, m, dim); draws r (R, m, 4), then X_rand's
        indices (R, m, dim)."""
        m = X.shape[1]
        r = self._random(m, 4)
        idx = np.stack([g.integers(0, m, (m, self.dim)) for g in self._rngs])
        a, a2 = 2 - 2 * t / self.iters, -1 - t / self.iters
        threshold, w, w_ref = self._rule(t)
        return whale_step(X, self._best_x, a, a2, r, idx, threshold, w, self.b, w_ref)

    def _propose(self, t):
        return self._whales(t, self._X)
