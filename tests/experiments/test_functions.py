"""F1-F23: known optima, agreement with plain-Python scalar definitions, shapes and errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from jerklib.errors import InputError
from jerklib.experiments import functions
from jerklib.experiments.functions import NAMES, get

# ---------------------------------------------------------------------------------------------
# Independent scalar definitions: loops and the math module, written from the formulas of
# Mirjalili's Get_Functions_details.m (not from jerklib's numpy code).


def s_f1(x):
    return sum(v * v for v in x)


def s_f2(x):
    return sum(abs(v) for v in x) + math.prod(abs(v) for v in x)


def s_f3(x):
    total = 0.0
    for i in range(len(x)):
        inner = 0.0
        for j in range(i + 1):
            inner += x[j]
        total += inner**2
    return total


def s_f4(x):
    return max(abs(v) for v in x)


def s_f5(x):
    return sum(100 * (x[i + 1] - x[i] ** 2) ** 2 + (x[i] - 1) ** 2 for i in range(len(x) - 1))


def s_f6(x):
    return sum(abs(v + 0.5) ** 2 for v in x)


def s_f7(x):  # noiseless part
    return sum((i + 1) * x[i] ** 4 for i in range(len(x)))


def s_f8(x):
    return sum(-v * math.sin(math.sqrt(abs(v))) for v in x)


def s_f9(x):
    return sum(v * v - 10 * math.cos(2 * math.pi * v) + 10 for v in x)


def s_f10(x):
    d = len(x)
    return (
        -20 * math.exp(-0.2 * math.sqrt(sum(v * v for v in x) / d))
        - math.exp(sum(math.cos(2 * math.pi * v) for v in x) / d)
        + 20
        + math.e
    )


def s_f11(x):
    p = 1.0
    for i, v in enumerate(x, start=1):
        p *= math.cos(v / math.sqrt(i))
    return sum(v * v for v in x) / 4000 - p + 1


def u(v, a, k, m):
    if v > a:
        return k * (v - a) ** m
    if v < -a:
        return k * (-v - a) ** m
    return 0.0


def s_f12(x):
    d = len(x)
    y = [1 + (v + 1) / 4 for v in x]
    s = 10 * math.sin(math.pi * y[0]) ** 2
    for i in range(d - 1):
        s += (y[i] - 1) ** 2 * (1 + 10 * math.sin(math.pi * y[i + 1]) ** 2)
    s += (y[-1] - 1) ** 2
    return math.pi / d * s + sum(u(v, 10, 100, 4) for v in x)


def s_f13(x):
    d = len(x)
    s = math.sin(3 * math.pi * x[0]) ** 2
    for i in range(d - 1):
        s += (x[i] - 1) ** 2 * (1 + math.sin(3 * math.pi * x[i + 1]) ** 2)
    s += (x[-1] - 1) ** 2 * (1 + math.sin(2 * math.pi * x[-1]) ** 2)
    return 0.1 * s + sum(u(v, 5, 100, 4) for v in x)


def s_f14(x):
    grid = [-32, -16, 0, 16, 32]
    total = 1 / 500
    for j in range(25):
        a1, a2 = grid[j % 5], grid[j // 5]
        total += 1 / (j + 1 + (x[0] - a1) ** 6 + (x[1] - a2) ** 6)
    return 1 / total


def s_f15(x):
    a = [0.1957, 0.1947, 0.1735, 0.16, 0.0844, 0.0627, 0.0456, 0.0342, 0.0323, 0.0235, 0.0246]
    b = [1 / v for v in (0.25, 0.5, 1, 2, 4, 6, 8, 10, 12, 14, 16)]
    return sum(
        (ai - x[0] * (bi**2 + bi * x[1]) / (bi**2 + bi * x[2] + x[3])) ** 2
        for ai, bi in zip(a, b, strict=True)
    )


def s_f16(x):
    x1, x2 = x
    return 4 * x1**2 - 2.1 * x1**4 + x1**6 / 3 + x1 * x2 - 4 * x2**2 + 4 * x2**4


def s_f17(x):
    x1, x2 = x
    return (
        (x2 - 5.1 / (4 * math.pi**2) * x1**2 + 5 / math.pi * x1 - 6) ** 2
        + 10 * (1 - 1 / (8 * math.pi)) * math.cos(x1)
        + 10
    )


def s_f18(x):
    x1, x2 = x
    return (
        1 + (x1 + x2 + 1) ** 2 * (19 - 14 * x1 + 3 * x1**2 - 14 * x2 + 6 * x1 * x2 + 3 * x2**2)
    ) * (
        30
        + (2 * x1 - 3 * x2) ** 2
        * (18 - 32 * x1 + 12 * x1**2 + 48 * x2 - 36 * x1 * x2 + 27 * x2**2)
    )


C_H = [1, 1.2, 3, 3.2]
A_H3 = [[3, 10, 30], [0.1, 10, 35], [3, 10, 30], [0.1, 10, 35]]
P_H3 = [[0.3689, 0.117, 0.2673], [0.4699, 0.4387, 0.747], [0.1091, 0.8732, 0.5547],
        [0.03815, 0.5743, 0.8828]]
A_H6 = [[10, 3, 17, 3.5, 1.7, 8], [0.05, 10, 17, 0.1, 8, 14], [3, 3.5, 1.7, 10, 17, 8],
        [17, 8, 0.05, 10, 0.1, 14]]
P_H6 = [[0.1312, 0.1696, 0.5569, 0.0124, 0.8283, 0.5886],
        [0.2329, 0.4135, 0.8307, 0.3736, 0.1004, 0.9991],
        [0.2348, 0.1415, 0.3522, 0.2883, 0.3047, 0.6650],
        [0.4047, 0.8828, 0.8732, 0.5743, 0.1091, 0.0381]]


def hartmann(A, P):
    def f(x):
        total = 0.0
        for i in range(4):
            inner = sum(A[i][j] * (x[j] - P[i][j]) ** 2 for j in range(len(x)))
            total -= C_H[i] * math.exp(-inner)
        return total

    return f


A_SH = [[4, 4, 4, 4], [1, 1, 1, 1], [8, 8, 8, 8], [6, 6, 6, 6], [3, 7, 3, 7], [2, 9, 2, 9],
        [5, 5, 3, 3], [8, 1, 8, 1], [6, 2, 6, 2], [7, 3.6, 7, 3.6]]
C_SH = [0.1, 0.2, 0.2, 0.4, 0.4, 0.6, 0.3, 0.7, 0.5, 0.5]


def shekel(m):
    def f(x):
        return -sum(
            1 / (sum((x[j] - A_SH[i][j]) ** 2 for j in range(4)) + C_SH[i]) for i in range(m)
        )

    return f


SCALAR = {
    "F1": s_f1, "F2": s_f2, "F3": s_f3, "F4": s_f4, "F5": s_f5, "F6": s_f6, "F7": s_f7,
    "F8": s_f8, "F9": s_f9, "F10": s_f10, "F11": s_f11, "F12": s_f12, "F13": s_f13,
    "F14": s_f14, "F15": s_f15, "F16": s_f16, "F17": s_f17, "F18": s_f18,
    "F19": hartmann(A_H3, P_H3), "F20": hartmann(A_H6, P_H6),
    "F21": shekel(5), "F22": shekel(7), "F23": shekel(10),
}

# Literature values (to the digits usually printed), independent of the registry.
LITERATURE = {
    "F1": 0, "F2": 0, "F3": 0, "F4": 0, "F5": 0, "F6": 0, "F7": 0, "F8": -418.9829 * 30,
    "F9": 0, "F10": 0, "F11": 0, "F12": 0, "F13": 0, "F14": 0.998004, "F15": 0.0003075,
    "F16": -1.0316285, "F17": 0.397887, "F18": 3, "F19": -3.86278, "F20": -3.32200,
    "F21": -10.1532, "F22": -10.4029, "F23": -10.5364,
}
# Functions whose value at the minimiser is exactly representable (0 or 3).
EXACT = {"F1", "F2", "F3", "F4", "F5", "F6", "F7", "F9", "F11", "F18"}
KIND = {**{f"F{i}": "unimodal" for i in range(1, 8)},
        **{f"F{i}": "multimodal" for i in range(8, 14)},
        **{f"F{i}": "fixed-dimension" for i in range(14, 24)}}


def test_registry_names():
    assert NAMES == tuple(f"F{i}" for i in range(1, 24))
    assert set(SCALAR) == set(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_metadata(name):
    f = get(name)
    assert f.name == name
    assert f.kind == KIND[name]
    assert f.dim == (30 if int(name[1:]) <= 13 else f.dim)
    for a in (f.lower, f.upper, f.minimizer):
        assert a.shape == (f.dim,) and a.dtype == float
    assert np.all(f.lower < f.upper)
    assert np.all((f.lower <= f.minimizer) & (f.minimizer <= f.upper))


def test_fixed_dimensions_and_bounds():
    dims = {"F14": 2, "F15": 4, "F16": 2, "F17": 2, "F18": 2, "F19": 3, "F20": 6,
            "F21": 4, "F22": 4, "F23": 4}
    for name, d in dims.items():
        assert get(name).dim == d
    assert get("F5").upper[0] == 30 and get("F6").upper[0] == 100
    assert get("F13").lower[0] == -50 and get("F14").upper[0] == 65.536
    np.testing.assert_array_equal(get("F17").lower, [-5, 0])
    np.testing.assert_array_equal(get("F17").upper, [10, 15])
    np.testing.assert_array_equal(get("F19").upper, [1, 1, 1])


@pytest.mark.parametrize("name", NAMES)
def test_value_at_minimiser(name):
    f = get(name)
    value = f.noiseless(f.minimizer[None, :])[0]
    if name in EXACT:
        assert value == f.optimum
    else:
        assert value == pytest.approx(f.optimum, rel=1e-12, abs=1e-12)
    assert f.optimum == pytest.approx(LITERATURE[name], rel=1e-4, abs=1e-4)


@pytest.mark.parametrize("name", NAMES)
def test_minimiser_is_locally_optimal(name):
    """No point in a small box around the minimiser does better than the optimum."""
    f = get(name)
    rng = np.random.default_rng(1)
    span = 1e-3 * (f.upper - f.lower)
    X = np.clip(f.minimizer + rng.uniform(-1, 1, (2000, f.dim)) * span, f.lower, f.upper)
    assert f.noiseless(X).min() >= f.optimum - 1e-12 * max(1.0, abs(f.optimum))


@pytest.mark.parametrize("name", NAMES)
def test_agrees_with_scalar_definition(name):
    f = get(name)
    rng = np.random.default_rng(abs(hash(name)) % 2**32)
    X = rng.uniform(f.lower, f.upper, (25, f.dim))
    # also points near the minimiser, where cancellation matters
    X = np.vstack([X, f.minimizer + rng.normal(0, 0.01, (5, f.dim))])
    expected = np.array([SCALAR[name](list(map(float, x))) for x in X])
    np.testing.assert_allclose(f.noiseless(X), expected, rtol=1e-11, atol=1e-11)
    if name != "F7":
        np.testing.assert_array_equal(f(X), f.noiseless(X))


@pytest.mark.parametrize("name", NAMES)
def test_shapes(name):
    f = get(name)
    X = np.tile(f.minimizer, (7, 1))
    assert f(X).shape == (7,)
    assert f(X[:0]).shape == (0,)
    assert np.shape(f(f.minimizer)) == ()
    # integer input is accepted and treated as float
    Xi = np.zeros((3, f.dim), dtype=int)
    np.testing.assert_allclose(f.noiseless(Xi), f.noiseless(Xi.astype(float)))
    # non-finite input propagates instead of raising
    Xn = np.full((1, f.dim), np.nan)
    assert np.isnan(f.noiseless(Xn)).all()


@pytest.mark.parametrize("name", NAMES)
def test_wrong_column_count(name):
    f = get(name)
    with pytest.raises(InputError, match=rf"{name} takes {f.dim} variables.*has {f.dim + 1}"):
        f(np.zeros((4, f.dim + 1)))
    with pytest.raises(InputError, match="must have shape"):
        f(np.zeros((2, 2, f.dim)))


def test_unknown_name():
    with pytest.raises(InputError, match="unknown benchmark function 'F24'.*F1, F2"):
        get("F24")
    for name in ("f3", " F3", 3, None):  # exact names only, as for the algorithms
        with pytest.raises(InputError, match="unknown benchmark function"):
            get(name)


def test_f7_noise_is_reproducible_and_bounded():
    X = np.random.default_rng(0).uniform(-1.28, 1.28, (500, 30))
    a, b = get("F7"), get("F7")
    va = a(X)
    np.testing.assert_array_equal(va, b(X))  # default generator: reproducible
    noise = va - a.noiseless(X)
    assert np.all((noise >= 0) & (noise < 1)) and noise.std() > 0.2
    c = get("F7", rng=np.random.default_rng(5))
    d = get("F7")
    expected = c.noiseless(X) + np.random.default_rng(5).random(500)
    np.testing.assert_array_equal(c(X), expected)  # generator held by the object
    # at the minimiser the noisy value lies in [optimum, optimum + 1)
    v = d(np.zeros((100, 30)))
    assert np.all((v >= 0) & (v < 1))


def test_table2_corrections_are_data():
    from jerklib.paper import TABLE2_CORRECTIONS

    assert "jerklib.paper.TABLE2_CORRECTIONS" in functions.__doc__
    text = " ".join(f"{name} {note}" for name, note in TABLE2_CORRECTIONS)
    for token in ("F5", "[-30, 30]", "F6", "-418.9829", "F13", "65.536", "Kowalik", "F17",
                  "Hartmann-3", ".1415", "Shekel"):
        assert token in text, token
