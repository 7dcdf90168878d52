"""Numbers printed in the paper, transcribed for side-by-side comparison only.

Nothing in jerklib computes with these; reports and tests put them next to jerklib's own
results. Section and table numbers refer to the paper (../shared/paper.md).
"""

import numpy as np

__all__ = ["EQ4_ROWS_PRINTED", "EQ5_MATRIX_PRINTED", "EQ22_PRINTED", "MAX_JERK_AFTER_PRINTED",
           "MAX_JERK_BEFORE_PRINTED", "MAX_SPEED_30S", "TABLE8", "TABLE10_AFTER", "TABLE10_BEFORE",
           "TABLE10_TOTAL_PRINTED", "is_paper_case"]

# Table 10: interval times before and after IWOA-PSO (s). The "after" column sums to 19.78 s,
# not the printed total of 19.85 s (paper-notes, Section IV.B).
TABLE10_BEFORE = np.array([6.0, 6.0, 6.0, 6.0, 6.0])
TABLE10_AFTER = np.array([5.13, 3.93, 2.53, 2.49, 5.7])
TABLE10_TOTAL_PRINTED = 19.85

# Section IV.B: maximum joint speeds of the unoptimized 30 s trajectory (deg/s).
MAX_SPEED_30S = np.array([8.05, 14.21, 9.60, 41.07, 13.26, 21.34])
# Section IV.B: "maximum jerk before optimization" and "after optimization" (deg/s^3). The
# "after" figures coincide with the *unoptimized* 30 s trajectory (paper-notes).
MAX_JERK_BEFORE_PRINTED = np.array([2.627, 6.861, 3.051, 19.829, 7.339, 21.971])
MAX_JERK_AFTER_PRINTED = np.array([0.533, 5.801, 3.166, 18.163, 5.655, 7.388])

# Eq. (22): the tool pose at P5 as printed (metres; the extraction dropped the point of
# "01825"). Entry (1, 1) (0-based) 0.2306 is a typo for 0.2360, and z is 197 mm below FK.
EQ22_PRINTED = np.array(
    [
        [-0.7468, -0.5107, -0.4261, 0.3275],
        [-0.5983, 0.2306, 0.7657, 0.1825],
        [-0.2905, 0.8268, -0.4818, 0.0139],
        [0.0, 0.0, 0.0, 1.0],
    ]
)

# Eq. (5)'s matrix as printed (rows: powers of u; columns: V_{i-2}..V_{i+3}), prefactor printed
# 1/120! (a typo for 1/120); and Eq. (4)'s rows as printed. See jerklib.uniform.
EQ5_MATRIX_PRINTED = np.array(
    [
        [1, 26, 66, 26, 1, 0],
        [-5, 50, 0, 50, 5, 0],
        [10, 20, -60, 20, 10, 0],
        [-10, 20, 0, -20, 10, 0],
        [5, -20, 30, -20, 5, 0],
        [-1, 5, -10, 10, -5, 1],
    ],
    dtype=float,
)
EQ4_ROWS_PRINTED = {
    "acceleration": np.array([1.0, 2, -6, 2, 1]),
    "velocity": np.array([1.0, 10, 0, -10, 1]),
    "value": np.array([1.0, 26, 66, 26, 1]),
}

# Table 8 via points (deg), to recognise the paper's case.
TABLE8 = np.array(
    [
        [120.34, 41.07, 31.09, 31.59, -74.67, -9.23],
        [109.33, -13.10, 26.96, 57.58, -24.00, -55.12],
        [65.74, -8.27, 39.03, -41.48, -38.38, 34.56],
        [42.78, 16.91, 34.61, -53.98, -64.94, 29.89],
        [30.35, 29.49, 5.08, -72.08, -66.00, 51.75],
        [29.13, 38.64, -30.00, 85.31, -61.55, 80.48],
    ]
)


def is_paper_case(case) -> bool:
    """True when ``case`` has the paper's Table 8 via points."""
    return case.via_points.shape == TABLE8.shape and np.allclose(case.via_points, TABLE8)
