"""Exact gradients of the spline's figures with respect to the intervals, against finite
differences (``Interpolator.segment_maxima_gradients``, ``coefficient_gradients``)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import jerklib
from jerklib.paper import TABLE10_AFTER, TABLE10_BEFORE
from jerklib.spline import Interpolator, MetricsGradient

FIGURES = ("max_velocity", "max_acceleration", "max_jerk", "jerk_squared_integral")
RTOL = 1e-5


def reference_figures(ip, H):
    """Per-segment maxima (B, n, N) found independently of ``segment_maxima``: the roots of
    the next derivative from companion-matrix eigenvalues, Newton-polished, and both ends; and
    the jerk integrals (B, N) of ``metrics``.

    (``segment_maxima``'s closed-form cubic roots can be off by 1e-3 where the acceleration
    cubic is nearly a quadratic, which moves |q'|'s maximum by about 1e-7 relative: harmless
    for the figure, not for a finite difference with a step of 1e-7.)
    """
    c = ip.coefficients(H)  # (6, B, n, N)
    cu = c * (H[None, :, :, None] ** np.arange(6)[:, None, None, None])
    out = {}
    for g, f in ((1, "max_velocity"), (2, "max_acceleration"), (3, "max_jerk")):
        k = np.arange(g, 6)
        poly = cu[g:] * np.array([np.prod(np.arange(j - g + 1, j + 1)) for j in k])[:, None,
                                                                                     None, None]
        dpoly = poly[1:] * np.arange(1, len(poly))[:, None, None, None]
        ddpoly = dpoly[1:] * np.arange(1, len(dpoly))[:, None, None, None]
        lead = np.where(np.abs(dpoly[-1]) > 1e-300, dpoly[-1], 1e-300)
        d = len(dpoly) - 1
        comp = np.zeros(dpoly.shape[1:] + (d, d))
        comp[..., 1:, :-1] = np.eye(d - 1)
        comp[..., :, -1] = -np.moveaxis(dpoly[:-1] / lead, 0, -1)
        u = np.moveaxis(np.linalg.eigvals(comp).real, -1, 0)
        u = np.clip(np.nan_to_num(u, nan=0.0, posinf=1.0, neginf=0.0), -1, 2)
        with np.errstate(all="ignore"):
            for _ in range(4):
                step = np.polynomial.polynomial.polyval(u, dpoly, tensor=False) \
                    / np.polynomial.polynomial.polyval(u, ddpoly, tensor=False) \
                    if len(ddpoly) else 0 * u
                new = u - step
                u = np.where(np.isfinite(new) & (np.abs(step) < 0.5), new, u)
        u = np.concatenate([np.clip(u, 0, 1), np.zeros((1,) + u.shape[1:]),
                            np.ones((1,) + u.shape[1:])])
        val = np.abs(np.polynomial.polynomial.polyval(u, poly[:, None], tensor=False))
        out[f] = val.max(axis=0) * H[:, :, None] ** -float(g)
    out["jerk_squared_integral"] = ip.metrics(H).jerk_squared_integral
    return out


def differences(ip, h, rel_step):
    """Central, forward and backward differences of every figure of ``reference_figures``,
    each with the interval axis last (the layout of ``MetricsGradient``)."""
    n = h.size
    step = rel_step * h
    H = np.vstack([h + np.diag(step), h - np.diag(step), h])
    fig = reference_figures(ip, H)
    out = {}
    for f in FIGURES:
        p, m = (np.moveaxis(fig[f][rows], 0, -1) for rows in (slice(0, n), slice(n, 2 * n)))
        b = fig[f][-1][..., None]
        out[f] = ((p - m) / (2 * step), (p - b) / step, (b - m) / step)
    return out


def compare(ip, h, one_sided=True):
    """Worst relative error of the exact gradient against finite differences, per figure.

    An entry counts as smooth where the central differences at two step sizes agree and the
    forward and backward ones do; there it is compared with the central difference. Elsewhere (a kink of a maximum within the step:
    a tie between two extrema) it must match the forward or the backward difference, when
    ``one_sided``. Errors are relative to the largest derivative of that figure's row (one
    segment and joint, all intervals), after subtracting the differences' rounding.
    """
    values, grad = ip.segment_maxima_gradients(h)
    coarse, fine = differences(ip, h, 1e-6), differences(ip, h, 1e-7)
    worst = {}
    for f in FIGURES:
        exact = getattr(grad, f)
        central, forward, backward = coarse[f][0], fine[f][1], fine[f][2]
        assert exact.shape == central.shape, (f, exact.shape, central.shape)
        scale = np.maximum(np.abs(exact), np.abs(central)).max(axis=-1, keepdims=True)
        scale = np.maximum(scale, 1e-300)
        # rounding of the differences (10 times that of the finer step): derivatives that
        # vanish, e.g. a maximum fixed by a boundary value, are 0 only to this
        noise = 1e-8 * np.abs(getattr(values, f))[..., None] / h.min()
        smooth = (np.abs(coarse[f][0] - fine[f][0]) <= 1e-6 * scale + noise) \
            & (np.abs(forward - backward) <= 1e-4 * scale + noise)
        err = np.maximum(np.abs(exact - central) - noise, 0) / scale
        if one_sided:
            side = np.minimum(np.abs(exact - forward), np.abs(exact - backward))
            side = np.maximum(side - noise, 0) / scale
            err = np.where(smooth, err, np.minimum(err, side))
        worst[f] = float(err.max())
    return worst


@st.composite
def cases(draw):
    N = draw(st.integers(1, 4))
    n = draw(st.integers(1, 12))
    angle = st.floats(-180, 180, allow_nan=False)
    P = np.array(draw(st.lists(st.lists(angle, min_size=N, max_size=N), min_size=n + 1,
                               max_size=n + 1)))
    bound = st.lists(st.floats(-20, 20, allow_nan=False), min_size=N, max_size=N)
    bc = {k: np.array(draw(bound)) for k in ("start_velocity", "start_acceleration",
                                            "end_velocity", "end_acceleration")}
    h = np.array(draw(st.lists(st.floats(0.3, 5.0), min_size=n, max_size=n)))
    return P, bc, h


@settings(max_examples=150, deadline=None)
@given(cases())
def test_gradients_match_finite_differences(case):
    P, bc, h = case
    worst = compare(Interpolator(P, **bc), h)
    assert max(worst.values()) < RTOL, worst


@pytest.mark.parametrize("seed", range(10))
def test_coefficient_gradients_match_finite_differences(seed):
    rng = np.random.default_rng(seed)
    n, N = int(rng.integers(1, 13)), int(rng.integers(1, 5))
    ip = Interpolator(rng.uniform(-180, 180, (n + 1, N)), start_velocity=rng.uniform(-20, 20, N),
                      end_acceleration=rng.uniform(-20, 20, N))
    h = rng.uniform(0.3, 5, n)
    c, dc = ip.coefficient_gradients(h)
    assert c.shape == (6, n, N) and dc.shape == (6, n, N, n)
    np.testing.assert_allclose(c, ip.coefficients(h)[:, 0], rtol=1e-12, atol=1e-12)
    step = 1e-6 * h
    H = np.vstack([h + np.diag(step), h - np.diag(step)])
    cH = ip.coefficients(H)  # (6, 2n, n, N)
    fd = np.moveaxis((cH[:, :n] - cH[:, n:]) / (2 * step)[None, :, None, None], 1, -1)
    scale = np.maximum(np.abs(fd).max(axis=-1, keepdims=True), 1e-300)
    noise = 1e-8 * np.abs(c)[..., None] / h.min()  # rounding of the differences
    assert np.max(np.maximum(np.abs(dc - fd) - noise, 0) / scale) < RTOL


@pytest.mark.parametrize("intervals", [TABLE10_BEFORE, TABLE10_AFTER], ids=["6s", "table10"])
def test_paper_case(intervals):
    ip = jerklib.example_case("paper").interpolator()
    worst = compare(ip, np.asarray(intervals, float), one_sided=False)
    assert max(worst.values()) < RTOL, worst


def test_maximum_at_a_segment_end():
    """A monotone path: |q'| and |q''| of several segments peak at a via point (u = 1 or 0),
    where the maximizing point moves with the interval."""
    P = np.array([[0.0, 0.0], [10.0, -5.0], [30.0, -20.0], [35.0, -60.0], [36.0, -61.0]])
    h = np.array([1.0, 1.5, 2.0, 0.8])
    ip = Interpolator(P, start_velocity=[12.0, 0.0], end_velocity=[0.0, -3.0])
    m = ip.segment_maxima(h)[0]
    tr = ip.trajectory(h)
    knots = np.abs(np.stack([tr(tr.breaks, g) for g in (1, 2)]))  # (2, n + 1, N)
    at_end = {g: (np.isclose(getattr(m, f), knots[g - 1, 1:], rtol=1e-12)
                  | np.isclose(getattr(m, f), knots[g - 1, :-1], rtol=1e-12))
              for g, f in ((1, "max_velocity"), (2, "max_acceleration"))}
    assert at_end[1].sum() >= 2 and at_end[2].sum() >= 2, at_end  # the case tests what it says
    worst = compare(ip, h, one_sided=False)
    assert max(worst.values()) < RTOL, worst


def test_tie_gives_a_one_sided_derivative():
    """Symmetric in time: the middle segment's |jerk| is equal at both ends and |velocity|
    peaks twice, a kink in h_0 and h_2; the gradient is that of one of the tied points."""
    ip = Interpolator(np.array([[0.0], [10.0], [10.0], [0.0]]))
    h = np.array([1.0, 2.0, 1.0])
    m = ip.segment_maxima(h)[0]
    tr = ip.trajectory(h)
    assert np.isclose(abs(tr([1.0], 3)[0, 0]), abs(tr([3.0], 3)[0, 0]), rtol=1e-12)
    assert np.isclose(m.max_jerk[1, 0], abs(tr([1.0], 3)[0, 0]), rtol=1e-12)
    fine = differences(ip, h, 1e-7)
    forward, backward = fine["max_jerk"][1], fine["max_jerk"][2]
    assert abs(forward[1, 0, 0] - backward[1, 0, 0]) > 1e-3 * abs(forward[1, 0, 0])  # a kink
    worst = compare(ip, h)
    assert max(worst.values()) < RTOL, worst


def test_batch_shapes_and_agreement():
    """Batched = one at a time (the dense and the block solves of the node values), T's
    gradient is ones, and the values are ``segment_maxima``'s."""
    rng = np.random.default_rng(3)
    n, N = 5, 3
    ip = Interpolator(rng.uniform(-90, 90, (n + 1, N)))
    H = rng.uniform(0.3, 5, (200, n))  # above the dense solve's batch size
    m, g = ip.segment_maxima_gradients(H)
    assert isinstance(g, MetricsGradient)
    assert g.max_velocity.shape == g.max_acceleration.shape == g.max_jerk.shape == (200, n, N, n)
    assert g.jerk_squared_integral.shape == (200, N, n) and g.total_time.shape == (200, n)
    np.testing.assert_array_equal(g.total_time, 1.0)
    ref = ip.segment_maxima(H)
    for f in ("max_velocity", "max_acceleration", "max_jerk", "jerk_squared_integral"):
        np.testing.assert_array_equal(getattr(m, f), getattr(ref, f))
    for b in (0, 17, 199):
        m1, g1 = ip.segment_maxima_gradients(H[b])
        assert g1.max_jerk.shape == (n, N, n) and m1.max_jerk.shape == (n, N)
        for f in FIGURES:
            np.testing.assert_allclose(getattr(g1, f), getattr(g, f)[b], rtol=1e-9, atol=1e-9
                                       * np.abs(getattr(g, f)[b]).max())


def test_acceleration_cubic_nearly_quadratic():
    """A tiny move with end accelerations: the acceleration cubic's leading term is 1e-8 of
    the others, where the closed-form cubic roots lose their accuracy; the gradient is still
    that of the true maximum of |q'| (about 0.0962 at u = 0.21 and 0.79)."""
    ip = Interpolator(np.array([[0.0], [1.0885994041039644e-10]]), start_acceleration=[1.0],
                      end_acceleration=[1.0])
    h = np.array([1.0])
    assert reference_figures(ip, h[None])["max_velocity"][0, 0, 0] == pytest.approx(0.0962250,
                                                                                    rel=1e-6)
    worst = compare(ip, h)
    assert max(worst.values()) < RTOL, worst
