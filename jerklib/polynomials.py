"""Real roots and values of low-degree polynomials, batched over any trailing axes.

The root finders give the candidate points of the spline's and the free_states family's
segment maxima (``jerklib.spline``, ``jerklib.position_extrema``, ``jerklib.free_states``): every
function works on coefficient arrays of shape (degree + 1, ...), ascending, and writes or
returns arrays of shape (roots, ...). Call them with floating-point warnings off: a missing
root is NaN or inf, never an error.
"""

import numpy as np

__all__ = ["NEAR_QUADRATIC", "cubic_roots_unit", "horner", "quadratic_roots"]

# Below this relative size of the cubic term the closed form loses digits to cancellation
NEAR_QUADRATIC = 1e-3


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

    Closed form (trigonometric for three real roots, Cardano for one); where the cubic term is
    below ``NEAR_QUADRATIC`` of the others, the quadratic part's roots (its vertex where it has
    none) polished by four Newton steps on the cubic. The caller clips the candidates into [0, 1]:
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
    np.negative(sphi + cphi, out=out[2])
    out *= r
    np.copyto(out, one, where=disc > 0)
    out -= b3
    near = np.abs(c3) <= NEAR_QUADRATIC * np.abs(coeffs[:3]).sum(axis=0)
    if near.any():
        a = coeffs[:, near]  # (4, K): the nearly quadratic cubics
        x = quadratic_roots(a[2], a[1], a[0], np.empty((2,) + a.shape[1:]))
        x = np.stack([x[0], x[1], x[1]])
        x = np.where(np.isfinite(x), x, -a[1] / (2 * a[2]))
        slope = (a[1], 2 * a[2], 3 * a[3])
        for _ in range(4):
            p = horner(a, x)
            p /= horner(slope, x)  # the Newton step
            np.subtract(x, p, out=x, where=np.isfinite(p))
        out[:, near] = x
    return b3
