"""Baselines: the spline family's own optimum, minimum time and Pareto front; TOPP-RA; Ruckig."""
