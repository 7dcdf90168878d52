import csv
import json
import subprocess
import sys

import numpy as np
import pytest
from helpers import PAPER_CASE

from jerklib.cli import main


def test_evaluate_paper_case(tmp_path):
    out = tmp_path / "ev"
    assert main(["evaluate", str(PAPER_CASE), "--intervals", "6,6,6,6,6", "--out", str(out)]) == 0
    result = json.loads((out / "result.json").read_text())
    for key in ("intervals", "total_time", "max_velocity", "max_acceleration", "max_jerk",
                "jerk_squared_integral", "limits", "feasible", "utilization"):
        assert key in result
    assert result["total_time"] == 30 and result["feasible"] is True
    np.testing.assert_allclose(
        result["max_velocity"], [8.046, 14.214, 9.597, 41.072, 13.264, 21.351], atol=1e-3
    )
    np.testing.assert_allclose(
        result["utilization"]["jerk"], np.array(result["max_jerk"]) / [60, 60, 55, 70, 75, 60]
    )
    with (out / "trajectory.csv").open() as fh:
        rows = list(csv.reader(fh))
    header = rows[0]
    assert header[:2] == ["t_s", "q1_deg"] and header[-3:] == ["x_mm", "y_mm", "z_mm"]
    assert len(header) == 28
    data = np.array(rows[1:], dtype=float)
    assert data.shape[0] == 3001 and data[0, 0] == 0 and data[-1, 0] == 30
    np.testing.assert_allclose(data[-1, 1:7], [29.13, 38.64, -30.00, 85.31, -61.55, 80.48])
    # x, y of the last row match Eq. (22) (in mm).
    np.testing.assert_allclose(data[-1, -3:-1], [327.5, 182.5], atol=0.1)


def test_evaluate_reports_infeasible_timing(tmp_path):
    out = tmp_path / "fast"
    assert main(["evaluate", str(PAPER_CASE), "--intervals", "1,1,1,1,1", "--out", str(out)]) == 0
    result = json.loads((out / "result.json").read_text())
    assert result["feasible"] is False and max(result["utilization"]["jerk"]) > 1


@pytest.mark.parametrize(
    "intervals, message",
    [
        ("6,6,6", "has 3 entries; the case has 5 intervals"),
        ("6,6,6,6,0", "entry 5 must be a finite positive number, got 0.0"),
        ("6,6,nan,6,6", "entry 3 must be a finite positive number, got nan"),
        ("6,inf,6,6,6", "entry 2 must be a finite positive number, got inf"),
        ("6,6,x,6,6", "comma-separated numbers"),
    ],
)
def test_evaluate_bad_intervals(tmp_path, capsys, intervals, message):
    out = tmp_path / "bad"
    assert main(["evaluate", str(PAPER_CASE), "--intervals", intervals, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not out.exists() or not any(out.iterdir())


def test_bad_case_file_exit_2_no_traceback(tmp_path):
    case = tmp_path / "case.toml"
    case.write_text(PAPER_CASE.read_text().replace("jerk = [60, 60, 55, 70, 75, 60]",
                                                   "jerk = [60, 60, 55, 70, 75, -1]"))
    out = tmp_path / "o"
    proc = subprocess.run(
        [sys.executable, "-m", "jerklib", "evaluate", str(case), "--out", str(out)],
        capture_output=True, text=True,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0 and "Traceback" not in proc.stderr
    assert "[limits] jerk (joint 6) must be positive" in proc.stderr
    assert not out.exists()
