"""What a user reads: every ``--help`` and the one-line messages of mistyped flags and numbers."""

import subprocess
import sys

import pytest
from helpers import PAPER_CASE, ROOT

from jerklib.cli import COMMANDS, main
from jerklib.optimizers import ALGORITHMS


def _help(capsys, *argv) -> str:
    assert main([*argv, "--help"]) == 0
    return capsys.readouterr().out


@pytest.mark.parametrize("argv", [(), *((name,) for name in COMMANDS)], ids=lambda a: " ".join(a)
                         or "jerklib")
def test_help_shows_no_rst_markup(capsys, argv):
    text = _help(capsys, *argv)
    assert "``" not in text and "usage: jerklib" in text


def test_notebooks_help_shows_no_rst_markup():
    proc = subprocess.run([sys.executable, "-m", "jerklib.outputs.notebooks", "--help"],
                          capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 0 and "Export the notebooks" in proc.stdout
    assert "``" not in proc.stdout


def test_plan_help_lists_the_algorithms_and_explains_elastic(capsys):
    text = " ".join(_help(capsys, "plan").split())  # argparse wraps the lines
    assert f"({', '.join(ALGORITHMS)}), or slsqp" in text
    elastic = text[text.index("--elastic E elastic"):text.index("--rate RATE sampling")]
    assert "∂" in elastic and "jerk term against its time term" in elastic
    assert "default: the case's [objective] elastic" in elastic and "default 0.3" not in elastic


@pytest.mark.parametrize("typo, hint", [("--itres", " (did you mean --iters?)"),
                                        ("--elastc=0.1", " (did you mean --elastic?)"),
                                        ("--population", " (did you mean --pop?)"),
                                        ("--iterations=9", " (did you mean --iters?)"),
                                        ("--zzzz", "")])
def test_mistyped_flag_is_refused_by_the_subcommand_with_the_closest_flag(capsys, tmp_path,
                                                                          typo, hint):
    argv = ["plan", str(PAPER_CASE), typo, "5", "--out", str(tmp_path / "x")]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err == f"jerklib plan: error: unrecognized arguments: {typo} 5{hint}\n"
    assert not (tmp_path / "x").exists()


def test_algorithm_in_capitals_is_answered_with_the_names(capsys, tmp_path):
    assert main(["plan", str(PAPER_CASE), "--algorithm", "PSO", "--out", str(tmp_path)]) == 2
    assert "unknown algorithm 'PSO'; valid: iwoa-pso, iwoa, woa, pso" in capsys.readouterr().err


BENCH = ("--functions", "F1", "--algorithms", "woa", "--iters", "2", "--pop", "4")


@pytest.mark.parametrize("argv", [
    ("evaluate", str(PAPER_CASE), "--intervals", "6_0,6,6,6,6"),
    ("evaluate", str(PAPER_CASE), "--intervals", "6,6,6,6,0x6"),
    ("evaluate", str(PAPER_CASE), "--rate", "1_00"),
    ("plan", str(PAPER_CASE), "--pop", "3_0", "--no-baselines"),
    ("plan", str(PAPER_CASE), "--kt", ".5", "--no-baselines"),
    ("plan", str(PAPER_CASE), "--seed", "٣", "--no-baselines"),
    ("compare", str(PAPER_CASE), "--runs", "2_0", "--algorithms", "pso"),  # cheap if taken
    ("bench", "--runs", "2_0", *BENCH),
    ("bench", "--sweep", "k=0_4", *BENCH),
])
def test_numbers_outside_the_toml_json_grammar_are_refused(capsys, tmp_path, argv):
    assert main([*argv, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"jerklib {argv[0]}: error: ") and err.count("\n") == 1
    assert not (tmp_path / "x").exists()


def test_numbers_in_the_grammar_are_taken(tmp_path, capsys):
    out = tmp_path / "x"
    assert main(["evaluate", str(PAPER_CASE), "--intervals", "6,6.0,6e0,+6,60E-1",
                 "--rate", "1e1", "--out", str(out)]) == 0
    assert "T = 30 s" in capsys.readouterr().out


def test_paper_check_note_says_joint_not_joints_for_one():
    from jerklib.case import load_case
    from jerklib.paper.checks import max_speed_30s

    note = max_speed_30s(load_case(PAPER_CASE)).note
    assert "except joint 6 (by " in note and "joint(s)" not in note
