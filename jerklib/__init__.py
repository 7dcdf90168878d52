"""jerklib: time-jerk optimal trajectory planning (quintic B-spline + IWOA-PSO and peers).

Implements and checks Serial Manipulator Time-Jerk Optimal Trajectory Planning Based on Hybrid
IWOA-PSO Algorithm (IEEE Access). Units at the interface: degrees, seconds, millimetres.

The names a user needs are here::

    import jerklib
    case = jerklib.load_case("data/paper_case.toml")   # or jerklib.example_case("paper")
    result = jerklib.plan(case)                          # optimise, repair, evaluate exactly
    ev = jerklib.evaluate(case, [6, 6, 6, 6, 6])         # one timing, exact maxima and check

The numerical core is the top-level modules (``spline``, ``kinematics``, ``case``, ``limits``,
``motion``, ``objective``, ``evaluation``, ``planning``, ``optimizers``); the subpackages
``baselines``, ``experiments``, ``paper``, ``outputs`` and ``cli`` are built on it and the core
never imports them.
"""

__version__ = "0.1.0"

_EXPORTS = {
    "Case": "jerklib.case", "example_case": "jerklib.case", "load_case": "jerklib.case",
    "InfeasibleError": "jerklib.errors", "InputError": "jerklib.errors",
    "JerklibError": "jerklib.errors",
    "Evaluation": "jerklib.evaluation", "evaluate": "jerklib.evaluation",
    "Robot": "jerklib.kinematics", "Limits": "jerklib.limits", "Motion": "jerklib.motion",
    "minimize": "jerklib.optimizers",
    "PlanResult": "jerklib.planning", "plan": "jerklib.planning",
    "settings_with": "jerklib.planning",
    "Interpolator": "jerklib.spline", "Trajectory": "jerklib.spline",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    # Lazy: ``import jerklib`` stays cheap (the command line starts fast and handles Ctrl-C
    # from its first moment); each name loads its module on first use.
    if name in _EXPORTS:
        import importlib

        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'jerklib' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
