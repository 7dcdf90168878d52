"""Harris hawks optimization (Heidari et al. 2019), as the authors' MATLAB code ``HHO.m`` runs it.

Source: A. A. Heidari, S. Mirjalili, H. Faris, I. Aljarah, M. Mafarja, H. Chen, "Harris hawks
optimization: Algorithm and applications", Future Gener. Comput. Syst. 97 (2019) 849-872, and its
reference code ``HHO.m`` (github.com/aliasgharheidaricom/
Harris-Hawks-Optimization-Algorithm-and-Applications). A run equals the loop-per-hawk
transcription ``hho`` in ``tests/optimizer_oracles.py`` bit for bit (with its ``clip_dives``).

``HHO.m``'s iteration: evaluate every hawk and update the rabbit (the best hawk so far); then move
the hawks one after the other, each seeing the hawks already moved (mean(X) and X_rand):

- E = 2 (1 - t/t_max) (2 rand - 1) per hawk; exploration (|E| >= 1): with q < 0.5
  ``X_rand - r1 |X_rand - 2 r2 X|``, else ``(X_rabbit - mean X) - r3 (lb + r4 (ub - lb))``;
  soft / hard besiege (r >= 0.5); jump strength J = 2 (1 - rand).
- progressive rapid dives (r < 0.5, |E| < 1): Y = X_rabbit - E |J X_rabbit - X| (hard dive:
  mean X in place of X) is evaluated on the spot and kept if better than the hawk; else
  Z = Y + S * Levy(dim) is evaluated and kept if better. ``Levy(dim)`` is ``HHO.m``'s (Mantegna,
  beta = 1.5, without the paper's 0.01). These evaluations do not update the rabbit.

Ask/tell: ``HHO.m``'s loop runs as a generator (`_iterations`) over all runs at once, hawk by
hawk, and pauses at each evaluation: an iteration's evaluation loop (the whole population) or
hawk i's rapid dives. A single run asks for its population (shape (pop, dim)) and for each
dive point alone ((1, dim)). A batch of runs asks for (R, m, dim): the population, or the Y
and Z of hawk i of the runs where it dives (Z is used only if Y is not kept), the other rows
being padding (a finished run sends none); `_numbers` gives each row's evaluation number in
its run (-1: padding), which ``jerklib.optimizers.base.run`` uses to evaluate only the real
rows and a ``numbered`` objective (F7's per-run noise) to give every evaluation its own draw.
So run r of a batch equals the single run. The random numbers of an iteration are drawn per
run when its moves start: 8 uniforms per hawk (E, q, r, J, r1..r4), S (pop, dim), the Levy
normals (pop, 2, dim), the X_rand indices (pop,).

``nfev`` counts what is evaluated: pop per iteration plus one or two per dive, so it differs
between runs (22 730 to 22 936 on F1 at pop 30 and 500 iterations, seeds 0-7; ``HHO.m`` also
re-evaluates the hawk before each comparison, two more per dive). ``budget="evaluations"``
stops each run after exactly ``pop * (iters + 1)`` evaluations, with t/t_max in E replaced by
the share of the evaluations after the initial population used when the iteration's moves
start; the history then holds the best-so-far after every pop evaluations.

Cost: a batch of runs takes one ask per iteration and one per hawk that dives in some run
(pop 30, 500 iterations, 20 runs: about 15 500 asks, against 1001 for an algorithm that moves
the population at once), each a few dozen numpy calls on (R, dim) arrays, so HHO is still
slower than the others.

Departures from ``HHO.m``: Y and Z are clipped to the box before they are evaluated and kept
clipped (``HHO.m`` evaluates them unclipped); the last iteration's moves are evaluated.
"""

import numpy as np

from jerklib.optimizers.base import Strategy, levy

_NEAR, _FAR, _BESIEGE, _SOFT_DIVE, _HARD_DIVE = range(5)  # kind of move (explorations first)


class HHO(Strategy):
    """Harris hawks optimization with ``HHO.m``'s sequential hawks; see the module docstring.

    State per run r (arrays with a leading runs axis): the working positions ``_X`` (R, pop,
    dim; stored hawk-major, so that mean(X) adds contiguous rows, in the same order), where
    hawks moved in this iteration stay unclipped until evaluated, as in ``HHO.m``;
    their fitness ``_F`` (R, pop) from the last evaluation loop; the rabbit; and ``_loop``,
    ``HHO.m``'s loop as a generator paused at its next ask (``_asking``; None once done).
    """

    name = "hho"
    defaults = {}

    def _setup(self, X, F):
        R, m, d = self.runs, self.pop, self.dim
        self._X, self._F = X.transpose(1, 0, 2).copy().transpose(1, 0, 2), F.copy()  # hawk-major
        self._rab_f, self._rab_x = np.full(R, np.inf), np.zeros((R, d))  # HHO.m's rabbit
        self._scan_rabbit(np.arange(R), X, F)
        # evaluations of a run under budget="evaluations" (no cap under "iterations")
        self._cap = m * (self.iters + 1) if self.budget == "evaluations" else np.iinfo(int).max
        # the iteration's draws of each run, and what follows from them: E0, q, r, J, r1, r2,
        # r3, r4 of each hawk; X_rand's row in X's hawk-major storage; the part of each move
        # that needs no other hawk; Z - Y = S * Levy
        self._u, self._idx = np.zeros((R, m, 8)), np.zeros((R, m), dtype=int)
        self._E, (self._lb, self._wide) = np.zeros((R, m)), self._box()  # wide: ub - lb
        self._fixed, self._step_z = np.zeros((R, m, d)), np.zeros((R, m, d))
        self._loop = self._iterations()
        self._asking = next(self._loop)

    def _scan_rabbit(self, runs, X, F):
        """``if fitness < Rabbit_Energy`` over the hawks X (n, k, dim), F (n, k) in order."""
        j, k = np.argmin(F, axis=1), np.arange(runs.size)
        up = F[k, j] < self._rab_f[runs]
        self._rab_f[runs[up]], self._rab_x[runs[up]] = F[k[up], j[up]], X[k[up], j[up]]

    # -- the moves --------------------------------------------------------------------------
    def _begin_moves(self, runs):
        """Draw the iteration's numbers of `runs` and precompute what needs no other hawk.

        `_fixed` holds, per hawk: the besiege move; a soft dive's Y; a hard dive's J X_rabbit;
        for an exploration near a random hawk ``2 r2 X``; for one on a random tree
        ``r3 (lb + r4 (ub - lb))``. `_is` marks per hawk of each run (False in the other runs)
        an exploration near a random hawk, one on a random tree, a hard dive, a move kept
        unevaluated (no dive), a dive."""
        m, d = self.pop, self.dim
        US, N = np.empty((runs.size, m * (8 + d))), np.empty((runs.size, m, 2, d))
        for k, r in enumerate(runs.tolist()):  # u then S (one call, the same numbers), N, idx
            self._rngs[r].random(out=US[k]), self._rngs[r].standard_normal(out=N[k])
            self._idx[r] = self._rngs[r].integers(0, m, m) * self.runs + r  # row of X_rand
        u, S = US[:, :8 * m].reshape(-1, m, 8), US[:, 8 * m:].reshape(-1, m, d)
        s = ((self._nfev[runs] - m) / (self._cap - m) if self.budget == "evaluations"
             else self._nhist[runs] / self.iters)  # iterations done: one history entry each
        self._u[runs], self._E[runs] = u, (E := (2 * (1 - s))[:, None] * (2 * u[..., 0] - 1))
        aE, q, r, J = np.abs(E), u[..., 1], u[..., 2], 2 * (1 - u[..., 3])
        kind = np.where(aE >= 1, np.where(q < 0.5, _NEAR, _FAR),
                        np.where(r >= 0.5, _BESIEGE, np.where(aE < 0.5, _HARD_DIVE, _SOFT_DIVE)))
        kinds = [kind == c for c in (_NEAR, _FAR, _HARD_DIVE)] + [kind <= _BESIEGE, kind > _BESIEGE]
        self._is = np.zeros((5, self.runs, m), bool)
        self._is[:, runs] = kinds
        self._present = self._is.any(axis=1).T.tolist()  # per hawk: each kind in some run
        rr, hh = np.nonzero(kinds[4])  # the dives' Z - Y = S * Levy(dim)
        self._step_z[runs[rr], hh] = S[rr, hh] * levy(N[rr, hh, 0], N[rr, hh, 1])
        X, rab = self._X[runs], self._rab_x[runs][:, None]
        lb, wide = self._lb[runs], self._wide[runs]
        besiege, hard = kind == _BESIEGE, aE < 0.5  # a hard besiege: a soft dive's move, J = 1
        jb = np.where(besiege & hard, 1, J)[..., None] * rab  # J X_rabbit
        dev = E[..., None] * np.abs(jb - X)  # E |J X_rabbit - X|
        self._fixed[runs] = np.select(  # the rest: a soft dive, a hard besiege
            [c[..., None] for c in kinds[:3] + [besiege & ~hard]],
            [2 * u[..., 5:6] * X, u[..., 6:7] * (wide * u[..., 7:8] + lb), jb, (rab - X) - dev],
            rab - dev)

    def _iterations(self):
        """``HHO.m``'s loop over the runs at once, hawk by hawk: yields each ask's points."""
        m, X, rab = self.pop, self._X, self._rab_x  # the rabbit: updated in place
        flat = X.transpose(1, 0, 2).reshape(-1, self.dim)  # a view; hawk i of run r: row i R + r
        live = np.ones(self.runs, bool)
        while live.any():
            self._begin_moves(np.flatnonzero(live))
            for i, (near, far, hard, _, dives) in enumerate(self._present):  # hawk i of every
                new, kinds = self._fixed[:, i], self._is[..., i, None]  # run, seeing those moved
                if near:
                    x_rand = flat.take(self._idx[:, i], axis=0)
                    np.copyto(new, x_rand - self._u[:, i, 4:5] * np.abs(x_rand - new),
                              where=kinds[0])
                mean = np.add.reduce(X, axis=1) / m if far or hard else None
                if far:
                    np.copyto(new, (rab - mean) - new, where=kinds[1])
                if hard:
                    np.copyto(new, rab - self._E[:, i, None] * np.abs(new - mean), where=kinds[2])
                np.copyto(X[:, i], new, where=kinds[3])
                if dives:
                    yield from self._dive(i, kinds[4, :, 0], new)
                    if self.budget == "evaluations" and (self._nfev >= self._cap).any():
                        live &= self._nfev < self._cap
                        self._is[:, ~live] = False
                        self._present[:] = self._is.any(axis=1).T.tolist()  # read by the loop
            if not live.any():  # the budget ran out in the moves
                return
            e = np.flatnonzero(live)  # the evaluation loop (truncated: the rest inf), the rabbit
            F = yield from self._ask(X, np.where(live, self._cap - self._nfev, 0))
            self._count(X, F, np.add.reduce(self._ks >= 0, axis=1))
            self._F[e] = F[e]
            self._scan_rabbit(e, X[e], F[e])
            if self.budget == "iterations":
                self._record(e)
                live &= self._nhist < self.iters
            live &= self._nfev < self._cap

    def _dive(self, i, dive, Y):
        """Hawk i's rapid dive in the runs `dive`: Y, and Z = Y + S Levy(dim) if Y is not
        better than the hawk (a batch asks for both at once); the first better one is kept."""
        P = np.empty((self.runs, 2, self.dim))  # Y and Z, clipped when asked
        P[:, 0], P[:, 1] = Y, Y + self._step_z[:, i]
        f, left, k = self._F[:, i], self._cap - self._nfev, 2 if self.batched else 1
        F = yield from self._ask(P, n := np.minimum(dive * k, left))
        y = F[:, 0] < f
        F[y, 1] = np.inf  # Z is not used once Y is kept
        self._count(P, F, np.minimum(n, 2 - y))
        if not self.batched and (again := dive & ~y & (left > 1)).any():  # a single run's Z
            F[:, 1:] = yield from self._ask(P[:, 1:], again.astype(int))
            self._count(P[:, 1:], F[:, 1:], again)
        np.copyto(self._X[:, i], P[:, 0], where=y[:, None])
        np.copyto(self._X[:, i], P[:, 1], where=F[:, 1:] < f[:, None])

    # -- ask / tell ---------------------------------------------------------------------------
    def _ask(self, P, n):
        """Yield the first n[r] of the points P (R, k, dim) of each run r for evaluation (the
        rest padding); P takes the points as asked (clipped). Returns their values (R, k), inf
        on padding."""
        cols = np.arange(min(max(n.tolist()), P.shape[1]))
        self._ks = np.where(cols < n[:, None], self._nfev[:, None] + cols, -1)
        P[:, :cols.size], F = yield P[:, :cols.size]
        F[self._ks < 0], pad = np.inf, P.shape[1] - cols.size  # F: tell's own copy
        return np.concatenate([F, np.full((self.runs, pad), np.inf)], axis=1) if pad else F

    def _count(self, X, F, used):
        """Take the first used[r] evaluations of each run r of the points X (R, k, dim), values
        F (R, k) (inf where not used): best so far, nfev and, under budget="evaluations", an
        entry after every pop of them."""
        n0, before = self._nfev, self._best_f
        self._improve(X, F)
        self._nfev = n0 + used
        if self.budget == "iterations":
            return
        thr = self.pop * (self._nhist + 2)
        if (c := np.flatnonzero((n0 < thr) & (self._nfev >= thr))).size:
            first = np.minimum.accumulate(F[c], axis=1)[np.arange(c.size), thr[c] - n0[c] - 1]
            self._record(c, np.minimum(before[c], first))

    def _propose(self, step):
        return self._asking

    def _numbers(self):
        return super()._numbers() if self._F is None else self._ks

    def _told(self, X, F):
        try:
            self._asking = self._loop.send((X, F))
        except StopIteration:
            self._asking = None

    @property
    def done(self) -> bool:
        """True once every run has finished."""
        return self._X is not None and self._asking is None
