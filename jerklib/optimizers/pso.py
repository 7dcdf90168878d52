"""Particle swarm optimization, the paper's Eqs. (6)-(8) (Kennedy & Eberhart 1995; Shi & Eberhart).

Source: Section III.A of the paper, Eqs. (6)-(8), Table 3 (w_max = 0.9, w_min = 0.4,
c1 = c2 = 2). Choices where the paper is silent or wrong:

- Eq. (6) misprints the cognitive term as c1 r1 (p_ij - x_ij^{t+1}); used: c1 r1 (p_ij - x_ij^t).
- r1, r2 are drawn per particle and per dimension (Mirjalili's PSO code, EvoloPy).
- Velocities start at zero (Mirjalili's code). Inertia Eq. (8) at iteration t = 0 .. iters-1
  with t_max = iters.
- Velocity clamp: each component is clipped to +-v_clamp * (upper - lower), v_clamp = 0.03 by
  default. The paper has none; Mirjalili's ``PSO.m`` (whose F1 result, 1.36e-4, the paper's
  Table 4 reprints from the GWO paper) clamps at an absolute Vmax = 6, i.e. 0.03 of F1's range,
  with w_min = 0.2. ``v_clamp = 0`` turns the clamp off (then PSO diverges to the box walls on
  the sphere, ~10 after 500 iterations).
- Positions leaving the box are clipped to it (as in the reference codes); the velocity is kept.
- p_i is the best position particle i has evaluated, p_g the best position of the swarm so far.
"""

from __future__ import annotations

import numpy as np

from jerklib.optimizers.base import Strategy


def inertia(t, t_max, w_max: float = 0.9, w_min: float = 0.4):
    """Linearly decreasing inertia weight, Eq. (8): ``w_max - (w_max - w_min) t / t_max``."""
    return w_max - (w_max - w_min) * np.asarray(t, dtype=float) / t_max


def velocity_step(X, V, P, G, w, c1, c2, r1, r2, vmax):
    """One PSO move, Eqs. (6)-(7) with the cognitive-term misprint fixed.

    Parameters
    ----------
    X, V, P : ndarray, shape (R, m, dim)
        Positions, velocities, personal bests.
    G : ndarray, shape (R, dim)
        Swarm best.
    w, c1, c2 : float
        Inertia and acceleration constants.
    r1, r2 : ndarray, shape (R, m, dim)
        Uniform [0, 1) numbers.
    vmax : ndarray, shape (dim,), or None
        Velocity clamp (None: no clamp).

    Returns
    -------
    X_new, V_new : ndarray, shape (R, m, dim)
    """
    V = w * V + c1 * r1 * (P - X) + c2 * r2 * (G[:, None, :] - X)
    if vmax is not None:
        V = np.clip(V, -vmax, vmax)
    return X + V, V


class PSO(Strategy):
    """Particle swarm optimization (Eqs. 6-8); see the module docstring for the choices."""

    name = "pso"
    defaults = {
        "w_max": 0.9,  # Eq. (8) initial inertia weight
        "w_min": 0.4,  # Eq. (8) final inertia weight
        "c1": 2.0,  # Eq. (6) cognitive acceleration constant
        "c2": 2.0,  # Eq. (6) social acceleration constant
        "v_clamp": 0.03,  # |v| <= v_clamp * (upper - lower); 0 = no clamp
    }

    ranges = {"w_max": (0, 1.5, True), "w_min": (0, 1.5, True), "c1": (0, 4, True),
              "c2": (0, 4, True), "v_clamp": (0, 1, True)}

    def _setup(self, X, F):
        self._V = np.zeros_like(X)
        self._P, self._PF = X.copy(), F.copy()
        self._vmax = self.v_clamp * (self.upper - self.lower) if self.v_clamp > 0 else None

    def _propose(self, t):
        r = self._random(2, self.pop, self.dim)
        w = inertia(t, self.iters, self.w_max, self.w_min)
        Xn, self._V = velocity_step(self._X, self._V, self._P, self._best_x, w, self.c1,
                                    self.c2, r[:, 0], r[:, 1], self._vmax)
        return Xn

    def _accept(self, X, F):
        self._X, self._F = X, F
        better = F < self._PF
        self._P = np.where(better[..., None], X, self._P)
        self._PF = np.where(better, F, self._PF)
