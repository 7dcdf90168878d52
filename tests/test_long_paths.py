"""Long paths and requested durations: ``[path] via_points_file`` and ``plan --duration``."""

import io
import json
import time
import tomllib

import numpy as np
import pytest
from helpers import PAPER_CASE

from jerklib import input_caps
from jerklib.baselines.spline_family import min_jerk_at, pareto_front, plan_duration
from jerklib.case import load_case, parse_case, read_via_points_csv
from jerklib.cli import main
from jerklib.cli.progress import Status
from jerklib.errors import CaseError, InfeasibleError, InputError
from jerklib.optimizers import minimize

LIMITS = {"velocity": [100.0] * 3, "acceleration": [200.0] * 3, "jerk": [500.0] * 3}


def _paper_with_file(tmp_path, csv_text: str, name: str = "path.csv"):
    """The paper's case with its via points moved to ``name`` beside the case file."""
    data = tomllib.loads(PAPER_CASE.read_text(encoding="utf-8"))
    (tmp_path / name).write_text(csv_text, encoding="utf-8")
    text = PAPER_CASE.read_text(encoding="utf-8")
    start = text.index("via_points = [")
    depth, end = 0, start + len("via_points = ")
    while True:  # to the matching bracket of the via_points array
        depth += {"[": 1, "]": -1}.get(text[end], 0)
        end += 1
        if depth == 0:
            break
    case_file = tmp_path / "case.toml"
    case_file.write_text(text[:start] + f'via_points_file = "{name}"' + text[end:],
                         encoding="utf-8")
    return case_file, np.asarray(data["path"]["via_points"], dtype=float)


def _csv(P, header="q1,q2,q3,q4,q5,q6") -> str:
    rows = [",".join(repr(float(v)) for v in row) for row in P]
    return "\n".join(([header] if header else []) + rows) + "\n"


# --- via_points_file ---------------------------------------------------------------------------

@pytest.mark.parametrize("header", ["q1,q2,q3,q4,q5,q6", "", "joint 1, joint 2,a,b,c,d"])
def test_via_points_file_equals_inline(tmp_path, case, header):
    case_file, P = _paper_with_file(tmp_path, _csv(case.via_points, header))
    from_file = load_case(case_file)
    assert np.array_equal(from_file.via_points, case.via_points)
    assert np.array_equal(from_file.reference_intervals, case.reference_intervals)
    assert from_file.limits.stacked().tolist() == case.limits.stacked().tolist()


def test_relative_to_the_case_file_and_to_the_current_folder(tmp_path, monkeypatch, case):
    sub = tmp_path / "cases"
    sub.mkdir()
    case_file, _ = _paper_with_file(sub, _csv(case.via_points))
    monkeypatch.chdir(tmp_path)  # load_case: beside the case file, not the current folder
    assert np.array_equal(load_case("cases/case.toml").via_points, case.via_points)
    data = tomllib.loads(case_file.read_text(encoding="utf-8"))
    with pytest.raises(CaseError, match="no such via points file"):
        parse_case(data)  # parse_case without a folder: the current folder
    monkeypatch.chdir(sub)
    assert np.array_equal(parse_case(data).via_points, case.via_points)
    assert np.array_equal(parse_case(data, folder=sub).via_points, case.via_points)


@pytest.mark.parametrize("content, message", [
    ("q1,q2\n1,2\n3,abc\n", r"bad\.csv: row 3, column 2: 'abc' is not a number"),
    ("1,2\n3,4\n\n5,6\n7,x\n", r"bad\.csv: row 5, column 2: 'x' is not a number"),
    ("1,2\n3\n", r"bad\.csv: row 2 has 1 value; expected 2 \(as in row 1\)"),
    ("1,2\n3,4,5\n", r"bad\.csv: row 2 has 3 values; expected 2"),
    ("1,2\nnan,3\n", r"bad\.csv: row 2, column 1: 'nan' is not finite"),
    ("1,2\n3,inf\n", r"bad\.csv: row 2, column 2: 'inf' is not finite"),
    ("1,2\n3,1e400\n", r"bad\.csv: row 2, column 2: '1e400' is not finite"),
    ("1,2\n3,\n", r"bad\.csv: row 2, column 2: '' is not a number"),
    ("", r"bad\.csv: no via points"),
    ("\n\n", r"bad\.csv: no via points"),
    ("q1,q2\n", r"bad\.csv: no via points"),
    (b"1,2\n\xff\xfe,3\n", r"bad\.csv: not a UTF-8 text file"),
])
def test_csv_errors(tmp_path, content, message):
    path = tmp_path / "bad.csv"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    with pytest.raises(CaseError, match=message) as err:
        read_via_points_csv(path)
    assert "\n" not in str(err.value)


def test_csv_missing_folder_and_too_many_rows(tmp_path, monkeypatch):
    with pytest.raises(CaseError, match="nope.csv: no such via points file"):
        read_via_points_csv(tmp_path / "nope.csv")
    with pytest.raises(CaseError, match="is a directory"):
        read_via_points_csv(tmp_path)
    monkeypatch.setattr(input_caps, "MAX_VIA_POINTS", 5)
    path = tmp_path / "long.csv"
    path.write_text("1,2\n" * 6)
    with pytest.raises(CaseError, match=r"more than 5 via points \(jerklib.input_caps"):
        read_via_points_csv(path)
    path.write_text("1,2\n" * 5)
    assert read_via_points_csv(path).shape == (5, 2)


def test_csv_accepts_a_bom_spaces_and_crlf(tmp_path):
    path = tmp_path / "p.csv"
    path.write_bytes("\ufeffa, b\r\n 1 , 2\r\n3,4.5e1\r\n".encode())
    assert read_via_points_csv(path).tolist() == [[1.0, 2.0], [3.0, 45.0]]


@pytest.mark.parametrize("path, message", [
    ({"via_points": [[0.0] * 3] * 2, "via_points_file": "p.csv"},
     "both via_points and via_points_file"),
    ({"via_points_file": 3}, "via_points_file must be a file name"),
    ({"via_points_file": ""}, "via_points_file must be a file name"),
    ({"via_points_file": "p.csv"}, "p.csv: no such via points file"),
    ({"via_points_file": "one.csv"}, "needs at least 2 via points"),
    ({"via_points_file": "two.csv", "reference_intervals": [1.0, 1.0]},
     "reference_intervals has 2 entries; expected 1"),
])
def test_case_errors_name_the_case_file(tmp_path, path, message):
    (tmp_path / "one.csv").write_text("1,2,3\n")
    (tmp_path / "two.csv").write_text("1,2,3\n4,5,6\n")
    with pytest.raises(CaseError, match=message):
        parse_case({"path": path, "limits": LIMITS}, "case.toml", folder=tmp_path)


def _long_path(rows: int, joints: int = 6, seed: int = 0) -> np.ndarray:
    steps = np.random.default_rng(seed).normal(0, 3, (rows, joints))
    return np.cumsum(steps, axis=0).round(4)


def test_101_via_points_from_a_csv_plan_in_the_cli(tmp_path, capsys):
    P = _long_path(101)
    (tmp_path / "long.csv").write_text(_csv(P), encoding="utf-8")
    (tmp_path / "case.toml").write_text(
        'name = "101 via points"\n[path]\nvia_points_file = "long.csv"\n[limits]\n'
        + "".join(f"{k} = {[v[0]] * 6}\n" for k, v in LIMITS.items()), encoding="utf-8")
    out = tmp_path / "out"
    status = main(["plan", str(tmp_path / "case.toml"), "--iters", "5", "--pop", "6",
                   "--no-baselines", "--out", str(out)])
    assert status in (0, 3)
    r = json.loads((out / "result.json").read_text())
    assert len(r["intervals"]) == 100 and r["iterations"] == 5
    assert capsys.readouterr().err.count("\n") <= (1 if status == 3 else 0)  # no progress


# --- progress ----------------------------------------------------------------------------------

def test_minimize_callback_changes_nothing():
    def fun(X):
        return (X ** 2).sum(axis=1)

    plain = minimize(fun, [-1] * 4, [1] * 4, pop=8, iters=15, seed=3)
    seen = []
    watched = minimize(fun, [-1] * 4, [1] * 4, pop=8, iters=15, seed=3,
                       callback=lambda i, best: seen.append((i, best)))
    assert np.array_equal(plain.x, watched.x) and plain.fun == watched.fun
    assert np.array_equal(plain.history, watched.history) and plain.nfev == watched.nfev
    assert [i for i, _ in seen] == list(range(16))
    assert [b for _, b in seen[1:]] == plain.history.tolist()


class _Stream(io.StringIO):
    def __init__(self, tty: bool):
        super().__init__()
        self.tty = tty

    def isatty(self) -> bool:
        return self.tty


def test_status_line_only_on_a_tty_and_only_when_slow():
    quiet = _Stream(tty=False)
    with Status("plan", stream=quiet, delay=0.0, interval=0.01) as s:
        s.update("working")
        time.sleep(0.05)
    assert quiet.getvalue() == ""
    fast = _Stream(tty=True)
    with Status("plan", stream=fast, delay=5.0) as s:
        s.update("working")
    assert fast.getvalue() == ""
    slow = _Stream(tty=True)
    with Status("plan", stream=slow, delay=0.0, interval=0.01) as s:
        s.optimizer_callback("pso", 10)(4, 1.5)
        time.sleep(0.05)
    text = slow.getvalue()
    assert "plan: pso iteration 4/10, best 1.5" in text and "\n" not in text
    last = text.rstrip("\r").rsplit("\r", 1)[-1]
    assert last.replace("\033[K", "").strip() == ""  # the line is erased at the end


# --- --duration --------------------------------------------------------------------------------

def test_duration_at_the_reference_optimum_is_the_pareto_point(case, reference):
    T = reference.total_time
    point = min_jerk_at(case, T)
    front = pareto_front(case, points=2, t_min=T, t_max=T)
    assert point.total_time == pytest.approx(T, rel=1e-12)
    assert point.mean_jerk_squared == pytest.approx(front.mean_jerk_squared[0], rel=1e-6)
    np.testing.assert_allclose(point.intervals, front.intervals[0], rtol=1e-6)
    # the optimum of Eq. (1) is the minimum-jerk timing of its own T
    assert point.mean_jerk_squared == pytest.approx(reference.mean_jerk_squared, rel=1e-6)
    assert point.feasible and point.details["requested_duration"] == T


def test_duration_below_the_minimum_time(case):
    r = plan_duration(case, 10.0)
    assert not r.feasible and r.requested_duration == 10.0
    assert r.evaluation.intervals.sum() == pytest.approx(10.0, rel=1e-12)
    assert "below the minimum time" in r.infeasibility_message()
    assert "limit of joint" in r.infeasibility_message()
    with pytest.raises(InfeasibleError, match="10 s meets the limits"):
        min_jerk_at(case, 10.0)


@pytest.mark.parametrize("T", [float("nan"), float("inf"), -1.0, 0.0, 0.4, 50.1, 1e300, True,
                               "25"])
def test_duration_out_of_range(case, T):
    with pytest.raises(InputError, match="duration"):
        plan_duration(case, T)


def test_plan_duration_25_in_the_cli(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["plan", str(PAPER_CASE), "--duration", "25", "--out", str(out)]) == 0
    r = json.loads((out / "result.json").read_text())
    assert r["algorithm"] == "min-jerk-at-duration" and r["requested_duration"] == 25.0
    assert r["feasible"] is True and abs(sum(r["intervals"]) - 25) <= 1e-9
    assert abs(r["total_time"] - 25) <= 1e-9 and "convergence" not in r
    for name in ("trajectory.csv", "baselines.json", "recording.rrd", "report.html"):
        assert (out / name).stat().st_size > 0
    assert "min-jerk-at-duration: T = 25 s" in capsys.readouterr().out
    assert "requested duration" in (out / "report.html").read_text(encoding="utf-8")


def test_plan_duration_below_the_minimum_time_in_the_cli(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["plan", str(PAPER_CASE), "--duration", "10", "--no-baselines",
                 "--out", str(out)]) == 3
    err = capsys.readouterr().err
    assert "below the minimum time" in err and "limit of joint" in err
    r = json.loads((out / "result.json").read_text())
    assert r["feasible"] is False and r["requested_duration"] == 10.0


def test_plan_duration_refuses_optimizer_flags(tmp_path, capsys):
    assert main(["plan", str(PAPER_CASE), "--duration", "25", "--iters", "5",
                 "--out", str(tmp_path / "out")]) == 2
    assert "--duration runs no optimizer" in capsys.readouterr().err
