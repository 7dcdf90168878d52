import numpy as np
from helpers import TABLE8

from jerklib import paper
from jerklib.spline import interpolate
from jerklib.uniform_knots import control_points, eq4_rows, eq5_matrix, evaluate_segments


def test_eq5_matrix_is_the_printed_one_but_for_one_sign():
    M = eq5_matrix()
    diff = np.argwhere(~np.isclose(M, paper.EQ5_MATRIX_PRINTED))
    assert diff.tolist() == [[1, 1]]  # row u^1, column V_{i-1}
    assert M[1, 1] == -50 and paper.EQ5_MATRIX_PRINTED[1, 1] == 50
    np.testing.assert_allclose(M.sum(axis=1), [120, 0, 0, 0, 0, 0], atol=1e-9)  # partition of unity


def test_eq4_rows():
    rows = eq4_rows()
    np.testing.assert_allclose(rows["value"], paper.EQ4_ROWS_PRINTED["value"])
    np.testing.assert_allclose(rows["acceleration"], 20 * paper.EQ4_ROWS_PRINTED["acceleration"])
    # the velocity row is antisymmetric; the printed one is not
    np.testing.assert_allclose(rows["velocity"], 5 * np.array([-1, -10, 0, 10, 1]))
    assert not np.allclose(rows["velocity"] / 5, paper.EQ4_ROWS_PRINTED["velocity"])


def test_eq4_eq5_reproduce_the_general_spline_at_uniform_intervals():
    h = 6.0
    V = control_points(TABLE8, h)
    assert V.shape == (10, 6)  # "10 control vertices" (Section IV.B)
    t, q = evaluate_segments(V, h, np.linspace(0, 1, 25))
    ref = interpolate(TABLE8, [h] * 5)(t)
    np.testing.assert_allclose(q, ref, atol=1e-9)
    # with the printed velocity row the interpolation is wrong by tens of degrees
    _, q_bad = evaluate_segments(control_points(TABLE8, h, paper.EQ4_ROWS_PRINTED), h,
                                 np.linspace(0, 1, 25))
    assert np.abs(q_bad - ref).max() > 10
