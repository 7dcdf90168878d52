"""Where the time of one ``jerklib plan`` goes, in both of its processes: the start and end of
each main part, in seconds from this script's start (the command's own start-up included).

    .venv/bin/python benchmarks/plan_timeline.py CASE.toml [plan options ...]

e.g. ``benchmarks/plan_timeline.py /tmp/case.toml --algorithm slsqp``, with the case from
``bench_gradient_planner.write_case``; the output goes to a temporary folder. Each part is
timed by wrapping its function (``functools.wraps`` keeps the name, so the parts sent to the
second process are found there too); rows are printed as they end, ``P`` for the command's
process, ``W`` for its worker. Single-threaded BLAS, as the ``jerklib`` command sets it.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import functools  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

T0 = time.perf_counter()
PARENT = os.getpid()

PARTS = [
    ("jerklib.cli.plan", None, "plan"),
    ("jerklib.baselines", None, "independent_baselines"),
    ("jerklib.baselines", None, "free_states_min_time"),
    ("jerklib.baselines", None, "run_baselines"),
    ("jerklib.free_states", None, "front_chain"),
    ("jerklib.free_states", None, "project"),
    ("jerklib.baselines.external", None, "toppra_baseline"),
    ("jerklib.baselines.external", None, "ruckig_optimized_states"),
    ("jerklib.outputs.recording", None, "record_plan"),
    ("jerklib.outputs.report", None, "draft_report"),
    ("jerklib.outputs.report", None, "draft_curves"),
    ("jerklib.outputs.files", "OutputSet", "write_json"),
    ("jerklib.outputs.files", "OutputSet", "write_text"),
    ("jerklib.outputs.report", None, "render"),
    ("jerklib.outputs.report", None, "write_report"),
    ("jerklib.outputs.files", "OutputSet", "commit"),
]


def timed(f, label):
    @functools.wraps(f)
    def part(*args, **kwargs):
        t = time.perf_counter()
        try:
            return f(*args, **kwargs)
        finally:
            end = time.perf_counter()
            who = "P" if os.getpid() == PARENT else "W"
            print(f"{who} {label:24s} {t - T0:6.3f} -> {end - T0:6.3f}  ({end - t:.3f} s)",
                  file=sys.stderr, flush=True)
    return part


class _WrapOnLoad:
    """A meta-path finder that wraps ``PARTS`` in each module as it is loaded, so that the
    modules the command loads late (rerun-sdk with the recording, toppra with TOPP-RA) are
    still loaded when the command loads them."""

    def find_spec(self, name, path=None, target=None):
        parts = [(owner, attr) for module, owner, attr in PARTS if module == name]
        if not parts:
            return None
        import importlib.machinery

        spec = importlib.machinery.PathFinder.find_spec(name, path)
        if spec is None or spec.loader is None:
            return spec
        exec_module = spec.loader.exec_module

        def exec_and_wrap(module):
            exec_module(module)
            for owner, attr in parts:
                holder = getattr(module, owner) if owner else module
                if hasattr(holder, attr):  # parts of other versions of the code are left out
                    setattr(holder, attr, timed(getattr(holder, attr), attr))

        spec.loader.exec_module = exec_and_wrap
        return spec


def main():
    sys.meta_path.insert(0, _WrapOnLoad())
    from jerklib.cli import main as cli

    with tempfile.TemporaryDirectory() as out:
        status = cli(["plan", *sys.argv[1:], "--out", out])
    print(f"P {'command returned':24s} {time.perf_counter() - T0:6.3f}", file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())
