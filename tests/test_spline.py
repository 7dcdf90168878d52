import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import make_interp_spline

from jerklib.errors import InputError, JerklibError
from jerklib.spline import Interpolator, Metrics, interpolate, metrics


def scipy_reference(P, h, bc):
    t = np.concatenate([[0.0], np.cumsum(h)])
    return make_interp_spline(
        t,
        P,
        k=5,
        bc_type=(
            [(1, bc["start_velocity"]), (2, bc["start_acceleration"])],
            [(1, bc["end_velocity"]), (2, bc["end_acceleration"])],
        ),
    )


def random_case(rng, n_via=None, n_joints=None):
    n1 = n_via or int(rng.integers(2, 11))
    N = n_joints or int(rng.integers(1, 8))
    P = rng.uniform(-180, 180, (n1, N))
    h = rng.uniform(0.2, 10.0, n1 - 1)
    bc = {
        k: rng.uniform(-20, 20, N)
        for k in ("start_velocity", "start_acceleration", "end_velocity", "end_acceleration")
    }
    return P, h, bc


@pytest.mark.parametrize("seed", range(25))
def test_agrees_with_make_interp_spline(seed):
    rng = np.random.default_rng(seed)
    P, h, bc = random_case(rng)
    ours = interpolate(P, h, **bc)
    ref = scipy_reference(P, h, bc)
    t = np.linspace(0, h.sum(), 3001)
    for k in range(5):
        expected = ref(t, k)
        scale = np.abs(expected).max() + 1e-300
        np.testing.assert_allclose(ours(t, k), expected, rtol=0, atol=1e-9 * scale)


def test_batch_equals_single_trajectories():
    rng = np.random.default_rng(7)
    P, _, bc = random_case(rng, n_via=6, n_joints=6)
    H = rng.uniform(0.5, 8, (40, 5))
    interp = Interpolator(P, **bc)
    batch = interp.metrics(H)
    for b in range(0, 40, 7):
        single = interp.trajectory(H[b]).metrics()
        np.testing.assert_allclose(batch.max_velocity[b], single.max_velocity, rtol=1e-12)
        np.testing.assert_allclose(batch.max_jerk[b], single.max_jerk, rtol=1e-12)
        np.testing.assert_allclose(
            batch.jerk_squared_integral[b], single.jerk_squared_integral, rtol=1e-12
        )
    assert batch.max_velocity.shape == (40, 6)
    assert batch.total_time.shape == (40,)


def sampled_maxima(traj, count):
    t = np.linspace(0, traj.duration, count)
    return [np.abs(traj(t, k)).max(axis=0) for k in (1, 2, 3)]


@pytest.mark.parametrize("seed", range(30))
def test_exact_maxima_bound_dense_sampling_and_match_refined(seed):
    rng = np.random.default_rng(100 + seed)
    P, h, bc = random_case(rng)
    traj = interpolate(P, h, **bc)
    m = traj.metrics()
    exact = [m.max_velocity, m.max_acceleration, m.max_jerk]
    for e, s in zip(exact, sampled_maxima(traj, 2001), strict=True):
        assert np.all(e >= s * (1 - 1e-12) - 1e-12)
    # A refined sampling around every segment approaches the exact value from below.
    fine = [np.zeros(P.shape[1]) for _ in range(3)]
    for i in range(len(h)):
        t = np.linspace(traj.breaks[i], traj.breaks[i + 1], 20001)
        for k in range(3):
            fine[k] = np.maximum(fine[k], np.abs(traj(t, k + 1)).max(axis=0))
    for e, f in zip(exact, fine, strict=True):
        np.testing.assert_allclose(e, f, rtol=1e-6, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(
    st.integers(2, 9),
    st.integers(1, 7),
    st.integers(0, 2**32 - 1),
    st.floats(0.01, 100.0),
)
def test_exact_maxima_property(n_via, n_joints, seed, time_scale):
    rng = np.random.default_rng(seed)
    P = rng.uniform(-100, 100, (n_via, n_joints))
    if rng.random() < 0.3:  # repeated via points and straight lines are degenerate cases
        P[1:] = P[:1] + np.outer(np.arange(1, n_via), rng.uniform(-5, 5, n_joints))
    h = rng.uniform(0.1, 3.0, n_via - 1) * time_scale
    traj = interpolate(P, h)
    m = traj.metrics()
    for e, s in zip(
        [m.max_velocity, m.max_acceleration, m.max_jerk], sampled_maxima(traj, 1501), strict=True
    ):
        assert np.all(e >= s * (1 - 1e-9) - 1e-9 * (1 + s))


def test_jerk_integral_matches_quadrature():
    rng = np.random.default_rng(3)
    P, h, bc = random_case(rng, n_via=5, n_joints=3)
    traj = interpolate(P, h, **bc)
    total = np.zeros(3)
    for i in range(len(h)):
        # Gauss-Legendre with 5 nodes is exact for the quartic jerk**2.
        x, w = np.polynomial.legendre.leggauss(5)
        a, b = traj.breaks[i], traj.breaks[i + 1]
        t = 0.5 * (b - a) * x + 0.5 * (a + b)
        total += 0.5 * (b - a) * (w[:, None] * traj(t, 3) ** 2).sum(axis=0)
    np.testing.assert_allclose(traj.metrics().jerk_squared_integral, total, rtol=1e-10)


def test_paper_max_speeds_uniform_six_seconds(table8):
    m = metrics(table8, [6.0] * 5)
    paper = [8.05, 14.21, 9.60, 41.07, 13.26, 21.34]
    # Joint 6 prints 21.34; the exact value is 21.351: 0.011 off.
    np.testing.assert_allclose(m.max_velocity[:5], paper[:5], atol=0.01)
    assert abs(m.max_velocity[5] - paper[5]) < 0.012
    np.testing.assert_allclose(
        m.max_jerk, [0.533, 5.801, 3.166, 18.163, 5.655, 7.473], atol=1e-3
    )
    np.testing.assert_allclose(
        m.jerk_squared_integral, [1.909, 48.311, 13.180, 620.571, 47.612, 149.547], atol=1e-3
    )
    assert m.total_time == pytest.approx(30.0)


def test_boundary_conditions_hold(table8):
    traj = interpolate(table8, [5.13, 3.93, 2.53, 2.49, 5.7])
    ends = np.array([0.0, traj.duration])
    np.testing.assert_allclose(traj(ends, 1), 0, atol=1e-12)
    np.testing.assert_allclose(traj(ends, 2), 0, atol=1e-12)
    np.testing.assert_allclose(traj(traj.breaks), table8, atol=1e-10)


def test_two_via_points_one_joint_integer_input():
    traj = interpolate([[0], [10]], [2])
    # With zero end velocity and acceleration this is the minimum-jerk quintic 10(6s^5-15s^4+10s^3).
    s = np.linspace(0, 1, 11)
    np.testing.assert_allclose(traj(2 * s)[:, 0], 10 * (6 * s**5 - 15 * s**4 + 10 * s**3))
    m = traj.metrics()
    assert m.max_velocity[0] == pytest.approx(1.875 * 10 / 2)
    assert m.max_jerk[0] == pytest.approx(60 * 10 / 8)
    one_d = interpolate([0, 10, 5], [1, 1])  # a 1-D via-point list is one joint
    assert one_d.n_joints == 1


def test_sample_includes_both_ends():
    traj = interpolate([[0, 0], [1, 2], [3, 1]], [1.005, 0.5])
    m = traj.sample(100)
    t, d = m.t, m.derivatives
    assert t[0] == 0 and t[-1] == pytest.approx(1.505)
    assert d.shape == (4, t.size, 2)
    assert np.all(np.diff(t) > 0)
    np.testing.assert_array_equal(m.dddq, traj(t, 3))


@pytest.mark.parametrize(
    "P, h, match",
    [
        ([[0, 0], [1, 1]], [1, 1], "expected \\(1,\\)"),
        ([[0, 0], [1, 1], [2, 2]], [1], "expected \\(2,\\)"),
        ([[0, 0], [1, 1]], [0], "positive"),
        ([[0, 0], [1, 1]], [-1], "positive"),
        ([[0, 0], [1, 1]], [np.nan], r"intervals\[0\] is not finite"),
        ([[0, 0]], [], "at least 2 rows"),
        ([[0, np.nan], [1, 1]], [1], r"via_points\[0, 1\] is not finite"),
        (np.zeros((2, 2, 2)), [1], r"via_points has shape \(2, 2, 2\)"),
    ],
)
def test_bad_input_raises_clear_value_error(P, h, match):
    with pytest.raises(JerklibError, match=match):
        metrics(P, h)
    assert issubclass(InputError, ValueError) and issubclass(InputError, JerklibError)


def test_bad_boundary_shape():
    with pytest.raises(ValueError, match="start_velocity has shape \\(3,\\); expected \\(2,\\)"):
        Interpolator([[0, 0], [1, 1]], start_velocity=[1, 2, 3])


def test_trajectory_rejects_times_outside():
    traj = interpolate([[0], [1]], [1])
    with pytest.raises(ValueError, match="t must lie"):
        traj([1.5])


def test_segment_maxima_reduce_to_overall_maxima():
    rng = np.random.default_rng(11)
    P, _, bc = random_case(rng, n_via=6, n_joints=4)
    interp = Interpolator(P, **bc)
    H = rng.uniform(0.5, 5, (9, 5))
    seg, whole = interp.segment_maxima(H), interp.metrics(H)
    assert seg.max_velocity.shape == (9, 5, 4)
    for name in ("max_velocity", "max_acceleration", "max_jerk"):
        np.testing.assert_array_equal(getattr(seg, name).max(axis=1), getattr(whole, name))
    traj = interp.trajectory(H[0])
    t = np.linspace(traj.breaks[2], traj.breaks[3], 5001)
    np.testing.assert_allclose(seg.max_jerk[0, 2], np.abs(traj(t, 3)).max(axis=0), rtol=1e-6)


def test_dense_and_block_solvers_agree():
    rng = np.random.default_rng(5)
    for n_via in (3, 6, 10):
        P, _, bc = random_case(rng, n_via=n_via, n_joints=3)
        interp = Interpolator(P, **bc)
        H = rng.uniform(0.1, 10, (200, n_via - 1))
        blocks = interp.segment_maxima(H)  # a batch above the dense solver's size
        for part in (slice(0, 100), slice(100, 200)):  # two batches the dense solver takes
            dense = interp.segment_maxima(H[part])
            for f in ("max_velocity", "max_acceleration", "max_jerk"):
                a, b = getattr(dense, f), getattr(blocks, f)[part]
                np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9 * np.abs(a).max())
    # both paths are exercised through the public API against scipy
    H = rng.uniform(0.5, 5, (300, 5))
    big = Interpolator(P[:6], **bc).metrics(H)
    small = Interpolator(P[:6], **bc).metrics(H[:20])
    np.testing.assert_allclose(big.max_jerk[:20], small.max_jerk, rtol=1e-10)


def test_cubic_root_candidates_cover_every_real_root_in_unit_interval():
    from jerklib.polynomials import cubic_roots_unit

    rng = np.random.default_rng(21)
    cubics = [rng.normal(size=4) for _ in range(200)]
    cubics += [np.array([-0.027, 0.27, -0.9, 1.0]),  # (u - 0.3)^3: triple root
               np.array([0.02, -0.3, 1.0, 0.0]),  # degenerate: quadratic, roots 0.1 and 0.2
               np.array([0.02, -0.3, 1.0, 1e-12])]  # nearly so
    coeffs = np.array(cubics).T  # (4, M), ascending
    out = np.empty((3, coeffs.shape[1]))
    with np.errstate(all="ignore"):
        b3 = cubic_roots_unit(coeffs, out)
    np.testing.assert_allclose(b3[:-3], coeffs[2, :-3] / (3 * coeffs[3, :-3]))
    for j, c in enumerate(cubics):
        roots = np.roots(c[::-1][np.argmax(c[::-1] != 0):])
        real = roots[(np.abs(roots.imag) < 1e-7) & (roots.real >= 0) & (roots.real <= 1)].real
        for x in real:
            assert np.min(np.abs(out[:, j] - x)) < 1e-5, (j, x, out[:, j])


# --- hardening (issue 14): the documented valid range, and one-line errors outside it ----------

def _all_finite(m):
    return all(np.all(np.isfinite(getattr(m, f))) for f in m.__dataclass_fields__)


@settings(max_examples=150, deadline=None)
@given(
    n_via=st.integers(2, 14),
    n_joints=st.integers(1, 4),
    seed=st.integers(0, 2**32 - 1),
    log_scale=st.floats(-6, 19),
    log_spread=st.floats(0, 13),
    log_angle=st.floats(-3, 6),
    log_boundary=st.one_of(st.none(), st.floats(-9, 9)),
    batch=st.sampled_from([1, 3, 200]),
)
def test_valid_extremes_give_finite_metrics_without_warnings(
        n_via, n_joints, seed, log_scale, log_spread, log_angle, log_boundary, batch):
    """Anywhere in the documented range (via points up to 1e6, boundary values up to 1e9,
    intervals in [1e-6, 1e20] s with a spread up to 1e13): finite figures, no RuntimeWarning."""
    import warnings

    rng = np.random.default_rng(seed)
    P = rng.uniform(-1, 1, (n_via, n_joints)) * 10**log_angle
    if rng.random() < 0.3:
        P[:] = P[0]  # no motion at all
    bc = {}
    if log_boundary is not None:
        bc = {k: rng.uniform(-1, 1, n_joints) * 10**log_boundary
              for k in ("start_velocity", "start_acceleration", "end_velocity",
                        "end_acceleration")}
    lo = max(1e-6, 10**log_scale)
    hi = min(1e20, lo * 10**log_spread)
    H = np.exp(rng.uniform(np.log(lo), np.log(hi), (batch, n_via - 1)))
    H[:, 0], H[:, -1] = lo, hi  # both ends of the spread present
    if n_via == 2:
        H[:, 0] = lo
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        interp = Interpolator(P, **bc)
        assert _all_finite(interp.metrics(H))
        assert _all_finite(interp.segment_maxima(H[:2]))
        assert _all_finite(interp.trajectory(H[0]).metrics())


def test_intervals_of_1e_minus_80_are_rejected_not_nan():
    with pytest.raises(InputError, match=r"^intervals\[1\] = 1e-80 is outside \[1e-06, 1e\+20\] "
                                         r"s \(jerklib.input_caps.INTERVAL_RANGE\)$"):
        metrics([[0, 0], [1, 2], [3, 1]], [1.0, 1e-80])
    with pytest.raises(InputError, match=r"^intervals\[0, 0\] = 1e\+300 is outside"):
        metrics([[0, 0], [1, 2]], [[1e300]])
    with pytest.raises(InputError, match=r"^intervals spans 1e-06 to 1e\+10 s, a ratio of 1e\+16;"
                                         r" at most 1e\+13 \(jerklib.input_caps.INTERVAL_RATIO_MAX"):
        metrics([[0], [1], [2]], [1e-6, 1e10])
    with pytest.raises(InputError, match=r"^intervals\[1\] spans"):
        metrics([[0], [1], [2]], [[1, 1], [1e-6, 1e10]])


@pytest.mark.parametrize("h, match", [
    ([True], "intervals must contain only numbers, got \\[True\\]"),
    ([1.0, False], "intervals must contain only numbers"),
    (["1"], "intervals must contain only numbers, got \\['1'\\]"),
    (np.array(["1"]), "intervals must contain only numbers, got an array of <U1"),
    (np.array([True]), "intervals must contain only numbers, got an array of bool"),
    ([1 + 0j], "intervals must contain only numbers"),
    ([None], "intervals must contain only numbers"),
    ([[1], [1, 2]], "intervals must be a rectangular array"),
    ([10**400], "intervals contains a number too large to be finite"),
    (np.empty((0, 1)), r"intervals has shape \(0, 1\), an empty batch; expected \(B, 1\)"),
])
def test_intervals_must_be_real_numbers(h, match):
    with pytest.raises(InputError, match="^" + match):
        metrics([[0, 0], [1, 1]], h)


@pytest.mark.parametrize("h", [[True], ["1"], [None], np.array([True]), [10**400]])
def test_trajectory_intervals_must_be_real_numbers(h):
    with pytest.raises(InputError, match="^intervals (must contain only numbers|contains a number)"):
        interpolate([[0, 0], [1, 1]], h)


@pytest.mark.parametrize("P, match", [
    ([[0, True], [1, 1]], "via_points must contain only numbers"),
    ([["0", 1], [1, 1]], "via_points must contain only numbers"),
    ([[0, 1e200], [1, 1]], r"via_points\[0, 1\] = 1e\+200 is outside \[-1e\+06, 1e\+06\] "
                           r"\(jerklib.input_caps.ANGLE_MAX\)"),
    ([[0, -np.inf], [1, 1]], r"via_points\[0, 1\] is not finite \(-inf\)"),
    (np.zeros((10_002, 1)), r"via_points rows = 10002 exceeds the cap of 10001"),
])
def test_via_points_checked(P, match):
    with pytest.raises(InputError, match="^" + match):
        Interpolator(P)


def test_boundary_values_checked():
    with pytest.raises(InputError, match=r"^start_velocity\[1\] = 1e\+10 is outside \[-1e\+09"):
        Interpolator([[0, 0], [1, 1]], start_velocity=[0, 1e10])
    with pytest.raises(InputError, match="^end_acceleration must contain only numbers"):
        Interpolator([[0, 0], [1, 1]], end_acceleration=[0, True])


def test_via_points_array_of_the_caller_stays_writable():
    P = np.array([[0.0], [1.0]])
    Interpolator(P)
    P[0, 0] = 2.0


@pytest.mark.parametrize("derivative", [2.5, 2.0, True, "2", -1, 6, None])
def test_derivative_must_be_an_integer_0_to_5(derivative):
    traj = interpolate([[0], [1], [3]], [1, 2])
    with pytest.raises(InputError, match="^derivative must be an integer from 0 to 5, got "):
        traj([0.5], derivative)


def test_derivative_numpy_integer_accepted():
    traj = interpolate([[0], [1], [3]], [1, 2])
    np.testing.assert_array_equal(traj([0.5], np.int64(2)), traj([0.5], 2))


def test_times_must_be_real_numbers():
    traj = interpolate([[0], [1]], [1])
    with pytest.raises(InputError, match="^t must contain only numbers"):
        traj([True])


def test_many_via_points_agree_with_scipy():
    """1000 via points (a dense interior map would need 119 GiB): built and evaluated in O(n)."""
    rng = np.random.default_rng(3)
    P = rng.uniform(-100, 100, (1001, 3))
    h = rng.uniform(0.5, 2, 1000)
    interp = Interpolator(P)
    traj = interp.trajectory(h)
    z = np.zeros(3)
    ref = make_interp_spline(traj.breaks, P, k=5, bc_type=([(1, z), (2, z)], [(1, z), (2, z)]))
    t = np.linspace(0, h.sum(), 20001)
    for k in range(4):
        np.testing.assert_allclose(traj(t, k), ref(t, k), rtol=0,
                                   atol=1e-9 * np.abs(ref(t, k)).max())
    np.testing.assert_allclose(interp.metrics(h).max_jerk, traj.metrics().max_jerk, rtol=1e-9)


def test_small_and_large_batches_agree():
    """A small batch (the interior systems solved densely by LAPACK) and a large one (block
    elimination over the batch) give the same figures, and so does one timing alone."""
    rng = np.random.default_rng(5)
    P = rng.uniform(-100, 100, (6, 6))
    H = rng.uniform(0.5, 5, (300, 5))
    interp = Interpolator(P, start_velocity=rng.uniform(-5, 5, 6))
    large, small = interp.metrics(H), interp.metrics(H[:100])
    for name in Metrics.__dataclass_fields__:
        np.testing.assert_allclose(getattr(small, name), getattr(large, name)[:100], rtol=1e-11)
    for k in (0, 99, 299):
        one = interp.trajectory(H[k]).metrics()
        np.testing.assert_allclose(one.max_jerk, large.max_jerk[k], rtol=1e-11)
        np.testing.assert_allclose(one.jerk_squared_integral, large.jerk_squared_integral[k],
                                   rtol=1e-11)


def test_huge_batches_and_sampling_are_refused_before_allocating():
    interp = Interpolator([[0, 0], [1, 1], [2, 0]])
    huge = np.broadcast_to(np.ones(2), (10**9, 2))  # no memory behind it
    with pytest.raises(InputError, match=r"^intervals of shape \(1000000000, 2\) with 2 joints "
                                         r"needs about .* GiB; the cap is 4 GiB"):
        interp.metrics(huge)
    with pytest.raises(InputError, match=r"^intervals of shape"):
        interp.segment_maxima(huge)
    traj = interp.trajectory([1e6, 1e6])
    with pytest.raises(InputError, match=r"^sampling T = 2e\+06 s at rate = 1e\+06 Hz \(2e\+12 "
                                         r"samples x 2 joints\) needs about"):
        traj.sample(1e6)
    with pytest.raises(InputError, match=r"^rate must be a positive number of Hz, got True"):
        traj.sample(True)


@pytest.mark.parametrize("move", [1.0886e-10, 1e-9, 1e-6, 1e-3])
def test_nearly_quadratic_acceleration_cubic_keeps_the_velocity_maximum(move):
    # start and end accelerations of 1 with a tiny move: the acceleration cubic's leading term
    # is ~1e-8 of the others, where the closed-form roots lost every digit (max |v| came out 0)
    interp = Interpolator([[0.0], [move]], start_acceleration=[1.0], end_acceleration=[1.0])
    exact = interp.metrics(np.array([[1.0]])).max_velocity[0, 0]
    t = np.linspace(0.0, 1.0, 200_001)
    dense = np.abs(interp.trajectory([1.0])(t, 1)).max()
    assert exact >= dense - 1e-12 and exact <= dense + 1e-9
