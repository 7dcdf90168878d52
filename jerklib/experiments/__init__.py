"""Experiment 1 (F1-F23 x 7 optimizers) and the optimizer comparison on a case."""
