"""Real roots and values of low-degree polynomials, batched over any trailing axes.

The root finders give the candidate points of the spline's and the free_states family's
segment maxima (``jerklib.spline``, ``jerklib.position_extrema``, ``jerklib.free_states``): every
function works on coefficient arrays of shape (degree + 1, ...), ascending, and writes or
returns arrays of shape (roots, ...). Call them with floating-point warnings off: a missing
root is NaN or inf, never an error.
"""

from __future__ import annotations

import numpy as np

__all__ = ["NEAR_QUADRATIC", "cubic_roots_unit", "horner", "polish_near_quadratic",
           "quadratic_roots"]


NEAR_QUADRATIC = 1e-3
"""Below this relative size of the cubic term the closed form loses digits to cancellation:
there the roots start from the quadratic part's and are polished by Newton steps on the
cubic (``polish_near_quadratic``)."""


def horner(coeffs, x):
    """Evaluate sum_k coeffs[k] * x**k (coeffs ascending, degree >= 1), broadcasting x."""
    out = coeffs[-1] * x
    for ck in coeffs[-2:0:-1]:
        out += ck
        out *= x
    out += coeffs[0]
    return out


def quadratic_roots(c2, c1, c0, out):
    """Real roots of c2 x^2 + c1 x + c0 in the numerically stable form, written to out (2, ...).

    NaN or inf where a root does not exist (no real roots, or c2 == 0 for the first). Call with
    floating-point warnings off.
    """
    q = np.sqrt(c1 * c1 - 4 * c2 * c0)
    np.copysign(q, c1, out=q)
    q += c1
    q *= -0.5
    np.divide(q, c2, out=out[0])
    np.divide(c0, q, out=out[1])
    return out


def cubic_roots_unit(coeffs, out):
    """Candidate real roots of c3 u^3 + c2 u^2 + c1 u + c0, written to out (3, ...).

    Closed form (trigonometric for three real roots, Cardano for one), with the quadratic
    formula where the cubic term is negligible. The caller clips the candidates into [0, 1]:
    extra candidates are harmless, since a maximum over points of the domain is never
    overstated, and the function whose maximum is sought is stationary at these roots, so a
    root error delta changes that maximum only by O(delta^2). Call with floating-point
    warnings off.

    Parameters
    ----------
    coeffs : ndarray, shape (4, ...)
        c0, c1, c2, c3 (ascending).
    out : ndarray, shape (3, ...)

    Returns
    -------
    ndarray, shape (...)
        c2 / (3 c3): minus the inflection point, i.e. minus the vertex of the derivative.
    """
    c0, c1, c2, c3 = coeffs
    degenerate = np.abs(c3) <= 1e-9 * np.abs(coeffs[:3]).sum(axis=0)
    inv = 1 / c3
    b3 = c2 * inv / 3
    c, d = c1 * inv, c0 * inv
    p3 = c / 3 - b3 * b3  # p / 3 of the depressed cubic x^3 + p x + q, u = x - b/3
    q2 = b3 * (b3 * b3 - c / 2) + d / 2  # q / 2
    disc = q2 * q2 + p3 * p3 * p3
    sq = np.sqrt(np.maximum(disc, 0))
    one = np.cbrt(sq - q2) - np.cbrt(sq + q2)
    r = np.sqrt(np.maximum(-p3, 0))
    # fmin/fmax map the 0/0 of a triple root (r = q2 = 0) to -1, which gives that root
    cphi = np.cos(np.arccos(np.fmin(np.fmax(-q2 / (r * r * r), -1), 1)) / 3)
    sphi = np.sqrt(3 * (1 - cphi * cphi))  # sqrt(3) sin(phi), phi in [0, pi/3]
    np.multiply(cphi, 2, out=out[0])
    np.subtract(sphi, cphi, out=out[1])  # 2 cos(phi -+ 2 pi / 3)
    np.add(sphi, cphi, out=out[2])
    np.negative(out[2], out=out[2])
    out *= r
    np.copyto(out, one, where=disc > 0)
    out -= b3
    if degenerate.any():
        quad = quadratic_roots(c2, c1, c0, np.empty((2,) + c3.shape))
        np.copyto(out[:2], quad, where=degenerate)
        np.copyto(out[2], quad[0], where=degenerate)
    near = np.abs(c3) <= NEAR_QUADRATIC * np.abs(coeffs[:3]).sum(axis=0)
    if near.any():
        polish_near_quadratic(coeffs, out, near)
    return b3


def polish_near_quadratic(coeffs, out, near, steps: int = 4):
    """Roots of nearly quadratic cubics (``near``, a mask over ``...``): the quadratic part's
    roots as starts, then Newton steps on the full cubic; written into ``out[:, near]``."""
    c0, c1, c2, c3 = (c[near] for c in coeffs)
    x = quadratic_roots(c2, c1, c0, np.empty((2,) + c3.shape))
    x = np.stack([x[0], x[1], x[1]])
    vertex = -c1 / (2 * c2)  # where the quadratic part has no real root
    x = np.where(np.isfinite(x), x, vertex)
    cubic, slope = (c0, c1, c2, c3), (c1, 2 * c2, 3 * c3)
    for _ in range(steps):
        p = horner(cubic, x)
        p /= horner(slope, x)  # the Newton step
        np.subtract(x, p, out=x, where=np.isfinite(p))
    out[:, near] = x
