"""Marine predators algorithm (Faramarzi et al. 2020), after the authors' MATLAB code.

Source: A. Faramarzi, M. Heidarinejad, S. Mirjalili, A. H. Gandomi, "Marine Predators
Algorithm: A nature-inspired metaheuristic", Expert Syst. Appl. 152 (2020) 113377, and its
reference code ``MPA.m``; FADs = 0.2, P = 0.5 (Table 3). Choices:

- ``MPA.m`` evaluates the population twice per iteration (after the predator move and after the
  FADs/eddy step). Here each of those half-steps is one iteration with one evaluation, in the
  same order, so ``iters`` iterations cost the same ``pop * (iters + 1)`` evaluations as the other
  algorithms and are ``iters / 2`` iterations of ``MPA.m``: the schedules (phases, CF) use
  ``Iter = t // 2`` and ``Max_iter = iters / 2``.
- Phases as coded in ``MPA.m``: phase 1 while Iter < Max_iter/3, phase 2 while
  Max_iter/3 < Iter < 2 Max_iter/3 (the upper half of the prey Brownian, the lower half Levy),
  else phase 3; CF = (1 - Iter/Max_iter) ** (2 Iter/Max_iter); R, RB, RL per prey and
  dimension; RL = 0.05 * Levy(1.5) (Mantegna). Elite = best position so far.
- Marine memory after every evaluation: a prey keeps its previous position when that one was
  strictly better (``MPA.m``'s ``fit_old < fitness``).
- FADs step as in ``MPA.m``: with probability FADs a random jump ``CF (lb + rand (ub - lb)) U``
  with U = (rand < FADs) per component, else ``(FADs (1 - r) + r) (X[perm1] - X[perm2])``.
- Positions leaving the box are clipped to it, as ``MPA.m`` does before evaluating.
"""

from __future__ import annotations

import numpy as np

from jerklib.optimizers.base import Strategy, levy


class MPA(Strategy):
    """Marine predators algorithm; see the module docstring for the choices."""

    name = "mpa"
    defaults = {
        "FADs": 0.2,  # fish aggregating devices effect probability
        "P": 0.5,  # step-size constant
    }

    ranges = {"FADs": (0, 1, True), "P": (0, 10, True)}

    def _propose(self, t):
        T = self.iters / 2
        it = t // 2
        CF = (1 - it / T) ** (2 * it / T)
        X = self._X
        if t % 2 == 0:
            return self._predator_move(X, it, T, CF)
        out = np.empty_like(X)
        span = self.upper - self.lower
        for r, g in enumerate(self._rngs):  # branch and draws differ per run
            if g.random() < self.FADs:
                U = g.random((self.pop, self.dim)) < self.FADs
                out[r] = X[r] + CF * ((self.lower + g.random((self.pop, self.dim)) * span) * U)
            else:
                s = g.random()
                p1, p2 = g.permutation(self.pop), g.permutation(self.pop)
                out[r] = X[r] + (self.FADs * (1 - s) + s) * (X[r, p1] - X[r, p2])
        return out

    def _predator_move(self, X, it, T, CF):
        Rn = self._random(self.pop, self.dim)
        nrm = self._normal(3, self.pop, self.dim)
        RB = nrm[:, 0]
        RL = 0.05 * levy(nrm[:, 1:])
        E = self._best_x[:, None, :]
        P = self.P
        if it < T / 3:  # phase 1: Brownian, prey faster
            return X + P * Rn * (RB * (E - RB * X))
        if T / 3 < it < 2 * T / 3:  # phase 2: half Levy (lower), half Brownian (upper)
            upper_half = (np.arange(1, self.pop + 1) > self.pop / 2)[None, :, None]
            brown = E + P * CF * (RB * (RB * E - X))
            lev = X + P * Rn * (RL * (E - RL * X))
            return np.where(upper_half, brown, lev)
        return E + P * CF * (RL * (RL * E - X))  # phase 3: Levy, predator faster

    def _accept(self, X, F):
        keep = self._F < F  # marine memory
        self._X = np.where(keep[..., None], self._X, X)
        self._F = np.where(keep, self._F, F)
