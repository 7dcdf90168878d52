"""jerklib.paper.checks against values computed independently of jerklib (the paper's spline
evaluated outside the package)."""

import json

import numpy as np
import pytest

from jerklib import paper
from jerklib.errors import InputError
from jerklib.paper import checks

# Section II.B: the 30 s trajectory, max |speed| (deg/s) and max |jerk| (deg/s^3)
SPEED_30S = [8.046, 14.214, 9.597, 41.072, 13.264, 21.351]
JERK_30S = [0.533, 5.801, 3.166, 18.163, 5.655, 7.473]
# Section IV.B: Table 10's timing evaluated exactly, max |jerk| (deg/s^3)
JERK_TABLE10 = [1.487, 9.873, 2.834, 32.477, 9.604, 18.575]


@pytest.fixture(scope="module")
def result(case):
    from jerklib.planning import plan

    return plan(case)


@pytest.fixture(scope="module")
def every(case, reference, result):
    return checks.all_checks(case, reference=reference, result=result)


def test_table10_total():
    c = checks.table10_total()
    assert c.values["sum"] == pytest.approx(19.78, abs=1e-9)
    assert c.values["printed_total"] == 19.85
    assert c.verdict == "erratum"


def test_max_speed_30s(case):
    c = checks.max_speed_30s(case)
    np.testing.assert_allclose(c.values["computed"], SPEED_30S, atol=5e-4)
    assert c.values["joints_beyond_rounding"] == [6]  # 21.351 against 21.34
    assert c.values["max_abs_difference"] == pytest.approx(0.011, abs=1e-3)
    assert c.verdict == "agrees"


def test_max_jerk_after_is_the_unoptimized_trajectory(case):
    c = checks.max_jerk_after(case)
    np.testing.assert_allclose(c.values["unoptimized_30s"], JERK_30S, atol=5e-4)
    np.testing.assert_allclose(c.values["table10"], JERK_TABLE10, atol=5e-4)
    # the printed "after" figures equal the 30 s trajectory's on joints 1-5 ...
    np.testing.assert_allclose(paper.MAX_JERK_AFTER_PRINTED[:5], c.values["unoptimized_30s"][:5],
                               atol=5e-4)
    assert c.values["max_abs_difference_unoptimized_joints_1_5"] < 5e-4
    # ... and are far from the Table 10 timing's
    assert c.values["max_abs_difference_table10"] > 10


def test_max_jerk_before_matches_neither(case):
    c = checks.max_jerk_before(case)
    assert c.values["max_abs_difference_unoptimized"] == pytest.approx(14.5, abs=0.1)
    assert c.values["max_abs_difference_table10"] == pytest.approx(12.6, abs=0.1)
    assert c.verdict == "inconsistent"


def test_table10_optimality(case, reference):
    c = checks.table10_optimality(case, reference=reference)
    v = c.values
    assert v["total_time"] == pytest.approx(19.78, abs=1e-9)
    assert v["mean_jerk_squared"] == pytest.approx(184.8, abs=0.1)
    assert v["best_mean_jerk_squared_same_T"] == pytest.approx(160.0, abs=1.0)
    assert sum(v["best_intervals_same_T"]) == pytest.approx(19.78, abs=1e-6)
    assert v["percent_less_jerk"] == pytest.approx(13.4, abs=0.5)
    assert v["optimum_objective"] == pytest.approx(97.47, abs=0.01)
    assert v["optimum_total_time"] == pytest.approx(19.89, abs=0.01)
    np.testing.assert_allclose(v["optimum_intervals"], [4.63, 4.94, 1.67, 2.62, 6.03], atol=0.02)
    assert v["objective"] > v["optimum_objective"] + 1  # Table 10 is not the optimum
    assert v["best_source"] == "SLSQP at fixed T"


def test_table10_optimality_reads_a_front_with_a_point_at_T(case, reference):
    from jerklib.baselines.summary import ParetoFront

    T = float(paper.TABLE10_AFTER.sum())
    h = np.full(5, T / 5)
    front = ParetoFront(total_time=np.array([15.0, T]), mean_jerk_squared=np.array([500.0, 1.0]),
                        intervals=np.vstack([h, h]), wall_time_s=0.0)
    c = checks.table10_optimality(case, reference=reference, front=front)
    assert c.values["best_mean_jerk_squared_same_T"] == 1.0  # taken from the front, not solved
    assert c.values["best_source"] == "the given Pareto front"
    no_point = ParetoFront(total_time=np.array([15.0, 25.0]), mean_jerk_squared=np.ones(2),
                           intervals=np.vstack([h, h]), wall_time_s=0.0)
    solved = checks.table10_optimality(case, reference=reference, front=no_point)
    assert solved.values["best_mean_jerk_squared_same_T"] == pytest.approx(160.0, abs=1.0)


def test_eq22_position_z_offset(case):
    c = checks.eq22_position(case)
    assert c.values["z_offset_mm"] == pytest.approx(197.0, abs=0.1)
    assert c.values["xy_max_abs_difference_mm"] < 0.1
    np.testing.assert_allclose(c.values["fk_mm"], [327.5, 182.5, 210.9], atol=0.06)


def test_eq22_rotation_typo(case):
    c = checks.eq22_rotation(case)
    assert c.values["entry_printed"] == 0.2306
    assert c.values["entry_fk"] == pytest.approx(0.2360, abs=5e-5)
    assert c.values["max_abs_difference_corrected"] < 5e-3
    assert c.values["orthonormality_corrected"] < 1e-3 < c.values["orthonormality_printed"]


def test_eq4_eq5(case):
    c4 = checks.eq4_rows(case)
    assert c4.values["derived"]["velocity"] == [-1, -10, 0, 10, 1]
    assert c4.values["printed"]["velocity"] == [1, 10, 0, -10, 1]
    assert c4.values["gap_derived_rows_deg"] < 1e-9
    assert c4.values["gap_printed_rows_deg"] > 10
    c5 = checks.eq5_matrix(case)
    assert c5.values["differing_cells_1based"] == [[2, 2]]
    assert c5.values["derived"][1][1] == -50 and c5.values["printed"][1][1] == 50
    np.testing.assert_allclose(c5.values["derived_row_sums"], [120, 0, 0, 0, 0, 0], atol=1e-9)
    assert c5.values["gap_derived_matrix_deg"] < 1e-9


def test_eq19_inertia():
    c = checks.eq19_inertia()
    assert c.values["w_start"] == 1.0
    assert c.values["w_end"] == pytest.approx(np.exp(-1), abs=1e-12)
    assert c.values["w_half"] == pytest.approx(0.469, abs=1e-3)
    lo, hi = c.values["band_t_over_t_max"]
    assert 0 < lo < hi < 1


def test_elastic_sweep(case, reference):
    c = checks.elastic_sweep(case, known={0.3: reference})
    T = dict(zip(c.values["elastic"], c.values["total_time"], strict=True))
    assert T[0.3] == pytest.approx(19.89, abs=0.01)
    assert T[0.3] == reference.total_time  # reused, not recomputed
    np.testing.assert_allclose([T[0.1], T[0.2], T[0.5], T[1.0]], [17.00, 18.77, 21.40, 23.63],
                               atol=0.02)
    assert c.values["closest_to_printed"] == 0.3
    assert c.verdict == "not given"


def test_table2_corrections():
    c = checks.table2_corrections()
    names = [x["function"] for x in c.values["corrections"]]
    for name in ("F5", "F6", "F8", "F12, F13", "F14", "F17", "F19", "F21-F23"):
        assert name in names
    assert names == [name for name, _ in paper.TABLE2_CORRECTIONS]


def test_tables_flagged():
    c = checks.tables_flagged()
    v = c.values
    assert v["cells_total"] == 322  # 23 functions x 2 statistics x 7 algorithms
    assert v["flagged"] == len(v["cells"]) > 0
    assert v["by_flag"]["std_equals_mean"] == 3  # GWO, Table 6 (F16-F18)
    assert v["by_flag"]["negative_std"] >= 1
    assert set(v["impossible_by_algorithm"]) >= {"iwoa-pso", "gwo"}
    assert v["impossible"] == sum(v["impossible_by_algorithm"].values())


def test_iwoa_pso_result(case, reference, result):
    c = checks.iwoa_pso_result(case, result=result, reference=reference)
    assert c.values["total_time"] == pytest.approx(19.89, abs=0.01)
    assert abs(c.values["gap_percent"]) < 1e-3


def test_all_checks_order_json_and_markdown(every):
    assert [c.key for c in every] == list(checks.CHECKS)
    for c in every:
        assert c.verdict in checks.VERDICTS
        assert json.loads(json.dumps(c.to_dict()))["values"] == c.values
    md = checks.to_markdown(every)
    lines = md.strip().splitlines()
    assert lines[0] == "| check | paper prints | jerklib computes | verdict |"
    assert len(lines) == 2 + len(every)
    assert all(line.count(" | ") == 3 for line in lines[2:])  # pipes in the text are escaped


def test_all_checks_reuses_precomputed_inputs(case, reference, result, monkeypatch):
    """The report passes what it has; nothing expensive is recomputed."""
    from jerklib.baselines import Baselines
    from jerklib.baselines import spline_family as sf
    from jerklib.baselines.external import ruckig_baseline, toppra_baseline
    from jerklib.baselines.summary import ParetoFront

    T = float(paper.TABLE10_AFTER.sum())
    front_T = sf.pareto_front(case, points=1, t_max=T, t_min=T)
    front = ParetoFront(total_time=np.r_[13.6, front_T.total_time],
                        mean_jerk_squared=np.r_[2000.0, front_T.mean_jerk_squared],
                        intervals=np.vstack([front_T.intervals, front_T.intervals]),
                        wall_time_s=0.0)
    baselines = Baselines(entries={"reference_optimum": reference, "min_time": sf.min_time(case),
                                   "toppra": toppra_baseline(case),
                                   "toppra_unoptimized_path": toppra_baseline(case),
                                   "ruckig_stops": ruckig_baseline(case)},
                          pareto=front)

    def forbidden(*args, **kwargs):
        raise AssertionError("recomputed an input that was given")

    solved = []
    real_reference = sf.reference_optimum

    def sweep_only(case, objective=None, **kwargs):  # the elastic sweep's other points
        assert objective is not None and objective.elastic != case.objective.elastic
        solved.append(objective.elastic)
        return real_reference(case, objective, **kwargs)

    monkeypatch.setattr(checks, "reference_optimum", sweep_only)
    monkeypatch.setattr(checks, "pareto_front", forbidden)
    monkeypatch.setattr(checks, "min_time", forbidden)
    monkeypatch.setattr(checks, "plan", forbidden)
    monkeypatch.setattr("jerklib.baselines.external.toppra_baseline", forbidden)
    monkeypatch.setattr("jerklib.baselines.external.ruckig_baseline", forbidden)
    got = checks.all_checks(case, result=result, baselines=baselines)
    by_key = {c.key: c for c in got}
    assert by_key["table10_optimality"].values["best_source"] == "the given Pareto front"
    assert by_key["time_bounds"].values["ruckig_stops"] == pytest.approx(15.84, abs=0.01)
    assert by_key["time_bounds"].values["min_time"] == pytest.approx(13.52, abs=0.01)
    assert by_key["iwoa_pso_result"].values["optimum_objective"] == reference.objective
    assert sorted(solved) == [0.1, 0.2, 0.5, 1.0]  # 0.3 is the given reference itself


def test_the_checks_need_the_paper_case(case):
    from dataclasses import replace

    other = replace(case, via_points=case.via_points + 1.0)
    with pytest.raises(InputError, match="paper's case"):
        checks.all_checks(other)
    with pytest.raises(InputError, match="paper's case"):
        checks.max_speed_30s(other)


def test_paper_check_rejects_unknown_verdicts():
    with pytest.raises(ValueError, match="verdict"):
        checks.PaperCheck("k", "t", "p", "c", "maybe")
    c = checks.PaperCheck("k", "t", "p", "c", "agrees", {"a": np.arange(2), "b": np.float64(1)})
    assert c.values == {"a": [0, 1], "b": 1.0} and type(c.values["b"]) is float
