"""Signals and faults: SIGINT and SIGTERM at several moments of ``plan`` and ``bench``, a disk
that fills up, an output folder on another filesystem. Each run must end with the documented
exit status, one line on stderr, no traceback, a consistent output folder (the previous set or
the new one, whole), nothing left in the temporary folder and no process left behind."""

import errno
import json
import os
import signal
import subprocess
import sys
import time
import uuid
from pathlib import Path

import numpy as np
import pytest
from harness import RUN_FILE, check_folder, snapshot

STATUS = {signal.SIGINT: 130, signal.SIGTERM: 143}
QUICK_PLAN = ["plan", "--example", "paper", "--iters", "5", "--no-baselines", "--out"]


def _spawn(argv, tmp_path, mark):
    env = {**os.environ, "TMPDIR": str(tmp_path / "tmp"), "JERKLIB_TEST_MARK": mark}
    (tmp_path / "tmp").mkdir(exist_ok=True)
    return subprocess.Popen([sys.executable, "-m", "jerklib", *argv], cwd=tmp_path, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def _marked_processes(mark: str) -> list[int]:
    pids = []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            if f"JERKLIB_TEST_MARK={mark}".encode() in (proc / "environ").read_bytes():
                pids.append(int(proc.name))
        except OSError:
            continue
    return pids


def _interrupt(argv, tmp_path, sig, delay):
    mark = uuid.uuid4().hex
    proc = _spawn(argv, tmp_path, mark)
    time.sleep(delay)
    proc.send_signal(sig)
    try:
        _, err = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()
        raise AssertionError(f"no exit 60 s after {sig.name}") from None
    deadline = time.time() + 10
    while _marked_processes(mark) and time.time() < deadline:
        time.sleep(0.2)
    assert not _marked_processes(mark), "processes left running after the command ended"
    assert "Traceback" not in err, err
    assert len(err.strip().splitlines()) <= 3, err
    assert not list((tmp_path / "tmp").iterdir()), "temporary files left behind"
    return proc.returncode, err


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=lambda s: s.name)
@pytest.mark.parametrize("delay", [0.4, 1.2, 2.5])
def test_plan_interrupted(tmp_path, sig, delay):
    from jerklib.cli import main

    out = tmp_path / "out"
    assert main([*QUICK_PLAN, str(out)]) == 0
    previous = snapshot(out)
    status, err = _interrupt(["plan", "--example", "paper", "--out", "out"], tmp_path, sig, delay)
    assert status in (STATUS[sig], 0), (status, err)
    check_folder(out, status)
    if status != 0:
        assert snapshot(out) == previous, "an interrupted run changed the previous set"


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=lambda s: s.name)
@pytest.mark.parametrize("delay", [0.6, 2.0])
def test_bench_interrupted(tmp_path, sig, delay):
    argv = ["bench", "--functions", "F1,F5,F9,F10,F12,F13", "--runs", "20", "--iters", "2000",
            "--jobs", "2", "--out", "b"]
    status, err = _interrupt(argv, tmp_path, sig, delay)
    assert status in (STATUS[sig], 0), (status, err)
    out = tmp_path / "b"
    assert not out.exists() or status == 0
    check_folder(out, status)


def test_disk_full_keeps_the_previous_set(tmp_path, monkeypatch, capsys):
    from jerklib.cli import main
    from jerklib.outputs import files

    out = tmp_path / "out"
    assert main([*QUICK_PLAN, str(out)]) == 0
    previous = snapshot(out)
    real = files.OutputSet.write_text

    def full(self, name, text):
        if name == "report.html":
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(self.path(name)))
        return real(self, name, text)

    monkeypatch.setattr(files.OutputSet, "write_text", full)
    capsys.readouterr()
    status = main([*QUICK_PLAN, str(out)])
    err = capsys.readouterr().err
    assert status == 4 and "No space left on device" in err and err.count("\n") == 1
    assert snapshot(out) == previous
    check_folder(out, 4)


def test_closed_stdout_pipe(tmp_path):
    proc = subprocess.run(f"{sys.executable} -m jerklib plan --example paper --iters 5 "
                          f"--no-baselines --out out | head -c 0", shell=True, cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)
    assert "Traceback" not in proc.stderr and "BrokenPipe" not in proc.stderr, proc.stderr
    record = json.loads((tmp_path / "out" / RUN_FILE).read_text())
    assert "result.json" in record["files"]


@pytest.mark.skipif(not Path("/dev/shm").is_dir(), reason="no /dev/shm")
def test_output_folder_on_another_filesystem(tmp_path, capsys):
    from jerklib.cli import main

    shm = Path("/dev/shm") / f"jerklib-test-{uuid.uuid4().hex}"
    shm.mkdir()
    if os.stat(shm).st_dev == os.stat(tmp_path).st_dev:
        shm.rmdir()
        pytest.skip("/dev/shm is on the same filesystem as the test folder")
    try:
        out = shm / "out"
        for _ in range(2):  # a first set, then a second one swapped in on that filesystem
            assert main([*QUICK_PLAN, str(out)]) == 0
        check_folder(out, 0)
    finally:
        import shutil

        shutil.rmtree(shm, ignore_errors=True)


def _long_case(tmp_path, via: int = 151) -> str:
    """A path of ``via`` via points (150 intervals by default: a plan and baselines that take
    minutes)."""
    rng = np.random.default_rng(0)
    P = np.vstack([np.zeros(6), np.cumsum(rng.normal(0, 8, (via - 1, 6)), axis=0)])
    np.savetxt(tmp_path / "path.csv", P, delimiter=",", header="q1,q2,q3,q4,q5,q6",
               comments="")
    (tmp_path / "case.toml").write_text(
        '[path]\nvia_points_file = "path.csv"\n[limits]\n'
        "velocity = [100.0, 95.0, 100.0, 150.0, 130.0, 110.0]\n"
        "acceleration = [45.0, 40.0, 75.0, 70.0, 90.0, 80.0]\n"
        "jerk = [60.0, 60.0, 55.0, 70.0, 75.0, 70.0]\n", encoding="utf-8")
    return "case.toml"


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=lambda s: s.name)
def test_long_plan_interrupted(tmp_path, sig):
    argv = ["plan", _long_case(tmp_path), "--algorithm", "slsqp", "--out", "out"]
    status, err = _interrupt(argv, tmp_path, sig, 4.0)
    assert status == STATUS[sig], (status, err)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=lambda s: s.name)
@pytest.mark.parametrize("after", [1.0, 2.0, 3.0])
def test_short_plan_interrupted_while_its_baselines_run(tmp_path, sig, after):
    """6 via points, every baseline (the free_states ones included), in one process: a signal
    ``after`` s (the plan, the baselines, the recording or the report) ends it in one line,
    with no output folder."""
    argv = ["plan", _long_case(tmp_path, via=6), "--algorithm", "slsqp", "--out", "out"]
    status, err = _interrupt(argv, tmp_path, sig, after)
    assert len(err.strip().splitlines()) <= 1, err
    assert status in (STATUS[sig], 0), (status, err)
    check_folder(tmp_path / "out", status)
    if status != 0:
        assert not (tmp_path / "out").exists()
