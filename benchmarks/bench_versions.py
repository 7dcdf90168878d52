"""The same measurements on two checkouts, side by side: exact metrics (candidates/s at batch
1, 30, 1000) and one IWOA-PSO plan of the paper's case (30 x 100), medians of 7 and 5 repeats.

Run: ``git worktree add /tmp/old REV`` then
``.venv/bin/python benchmarks/bench_versions.py /tmp/old .`` (each checkout is measured in a
fresh process of this venv; run it twice, the machine is noisy).
"""

import json
import subprocess
import sys

from jerklib.outputs import markdown

CODE = r"""
import json, os, sys, time
os.environ["OPENBLAS_NUM_THREADS"] = "1"
sys.path.insert(0, sys.argv[1])
import numpy as np
from jerklib.case import load_case
from jerklib.memory import keep_freed_memory
from jerklib.planning import plan
keep_freed_memory()
case = load_case(os.path.join(sys.argv[1], "data", "paper_case.toml"))
interp = case.interpolator()
rng = np.random.default_rng(0)
rates = []
for B in (1, 30, 1000):
    H = rng.uniform(0.5, 10, (B, 5))
    interp.metrics(H)
    reps = max(3, 3000 // B)
    ts = []
    for _ in range(7):
        t0 = time.perf_counter()
        for _ in range(reps):
            interp.metrics(H)
        ts.append((time.perf_counter() - t0) / reps)
    rates.append(B / float(np.median(ts)))
ts = []
for _ in range(5):
    t0 = time.perf_counter()
    plan(case)
    ts.append(time.perf_counter() - t0)
print(json.dumps([*(f"{r:,.0f}" for r in rates), f"{np.median(ts):.4f}"]))
"""


def main(paths):
    print(markdown.header(["checkout", "batch 1 (cand/s)", "batch 30", "batch 1000",
                           "plan 30x100 (s)"]))
    for path in paths:
        out = subprocess.run([sys.executable, "-c", CODE, path], capture_output=True, text=True,
                             check=True, cwd=path).stdout.strip()
        print(markdown.row([path, *json.loads(out)]))


if __name__ == "__main__":
    main(sys.argv[1:] or ["."])
