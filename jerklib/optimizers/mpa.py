"""Marine predators algorithm (Faramarzi et al. 2020), after the authors' MATLAB code.

Source: A. Faramarzi, M. Heidarinejad, S. Mirjalili, A. H. Gandomi, "Marine Predators
Algorithm: A nature-inspired metaheuristic", Expert Syst. Appl. 152 (2020) 113377, and its
reference code ``MPA.m`` with ``levy.m`` (github.com/afshinfaramarzi/Marine-Predators-Algorithm);
FADs = 0.2, P = 0.5 (Table 3). Followed as written:

- Iterations as ``MPA.m`` counts them: each iteration evaluates the population twice, after the
  predator move and after the FADs / eddy step (`steps_per_iteration` = 2). Here each of those
  is one ask/tell step, in the same order, so ``iters = 500`` is 500 ``MPA.m`` iterations and
  ``pop * (2 * 500 + 1)`` evaluations. ``budget="evaluations"`` cuts the run to ``iters`` steps
  (``iters / 2`` ``MPA.m`` iterations, the schedules with ``Max_iter = iters / 2``), the budget
  of the other algorithms.
- Phases as coded: phase 1 while Iter < Max_iter/3, phase 2 while Max_iter/3 < Iter <
  2 Max_iter/3 (prey i > pop/2, 1-based, Brownian; the others Levy), else phase 3;
  CF = (1 - Iter/Max_iter) ** (2 Iter/Max_iter); RL = 0.05 levy(pop, dim, 1.5) (Mantegna),
  RB = randn(pop, dim), R = rand() per prey and dimension (drawn in that order: u and v of
  the Levy steps, RB, then R in row order, the order of ``MPA.m``'s calls).
- Marine memory after every evaluation: a prey keeps its previous position when that one was
  strictly better (``fit_old < fitness``), except after the predator move of iteration 0, where
  ``MPA.m`` resets ``fit_old`` (its ``if Iter==0`` block) and the move is always kept.
- FADs step: with probability FADs a jump ``CF (lb + rand (ub - lb)) U`` with
  U = (rand < FADs) per component, else ``(FADs (1 - r) + r) (X[perm1] - X[perm2])``.
- Elite = best position evaluated so far (``Top_predator_pos``); positions leaving the box
  are clipped to it before they are evaluated.

Departures: ``MPA.m``'s last FADs step is computed but never evaluated; here it is evaluated
(one more population evaluation, as for every algorithm's last move). With identical draws a
run equals a loop-per-prey transcription of ``MPA.m`` bit for bit
(``tests/test_optimizer_oracles.py``).
"""

import numpy as np

from jerklib.optimizers.base import Strategy, levy


class MPA(Strategy):
    """Marine predators algorithm; see the module docstring for the choices."""

    name = "mpa"
    steps_per_iteration = 2  # MPA.m evaluates after the predator move and after the FADs step
    defaults = {
        "FADs": 0.2,  # fish aggregating devices effect probability
        "P": 0.5}  # step-size constant

    ranges = {"FADs": (0, 1, True), "P": (0, 10, True)}

    def _propose(self, t):
        T = self.steps / 2  # Max_iter: iters, or iters / 2 under budget="evaluations"
        it = t // 2
        CF, X = (1 - it / T) ** (2 * it / T), self._X
        if t % 2 == 0:
            return self._predator_move(X, it, T, CF)
        out, (lower, span) = np.empty_like(X), self._box()
        for r, g in enumerate(self._rngs):  # branch and draws differ per run
            if g.random() < self.FADs:
                U = g.random((self.pop, self.dim)) < self.FADs
                out[r] = X[r] + CF * ((lower[r] + g.random((self.pop, self.dim)) * span[r]) * U)
            else:
                s, p1, p2 = g.random(), g.permutation(self.pop), g.permutation(self.pop)
                out[r] = X[r] + (self.FADs * (1 - s) + s) * (X[r, p1] - X[r, p2])
        return out

    def _predator_move(self, X, it, T, CF):
        nrm = self._random(3, self.pop, self.dim, kind="standard_normal")  # Levy u, Levy v, RB
        Rn, RB, E, P = self._random(self.pop, self.dim), nrm[:, 2], self._best_x[:, None, :], self.P
        if it < T / 3:  # phase 1: Brownian, prey faster
            return X + P * Rn * (RB * (E - RB * X))
        RL = 0.05 * levy(nrm[:, 0], nrm[:, 1])  # phases 2 and 3
        if T / 3 < it < 2 * T / 3:  # phase 2: half Levy (lower), half Brownian (upper)
            upper_half = (np.arange(1, self.pop + 1) > self.pop / 2)[None, :, None]
            brown = E + P * CF * (RB * (RB * E - X))
            lev = X + P * Rn * (RL * (E - RL * X))
            return np.where(upper_half, brown, lev)
        return E + P * CF * (RL * (RL * E - X))  # phase 3: Levy, predator faster

    def _accept(self, X, F):
        keep = (self._F < F) & (self._step > 0)  # marine memory, not after the first move
        self._X, self._F = np.where(keep[..., None], self._X, X), np.where(keep, self._F, F)
