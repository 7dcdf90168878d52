"""jerklib's peers against loop-per-agent transcriptions of their authors' codes.

The transcriptions are in ``optimizer_oracles.py``. GWO, PSO, MPA and HHO draw their random
numbers in the reference codes' order, so a run equals its transcription bit for bit (HHO with
the transcription's ``clip_dives``: jerklib clips the dive points Y and Z, ``HHO.m`` does not).
WOA.m updates whales one after the other (a later whale sees the new position of an earlier
one), which the vectorized update does not, so it is compared in distribution: 20 seeds each,
Mann-Whitney rank-sum on the final values of F1, F9, F10, F12, F21, for all five algorithms
(HHO against the literal, unclipped transcription).
"""

import numpy as np
import pytest
from optimizer_oracles import ORACLES
from scipy.stats import mannwhitneyu

from jerklib.experiments import functions
from jerklib.optimizers import minimize_runs
from jerklib.optimizers.gwo import update_leaders

ALIGNED = ("gwo", "pso", "mpa", "hho")
DISTRIBUTION_FUNCTIONS = ("F1", "F9", "F10", "F12", "F21")
P_MIN = 1e-3
"""A rank-sum p-value below this is a different distribution."""
SEEDS, ORACLE_SEEDS = tuple(range(20)), tuple(range(1000, 1020))


@pytest.mark.parametrize("algorithm", ALIGNED)
@pytest.mark.parametrize("function,pop", [("F1", 10), ("F9", 7), ("F12", 10), ("F21", 9)])
def test_equals_transcription_bit_for_bit(algorithm, function, pop):
    f = functions.get(function)
    seeds = (0, 1, 2)
    extra = {"clip_dives": True} if algorithm == "hho" else {}
    best, history = ORACLES[algorithm](f, f.lower, f.upper, pop, 60, seeds, **extra)
    runs = minimize_runs(f, f.lower, f.upper, algorithm, pop=pop, iters=60, seeds=seeds)
    assert np.array_equal(best, [r.fun for r in runs])
    assert np.array_equal(history, np.array([r.history for r in runs]))


def _scan(LF, LX, F, X):
    """GWO.m's leader loop, scalar, for one run."""
    (a, b, d), (pa, pb, pd) = LF, LX
    for f, x in zip(F, X, strict=True):
        if f < a:
            a, pa = f, x
        if f > a and f < b:
            b, pb = f, x
        if f > a and f > b and f < d:
            d, pd = f, x
    return [a, b, d], [pa, pb, pd]


def test_update_leaders_is_the_scan():
    g = np.random.default_rng(0)
    for _ in range(200):  # small integers: many ties, inf starts, carried-over leaders
        m = int(g.integers(1, 9))
        F = g.integers(0, 6, (4, m)).astype(float)
        F[g.random(F.shape) < 0.1] = np.inf
        X = g.normal(size=(4, m, 2))
        LF = np.sort(np.where(g.random((4, 3)) < 0.5, np.inf, g.integers(0, 6, (4, 3))), axis=1)
        LX = g.normal(size=(4, 3, 2))
        got_f, got_x = update_leaders(LF, LX, F, X)
        for r in range(4):
            want_f, want_x = _scan(LF[r], LX[r], F[r], X[r])
            assert np.array_equal(got_f[r], want_f)
            assert np.array_equal(got_x[r], np.array(want_x))


def finals(algorithm, function):
    """Final values of 20 runs of jerklib's algorithm and of the transcription (other seeds)."""
    f = functions.get(function)
    ours = [r.fun for r in minimize_runs(f, f.lower, f.upper, algorithm, pop=30, iters=500,
                                         seeds=SEEDS)]
    theirs, _ = ORACLES[algorithm](f, f.lower, f.upper, 30, 500, ORACLE_SEEDS)
    return np.array(ours), theirs


def rank_sum_p(a, b) -> float:
    """Two-sided Mann-Whitney p-value; 1 when every value is the same (both reach 0 exactly)."""
    if np.all(a == a[0]) and np.all(b == a[0]):
        return 1.0
    return float(mannwhitneyu(a, b).pvalue)


@pytest.mark.parametrize("function", DISTRIBUTION_FUNCTIONS)
@pytest.mark.parametrize("algorithm", ["gwo", "pso", "mpa", "woa", "hho"])
def test_same_distribution_as_transcription(algorithm, function):
    ours, theirs = finals(algorithm, function)
    p = rank_sum_p(ours, theirs)
    assert p > P_MIN, (algorithm, function, p, np.median(ours), np.median(theirs))
