"""``pip install .`` (a wheel, not editable) in a fresh venv gives a working jerklib without the
checkout: ``jerklib plan --example paper`` and ``jerklib bench`` with the paper's tables.

The fresh venv gets the dependencies from this test run's environment through a ``.pth`` line
(no download); jerklib itself comes only from the wheel, which the test checks.
"""

import json
import os
import shutil
import site
import subprocess
import sys
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"  # a copy, so that the build leaves nothing in the checkout
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(
        ".git", ".venv", "build", "out", "reports", "__pycache__", "*.egg-info", ".pytest_cache",
        "__marimo__"))
    dist = tmp / "dist"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                    "-q", "-w", str(dist), str(src)], check=True, capture_output=True,
                   cwd=tmp, env={**os.environ, "PIP_NO_INDEX": "1"})
    wheel, = dist.glob("jerklib-*.whl")
    env_dir = tmp / "venv"
    venv.EnvBuilder(with_pip=False).create(env_dir)
    py = env_dir / "bin" / "python"
    purelib = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_path("
                              "'purelib'))"], check=True, capture_output=True,
                             text=True).stdout.strip()
    deps = [p for p in site.getsitepackages() if Path(p).is_dir()]
    (Path(purelib) / "_test_deps.pth").write_text("\n".join(deps) + "\n")
    subprocess.run([sys.executable, "-m", "pip", "--python", str(py), "install", "--no-deps",
                    "-q", str(wheel)], check=True, capture_output=True, cwd=tmp)
    work = tmp / "elsewhere"  # no checkout here
    work.mkdir()
    return env_dir, work


def _run(env_dir, work, *args):
    return subprocess.run([str(env_dir / "bin" / "jerklib"), *args], cwd=work,
                          capture_output=True, text=True, timeout=600)


def test_wheel_holds_the_package_data(installed):
    env_dir, work = installed
    code = ("import jerklib, jerklib.paper as p; print(jerklib.__file__); "
            "print(p.CASE_FILE.is_file(), p.TABLES_FILE.is_file())")
    out = subprocess.run([str(env_dir / "bin" / "python"), "-c", code], cwd=work,
                         capture_output=True, text=True, check=True).stdout.split("\n")
    assert str(env_dir) in out[0] and str(ROOT) not in out[0]
    assert out[1] == "True True"


def test_wheel_plans_the_paper_example(installed):
    env_dir, work = installed
    proc = _run(env_dir, work, "plan", "--example", "paper", "--no-baselines", "--out", "o")
    assert proc.returncode == 0, proc.stderr
    result = json.loads((work / "o" / "result.json").read_text())
    assert result["feasible"] and abs(result["total_time"] - 19.89) < 0.05
    assert (work / "o" / "report.html").is_file()


def test_wheel_bench_has_the_paper_tables(installed):
    env_dir, work = installed
    proc = _run(env_dir, work, "bench", "--functions", "F1,F9", "--algorithms", "iwoa-pso,woa",
                "--runs", "2", "--iters", "5", "--jobs", "1", "--out", "b")
    assert proc.returncode == 0, proc.stderr
    tables = (work / "b" / "tables.md").read_text()
    assert "Mean, paper (printed)" in tables and "4.0" in tables  # printed means beside ours
    doc = json.loads((work / "b" / "bench.json").read_text())
    assert any(r.get("paper_mean") is not None for r in doc["records"])
