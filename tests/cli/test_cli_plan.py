"""End to end: ``jerklib plan`` on the paper case writes its five files with every key."""

import json
from pathlib import Path

import pytest
from helpers import PAPER_CASE

from jerklib.cli import main

FILES = ("result.json", "trajectory.csv", "baselines.json", "recording.rrd", "report.html")
EVALUATE_KEYS = ("intervals", "total_time", "max_velocity", "max_acceleration", "max_jerk",
                 "jerk_squared_integral", "limits", "feasible", "utilization")
PLAN_KEYS = ("objective", "objective_terms", "weights", "interval_bounds", "algorithm", "seed",
             "population", "iterations", "evaluations", "wall_time_s", "convergence")


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    out = tmp_path_factory.mktemp("plan") / "out"
    assert main(["plan", str(PAPER_CASE), "--out", str(out)]) == 0
    return out


def test_plan_writes_all_files(planned):
    for name in FILES:
        assert (planned / name).is_file(), name
        assert (planned / name).stat().st_size > 0, name


def test_plan_result_json_keys(planned):
    r = json.loads((planned / "result.json").read_text())
    for key in EVALUATE_KEYS + PLAN_KEYS:
        assert key in r, key
    assert set(r["objective_terms"]) >= {"time", "jerk", "penalty"}
    assert set(r["weights"]) >= {"k_t", "k_j", "elastic", "penalty"}
    assert r["algorithm"] == "iwoa-pso" and r["seed"] == 0
    assert r["population"] == 30 and r["iterations"] == 100
    assert len(r["convergence"]) == 100 and r["feasible"] is True
    assert abs(sum(r["intervals"]) - r["total_time"]) < 1e-9
    assert set(r["utilization"]) == {"velocity", "acceleration", "jerk"}


def test_plan_baselines_json(planned):
    b = json.loads((planned / "baselines.json").read_text())
    for key in ("reference_optimum", "min_time", "toppra", "ruckig_stops", "paper_table10",
                "pareto_front"):
        assert key in b, key
    for key in ("reference_optimum", "min_time", "toppra", "ruckig_stops", "paper_table10"):
        for field in ("total_time", "max_jerk", "mean_jerk_squared", "feasible", "wall_time_s"):
            assert field in b[key], (key, field)
    front = b["pareto_front"]
    assert len(front["total_time"]) >= 25
    assert len(front["mean_jerk_squared"]) == len(front["total_time"]) == len(front["intervals"])
    assert b["paper_table10"]["printed_total_time"] == 19.85
    assert abs(b["paper_table10"]["total_time"] - 19.78) < 1e-9


def test_plan_report_matches_result(planned):
    r = json.loads((planned / "result.json").read_text())
    text = (planned / "report.html").read_text()
    assert text.startswith("<!DOCTYPE html>")
    assert f"{r['total_time']:.3f} s" in text
    assert f"{r['objective']:.4f}" in text


def test_plan_no_baselines(tmp_path):
    out = tmp_path / "nb"
    assert main(["plan", str(PAPER_CASE), "--iters", "10", "--no-baselines", "--out",
                 str(out)]) == 0
    assert not (out / "baselines.json").exists()
    for name in ("result.json", "trajectory.csv", "recording.rrd", "report.html"):
        assert (out / name).is_file(), name
    assert "--no-baselines" in (out / "report.html").read_text()


def test_failing_baseline_still_leaves_a_complete_plan(tmp_path, monkeypatch, capsys):
    import jerklib.baselines.external as external
    from jerklib.errors import BaselineError

    def broken(case, *args, **kwargs):
        raise BaselineError("toppra could not parametrize the path (test)")

    monkeypatch.setattr(external, "toppra_baseline", broken)
    out = tmp_path / "out"
    assert main(["plan", str(PAPER_CASE), "--iters", "20", "--out", str(out)]) == 0
    for name in FILES:
        assert (out / name).is_file() and (out / name).stat().st_size > 0, name
    b = json.loads((out / "baselines.json").read_text())
    error = "BaselineError: toppra could not parametrize the path (test)"
    assert b["toppra"] == {"method": "TOPP-RA on the plan's path", "error": error}
    assert b["toppra_unoptimized_path"] == {"method": "TOPP-RA on the unoptimized path",
                                            "error": error}
    assert b["ruckig_stops"]["feasible"] and b["reference_optimum"]["gap_percent"] >= -1e-6
    assert "could not parametrize" in (out / "report.html").read_text()
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "baseline toppra failed" in err[0]
    assert "baseline toppra_unoptimized_path failed" in err[1]


def test_example_paper_equals_the_data_file(tmp_path):
    from jerklib.paper import CASE_FILE

    assert CASE_FILE.read_bytes() == PAPER_CASE.read_bytes()  # one file, two places
    out = tmp_path / "ex"
    assert main(["plan", "--example", "paper", "--iters", "10", "--no-baselines", "--out",
                 str(out)]) == 0
    assert json.loads((out / "result.json").read_text())["feasible"]


@pytest.mark.parametrize("argv, message", [
    (["plan", "--out", "x"], "give a case file or --example NAME"),
    (["plan", "c.toml", "--example", "paper", "--out", "x"], "give a case file or --example"),
    (["plan", "--example", "nope", "--out", "x"], "invalid choice"),
    (["plan", "--example", "paper", "--pop", "0", "--out", "x"], "must be a positive integer"),
    (["plan", "--example", "paper", "--seed", "-3", "--out", "x"], "non-negative integer"),
    (["plan", "--example", "paper", "--kt", "nan", "--out", "x"], "a number in [0, 1]"),
])
def test_bad_flags_one_line(tmp_path, capsys, argv, message):
    assert main([*argv[:-1], str(tmp_path / argv[-1])]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]
    assert not (tmp_path / "x").exists()


def test_version(capsys):
    import jerklib

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"jerklib {jerklib.__version__}"


@pytest.mark.parametrize("flags, why", [
    (("--family", "free_states", "--duration", "5"),
     "free_states found no trajectory of total time 5 s within the limits: the closest exceeds "
     "the jerk limit of joint 4 by 5504.7% (it is below the family's minimum time found, 10.9"),
    (("--duration", "13"), "exceeds the jerk limit of joint 4 by 19.7% (83.82 > 70 deg/s³)"),
], ids=["free_states", "spline"])
def test_an_infeasible_plan_writes_result_json_and_no_trajectory(tmp_path, capsys, flags, why):
    """Exit 3 with result.json marked infeasible (saying why) and no trajectory.csv of the
    limit-breaking motion; stderr names the one file written."""
    out = tmp_path / "y"
    assert main(["plan", "--example", "paper", *flags, "--no-baselines", "--out", str(out)]) == 3
    err = capsys.readouterr().err.strip()
    assert sorted(p.name for p in out.iterdir()) == [".jerklib-run.json", "result.json"]
    data = json.loads((out / "result.json").read_text())
    assert data["feasible"] is False and why in data["infeasibility"] and why in err
    assert data["requested_duration"] == float(flags[-1]) and "case" in data
    assert err.endswith(f"wrote {out}/result.json") and len(err.splitlines()) == 1


def test_the_open_hint_works_from_the_folder_it_is_printed_in(tmp_path, monkeypatch, capsys):
    """From a folder outside the checkout: the viewer by its absolute path, or plain rerun
    when the venv's is the one on PATH; never a path climbing out of the current folder."""
    import shlex
    import sys

    from jerklib.cli.plan import _rerun_command

    exe = Path(sys.executable).with_name("rerun")
    if not exe.exists():
        pytest.skip("no rerun executable beside this Python")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("PATH", "/usr/bin:/bin")
    assert main(["plan", "--example", "paper", "--family", "free_states", "--no-baselines",
                 "--out", "o"]) == 0
    hint = next(line for line in capsys.readouterr().out.splitlines() if line.startswith("open:"))
    command, rrd = shlex.split(hint)[1:3]
    assert Path(command).is_absolute() and Path(command).samefile(exe) and ".." not in command
    assert rrd == "o/recording.rrd" and Path(rrd).is_file()
    monkeypatch.setenv("PATH", f"{exe.parent}:/usr/bin:/bin")
    assert _rerun_command() == "rerun"


def test_an_output_folder_that_cannot_be_made_is_named(tmp_path, capsys):
    """Under a file: a usage error naming the file (exit 2). Where the system refuses the
    folder (/proc takes no new entries, even from root): exit 4 naming the folder asked for,
    not jerklib's staging folder beside it."""
    case = tmp_path / "case.toml"
    case.write_text(PAPER_CASE.read_text())
    assert main(["evaluate", str(case), "--out", f"{case}/sub/x"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.endswith(f"output folder {case}/sub/x cannot be made: {case} is a file, not a "
                        "folder") and len(err.splitlines()) == 1
    if not Path("/proc/self").is_dir():
        pytest.skip("no /proc")
    assert main(["evaluate", str(case), "--out", "/proc/jerklib-test/out"]) == 4
    err = capsys.readouterr().err.strip()
    assert err.endswith("(/proc/jerklib-test/out)") and "staging" not in err, err


def _ranking(baselines_json: Path, capsys) -> str:
    """What ``benchmarks/ranking.py`` prints for ``baselines_json``."""
    import importlib.util

    from helpers import ROOT

    spec = importlib.util.spec_from_file_location("ranking", ROOT / "benchmarks" / "ranking.py")
    ranking = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ranking)
    capsys.readouterr()
    ranking.main(str(baselines_json))
    return capsys.readouterr().out


def test_the_docs_ranking_is_what_the_current_code_prints(planned, tmp_path, capsys):
    """docs/methods.md's ranking tables (paper case and UR5) are ``benchmarks/ranking.py`` on
    the current code's baselines.json, row for row."""
    from helpers import ROOT

    docs = (ROOT / "docs" / "methods.md").read_text(encoding="utf-8")
    assert _ranking(planned / "baselines.json", capsys) in docs
    pytest.importorskip("pinocchio")
    assert main(["plan", str(ROOT / "data" / "ur5_case.toml"), "--out", str(tmp_path / "u")]) == 0
    assert _ranking(tmp_path / "u" / "baselines.json", capsys) in docs


def test_an_infeasible_exact_plan_exits_3_naming_the_binding_limit(tmp_path, capsys):
    """No timing within the interval bounds meets the limits: the exact planner (its route
    through the unconstrained minimum, then from the start itself) ends in exit 3 naming the
    binding limit, result.json only."""
    from helpers import ROOT

    text = (ROOT / "jerklib" / "examples" / "paper.toml").read_text(encoding="utf-8")
    case = tmp_path / "tight.toml"
    case.write_text(text.replace("elastic = 0.3\n", "elastic = 0.3\ninterval_bounds = [0.1, 1.5]\n"),
                    encoding="utf-8")
    out = tmp_path / "o"
    assert main(["plan", str(case), "--algorithm", "slsqp", "--no-baselines", "--out", str(out)]) == 3
    err = capsys.readouterr().err
    assert "interval_bounds [0.1, 1.5] s" in err and "exceeds the jerk limit of joint 4 by" in err
    assert sorted(p.name for p in out.iterdir()) == [".jerklib-run.json", "result.json"]
