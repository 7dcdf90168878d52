"""Literal transcriptions of the authors' codes, loop per agent, for testing jerklib.optimizers.

Each function follows one reference file line by line: ``GWO.m`` (alimirjalili/GWO), ``PSO.py``
(7ossam81/EvoloPy, the loop of Mirjalili's ``PSO.m``), ``MPA.m`` with ``levy.m``
(afshinfaramarzi/Marine-Predators-Algorithm), ``WOA.m`` (alimirjalili/WOA) and ``HHO.m``
(aliasgharheidaricom/Harris-Hawks-Optimization-Algorithm-and-Applications). Agents are evaluated
and updated one after the other, in index order, with the authors' sequential leader, memory
and in-place updates. Two liberties, neither of which changes a number:

- ``R`` independent runs are carried side by side: every per-agent quantity has a leading runs
  axis, so ``X[:, i]`` is agent i in all runs, shape (R, dim). The MATLAB loops over j (one
  dimension at a time) are elementwise and are written as arithmetic over that row.
- Random numbers come from one ``numpy.random.Generator`` per run, in blocks that hold the
  reference's sequence of ``rand()`` calls in call order (a block of ``g.random((m, n))`` is the
  same numbers as ``m * n`` scalar calls). For GWO, PSO and MPA the blocks are drawn where
  jerklib draws them, so a run equals jerklib's bit for bit; WOA.m and HHO.m update agents in
  sequence (later agents see earlier agents' new positions), which jerklib does not, and their
  draws are not aligned.

Conventions shared with jerklib: the initial population is ``lb + rand (ub - lb)``; positions
are clipped to the box before evaluation (the ``Flag4ub``/``Flag4lb`` lines); NaN and +-inf
fitness count as +inf; the schedules run over t = 0 .. iters-1 and the last move is evaluated
too; ``history[:, t]`` is the best-so-far value after the evaluation of move t.

Every oracle returns ``(best_f, history)`` with shapes (R,) and (R, iters).
"""

from __future__ import annotations

import math

import numpy as np


def _start(lower, upper, pop, seeds):
    lo, hi = np.asarray(lower, float), np.asarray(upper, float)
    rngs = [np.random.default_rng(s) for s in seeds]
    X = np.stack([lo + g.random((pop, lo.size)) * (hi - lo) for g in rngs])  # initialization.m
    return lo, hi, rngs, X


def _fitness(fun, x):
    f = np.asarray(fun(x), dtype=float)
    return np.where(np.isfinite(f), f, np.inf)


def _block(rngs, *shape):
    return np.stack([g.random(shape) for g in rngs])


def _normal(rngs, *shape):
    return np.stack([g.standard_normal(shape) for g in rngs])


def _levy_sigma(beta=1.5):
    num = math.gamma(1 + beta) * math.sin(math.pi * beta / 2)
    den = math.gamma((1 + beta) / 2) * beta * 2 ** ((beta - 1) / 2)
    return (num / den) ** (1 / beta)


def gwo(fun, lower, upper, pop, iters, seeds):
    """``GWO.m``: wolf-by-wolf leader update, then the position update of Eqs. (3.3)-(3.7)."""
    lo, hi, rngs, X = _start(lower, upper, pop, seeds)
    R, dim = X.shape[0], X.shape[2]
    alpha_s, beta_s, delta_s = (np.full(R, np.inf) for _ in range(3))
    alpha_p, beta_p, delta_p = (np.zeros((R, dim)) for _ in range(3))
    history = []
    for l in range(iters + 1):
        for i in range(pop):
            X[:, i] = np.clip(X[:, i], lo, hi)
            fit = _fitness(fun, X[:, i])
            up = fit < alpha_s
            alpha_s = np.where(up, fit, alpha_s)
            alpha_p = np.where(up[:, None], X[:, i], alpha_p)
            up = (fit > alpha_s) & (fit < beta_s)
            beta_s = np.where(up, fit, beta_s)
            beta_p = np.where(up[:, None], X[:, i], beta_p)
            up = (fit > alpha_s) & (fit > beta_s) & (fit < delta_s)
            delta_s = np.where(up, fit, delta_s)
            delta_p = np.where(up[:, None], X[:, i], delta_p)
        if l:
            history.append(alpha_s.copy())
        if l == iters:
            break
        a = 2 - l * ((2) / iters)
        r = _block(rngs, pop, dim, 3, 2)  # r1, r2 for alpha, beta, delta of each (i, j)
        for i in range(pop):
            r1, r2 = r[:, i, :, 0, 0], r[:, i, :, 0, 1]
            A1, C1 = 2 * a * r1 - a, 2 * r2
            X1 = alpha_p - A1 * np.abs(C1 * alpha_p - X[:, i])
            r1, r2 = r[:, i, :, 1, 0], r[:, i, :, 1, 1]
            A2, C2 = 2 * a * r1 - a, 2 * r2
            X2 = beta_p - A2 * np.abs(C2 * beta_p - X[:, i])
            r1, r2 = r[:, i, :, 2, 0], r[:, i, :, 2, 1]
            A3, C3 = 2 * a * r1 - a, 2 * r2
            X3 = delta_p - A3 * np.abs(C3 * delta_p - X[:, i])
            X[:, i] = (X1 + X2 + X3) / 3
    return alpha_s, np.array(history).T


def pso(fun, lower, upper, pop, iters, seeds, w_max=0.9, w_min=0.2, c1=2.0, c2=2.0, v_max=6.0):
    """EvoloPy's ``PSO.py`` (Mirjalili's ``PSO.m`` loop), with its parameters."""
    lo, hi, rngs, X = _start(lower, upper, pop, seeds)
    R, dim = X.shape[0], X.shape[2]
    vel = np.zeros((R, pop, dim))
    p_best_s, p_best = np.full((R, pop), np.inf), np.zeros((R, pop, dim))
    g_best_s, g_best = np.full(R, np.inf), np.zeros((R, dim))
    history = []
    for l in range(iters + 1):
        for i in range(pop):
            X[:, i] = np.clip(X[:, i], lo, hi)
            fit = _fitness(fun, X[:, i])
            up = p_best_s[:, i] > fit
            p_best_s[:, i] = np.where(up, fit, p_best_s[:, i])
            p_best[:, i] = np.where(up[:, None], X[:, i], p_best[:, i])
            up = g_best_s > fit
            g_best_s = np.where(up, fit, g_best_s)
            g_best = np.where(up[:, None], X[:, i], g_best)
        if l:
            history.append(g_best_s.copy())
        if l == iters:
            break
        w = w_max - l * ((w_max - w_min) / iters)
        r = _block(rngs, pop, dim, 2)
        for i in range(pop):
            r1, r2 = r[:, i, :, 0], r[:, i, :, 1]
            v = w * vel[:, i] + c1 * r1 * (p_best[:, i] - X[:, i]) + c2 * r2 * (g_best - X[:, i])
            v = np.where(v > v_max, v_max, v)
            v = np.where(v < -v_max, -v_max, v)
            vel[:, i] = v
            X[:, i] = X[:, i] + v
    return g_best_s, np.array(history).T


def mpa(fun, lower, upper, pop, iters, seeds, FADs=0.2, P=0.5):
    """``MPA.m``: two evaluations per iteration, marine memory after each, three phases."""
    lo, hi, rngs, prey = _start(lower, upper, pop, seeds)
    R, dim = prey.shape[0], prey.shape[2]
    top_fit, top_pos = np.full(R, np.inf), np.zeros((R, dim))
    fitness = np.full((R, pop), np.inf)
    sigma = _levy_sigma(1.5)
    history = []
    old = None

    def detect(prey, top_fit, top_pos):
        for i in range(pop):
            prey[:, i] = np.clip(prey[:, i], lo, hi)
            fitness[:, i] = _fitness(fun, prey[:, i])
            up = fitness[:, i] < top_fit
            top_fit = np.where(up, fitness[:, i], top_fit)
            top_pos = np.where(up[:, None], prey[:, i], top_pos)
        return top_fit, top_pos

    def memory(prey, it, old):
        nonlocal fitness
        if it == 0:
            old = (fitness.copy(), prey.copy())
        fit_old, prey_old = old
        inx = fit_old < fitness
        prey = np.where(inx[..., None], prey_old, prey)
        fitness = np.where(inx, fit_old, fitness)
        return prey, (fitness.copy(), prey.copy())

    for it in range(iters):
        top_fit, top_pos = detect(prey, top_fit, top_pos)
        if it:
            history.append(top_fit.copy())
        prey, old = memory(prey, it, old)
        elite = top_pos
        CF = (1 - it / iters) ** (2 * it / iters)
        u, v = sigma * _normal(rngs, pop, dim), _normal(rngs, pop, dim)  # levy.m
        RL = 0.05 * (u / np.abs(v) ** (1 / 1.5))
        RB = _normal(rngs, pop, dim)
        Rs = _block(rngs, pop, dim)  # R = rand() for each (i, j)
        for i in range(pop):
            Rr, rb, rl, x = Rs[:, i], RB[:, i], RL[:, i], prey[:, i]
            if it < iters / 3:
                stepsize = rb * (elite - rb * x)
                prey[:, i] = x + P * Rr * stepsize
            elif iters / 3 < it < 2 * iters / 3:
                if i + 1 > pop / 2:
                    stepsize = rb * (rb * elite - x)
                    prey[:, i] = elite + P * CF * stepsize
                else:
                    stepsize = rl * (elite - rl * x)
                    prey[:, i] = x + P * Rr * stepsize
            else:
                stepsize = rl * (rl * elite - x)
                prey[:, i] = elite + P * CF * stepsize
        top_fit, top_pos = detect(prey, top_fit, top_pos)
        prey, old = memory(prey, it, old)
        for k, g in enumerate(rngs):  # eddy formation and FADs' effect
            if g.random() < FADs:
                U = g.random((pop, dim)) < FADs
                prey[k] = prey[k] + CF * ((lo + g.random((pop, dim)) * (hi - lo)) * U)
            else:
                r = g.random()
                p1, p2 = g.permutation(pop), g.permutation(pop)
                prey[k] = prey[k] + (FADs * (1 - r) + r) * (prey[k, p1] - prey[k, p2])
    top_fit, top_pos = detect(prey, top_fit, top_pos)  # jerklib evaluates the last move
    history.append(top_fit.copy())
    return top_fit, np.array(history).T


def woa(fun, lower, upper, pop, iters, seeds, b=1.0):
    """``WOA.m``: whales move one after the other, X_rand may already have moved."""
    lo, hi, rngs, X = _start(lower, upper, pop, seeds)
    R, dim = X.shape[0], X.shape[2]
    leader_s, leader = np.full(R, np.inf), np.zeros((R, dim))
    rows = np.arange(R)[:, None]
    cols = np.arange(dim)[None, :]
    history = []
    for t in range(iters + 1):
        for i in range(pop):
            X[:, i] = np.clip(X[:, i], lo, hi)
            fit = _fitness(fun, X[:, i])
            up = fit < leader_s
            leader_s = np.where(up, fit, leader_s)
            leader = np.where(up[:, None], X[:, i], leader)
        if t:
            history.append(leader_s.copy())
        if t == iters:
            break
        a = 2 - t * ((2) / iters)
        a2 = -1 + t * ((-1) / iters)
        r = _block(rngs, pop, 4)  # r1, r2, rand for l, p per whale
        idx = np.stack([g.integers(0, pop, (pop, dim)) for g in rngs])  # floor(N rand + 1)
        for i in range(pop):
            A = (2 * a * r[:, i, 0] - a)[:, None]
            C = (2 * r[:, i, 1])[:, None]
            l = ((a2 - 1) * r[:, i, 2] + 1)[:, None]
            p = r[:, i, 3][:, None]
            x_rand = X[rows, idx[:, i], cols]  # Positions(rand_leader_index, j), current X
            explore = x_rand - A * np.abs(C * x_rand - X[:, i])
            encircle = leader - A * np.abs(C * leader - X[:, i])
            spiral = np.abs(leader - X[:, i]) * np.exp(b * l) * np.cos(l * 2 * np.pi) + leader
            X[:, i] = np.where(p < 0.5, np.where(np.abs(A) >= 1, explore, encircle), spiral)
    return leader_s, np.array(history).T


def hho(fun, lower, upper, pop, iters, seeds, clip_dives=False):
    """``HHO.m``: hawks move one after the other; rapid dives evaluate Y and Z on the spot
    (those evaluations do not update the rabbit, as in ``HHO.m``); Y, Z are not clipped
    (``clip_dives``: clipped before they are evaluated and kept clipped, as jerklib does)."""
    lo, hi, rngs, X = _start(lower, upper, pop, seeds)
    R, dim = X.shape[0], X.shape[2]
    rabbit_s, rabbit = np.full(R, np.inf), np.zeros((R, dim))
    sigma = _levy_sigma(1.5)
    history = []
    for t in range(iters + 1):
        for i in range(pop):
            X[:, i] = np.clip(X[:, i], lo, hi)
            fit = _fitness(fun, X[:, i])
            up = fit < rabbit_s
            rabbit_s = np.where(up, fit, rabbit_s)
            rabbit = np.where(up[:, None], X[:, i], rabbit)
        if t:
            history.append(rabbit_s.copy())
        if t == iters:
            break
        E1 = 2 * (1 - (t / iters))
        u = _block(rngs, pop, 8)
        S = _block(rngs, pop, dim)
        nrm = _normal(rngs, pop, 2, dim)
        hawk = np.stack([g.integers(0, pop, pop) for g in rngs])  # floor(N rand() + 1)
        for i in range(pop):
            E = (E1 * (2 * u[:, i, 0] - 1))[:, None]
            q, r, J = u[:, i, 1:2], u[:, i, 2:3], 2 * (1 - u[:, i, 3:4])
            r1, r2, r3, r4 = (u[:, i, k:k + 1] for k in range(4, 8))
            x = X[:, i].copy()
            mean = X.mean(axis=1)  # mean(X), with the hawks already moved
            x_rand = X[np.arange(R), hawk[:, i]]
            explore = np.where(q < 0.5, x_rand - r1 * np.abs(x_rand - 2 * r2 * x),
                               (rabbit - mean) - r3 * ((hi - lo) * r4 + lo))
            hard = rabbit - E * np.abs(rabbit - x)
            soft = (rabbit - x) - E * np.abs(J * rabbit - x)
            ref = np.where(np.abs(E) < 0.5, mean, x)  # soft dives use X(i,:), hard mean(X)
            levy = sigma * nrm[:, i, 0] / np.abs(nrm[:, i, 1]) ** (1 / 1.5)
            Y = rabbit - E * np.abs(J * rabbit - ref)
            Z = Y + S[:, i] * levy
            if clip_dives:
                Y, Z = np.clip(Y, lo, hi), np.clip(Z, lo, hi)
            f_x = _fitness(fun, x)
            f_y, f_z = _fitness(fun, Y), _fitness(fun, Z)
            dive = np.where((f_y < f_x)[:, None], Y, np.where((f_z < f_x)[:, None], Z, x))
            aE = np.abs(E)
            X[:, i] = np.where(aE >= 1, explore,
                               np.where(r >= 0.5, np.where(aE < 0.5, hard, soft), dive))
    return rabbit_s, np.array(history).T


ORACLES = {"gwo": gwo, "pso": pso, "mpa": mpa, "woa": woa, "hho": hho}
"""Registry name -> transcription."""
