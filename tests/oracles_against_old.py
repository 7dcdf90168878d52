"""Throwaway check: the distribution tests of test_optimizer_oracles.py against jerklib's earlier
MPA, PSO and GWO (commit 7eec390, before they followed MPA.m, PSO.m/PSO.py and GWO.m).

Run from the repository root: ``.venv/bin/python tests/oracles_against_old.py``. It copies the old
``jerklib/optimizers`` out of git into a temporary package ``old_optimizers`` and prints, for each
algorithm and function, the rank-sum p-value of the old code against the transcription (the
tests require p > 1e-3) and, for comparison, of the current code.
"""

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

OLD_COMMIT = "7eec390"
FILES = ("__init__", "base", "gwo", "hho", "iwoa", "iwoa_pso", "mpa", "pso", "woa")


def old_package() -> object:
    root = Path(tempfile.mkdtemp(prefix="old-optimizers-"))
    pkg = root / "old_optimizers"
    pkg.mkdir()
    for name in FILES:
        text = subprocess.run(["git", "show", f"{OLD_COMMIT}:jerklib/optimizers/{name}.py"],
                              capture_output=True, text=True, check=True).stdout
        text = text.replace("jerklib.optimizers", "old_optimizers")
        (pkg / f"{name}.py").write_text(text)
    sys.path.insert(0, str(root))
    import old_optimizers

    return old_optimizers


def main() -> None:
    old = old_package()
    print(f"{'algorithm':9} {'function':8} {'p old':>10} {'p now':>10} "
          f"{'old mean':>11} {'now mean':>11} {'oracle mean':>11}")
    for algorithm in ("mpa", "pso", "gwo"):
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
