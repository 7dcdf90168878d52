"""Throwaway check: the distribution tests of test_optimizer_oracles.py against jerklib's earlier
MPA, PSO and GWO (commit 7eec390, before they followed MPA.m, PSO.m/PSO.py and GWO.m) and HHO
(commit c6ab3fe, hawks moved together from the positions at the start of the iteration).

Run from the repository root: ``.venv/bin/python tests/oracles_against_old.py``. It copies the old
``jerklib/optimizers`` out of git into a temporary package ``old_optimizers`` and prints, for each
algorithm and function, the rank-sum p-value of the old code against the transcription (the
tests require p > 1e-3) and, for comparison, of the current code.
"""

import importlib
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from optimizer_oracles import ORACLES  # noqa: E402
from test_optimizer_oracles import (  # noqa: E402
    DISTRIBUTION_FUNCTIONS,
    ORACLE_SEEDS,
    P_MIN,
    SEEDS,
    rank_sum_p,
)

from jerklib.experiments import functions  # noqa: E402
from jerklib.optimizers import minimize_runs  # noqa: E402

OLD_COMMIT = {"mpa": "7eec390", "pso": "7eec390", "gwo": "7eec390", "hho": "c6ab3fe"}
FILES = ("__init__", "base", "gwo", "hho", "iwoa", "iwoa_pso", "mpa", "pso", "woa")


def old_package(commit: str) -> object:
    root = Path(tempfile.mkdtemp(prefix="old-optimizers-"))
    name_ = f"old_optimizers_{commit}"
    pkg = root / name_
    pkg.mkdir()
    for name in FILES:
        text = subprocess.run(["git", "show", f"{commit}:jerklib/optimizers/{name}.py"],
                              capture_output=True, text=True, check=True).stdout
        text = text.replace("jerklib.optimizers", name_)
        (pkg / f"{name}.py").write_text(text)
    sys.path.insert(0, str(root))
    return importlib.import_module(name_)


def main() -> None:
    packages = {c: old_package(c) for c in set(OLD_COMMIT.values())}
    print(f"{'algorithm':9} {'function':8} {'p old':>10} {'p now':>10} "
          f"{'old mean':>11} {'now mean':>11} {'oracle mean':>11}")
    for algorithm in ("mpa", "pso", "gwo", "hho"):
        old = packages[OLD_COMMIT[algorithm]]
        for name in DISTRIBUTION_FUNCTIONS:
            f = functions.get(name)
            theirs, _ = ORACLES[algorithm](f, f.lower, f.upper, 30, 500, ORACLE_SEEDS)
            was = np.array([r.fun for r in old.minimize_runs(f, f.lower, f.upper, algorithm,
                                                             pop=30, iters=500, seeds=SEEDS)])
            now = np.array([r.fun for r in minimize_runs(f, f.lower, f.upper, algorithm, pop=30,
                                                         iters=500, seeds=SEEDS)])
            p_old, p_now = rank_sum_p(was, theirs), rank_sum_p(now, theirs)
            flag = "FAILS" if p_old <= P_MIN else "passes"
            print(f"{algorithm:9} {name:8} {p_old:10.2e} {p_now:10.2e} {was.mean():11.3e} "
                  f"{now.mean():11.3e} {theirs.mean():11.3e}  old {flag}", flush=True)


if __name__ == "__main__":
    main()
