"""Hostile input to ``jerklib bench``'s options for larger suites: --dim, --budget, --sweep,
--sweep-file, --block, --scheduler, --scheduler-timeout, --tasks (one line per case, see
``harness.py``). Every case: one line on stderr naming the flag or key, exit 2, no traceback,
the output folder untouched."""

import pytest
from harness import Hostile, run

FAST = ("--algorithms", "iwoa,woa", "--functions", "F16", "--runs", "2", "--iters", "2",
        "--pop", "4", "--jobs", "1")
BENCH = ("bench", *FAST, "--out", "{out}")
SWEEP_FILE = ("bench", *FAST, "--sweep-file", "{case}", "--out", "{out}")
DEAD = "tcp://127.0.0.1:1"  # nothing listens on port 1


def _sweep(value: str, message: str, name: str | None = None) -> Hostile:
    return Hostile(name or f"sweep-{value[:30]}", ("bench", *FAST, "--sweep", value,
                                                   "--out", "{out}"), message=message)


def _file(name: str, text: str, message: str) -> Hostile:
    return Hostile(f"sweep-file-{name}", SWEEP_FILE, case=text, message=message)


CASES = [
    # --dim
    *[Hostile(f"dim-{v}", ("bench", *FAST, f"--dim={v}", "--out", "{out}"),
              message="argument --dim: must be a positive integer")
      for v in ("nan", "inf", "-inf", "-1", "0", "1e300", "1e-300", "1.5", "abc", "")],
    Hostile("dim-one", ("bench", *FAST, "--dim", "1", "--out", "{out}"),
            message="dim = 1; expected an integer dim >= 2"),
    Hostile("dim-huge", ("bench", *FAST, "--dim", "10" * 200, "--out", "{out}"),
            message="dim = an integer of 1326 bits exceeds the cap of 1,000,000"),
    Hostile("dim-memory", ("bench", "--algorithms", "woa", "--functions", "F1", "--runs", "20",
                           "--pop", "100000", "--dim", "1000000", "--out", "{out}"),
            message="the cap is 4 GiB (jerklib.input_caps.MEMORY_CAP)"),
    # --budget
    *[Hostile(f"budget-{v or 'empty'}", ("bench", *FAST, "--budget", v, "--out", "{out}"),
              message="argument --budget: invalid choice")
      for v in ("time", "nan", "", "Iterations")],
    # --sweep on the command line
    _sweep("k", "argument --sweep: expected NAME=V1,V2,..., got 'k'"),
    _sweep("k=", "argument --sweep: expected NAME=V1,V2,..."),
    _sweep("=0.2", "argument --sweep: expected NAME=V1,V2,..."),
    _sweep("k=,,", "argument --sweep: expected NAME=V1,V2,..."),
    _sweep("k=abc", "argument --sweep: k: 'abc' is not a number"),
    _sweep("k=nan", "sweep k = nan is not a finite number"),
    _sweep("k=inf", "sweep k = inf is not a finite number"),
    _sweep("k=-inf", "sweep k = -inf is not a finite number"),
    _sweep("k=1e300", "sweep k = 1e+300 is outside (0, 100] for iwoa"),
    _sweep("k=-1e-300", "sweep k = -1e-300 is outside (0, 100] for iwoa"),
    _sweep("k=1e999", "sweep k = inf is not a finite number"),
    _sweep("b=" + "9" * 400, "sweep b = 9999", name="sweep-huge-int"),
    _sweep("zz=1", "sweep zz: no selected algorithm has a parameter 'zz'; valid: pop, b, k"),
    _sweep("P_c=0.3", "sweep P_c: no selected algorithm has a parameter 'P_c'"),
    _sweep("pop=0", "sweep pop value 0; expected integers pop >= 2"),
    _sweep("pop=30.5", "sweep pop value 30.5; expected integers pop >= 2"),
    _sweep("pop=1e9", "sweep pop value 1000000000.0; expected integers pop >= 2"),
    _sweep("pop=100000000", "sweep pop = 100000000 exceeds the cap of 1000000"),
    _sweep("pop=nan", "sweep pop value nan; expected integers pop >= 2"),
    Hostile("sweep-twice", ("bench", *FAST, "--sweep", "k=0.2", "--sweep", "k=0.4",
                            "--out", "{out}"), message="sweep lists k more than once"),
    Hostile("sweep-too-many-tasks",
            ("bench", *FAST, "--sweep", "k=" + ",".join(f"{i + 1}" for i in range(99)),
             "--sweep", "pop=" + ",".join(str(i) for i in range(2, 2002)),
             "--sweep", "b=" + ",".join(f"{i / 10}" for i in range(1, 11)), "--out", "{out}"),
            message="tasks exceed the cap of 1,000,000"),
    # --sweep-file
    _file("syntax", "[sweep\nk = [0.2]", "--sweep-file"),
    _file("binary", "\x00\x01\x02", "--sweep-file"),
    _file("empty", "", "no [sweep] table"),
    _file("unknown-table", "[sweep]\nk = [0.2]\n[other]\nx = 1\n", "unknown key(s) other"),
    _file("not-a-table", "sweep = 3\n", "no [sweep] table"),
    _file("scalar", "[sweep]\nk = 0.2\n", "sweep k must be a non-empty list of numbers"),
    _file("nan-scalar", "[sweep]\nk = nan\n", "sweep k must be a non-empty list of numbers"),
    _file("empty-list", "[sweep]\nk = []\n", "sweep k must be a non-empty list"),
    _file("nan", "[sweep]\nk = [nan]\n", "sweep k = nan is not a finite number"),
    _file("inf", "[sweep]\nk = [0.2, inf]\n", "sweep k = inf is not a finite number"),
    _file("minus-inf", "[sweep]\nb = [-inf]\n", "sweep b = -inf is not a finite number"),
    _file("huge", "[sweep]\nk = [1e300]\n", "sweep k = 1e+300 is outside (0, 100] for iwoa"),
    _file("tiny-negative", "[sweep]\nk = [-1e-300]\n", "sweep k = -1e-300 is outside"),
    _file("string", "[sweep]\nk = ['0.2']\n", "sweep k must be a number, got '0.2'"),
    _file("bool", "[sweep]\nk = [true]\n", "sweep k must be a number, got True"),
    _file("nested", "[sweep]\nk = [[0.2]]\n", "sweep k must be a number, got [0.2]"),
    _file("deep", "[sweep]\nk = " + "[" * 2000 + "]" * 2000 + "\n", "--sweep-file"),
    _file("pop-float", "[sweep]\npop = [30.0]\n", "sweep pop value 30.0; expected integers"),
    _file("unknown-name", "[sweep]\nkk = [1]\n", "sweep kk: no selected algorithm"),
    Hostile("sweep-file-missing", ("bench", *FAST, "--sweep-file", "/nonexistent/s.toml",
                                   "--out", "{out}"), message="no such file"),
    Hostile("sweep-file-folder", ("bench", *FAST, "--sweep-file", "/", "--out", "{out}"),
            message="is a folder, expected a TOML file"),
    # --block
    *[Hostile(f"block-{v}", ("bench", *FAST, f"--block={v}", "--out", "{out}"),
              message="argument --block: must be a positive integer")
      for v in ("0", "-1", "nan", "inf", "-inf", "1e300", "2.5", "x")],
    # --scheduler and --scheduler-timeout
    Hostile("scheduler-unreachable", ("bench", *FAST[:-2], "--scheduler", DEAD,
                                      "--scheduler-timeout", "1", "--out", "{out}"),
            message=f"--scheduler '{DEAD}': cannot connect within 1 s"),
    Hostile("scheduler-garbage", ("bench", *FAST[:-2], "--scheduler", "not a scheduler",
                                  "--scheduler-timeout", "1", "--out", "{out}"),
            message="--scheduler 'not a scheduler': cannot connect"),
    Hostile("scheduler-bad-port", ("bench", *FAST[:-2], "--scheduler", "tcp://127.0.0.1:99999",
                                   "--scheduler-timeout", "1", "--out", "{out}"),
            message="cannot connect"),
    Hostile("scheduler-nan", ("bench", *FAST[:-2], "--scheduler", "nan",
                              "--scheduler-timeout", "1", "--out", "{out}"),
            message="--scheduler 'nan': cannot connect"),
    Hostile("scheduler-empty", ("bench", *FAST[:-2], "--scheduler", "", "--out", "{out}"),
            message="--scheduler needs an address"),
    Hostile("scheduler-and-jobs", ("bench", *FAST, "--scheduler", DEAD, "--out", "{out}"),
            message="--jobs and --scheduler exclude each other"),
    *[Hostile(f"scheduler-timeout-{v}", ("bench", *FAST, f"--scheduler-timeout={v}",
                                         "--out", "{out}"),
              message="argument --scheduler-timeout: must be a positive number")
      for v in ("nan", "inf", "-inf", "0", "-1", "abc")],
    Hostile("scheduler-timeout-huge", ("bench", *FAST, "--scheduler-timeout", "1e300",
                                       "--out", "{out}"),
            message="--scheduler-timeout 1e+300; expected at most 3600 s"),
    # --tasks
    Hostile("tasks-is-a-file", ("bench", *FAST, "--tasks", "{case}", "--out", "{out}"),
            case="not a folder", message="--tasks", expect=2),
]


@pytest.mark.parametrize("h", CASES, ids=[h.id for h in CASES])
def test_hostile_bench(h, tmp_path, capsys):
    run(h, tmp_path, capsys)
    assert not list(tmp_path.glob(".out.bench-tasks/*")), "a rejected run stored tasks"
