"""Experiment 1 (F1-F23 x 7 optimizers) and the optimizer comparison on a case.

- ``functions``: the F1-F23 registry.
- ``config``: what to run (``BenchConfig``) and the seeding contract.
- ``runner``: running the (variant, algorithm, function, run-block) tasks in a process pool or on
  a ``dask.distributed`` cluster, kept on disk for resuming (``run_block``, ``TaskStore``,
  ``run_pairs``, ``run_experiment``, ``bench``).
- ``results``: the immutable results (``PairResult``, ``ExperimentResult``), written to and read
  from ``bench.json``.
- ``statistics``: Wilcoxon rank-sum and Friedman tests, mean ranks.
- ``tables``: the paper's printed Tables 4-6, ``bench.csv`` and ``tables.md``.
- ``compare``: the seven optimizers on a case's trajectory problem (``CompareResult``).
"""
