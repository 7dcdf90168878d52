"""Tests of jerklib.optimizers: convergence, reproducibility, batching, bounds, NaN, errors."""

import numpy as np
import pytest

import jerklib
from jerklib.errors import InputError, JerklibError
from jerklib.experiments import functions
from jerklib.optimizers import ALGORITHMS, iwoa, minimize, minimize_runs
from jerklib.optimizers.iwoa_pso import crossover
from jerklib.optimizers.woa import whale_step

NAMES = list(ALGORITHMS)
LO30, HI30 = -100 * np.ones(30), 100 * np.ones(30)


def sphere(X):
    """F1, minimum 0 at the origin."""
    return np.sum(X**2, axis=1)


def camel(X):
    """Six-hump camel back (F16), minimum -1.0316284535 at (+-0.0898, -+0.7126)."""
    x, y = X[:, 0], X[:, 1]
    return 4 * x**2 - 2.1 * x**4 + x**6 / 3 + x * y - 4 * y**2 + 4 * y**4


@pytest.fixture(scope="module")
def sphere_runs():
    # seeds 0..2 of every algorithm on the 30-D sphere, pop 30, 500 iterations
    return {a: minimize_runs(sphere, LO30, HI30, a, seeds=(0, 1, 2)) for a in NAMES}


@pytest.mark.parametrize("algorithm,tol", [
    ("woa", 1e-20), ("iwoa", 1e-20), ("gwo", 1e-20), ("hho", 1e-20),
    # Not 1e-20: S1 is an IWOA of 15 whales (alone ~1e-20 at best) and crossing
    # it with the PSO half (alone ~1e-2) costs ~4 orders; seeds 0..9 end at 8e-15 at worst.
    # Eq. (20) as printed, no bug: see the iwoa_pso docstring, and test_w_ref_reading.
    ("iwoa-pso", 1e-13),
    ("mpa", 1e-18),  # 500 MPA.m iterations (1000 population evaluations)
    ("pso", 1e-1),  # PSO.m's Vmax = 6 and w_min = 0.2; see test_pso_reference_settings
])
def test_sphere_convergence(sphere_runs, algorithm, tol):
    steps = 500 * ALGORITHMS[algorithm].steps_per_iteration  # MPA.m: two per iteration
    for r in sphere_runs[algorithm]:
        assert r.fun < tol, (algorithm, r.seed, r.fun)
        assert r.fun == r.history[-1] and np.all(np.diff(r.history) <= 0)
        assert len(r.history) == 500 and r.nit == 500
        if algorithm == "hho":  # HHO.m: pop per iteration plus one or two per rapid dive
            assert 30 * 501 < r.nfev < 30 * 501 + 2 * 30 * 500
        else:
            assert r.nfev == 30 * (steps + 1)


@pytest.mark.parametrize("algorithm", NAMES)
def test_evaluation_budget(algorithm):
    # budget="evaluations": pop * (iters + 1) evaluations for every algorithm
    r = minimize(sphere, LO30[:4], HI30[:4], algorithm, pop=8, iters=30, seed=0,
                 budget="evaluations")
    assert r.nfev == 8 * 31 and len(r.history) == 30 and r.budget == "evaluations"


def test_hho_counts_what_it_evaluates():
    # nfev is the rows a single run asked for; under budget="evaluations" exactly
    # pop * (iters + 1), and history[k] is the best of the first pop * (k + 2) values
    seen = []

    def f(X):
        F = camel(X[:, :2]) + X[:, 2] ** 2
        seen.extend(F)
        return F

    lo, hi = [-3, -2, -1], [3, 2, 1]
    r = minimize(f, lo, hi, "hho", pop=7, iters=25, seed=5)
    assert r.nfev == len(seen) > 7 * 26
    seen.clear()
    r = minimize(f, lo, hi, "hho", pop=7, iters=25, seed=5, budget="evaluations")
    assert r.nfev == len(seen) == 7 * 26 and len(r.history) == 25
    assert np.array_equal(r.history, [min(seen[:7 * (k + 2)]) for k in range(25)])
    runs = minimize_runs(f, lo, hi, "hho", pop=7, iters=25, seeds=range(4),
                         budget="evaluations")
    assert [q.nfev for q in runs] == [7 * 26] * 4 and runs[1].fun == minimize(
        f, lo, hi, "hho", pop=7, iters=25, seed=1, budget="evaluations").fun


@pytest.mark.parametrize("dives_only", [False, True])
@pytest.mark.parametrize("budget", ["iterations", "evaluations"])
@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf, 1e300, -1e300])
def test_hho_hostile_values(budget, value, dives_only):
    # every value, or every dive point's value, NaN / +-inf / +-1e300: the run finishes, its
    # best is finite unless every value is non-finite, and nothing leaves the box
    lo, hi = [0, -1], [1, 2]
    asked = []

    def f(X):
        asked.append(X)
        return np.full(len(X), value) if not dives_only or len(X) == 1 else sphere(X)

    r = minimize(f, lo, hi, "hho", pop=5, iters=12, seed=3, budget=budget)
    P = np.concatenate(asked)
    assert np.all((P >= lo) & (P <= hi)) and np.all((r.x >= lo) & (r.x <= hi))
    assert len(r.history) == 12 and r.nfev == len(P)
    assert (r.fun == np.inf) == (not dives_only and not np.isfinite(value))


def test_hho_tell_checks_the_asked_shape():
    s = ALGORITHMS["hho"]([-1, -1], [1, 1], pop=6, iters=50, seed=0)
    s.tell(sphere(s.ask()))
    while s.ask().shape[0] == 6:  # until a rapid dive asks for one point
        s.tell(sphere(s.ask()))
    with pytest.raises(InputError, match=r"expected \(1,\)"):
        s.tell(np.zeros(6))
    s.tell(np.zeros(1))


def test_mpa_budgets():
    # 2 x 250 steps of budget="evaluations" are MPA.m's 250 iterations, i.e. budget="iterations"
    # with iters = 250: the same draws, the same run
    a = minimize(sphere, LO30, HI30, "mpa", iters=250, seed=3)
    b = minimize(sphere, LO30, HI30, "mpa", iters=500, seed=3, budget="evaluations")
    assert a.nfev == b.nfev == 30 * 501 and a.fun == b.fun
    assert np.array_equal(a.history, b.history[1::2])


def test_pso_reference_settings():
    # Mirjalili's PSO.m settings, the defaults (w_min = 0.2, Vmax = 6, 0.03 of [-100, 100]):
    # the GWO paper's F1 mean 1.36e-4, which the paper's Table 4 reprints; Table 3's
    # w_min = 0.4 stops two orders higher
    ref = [r.fun for r in minimize_runs(sphere, LO30, HI30, "pso", seeds=range(5))]
    table3 = [r.fun for r in minimize_runs(sphere, LO30, HI30, "pso", seeds=range(5), w_min=0.4)]
    assert np.median(ref) < 1e-3 < np.median(table3)


@pytest.mark.parametrize("algorithm", NAMES)
def test_six_hump_camel(algorithm):
    rs = minimize_runs(camel, [-5, -5], [5, 5], algorithm, pop=30, iters=500, seeds=range(10))
    hits = sum(abs(r.fun - (-1.0316284535)) < 1e-4 for r in rs)
    assert hits >= 8, [r.fun for r in rs]


@pytest.mark.parametrize("algorithm", NAMES)
def test_reproducible_and_seed_kinds(algorithm):
    a = minimize(sphere, LO30[:5], HI30[:5], algorithm, pop=8, iters=20, seed=3)
    b = minimize(sphere, LO30[:5], HI30[:5], algorithm, pop=8, iters=20, seed=3)
    c = minimize(sphere, LO30[:5], HI30[:5], algorithm, pop=8, iters=20,
                 seed=np.random.default_rng(3))
    d = minimize(sphere, LO30[:5], HI30[:5], algorithm, pop=8, iters=20,
                 seed=np.random.SeedSequence(3))
    e = minimize(sphere, LO30[:5], HI30[:5], algorithm, pop=8, iters=20, seed=4)
    assert np.array_equal(a.x, b.x) and np.array_equal(a.history, b.history)
    assert np.array_equal(a.history, c.history)
    assert d.fun == d.history[-1]
    assert not np.array_equal(a.history, e.history)


@pytest.mark.parametrize("algorithm", NAMES)
def test_minimize_equals_manual_loop(algorithm):
    lo, hi = [-3, 0, 1], [2, 5, 1.5]
    def camel_plus(X):
        return camel(X) + X[:, 2]

    res = minimize(camel_plus, lo, hi, algorithm, pop=10, iters=15, seed=7)
    s = ALGORITHMS[algorithm](lo, hi, pop=10, iters=15, seed=7)
    if algorithm == "hho":  # the population, or one rapid dive's point
        rows = 0
        while not s.done:
            X = s.ask()
            assert X.shape in ((10, 3), (1, 3))
            s.tell(camel_plus(X))
            rows += len(X)
        assert np.array_equal(res.x, s.best_x) and res.fun == s.best_f
        assert np.array_equal(res.history, s.results()[0].history) and res.nfev == rows
        return
    per = s.steps_per_iteration  # evaluations of the population per iteration
    hist = []
    for _ in range(1 + 15 * per):
        X = s.ask()
        assert X.shape == (10, 3)
        s.tell(camel_plus(X))
        hist.append(s.best_f)
    assert s.done and s.steps == 15 * per
    assert np.array_equal(res.x, s.best_x) and res.fun == s.best_f
    assert np.array_equal(res.history, hist[per::per])


@pytest.mark.parametrize("algorithm", NAMES)
def test_minimize_runs_equals_separate_runs(algorithm):
    seeds = [0, 5, np.random.SeedSequence(11)]
    lo, hi = -5 * np.ones(6), 10 * np.ones(6)
    calls = []

    def f(X):
        calls.append(X.shape)
        return sphere(X - 1) + np.cos(X[:, 0])

    batch = minimize_runs(f, lo, hi, algorithm, pop=12, iters=40, seeds=seeds)
    n = len(calls)
    assert calls[0] == (36, 6) and all(m <= 36 for m, _ in calls)
    if algorithm != "hho":
        assert n == 1 + 40 * ALGORITHMS[algorithm].steps_per_iteration
    else:  # HHO: per iteration, one call per hawk that dives in some run (Y with Z) and the loop
        assert 1 + 40 < n <= 1 + 40 * (12 + 1)
    for seed, rb in zip(seeds, batch, strict=True):
        r1 = minimize(f, lo, hi, algorithm, pop=12, iters=40, seed=seed)
        assert np.array_equal(r1.x, rb.x) and r1.fun == rb.fun
        assert np.array_equal(r1.history, rb.history) and r1.nfev == rb.nfev


@pytest.mark.parametrize("budget", ["iterations", "evaluations"])
@pytest.mark.parametrize("algorithm", NAMES)
def test_a_box_per_run_equals_separate_runs(algorithm, budget):
    seeds, shift = [0, 5, 9], np.array([[0.0], [3.0], [-40.0]])
    lo = -5 + shift * np.ones(6)  # (3, 6): run r's box in row r
    hi = lo + 15 + np.abs(shift)

    def f(X):
        return sphere(X - 1) + np.cos(X[:, 0])

    batch = minimize_runs(f, lo, hi, algorithm, pop=12, iters=30, seeds=seeds, budget=budget)
    for r, (seed, rb) in enumerate(zip(seeds, batch, strict=True)):
        r1 = minimize(f, lo[r], hi[r], algorithm, pop=12, iters=30, seed=seed, budget=budget)
        assert np.array_equal(r1.x, rb.x) and np.array_equal(r1.history, rb.history)
        assert np.all(rb.x >= lo[r]) and np.all(rb.x <= hi[r])


@pytest.mark.parametrize("box,match", [
    (([[0, 0]] * 3, [[1, 1]] * 3), r"shape \(dim,\) or, a box per run, \(2, dim\)"),
    (([[0, 0], [0, 2]], [[1, 1]] * 2), r"lower\[1, 1\] = 2 is not below upper\[1, 1\] = 1"),
    (([[[0, 0]]] * 2, [[[1, 1]]] * 2), "shape"),
    (([[0, 0], [0, np.nan]], [[1, 1]] * 2), r"lower\[1, 1\] is not finite \(nan\)"),
    (([[0, 0]] * 2, [[1, 1], [np.inf, 1]]), r"upper\[1, 0\] is not finite \(inf\)"),
    (([[0, 0]] * 2, [[1, 1], ["x", 1]]), "upper must contain only numbers"),
    (([[0, 0]] * 2, np.ones((2, 10**6))), r"upper has shape \(2, 1000000\)"),
])
def test_a_box_per_run_is_checked(box, match):
    with pytest.raises(InputError, match=match):
        minimize_runs(sphere, *box, "woa", pop=4, iters=2, seeds=[0, 1])
    with pytest.raises(InputError, match=r"expected two arrays of shape \(dim,\)$"):
        minimize(sphere, [[0, 0]], [[1, 1]], "woa", pop=4, iters=2)


@pytest.mark.parametrize("algorithm", NAMES)
def test_points_inside_bounds(algorithm):
    lo, hi = np.array([-1.0, 2.0, 10.0]), np.array([1.0, 2.5, 11.0])
    seen = []

    def f(X):  # optimum outside the box pushes agents onto the walls
        seen.append(X.copy())
        return np.sum((X - 20) ** 2, axis=1) * np.where(X[:, 0] > 0, 1.0, -1.0)

    minimize(f, lo, hi, algorithm, pop=8, iters=60, seed=1)
    P = np.concatenate(seen)
    assert np.all(P >= lo) and np.all(P <= hi) and np.all(np.isfinite(P))


@pytest.mark.parametrize("algorithm", NAMES)
def test_nan_and_inf_never_best(algorithm):
    def f(X):
        v = sphere(X)
        v[X[:, 0] < 0] = np.nan  # half the box is undefined
        v[X[:, 1] < -2] = -np.inf
        return v

    r = minimize(f, [-5, -5], [5, 5], algorithm, pop=10, iters=30, seed=2)
    assert np.isfinite(r.fun) and r.x[0] >= 0 and r.x[1] >= -2
    assert np.all(np.isfinite(r.history))


def test_all_nan_keeps_inf():
    r = minimize(lambda X: np.full(len(X), np.nan), [0, 0], [1, 1], "woa", pop=4, iters=3)
    assert r.fun == np.inf and np.all((r.x >= 0) & (r.x <= 1))


def test_schedules_end_points():
    assert iwoa.threshold(0, 500) == 1.0
    assert iwoa.threshold(500, 500) == pytest.approx(0.0, abs=1e-15)
    assert iwoa.inertia(0, 500, 0.4) == 1.0
    assert iwoa.inertia(500, 500, 0.4) == pytest.approx(np.exp(-1), rel=1e-15)
    t = np.arange(501)
    assert np.all(np.diff(iwoa.threshold(t, 500)) < 0)
    assert np.all(np.diff(iwoa.inertia(t, 500)) < 0)


def test_public_api_and_strategy_view():
    assert jerklib.minimize is minimize
    assert set(NAMES) == {"iwoa-pso", "iwoa", "woa", "pso", "gwo", "mpa", "hho"}
    s = ALGORITHMS["woa"]([-1, -1], [1, 1], pop=6, iters=2, seed=0)
    X0 = s.ask()
    assert np.array_equal(s.ask(), X0)  # asking twice gives the same points
    s.tell(sphere(X0))
    assert s.population.shape == (6, 2) and s.best_x.shape == (2,)
    assert isinstance(s.best_f, float)


@pytest.mark.parametrize("kwargs,match", [
    (dict(lower=[0, 1], upper=[1, 1]), r"lower\[1\]"),
    (dict(lower=[0, 0], upper=[1, 1, 1]), "shape"),
    (dict(lower=[], upper=[]), "upper has shape"),
    (dict(lower=[0, np.nan]), r"lower\[1\] is not finite"),
    (dict(upper=["1", 1]), "upper must contain only numbers"),
    (dict(pop=1), "pop"),
    (dict(iters=0), "iters"),
    (dict(algorithm="iwoa-pso", pop=7), "even pop >= 4"),
    (dict(algorithm="iwoa-pso", pop=2), "pop"),
    (dict(algorithm="sa"), "valid: iwoa-pso, iwoa, woa, pso, gwo, mpa, hho"),
    (dict(algorithm="woa", kk=0.4), "unknown parameter.*kk.*valid: b"),
    (dict(algorithm="iwoa", c1=2), "valid: k, b"),
    (dict(algorithm="iwoa", w_ref=0.5), "w_ref = 0.5 must be 0"),
    (dict(algorithm="iwoa-pso", w_ref=2), "w_ref = 2 must be 0"),
    (dict(fun=3), "callable"),
    (dict(fun=lambda X: np.zeros((len(X), 1))), r"shape \(4, 1\)"),
    (dict(fun=lambda X: np.zeros(3)), "expected"),
    (dict(budget="time"), "budget = 'time'; valid: iterations, evaluations"),
    (dict(budget=None), "budget = None; valid"),
])
def test_bad_arguments(kwargs, match):
    args = dict(fun=sphere, lower=[0, 0], upper=[1, 1], algorithm="woa", pop=4, iters=2)
    args.update(kwargs)
    with pytest.raises(JerklibError, match=match):
        minimize(**args)
    assert issubclass(InputError, ValueError) and issubclass(InputError, JerklibError)


def test_tell_errors():
    s = ALGORITHMS["pso"]([0, 0], [1, 1], pop=4, iters=1, seed=0)
    with pytest.raises(JerklibError, match="before ask"):
        s.tell(np.zeros(4))
    s.ask()
    with pytest.raises(JerklibError, match=r"expected \(4,\)"):
        s.tell(np.zeros(5))
    s.tell(np.zeros(4))
    s.ask()
    s.tell(np.ones(4))
    assert s.done
    with pytest.raises(JerklibError, match="finished"):
        s.ask()


def _whale_loop(X, leader, a, a2, r, idx, threshold, w, b, w_ref):
    """Mirjalili's WOA.m update, agent by agent and dimension by dimension, with Eq. (20)'s w."""
    out = np.empty_like(X)
    for i in range(X.shape[0]):
        A = 2 * a * r[i, 0] - a
        C = 2 * r[i, 1]
        p = r[i, 2]
        l = (a2 - 1) * r[i, 3] + 1
        for j in range(X.shape[1]):
            if p < threshold:
                ref = X[idx[i, j], j] if abs(A) >= 1 else leader[j]
                D = abs(C * ref - X[i, j])
                out[i, j] = w * ref - A * D if w_ref else ref - w * A * D
            else:
                D = abs(leader[j] - X[i, j])
                curl = D * np.exp(b * l) * np.cos(2 * np.pi * l)
                out[i, j] = curl + w * leader[j] if w_ref else w * curl + leader[j]
    return out


@pytest.mark.parametrize("w_ref", [False, True])
@pytest.mark.parametrize("t", [0, 150, 499])
def test_whale_step_matches_reference_loop(t, w_ref):
    g = np.random.default_rng(t)
    R, m, dim, T = 2, 9, 5, 500
    X, leader = g.uniform(-5, 5, (R, m, dim)), g.uniform(-5, 5, (R, dim))
    r, idx = g.random((R, m, 4)), g.integers(0, m, (R, m, dim))
    a, a2 = 2 - 2 * t / T, -1 - t / T
    th, w = float(iwoa.threshold(t, T)), float(iwoa.inertia(t, T, 0.4))
    got = whale_step(X, leader, a, a2, r, idx, th, w, 1.0, w_ref)
    for k in range(R):  # every run uses its own leader and draws
        want = _whale_loop(X[k], leader[k], a, a2, r[k], idx[k], th, w, 1.0, w_ref)
        np.testing.assert_allclose(got[k], want, rtol=1e-13, atol=1e-13)


def test_crossover_eq21():
    g = np.random.default_rng(0)
    x, y = g.normal(size=(2, 3, 4)), g.normal(size=(2, 3, 4))
    u, r = np.array([[0.1, 0.5, 0.29], [0.9, 0.0, 0.3]]), g.random((2, 3))
    xn, yn = crossover(x, y, u, r, 0.3)
    go = u < 0.3
    np.testing.assert_allclose(xn + yn, x + y)  # arithmetic crossover keeps each pair's sum
    for k, i in zip(*np.nonzero(go), strict=True):
        np.testing.assert_allclose(xn[k, i], r[k, i] * y[k, i] + (1 - r[k, i]) * x[k, i])
    assert np.array_equal(xn[~go], x[~go]) and np.array_equal(yn[~go], y[~go])


def test_iwoa_pso_children_return_to_parent_slots():
    # same seed, so the same moves: P_c = 0 and P_c = 1 differ only in the S3 slots (the better
    # floor(pop/4) of S1 and of S2 by last fitness), and each crossed pair keeps its sum
    lo, hi = -5 * np.ones(4), 5 * np.ones(4)
    pop, h = 12, 3
    s0, s1 = (ALGORITHMS["iwoa-pso"](lo, hi, pop=pop, iters=5, seed=4, P_c=pc) for pc in (0, 1))
    F = sphere(s0.ask())  # the same initial population in both
    for s in (s0, s1):
        s.tell(sphere(s.ask()))
    S3 = np.concatenate([np.argsort(F[:6])[:h], np.argsort(F[6:])[:h] + 6])
    S3 = S3[np.argsort(F[S3])]  # paired by rank: (1st, 2nd), (3rd, 4th), ...
    X0, X1 = s0.ask(), s1.ask()
    changed = set(np.flatnonzero(np.any(X0 != X1, axis=1)))
    assert changed and changed <= set(S3)
    for i, j in zip(S3[0::2], S3[1::2], strict=True):
        np.testing.assert_allclose(X1[i] + X1[j], X0[i] + X0[j])


def test_pso_personal_bests_are_each_particles_best_point():
    # p_best_x, p_best_f (Eq. (6)'s p_i): per run and particle, the best point it was told about
    s = ALGORITHMS["pso"](-5 * np.ones(2), 5 * np.ones(2), pop=6, iters=8, seeds=[0, 1])
    assert s.p_best_x is None and s.p_best_f is None
    best_f, best_x = np.full((2, 6), np.inf), np.zeros((2, 6, 2))
    while not s.done:
        X = s.ask()
        F = np.sum(X**2, axis=-1)
        s.tell(F)
        b = F < best_f
        best_f[b], best_x[b] = F[b], X[b]
        np.testing.assert_array_equal(s.p_best_f, best_f)
        np.testing.assert_array_equal(s.p_best_x, best_x)
    np.testing.assert_array_equal(s.best_f, best_f.min(axis=1))


def test_iwoa_pso_personal_bests_follow_slots():
    # after crossovers change positions, each S2 slot's personal best is still the best point
    # that slot has been evaluated at (and the leader the best point so far)
    lo, hi = -5 * np.ones(3), 5 * np.ones(3)
    s = ALGORITHMS["iwoa-pso"](lo, hi, pop=8, iters=30, seed=1, P_c=1.0)
    best_f, best_x = np.full(8, np.inf), np.zeros((8, 3))
    while not s.done:
        X = s.ask()
        F = camel(X[:, :2]) + X[:, 2] ** 2
        s.tell(F)
        b = F < best_f
        best_f[b], best_x[b] = F[b], X[b]
        np.testing.assert_array_equal(s.p_best_f, best_f[4:])
        np.testing.assert_array_equal(s.p_best_x, best_x[4:])
        assert s.best_f == best_f.min()


def test_w_ref_reading():
    # w multiplying the reference whale (w X* - A D, ...) reproduces the paper's IWOA column
    # (F1 4.01e-282, F9 0); Eq. (20) as printed (w on the step) does not. That reading is an
    # origin bias: the same runs on a sphere shifted to x_i = 30 end far from 0.
    f1, f9 = functions.get("F1"), functions.get("F9")
    seeds = (0, 1, 2)
    wx1 = [r.fun for r in minimize_runs(f1, f1.lower, f1.upper, "iwoa", seeds=seeds, w_ref=1)]
    wx9 = [r.fun for r in minimize_runs(f9, f9.lower, f9.upper, "iwoa", seeds=seeds, w_ref=1)]
    eq9 = [r.fun for r in minimize_runs(f9, f9.lower, f9.upper, "iwoa", seeds=seeds)]
    assert max(wx1) < 1e-250 and max(wx9) == 0
    assert np.median(eq9) > 1  # Eq. (20) as printed: IWOA stalls on Rastrigin
    shifted = [r.fun for r in minimize_runs(lambda X: sphere(X - 30), LO30, HI30, "iwoa",
                                            seeds=seeds, w_ref=1)]
    assert min(shifted) > 1e-3


# --- every parameter, seed and size checked where it enters ---------------------------------

@pytest.mark.parametrize("algorithm,param", [
    (a, p) for a in NAMES for p in ALGORITHMS[a].defaults])
@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf, 10**400])
def test_non_finite_parameters_are_rejected(algorithm, param, value):
    with pytest.raises(InputError, match=rf"^{param} = .* is not a finite number$"):
        ALGORITHMS[algorithm]([0, 0], [1, 1], pop=4, iters=2, **{param: value})


@pytest.mark.parametrize("algorithm,param,value", [
    ("pso", "w_max", 2.0), ("pso", "w_min", -0.1), ("pso", "c1", 5), ("pso", "c2", -1),
    ("pso", "v_clamp", -0.5), ("pso", "v_clamp", 3), ("pso", "v_max", -6), ("iwoa", "k", 0),
    ("iwoa", "k", 1e9),
    ("woa", "b", -1), ("iwoa-pso", "P_c", 1.5), ("iwoa-pso", "k", -0.4), ("mpa", "FADs", 2),
    ("mpa", "P", -1),
])
def test_parameters_out_of_range_are_rejected(algorithm, param, value):
    with pytest.raises(InputError, match=rf"^{param} = .* is outside [\[(].*\] for {algorithm}$"):
        ALGORITHMS[algorithm]([0, 0], [1, 1], pop=4, iters=2, **{param: value})


@pytest.mark.parametrize("algorithm", ["iwoa", "iwoa-pso"])
def test_w_ref_is_checked_where_it_enters(algorithm):
    # the case file and the bench sweep check parameters with check_param alone
    cls = ALGORITHMS[algorithm]
    with pytest.raises(InputError, match=rf"^\[optimizer\] w_ref = 0.5 must be 0 or 1 for "
                                         rf"{algorithm}$"):
        cls.check_param("w_ref", 0.5, "[optimizer] w_ref")
    assert cls.check_param("w_ref", 1) == 1.0


def test_seeds_any_iterable_but_not_empty():
    runs = minimize_runs(sphere, [0, 0], [1, 1], "woa", pop=4, iters=2, seeds=iter([3, 4]))
    assert [r.seed for r in runs] == [3, 4]
    assert runs[1].fun == minimize(sphere, [0, 0], [1, 1], "woa", pop=4, iters=2, seed=4).fun
    for bad, match in (([], r"len\(seeds\)\) = 0 is too small"), (5, "seeds must be a sequence"),
                       ("01", "seeds must be a sequence")):
        with pytest.raises(InputError, match=match):
            minimize_runs(sphere, [0, 0], [1, 1], "woa", pop=4, iters=2, seeds=bad)


@pytest.mark.parametrize("value", [True, "0.5", None, [0.5]])
def test_parameters_must_be_numbers(value):
    with pytest.raises(InputError, match="^w_max must be a number"):
        ALGORITHMS["pso"]([0, 0], [1, 1], pop=4, iters=2, w_max=value)


def test_defaults_lie_in_their_ranges():
    for cls in ALGORITHMS.values():
        assert set(cls.ranges) <= set(cls.defaults)
        for k, v in cls.defaults.items():
            assert cls.check_param(k, v) == v


@pytest.mark.parametrize("seed", [-1, 1.5, True, np.float64(3), "3", 2**63, 10**400, [1, 2]])
def test_bad_seeds_are_one_line_input_errors(seed):
    with pytest.raises(InputError, match=r"^seed must be an integer in \[0, 2\*\*63 - 1\]"):
        minimize(sphere, [0, 0], [1, 1], "woa", pop=4, iters=2, seed=seed)
    with pytest.raises(InputError, match=r"^seeds\[1\] must be an integer"):
        minimize_runs(sphere, [0, 0], [1, 1], "woa", pop=4, iters=2, seeds=[0, seed])


def test_good_seed_kinds_are_accepted():
    for seed in (0, 2**63 - 1, np.int64(5), np.uint64(7), None, np.random.SeedSequence(1),
                 np.random.default_rng(2)):
        minimize(sphere, [0, 0], [1, 1], "woa", pop=4, iters=2, seed=seed)


@pytest.mark.parametrize("kwargs,match", [
    (dict(pop=10**8), r"^pop = 100000000 exceeds the cap of 1000000 \(jerklib.input_caps"),
    (dict(iters=10**12), r"^iters = 1000000000000 exceeds the cap"),
    (dict(pop=10**6, lower=-np.ones(60), upper=np.ones(60), iters=5),
     r"^1 run\(s\) of pop = 1000000 x 60 variables over iters = 5 needs about 7.15 GiB; the "
     r"cap is 4 GiB \(jerklib.input_caps.MEMORY_CAP\)$"),
    (dict(iters=9_000_000, seeds=range(100)), r"needs about .* GiB; the cap is"),
    (dict(seeds=range(10**8)), r"^runs \(len\(seeds\)\) = 100000000 exceeds the cap"),
])
def test_sizes_are_capped_before_allocating(kwargs, match):
    args = dict(lower=LO30, upper=HI30, pop=30, iters=10)
    args.update(kwargs)
    with pytest.raises(InputError, match=match):
        ALGORITHMS["woa"](**args)
