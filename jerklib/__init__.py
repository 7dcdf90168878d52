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

from jerklib.case import Case, example_case, load_case  # noqa: E402
from jerklib.errors import InfeasibleError, InputError, JerklibError  # noqa: E402
from jerklib.evaluation import Evaluation, evaluate  # noqa: E402
from jerklib.kinematics import Robot  # noqa: E402
from jerklib.limits import Limits  # noqa: E402
from jerklib.motion import Motion  # noqa: E402
from jerklib.optimizers import minimize  # noqa: E402
from jerklib.planning import PlanResult, plan, settings_with  # noqa: E402
from jerklib.spline import Interpolator, Trajectory  # noqa: E402

__all__ = [
    "Case", "Evaluation", "InfeasibleError", "InputError", "Interpolator", "JerklibError",
    "Limits", "Motion", "PlanResult", "Robot", "Trajectory", "evaluate", "example_case",
    "load_case", "minimize", "plan", "settings_with",
]
