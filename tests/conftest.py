from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
PAPER_CASE = ROOT / "data" / "paper_case.toml"

# Table 8 of the paper: via points P0..P5 (degrees), six joints.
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


@pytest.fixture
def table8():
    return TABLE8.copy()


@pytest.fixture(scope="session")
def case():
    """The paper's case, loaded once (immutable)."""
    from jerklib.case import load_case

    return load_case(PAPER_CASE)


@pytest.fixture(scope="session")
def reference(case):
    """The exact optimum of Eq. (1) on the paper's case (multi-start SLSQP)."""
    from jerklib.baselines.spline_family import reference_optimum

    return reference_optimum(case)
