"""Case files: a robot, via points, limits and planning settings in one TOML file.

A case file (see ``data/paper_case.toml``) has these tables; units are degrees, seconds and
millimetres throughout::

    name = "..."
    [robot]        # optional; standard DH: a, alpha, d, offset (mm, deg); or a URDF robot:
                   # urdf = "arm.urdf" (relative to the case file) and tip = "tool0" (the
                   # tool frame), or example = "ur5" / "panda" (example-robot-data), with
                   # optional base (a frame), payload_mass (kg) and payload_com (3 numbers,
                   # mm in the tip frame); see jerklib.urdf. Needs the robots extra.
    [path]         # via_points (n+1 rows x N joints, deg), or via_points_file: a CSV file
                   # of the same rows (relative to the case file; see read_via_points_csv);
                   # optional start_velocity,
                   # start_acceleration, end_velocity, end_acceleration (N each, deg/s, deg/s²)
                   # and reference_intervals (n, s): the unoptimized timing to compare against.
                   # Or, with a [robot], tool_poses (n+1 rows of x, y, z in mm and extrinsic
                   # x-y-z Euler angles in deg) and ik_seed (N, deg): the via points are then
                   # found by inverse kinematics along the path (the paper's Section IV.B step)
    [limits]       # velocity, acceleration, jerk: N positive numbers each (deg/s, /s^2, /s^3);
                   # optional position = N pairs [min, max] (deg), holding every via point;
                   # torque = N positive numbers (N·m), with a URDF robot only. A URDF
                   # robot's position, velocity and effort (torque) limits are the defaults
                   # of position, velocity and torque; position = "none" or torque = "none"
                   # switches such a default off. A URDF has no acceleration or jerk limits.
    [objective]    # k_t, k_j, elastic, penalty = [a1, a2, a3], interval_bounds = [lo, hi] (s),
                   # position_penalty = a4 (used only with [limits] position),
                   # torque_penalty = a5 per N·m (used only with torque limits)
    [optimizer]    # algorithm, population, iterations, seed, plus algorithm parameters;
                   # family = "spline" (default, the paper's C4 spline) or "free_states"
                   # (jerklib.free_states; solved by algorithm "slsqp", the default there)

Loading validates everything and raises ``CaseError`` (a ``ValueError``) whose one-line message
names the file, the key and the problem. Unknown keys are errors, with a suggestion for
misspellings.

Ranges (``jerklib.resources``), which keep every figure of the exact evaluation finite:
via points |angle| <= 1e6 deg and at most 10,001 of them; limits in [1e-9, 1e9] (deg/s,
deg/s², deg/s³), boundary values within the limits; reference intervals and both
``interval_bounds`` in [1e-6, 1e6] s; ``elastic`` in (0, 1e12], penalties in [0, 1e12];
population, iterations and seed as in ``OptimizerSettings``, and the optimizer's estimated
memory within ``jerklib.resources.MEMORY_CAP``.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from jerklib import resources
from jerklib.errors import CaseError, InputError
from jerklib.kinematics import Robot
from jerklib.limits import KINDS, POSITION, TORQUE, UNITS, Limits, as_vector
from jerklib.spline import Interpolator
from jerklib.urdf import UrdfRobot
from jerklib.validation import finite_array

__all__ = ["EXAMPLES", "FAMILIES", "Case", "Limits", "ObjectiveSettings", "OptimizerSettings",
           "example_case", "load_case", "parse_case", "read_via_points_csv"]

EXAMPLES_DIR = Path(__file__).with_name("examples")
EXAMPLES = {"paper": "the paper's case study: Tables 7-9 and the Section IV.B settings"}
"""Case files shipped with the package (``example_case(name)``); ``data/paper_case.toml`` in
the repository is the same file as ``paper``, the one to copy and edit."""

# Section IV.B settings, and the documented choices where the paper is silent.
DEFAULT_K_T = 0.7
DEFAULT_ELASTIC = 0.3  # not given in the paper; paper-notes: closest round value to T = 19.85 s
DEFAULT_PENALTY = (1000.0, 1000.0, 1000.0)  # a1, a2, a3; see jerklib.objective
DEFAULT_POSITION_PENALTY = 1000.0  # a4, per degree beyond [limits] position
DEFAULT_TORQUE_PENALTY = 1000.0  # a5, per N·m beyond [limits] torque
DEFAULT_INTERVAL_BOUNDS = (0.1, 10.0)  # s; not given in the paper
DEFAULT_ALGORITHM = "iwoa-pso"
DEFAULT_POPULATION = 30
DEFAULT_ITERATIONS = 100
# Section IV.B: crossover probability P_c = 0.4; Eq. (19) k = 0.4. Applied where the algorithm
# has such a parameter. ``crossover`` in a case file is the optimizer's ``P_c``.
SECTION_IVB_PARAMS = {"P_c": 0.4, "k": 0.4}
PARAM_ALIASES = {"crossover": "P_c"}
GRADIENT_ALGORITHMS = ("slsqp",)
"""Algorithms that are not metaheuristics: ``slsqp`` is multi-start SLSQP with exact gradients
on the constrained problem (``jerklib.planning.plan_slsqp``); population, iterations and
algorithm parameters do not apply to it."""


FAMILIES = ("spline", "free_states")
"""Trajectory families a plan can use: ``spline``, the paper's C4 quintic B-spline (only the
intervals are free; every algorithm), and ``free_states`` (``jerklib.free_states``: the
via-point velocities and accelerations are free too; SLSQP with exact gradients only)."""
FAMILY_ALGORITHM = ("family 'free_states' is solved by SLSQP with exact gradients (algorithm "
                    "'slsqp'); the metaheuristics optimise the C4 spline's intervals only, got "
                    "algorithm {algorithm!r}")


def check_algorithm(name) -> str:
    """``name`` if it is a metaheuristic of ``jerklib.optimizers`` or in
    ``GRADIENT_ALGORITHMS``; else ``InputError`` listing the valid names."""
    from jerklib.optimizers import ALGORITHMS

    if isinstance(name, str) and (name in ALGORITHMS or name in GRADIENT_ALGORITHMS):
        return name
    raise InputError(f"unknown algorithm {name!r}; valid: "
                     f"{', '.join([*ALGORITHMS, *GRADIENT_ALGORITHMS])}")
WEIGHT_MAX = 1e12  # the largest elastic coefficient and penalty weight accepted


def _is_number(value) -> bool:
    return not isinstance(value, bool | np.bool_) and isinstance(value, int | float | np.integer
                                                                 | np.floating)


def _in_range(arr: np.ndarray, name: str, lo: float, hi: float, unit: str, constant: str) -> None:
    """Raise ``InputError`` naming the first entry of ``arr`` outside [lo, hi]."""
    bad = np.argwhere((arr < lo) | (arr > hi))
    if bad.size:
        idx = tuple(int(i) for i in bad[0])
        label = f"{name}{list(idx)}".replace("[]", "")
        raise InputError(f"{label} = {arr[idx]:g} is outside [{lo:g}, {hi:g}] {unit} "
                         f"(jerklib.resources.{constant})")


def check_params(params: Mapping, label: str = "optimizer parameter") -> dict:
    """Algorithm parameters (names as stored: ``P_c``, not ``crossover``), each a finite
    number within the range of every algorithm that has it; raises ``InputError`` naming it."""
    from jerklib.optimizers import ALGORITHMS

    out = {}
    for key, value in params.items():
        owners = [cls for cls in ALGORITHMS.values() if key in cls.defaults]
        if not owners:
            known = sorted(set(PARAM_ALIASES).union(*(c.defaults for c in ALGORITHMS.values())))
            raise InputError(f"{label} {key!r} is unknown; valid: {', '.join(known)}")
        for cls in owners:
            out[key] = cls.check_param(key, value, f"{label} {key}")
    return out


@dataclass(frozen=True)
class ObjectiveSettings:
    """The ``[objective]`` table: the weights of Eq. (1) (the callable is
    ``jerklib.objective.TimeJerkObjective``, its value ``PlanResult.objective_value``).
    ``k_t + k_j == 1``; ``penalty`` = (a1, a2, a3);
    ``position_penalty`` = a4 (per degree beyond ``[limits] position``, when given);
    ``torque_penalty`` = a5 (per N·m beyond ``[limits] torque``, when given)."""

    k_t: float = DEFAULT_K_T
    k_j: float = 1 - DEFAULT_K_T
    elastic: float = DEFAULT_ELASTIC
    penalty: tuple[float, float, float] = DEFAULT_PENALTY
    interval_bounds: tuple[float, float] = DEFAULT_INTERVAL_BOUNDS
    position_penalty: float = DEFAULT_POSITION_PENALTY
    torque_penalty: float = DEFAULT_TORQUE_PENALTY

    def __post_init__(self):
        for name in ("k_t", "k_j"):
            value = getattr(self, name)
            if not (_is_number(value) and math.isfinite(value) and 0 <= value <= 1):
                raise InputError(f"objective.{name} must be in [0, 1], got {value!r}")
        if abs(self.k_t + self.k_j - 1) > 1e-9:
            raise InputError(
                f"objective.k_t + objective.k_j must equal 1, got {self.k_t} + {self.k_j}"
            )
        if not (_is_number(self.elastic) and math.isfinite(self.elastic)
                and 0 < self.elastic <= WEIGHT_MAX):
            raise InputError(f"objective.elastic must be positive and at most {WEIGHT_MAX:g}, "
                             f"got {self.elastic!r}")
        penalty = tuple(self.penalty) if isinstance(self.penalty, tuple | list) else ()
        if len(penalty) != 3 or not all(_is_number(p) and math.isfinite(p)
                                        and 0 <= p <= WEIGHT_MAX for p in penalty):
            raise InputError(
                f"objective.penalty must be 3 numbers [a1, a2, a3] in [0, {WEIGHT_MAX:g}], got "
                f"{self.penalty!r}"
            )
        for key in ("position_penalty", "torque_penalty"):
            a = getattr(self, key)
            if not (_is_number(a) and math.isfinite(a) and 0 <= a <= WEIGHT_MAX):
                raise InputError(f"objective.{key} must be a number in [0, "
                                 f"{WEIGHT_MAX:g}], got {a!r}"[:200])
        bounds = tuple(self.interval_bounds) if isinstance(self.interval_bounds, tuple | list) \
            else ()
        if len(bounds) != 2 or not all(_is_number(b) and math.isfinite(b) for b in bounds) \
                or not 0 < bounds[0] < bounds[1]:
            raise InputError(
                f"objective.interval_bounds must be [lo, hi] with 0 < lo < hi (s), got "
                f"{self.interval_bounds!r}"
            )
        lo, hi = resources.INTERVAL_BOUNDS_RANGE
        if bounds[0] < lo or bounds[1] > hi:
            raise InputError(
                f"objective.interval_bounds {list(bounds)} must lie within [{lo:g}, {hi:g}] s "
                "(jerklib.resources.INTERVAL_BOUNDS_RANGE)"
            )

    def with_k_t(self, k_t: float) -> ObjectiveSettings:
        """The same objective with K_T = ``k_t`` and K_J = 1 - ``k_t``."""
        if isinstance(k_t, bool) or not isinstance(k_t, (int, float, np.floating)) \
                or not (math.isfinite(k_t) and 0 <= k_t <= 1):
            raise InputError(f"objective.k_t must be in [0, 1], got {k_t!r}")
        return replace(self, k_t=float(k_t), k_j=1 - float(k_t))


@dataclass(frozen=True)
class OptimizerSettings:
    """Which metaheuristic to run and how.

    ``params`` holds the algorithm parameters the user gave (``crossover`` is stored as the
    optimizer's ``P_c``). Each applies to the algorithms that have it, so one case file serves
    every algorithm (``jerklib compare``); a name no algorithm knows is an error at load time.
    ``algorithm_params()`` adds the Section IV.B values where they apply.
    """

    algorithm: str = DEFAULT_ALGORITHM
    population: int = DEFAULT_POPULATION
    iterations: int = DEFAULT_ITERATIONS
    seed: int = 0
    params: dict = field(default_factory=dict)
    family: str = "spline"  # FAMILIES; "free_states" needs algorithm "slsqp"

    def algorithm_params(self, algorithm: str | None = None) -> dict:
        """Parameters for ``algorithm`` (default: ours): Section IV.B defaults, then the user's."""
        from jerklib.optimizers import get

        if (algorithm or self.algorithm) in GRADIENT_ALGORITHMS:
            return {}
        defaults = get(algorithm or self.algorithm).defaults
        merged = {**SECTION_IVB_PARAMS, **self.params}
        return {k: v for k, v in merged.items() if k in defaults}

    def __post_init__(self):
        if not isinstance(self.algorithm, str):
            raise InputError(f"optimizer.algorithm must be a string, got {self.algorithm!r}")
        check_algorithm(self.algorithm)  # exact registry name, else the list of valid ones
        if not isinstance(self.family, str) or self.family not in FAMILIES:
            raise InputError(f"optimizer.family must be one of {', '.join(FAMILIES)}, got "
                             f"{self.family!r}"[:200])
        if self.family == "free_states" and self.algorithm not in GRADIENT_ALGORITHMS:
            raise InputError(FAMILY_ALGORITHM.format(algorithm=self.algorithm))
        for name, low, cap in (("population", 2, "MAX_POPULATION"),
                               ("iterations", 1, "MAX_ITERATIONS"),
                               ("seed", 0, "MAX_SEED")):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                what = "a non-negative integer" if low == 0 else f"an integer >= {low}"
                raise InputError(f"optimizer.{name} must be {what}, got {value!r}")
            resources.check_count(f"optimizer.{name}", value, cap)
        if not isinstance(self.params, Mapping):
            raise InputError(f"optimizer.params must be a mapping, got {self.params!r}")
        object.__setattr__(self, "params", check_params(self.params, "optimizer parameter"))


BOUNDARY_KEYS = ("start_velocity", "start_acceleration", "end_velocity", "end_acceleration")


def _finite_matrix(value, name: str) -> np.ndarray:
    """A read-only (rows >= 2, cols >= 1) float matrix with finite entries."""
    arr = finite_array(value, name)
    if arr.ndim != 2:
        raise InputError(f"{name} must be a list of rows (one per via point), got shape "
                         f"{arr.shape}")
    if arr.shape[0] < 2:
        raise InputError(f"{name} needs at least 2 via points, got {arr.shape[0]}")
    if arr.shape[1] < 1:
        raise InputError(f"{name} rows are empty")
    return arr


@dataclass(frozen=True, eq=False)
class Case:
    """A validated planning problem; validated on construction, from TOML or from Python.

    Attributes
    ----------
    name : str
    via_points : ndarray, shape (n + 1, N)
        Degrees; n + 1 >= 2 rows, N >= 1 joints, finite.
    boundary : dict of ndarray, shape (N,)
        start_velocity, start_acceleration, end_velocity, end_acceleration (deg/s, deg/s²);
        missing entries are zero. Each within the matching limit.
    limits : Limits
        (or a mapping with keys velocity, acceleration, jerk), N entries each.
    robot : Robot, UrdfRobot or None
        With N joints; ``[limits] torque`` needs a ``UrdfRobot`` (a robot with dynamics).
    reference_intervals : ndarray, shape (n,), or None
        The unoptimized timing, s, positive (the paper: 6 s each).
    objective : ObjectiveSettings
    optimizer : OptimizerSettings
    source : str
        Where the case came from (a file path), for messages.

    Raises
    ------
    InputError
        One line naming the field as in a case file (``[limits] jerk has 5 entries; expected
        6 (one per joint)``); ``parse_case`` and ``load_case`` prefix it with the file name.
    """

    name: str
    via_points: np.ndarray
    boundary: dict
    limits: Limits
    robot: Robot | UrdfRobot | None = None
    reference_intervals: np.ndarray | None = None
    objective: ObjectiveSettings = field(default_factory=ObjectiveSettings)
    optimizer: OptimizerSettings = field(default_factory=OptimizerSettings)
    source: str = ""

    def __post_init__(self):
        if not isinstance(self.name, str):
            raise InputError(f"name must be a string, got {self.name!r}")
        P = _finite_matrix(self.via_points, "[path] via_points")
        n1, N = P.shape
        resources.check_count("[path] via_points rows", n1, "MAX_VIA_POINTS")
        _in_range(P, "[path] via_points", -resources.ANGLE_MAX, resources.ANGLE_MAX, "deg",
                  "ANGLE_MAX")
        limits = self.limits
        if isinstance(limits, Mapping):
            unknown = set(limits) - {*KINDS, POSITION, TORQUE}
            if unknown:
                raise InputError(f"unknown key [limits] {sorted(unknown)[0]}; valid keys: "
                                 + ", ".join((*KINDS, POSITION, TORQUE)))
            missing = [k for k in KINDS if k not in limits]
            if missing:
                raise InputError(f"missing [limits] {missing[0]}")
            limits = Limits(**limits)
        if not isinstance(limits, Limits):
            raise InputError(f"limits must be a jerklib Limits, got {type(limits).__name__}")
        if limits.n_joints != N:
            raise InputError(f"[limits] velocity has {limits.n_joints} entries; expected {N} "
                             "(one per joint)")
        for kind in KINDS:
            _in_range(limits.of(kind), f"[limits] {kind}", *resources.LIMIT_RANGE, UNITS[kind],
                      "LIMIT_RANGE")
        if limits.torque is not None:
            _in_range(limits.torque, f"[limits] {TORQUE}", *resources.LIMIT_RANGE,
                      UNITS[TORQUE], "LIMIT_RANGE")
            if not getattr(self.robot, "has_dynamics", False):
                raise InputError("[limits] torque needs a [robot] with dynamics: urdf or "
                                 "example (a DH table has no masses)")
        if limits.position is not None:
            lo, hi = limits.position.T
            out = np.argwhere((P < lo) | (P > hi))
            if out.size:
                i, j = (int(k) for k in out[0])
                raise InputError(
                    f"[path] via_points[{i}, {j}] = {P[i, j]:g} is outside [limits] "
                    f"position[{j}] = [{lo[j]:g}, {hi[j]:g}] deg; no timing can meet it")
        if not isinstance(self.boundary, Mapping):
            raise InputError(f"boundary must be a mapping, got {type(self.boundary).__name__}")
        unknown = set(self.boundary) - set(BOUNDARY_KEYS)
        if unknown:
            raise InputError(f"unknown boundary key {sorted(unknown)[0]!r}; valid: "
                             + ", ".join(BOUNDARY_KEYS))
        boundary = {key: as_vector(self.boundary.get(key, np.zeros(N)), f"[path] {key}", N)
                    for key in BOUNDARY_KEYS}
        for key in BOUNDARY_KEYS:
            kind = key.split("_")[1]
            over = np.flatnonzero(np.abs(boundary[key]) > limits.of(kind))
            if over.size:
                j = int(over[0])
                raise InputError(
                    f"[path] {key}[{j}] = {boundary[key][j]:g} exceeds [limits] {kind}[{j}] = "
                    f"{limits.of(kind)[j]:g}; no timing can meet it"
                )
        if self.robot is not None:
            if not isinstance(self.robot, Robot | UrdfRobot):
                raise InputError("robot must be a jerklib Robot or UrdfRobot, got "
                                 f"{type(self.robot).__name__}")
            if self.robot.n_joints != N:
                raise InputError(f"[robot] has {self.robot.n_joints} joints; expected {N} "
                                 "(one per joint, as in [path] via_points)")
        ref = self.reference_intervals
        if ref is not None:
            ref = np.atleast_1d(np.asarray(ref, dtype=object))
            if ref.ndim != 1 or ref.size != n1 - 1:
                raise InputError(
                    f"[path] reference_intervals has {ref.size} entries; expected {n1 - 1} "
                    f"(one per interval between the {n1} via points)"
                )
            ref = as_vector(ref.tolist(), "[path] reference_intervals", n1 - 1, positive=True)
            _in_range(ref, "[path] reference_intervals", *resources.INTERVAL_BOUNDS_RANGE,
                      "s", "INTERVAL_BOUNDS_RANGE")
        if not isinstance(self.objective, ObjectiveSettings):
            raise InputError(
                f"objective must be ObjectiveSettings, got {type(self.objective).__name__}"
            )
        if not isinstance(self.optimizer, OptimizerSettings):
            raise InputError(
                f"optimizer must be OptimizerSettings, got {type(self.optimizer).__name__}"
            )
        opt = self.optimizer
        resources.check_memory(
            resources.optimizer_bytes(1, opt.population, n1 - 1, opt.iterations),
            f"[optimizer] population = {opt.population} x {n1 - 1} intervals over iterations = "
            f"{opt.iterations}")
        for key, value in (("via_points", P), ("limits", limits), ("boundary", boundary),
                           ("reference_intervals", ref), ("source", str(self.source))):
            object.__setattr__(self, key, value)

    @property
    def n_joints(self) -> int:
        return self.via_points.shape[1]

    @property
    def n_intervals(self) -> int:
        return self.via_points.shape[0] - 1

    def interpolator(self) -> Interpolator:
        return Interpolator(self.via_points, **self.boundary)

    def with_limits(self, **changes) -> Case:
        """A copy with ``Limits`` fields replaced (``case.with_limits(torque=None)``: the same
        case without torque limits), validated again."""
        return replace(self, limits=replace(self.limits, **changes))


URDF_KEYS = ("urdf", "example", "tip", "base", "payload_mass", "payload_com")
"""[robot] keys of a URDF robot (``jerklib.urdf.UrdfRobot``)."""
OFF = "none"
"""``[limits] position = "none"`` / ``torque = "none"``: no such limit (not the URDF's)."""

_SCHEMA = {
    "": {"name", "robot", "path", "limits", "objective", "optimizer"},
    "robot": {"a", "alpha", "d", "offset", "name", *URDF_KEYS},
    "path": {
        "via_points",
        "start_velocity",
        "start_acceleration",
        "end_velocity",
        "end_acceleration",
        "reference_intervals",
        "tool_poses",
        "ik_seed",
        "via_points_file",
    },
    "limits": {*KINDS, POSITION, TORQUE},
    "objective": {"k_t", "k_j", "elastic", "penalty", "interval_bounds", "position_penalty",
                  "torque_penalty"},
}
_OPTIMIZER_KEYS = {"algorithm", "population", "iterations", "seed", "family"}


def _check_keys(table: dict, section: str, where: str) -> None:
    allowed = _SCHEMA[section]
    for key in table:
        if key not in allowed:
            label = f"[{section}] {key}" if section else key
            close = difflib.get_close_matches(key, sorted(allowed), n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            valid = ", ".join(sorted(allowed))
            raise CaseError(f"{where}: unknown key {label}{hint}; valid keys: {valid}")


def _numbers(value, key: str, where: str, shape: tuple | None = None) -> np.ndarray:
    """A numeric array from TOML lists; booleans and strings are rejected."""

    def bad(item):
        return isinstance(item, bool) or not isinstance(item, (int, float, list))

    stack = [value]
    while stack:
        item = stack.pop()
        if bad(item):
            raise CaseError(f"{where}: {key} must contain only numbers, found {item!r}")
        if isinstance(item, list):
            stack.extend(item)
    try:
        arr = np.asarray(value, dtype=float)
    except ValueError:
        raise CaseError(f"{where}: {key} must be a rectangular array of numbers") from None
    except OverflowError:  # an integer beyond float range
        raise CaseError(f"{where}: {key} contains a number too large to be finite") from None
    if shape is not None and arr.shape != shape:
        raise CaseError(f"{where}: {key} has shape {arr.shape}; expected {shape}")
    bad_idx = np.argwhere(~np.isfinite(arr))
    if bad_idx.size:
        idx = tuple(int(i) for i in bad_idx[0])
        raise CaseError(f"{where}: {key}{list(idx)} is not finite ({arr[idx]})")
    return arr


def _scalar(table: dict, key: str, section: str, where: str, default, kind=float):
    if key not in table:
        return default
    value = table[key]
    label = f"[{section}] {key}"
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise CaseError(f"{where}: {label} must be an integer, got {value!r}"[:200])
        return value
    if kind is str:
        if not isinstance(value, str):
            raise CaseError(f"{where}: {label} must be a string, got {value!r}"[:200])
        return value
    try:
        number = float(value) if not isinstance(value, bool) else math.nan
    except (TypeError, ValueError, OverflowError):  # not a number, or an int beyond float
        number = math.nan
    if not isinstance(value, (int, float)) or not math.isfinite(number):
        raise CaseError(f"{where}: {label} must be a finite number, got {value!r}"[:200])
    return number


def _table(data: dict, key: str, where: str, required: bool) -> dict | None:
    if key not in data:
        if required:
            raise CaseError(f"{where}: missing table [{key}]")
        return None
    if not isinstance(data[key], dict):
        raise CaseError(f"{where}: [{key}] must be a table")
    return data[key]


def _is_urdf(rob: dict) -> bool:
    return "urdf" in rob or "example" in rob


def _urdf_robot(rob: dict, name: str, where: str, folder) -> UrdfRobot:
    """A ``UrdfRobot`` from [robot] urdf (relative to ``folder``) or example."""
    _check_keys(rob, "robot", where)
    given = [k for k in ("urdf", "example", "a", "alpha", "d", "offset") if k in rob]
    if len(given) > 1:
        raise CaseError(f"{where}: [robot] has both {given[0]} and {given[1]}; give a DH table "
                        "(a, alpha, d), a urdf file or an example, one of them")
    kwargs = {}
    for key in ("tip", "base"):
        if key in rob:
            kwargs[key] = _scalar(rob, key, "robot", where, None, str)
    if "payload_mass" in rob:
        kwargs["payload_mass"] = _scalar(rob, "payload_mass", "robot", where, 0.0)
    if "payload_com" in rob:
        kwargs["payload_com"] = tuple(_numbers(rob["payload_com"], "[robot] payload_com", where,
                                               shape=(3,)))
    if "name" in rob:
        kwargs["name"] = _scalar(rob, "name", "robot", where, "", str)
    try:
        if "example" in rob:
            return UrdfRobot.example(_scalar(rob, "example", "robot", where, "", str), **kwargs)
        file = rob["urdf"]
        if not isinstance(file, str) or not file.strip():
            raise CaseError(f"{where}: [robot] urdf must be a file name, got {file!r}"[:200])
        if "tip" not in rob:
            raise CaseError(f"{where}: [robot] urdf needs tip, the name of the tool frame")
        kwargs.setdefault("name", name)
        return UrdfRobot(urdf=str(Path(folder or ".") / file), **kwargs)
    except CaseError:
        raise  # already names the file
    except InputError as exc:
        raise CaseError(f"{where}: {exc}") from None


def _robot(rob: dict, N: int | None, name: str, where: str) -> Robot:
    _check_keys(rob, "robot", where)
    urdf_only = [k for k in URDF_KEYS if k in rob]
    if urdf_only:
        raise CaseError(f"{where}: [robot] {urdf_only[0]} needs a URDF robot ([robot] urdf or "
                        "example); a DH table has no frames or masses")
    for key in ("a", "alpha", "d"):
        if key not in rob:
            raise CaseError(f"{where}: missing [robot] {key}")
    cols = {k: _numbers(rob[k], f"[robot] {k}", where) for k in ("a", "alpha", "d", "offset")
            if k in rob}
    for k, col in cols.items():
        if col.ndim != 1 or (N is not None and col.shape != (N,)):
            expected = N if N is not None else len(np.atleast_1d(cols["a"]))
            raise CaseError(
                f"{where}: [robot] {k} has {col.size} entries; expected {expected} "
                f"(one per joint, as in [path] via_points)"
            )
    try:
        return Robot(name=str(rob.get("name", name)), **cols)
    except CaseError:
        raise  # already names the file
    except InputError as exc:
        raise CaseError(f"{where}: {exc}") from None


def _via_points_from_poses(data: dict, path: dict, where: str,
                           robot: UrdfRobot | None = None) -> np.ndarray:
    """Joint-space via points from [path] tool_poses by IK, seeded from ik_seed (with
    ``robot`` when the case's is a URDF robot, already read)."""
    from scipy.spatial.transform import Rotation

    from jerklib.kinematics import UnreachablePoseError, ik_path

    rob = _table(data, "robot", where, required=False)
    if rob is None:
        raise CaseError(f"{where}: [path] tool_poses needs a [robot] table for inverse kinematics")
    if robot is None:
        robot = _robot(rob, None, str(data.get("name", "")), where)
    poses = _numbers(path["tool_poses"], "[path] tool_poses", where)
    if poses.ndim != 2 or poses.shape[1] != 6:
        raise CaseError(
            f"{where}: [path] tool_poses must be rows of 6 numbers (x, y, z mm; rx, ry, rz deg), "
            f"got shape {poses.shape}"
        )
    if poses.shape[0] < 2:
        raise CaseError(f"{where}: [path] tool_poses needs at least 2 poses, got {poses.shape[0]}")
    if "ik_seed" not in path:
        raise CaseError(f"{where}: [path] tool_poses needs ik_seed ({robot.n_joints} angles, deg)")
    seed = _numbers(path["ik_seed"], "[path] ik_seed", where)
    if seed.shape != (robot.n_joints,):
        raise CaseError(
            f"{where}: [path] ik_seed has {seed.size} entries; expected {robot.n_joints}"
        )
    T = np.tile(np.eye(4), (len(poses), 1, 1))
    T[:, :3, :3] = Rotation.from_euler("xyz", poses[:, 3:], degrees=True).as_matrix()
    T[:, :3, 3] = poses[:, :3]
    try:
        return ik_path(robot, T, seed)
    except UnreachablePoseError as exc:
        raise CaseError(f"{where}: [path] tool_poses: {exc}") from None


def _csv_number(text: str, label: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise CaseError(f"{label}: {text[:40]!r} is not a number") from None
    if not math.isfinite(value):
        raise CaseError(f"{label}: {text[:40]!r} is not finite")
    return value


def _existing_file(path, what: str, expected: str) -> Path:
    """``path`` as a Path; ``CaseError`` when it is missing or a folder."""
    path = Path(path)
    if not path.exists():
        raise CaseError(f"{path}: no such {what}")
    if path.is_dir():
        raise CaseError(f"{path}: is a directory, expected {expected}")
    return path


def read_via_points_csv(path: str | Path) -> np.ndarray:
    """Via points from a CSV file: one row per via point, one column per joint, degrees.

    Fields are separated by commas (spaces around them are ignored); blank lines are skipped.
    The first non-blank line may be a header of column names, recognised by not one of its
    fields being a number. Rows are counted as lines of the file (1-based, the header
    included), so a message names the line an editor shows.

    Returns
    -------
    ndarray, shape (rows, columns)
        Finite floats; shape and ranges are checked by ``Case``.

    Raises
    ------
    CaseError
        One line naming the file and, for content, the row and column: a missing file, a
        folder, a file that is not UTF-8 text, no data rows, a field that is not a finite
        number, rows of unequal length, more than ``jerklib.resources.MAX_VIA_POINTS`` rows.
    """
    path = _existing_file(path, "via points file", "a .csv file of via points")
    try:
        with path.open(encoding="utf-8-sig", newline="") as fh:
            rows = _csv_rows(fh, path)
    except UnicodeDecodeError:
        raise CaseError(f"{path}: not a UTF-8 text file (expected CSV of via points)") from None
    except OSError as exc:
        raise CaseError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    if not rows:
        raise CaseError(f"{path}: no via points (expected one row per via point, one column "
                        "per joint, degrees)")
    return np.array(rows, dtype=float)


def _csv_rows(lines, path: Path) -> list[list[float]]:
    """The numeric rows of ``read_via_points_csv``, read line by line (at most the cap)."""
    cap = resources.MAX_VIA_POINTS
    rows, width, first = [], None, True
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        fields = [f.strip() for f in line.split(",")]
        if first:
            first = False
            if not any(_is_float(f) for f in fields):
                continue  # a header of column names
        if width is None:
            width = (len(fields), number)
        elif len(fields) != width[0]:
            count = f"{len(fields)} value" + "s" * (len(fields) != 1)
            raise CaseError(f"{path}: row {number} has {count}; expected {width[0]} (as in "
                            f"row {width[1]})")
        if len(rows) == cap:
            raise CaseError(f"{path}: more than {cap} via points "
                            "(jerklib.resources.MAX_VIA_POINTS)")
        rows.append([_csv_number(f, f"{path}: row {number}, column {col}")
                     for col, f in enumerate(fields, start=1)])
    return rows


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def parse_case(data: dict, where: str = "case", folder: str | Path | None = None) -> Case:
    """Validate a case given as a dict (the parsed TOML); see the module docstring.

    ``folder`` is where a relative ``[path] via_points_file`` is looked for: ``load_case``
    passes the case file's folder; by default the current folder.
    """
    _check_keys(data, "", where)
    name = data.get("name", "")
    if not isinstance(name, str):
        raise CaseError(f"{where}: name must be a string")

    path = _table(data, "path", where, required=True)
    _check_keys(path, "path", where)
    given = [k for k in ("via_points", "via_points_file", "tool_poses") if k in path]
    if len(given) > 1:
        raise CaseError(f"{where}: [path] has both {given[0]} and {given[1]}; give one")
    rob = _table(data, "robot", where, required=False)
    urdf = _urdf_robot(rob, name, where, folder) if rob is not None and _is_urdf(rob) else None
    if "tool_poses" in path:
        P = _via_points_from_poses(data, path, where, urdf)
    elif "via_points" in path:
        P = _numbers(path["via_points"], "[path] via_points", where)
    elif "via_points_file" in path:
        file = path["via_points_file"]
        if not isinstance(file, str) or not file.strip():
            raise CaseError(f"{where}: [path] via_points_file must be a file name, got "
                            f"{file!r}"[:200])
        P = read_via_points_csv(Path(folder or ".") / file)
    else:
        raise CaseError(f"{where}: missing [path] via_points (or via_points_file, or "
                        "tool_poses with a [robot])")
    if P.ndim != 2:
        raise CaseError(
            f"{where}: [path] via_points must be a list of rows (one per via point), "
            f"got shape {P.shape}"
        )
    N = P.shape[1]
    if urdf is not None and urdf.n_joints != N:
        raise CaseError(f"{where}: [robot] has {urdf.n_joints} joints ("
                        f"{', '.join(urdf.joint_names)}) but [path] via_points has {N} "
                        "columns"[:300])
    boundary = {key: _numbers(path[key], f"[path] {key}", where)
                for key in BOUNDARY_KEYS if key in path}
    ref = None
    if "reference_intervals" in path:
        ref = _numbers(path["reference_intervals"], "[path] reference_intervals", where)

    lim = _table(data, "limits", where, required=True)
    _check_keys(lim, "limits", where)
    limits, defaults = _limits(lim, urdf, where)
    try:
        limits = Limits(**limits)
    except CaseError:
        raise  # already names the file
    except InputError as exc:
        raise CaseError(f"{where}: {exc}") from None

    robot = urdf
    if rob is not None and urdf is None:
        robot = _robot(rob, N, name, where)

    obj = _table(data, "objective", where, required=False) or {}
    _check_keys(obj, "objective", where)
    k_t = _scalar(obj, "k_t", "objective", where, None)
    k_j = _scalar(obj, "k_j", "objective", where, None)
    if k_t is None and k_j is None:
        k_t, k_j = DEFAULT_K_T, 1 - DEFAULT_K_T
    elif k_t is None:
        k_t = 1 - k_j
    elif k_j is None:
        k_j = 1 - k_t
    penalty = DEFAULT_PENALTY
    if "penalty" in obj:
        penalty = tuple(_numbers(obj["penalty"], "[objective] penalty", where, shape=(3,)))
    bounds = DEFAULT_INTERVAL_BOUNDS
    if "interval_bounds" in obj:
        bounds = tuple(
            _numbers(obj["interval_bounds"], "[objective] interval_bounds", where, shape=(2,))
        )
    try:
        objective = ObjectiveSettings(
            k_t=k_t,
            k_j=k_j,
            elastic=_scalar(obj, "elastic", "objective", where, DEFAULT_ELASTIC),
            penalty=tuple(float(p) for p in penalty),
            interval_bounds=tuple(float(b) for b in bounds),
            position_penalty=_scalar(obj, "position_penalty", "objective", where,
                                     DEFAULT_POSITION_PENALTY),
            torque_penalty=_scalar(obj, "torque_penalty", "objective", where,
                                   DEFAULT_TORQUE_PENALTY),
        )
    except CaseError:
        raise  # already names the file
    except InputError as exc:
        raise CaseError(f"{where}: {exc}") from None

    opt = _table(data, "optimizer", where, required=False) or {}
    params = {}
    for key, value in opt.items():
        if key in _OPTIMIZER_KEYS:
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise CaseError(f"{where}: [optimizer] {key} must be a number, got {value!r}"[:200])
        params[PARAM_ALIASES.get(key, key)] = value
    from jerklib.optimizers import ALGORITHMS

    known = set(PARAM_ALIASES).union(*(cls.defaults for cls in ALGORITHMS.values()))
    for key in opt:
        if key not in _OPTIMIZER_KEYS and key not in known:
            close = difflib.get_close_matches(key, sorted(known | _OPTIMIZER_KEYS), n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise CaseError(
                f"{where}: unknown key [optimizer] {key}{hint}; valid: "
                f"{', '.join(sorted(_OPTIMIZER_KEYS))} and algorithm parameters "
                f"{', '.join(sorted(known))}"
            )
    for key, value in opt.items():  # finite and in range for every algorithm that has it
        param = PARAM_ALIASES.get(key, key)
        for cls in ALGORITHMS.values():
            if key not in _OPTIMIZER_KEYS and param in cls.defaults:
                try:
                    cls.check_param(param, value, f"[optimizer] {key}")
                except InputError as exc:
                    raise CaseError(f"{where}: {exc}") from None
    if isinstance(opt.get("algorithm"), str) and opt["algorithm"] not in ALGORITHMS \
            and opt["algorithm"] not in GRADIENT_ALGORITHMS:
        raise CaseError(
            f"{where}: [optimizer] algorithm {opt['algorithm']!r} is unknown; valid: "
            f"{', '.join([*ALGORITHMS, *GRADIENT_ALGORITHMS])}"
        )
    family = _scalar(opt, "family", "optimizer", where, "spline", str)
    if family not in FAMILIES:
        raise CaseError(f"{where}: [optimizer] family {family!r} is unknown; valid: "
                        f"{', '.join(FAMILIES)}"[:300])
    try:
        optimizer = OptimizerSettings(
            family=family,
            algorithm=_scalar(opt, "algorithm", "optimizer", where,
                              "slsqp" if family == "free_states" else DEFAULT_ALGORITHM, str),
            population=_scalar(opt, "population", "optimizer", where, DEFAULT_POPULATION, int),
            iterations=_scalar(opt, "iterations", "optimizer", where, DEFAULT_ITERATIONS, int),
            seed=_scalar(opt, "seed", "optimizer", where, 0, int),
            params=params,
        )
    except CaseError:
        raise  # already names the file
    except InputError as exc:
        raise CaseError(f"{where}: {exc}") from None

    try:
        return Case(name=name, via_points=P, boundary=boundary, limits=limits, robot=robot,
                    reference_intervals=ref, objective=objective, optimizer=optimizer,
                    source=where)
    except CaseError:
        raise  # already names the file
    except InputError as exc:
        note = next((f" ([limits] {k} is the URDF's; set it in the case to override)"
                     for k in defaults if f"[limits] {k}" in str(exc)), "")
        raise CaseError(f"{where}: {exc}{note}") from None


def _limits(lim: dict, robot: UrdfRobot | None, where: str) -> tuple[dict, list[str]]:
    """The ``Limits`` arguments of [limits], with a URDF robot's limits where it sets none;
    and the kinds taken from the URDF."""
    urdf = {} if robot is None else {"velocity": robot.velocity_limits,
                                     POSITION: robot.position_limits,
                                     TORQUE: robot.effort_limits}
    limits, defaults = {}, []
    for key in (*KINDS, POSITION, TORQUE):
        if key in lim:
            if key in (POSITION, TORQUE) and lim[key] == OFF:
                continue
            limits[key] = _numbers(lim[key], f"[limits] {key}", where)
        elif urdf.get(key) is not None:
            limits[key], _ = urdf[key], defaults.append(key)
        elif key in KINDS:
            hint = ""
            if robot is not None:
                hint = (" (a URDF has no acceleration or jerk limits; give them in deg/s² and "
                        "deg/s³)" if key != "velocity" else " (the URDF gives none for some "
                        "joint)")
            raise CaseError(f"{where}: missing [limits] {key}{hint}")
    return limits, defaults


def load_case(path: str | Path) -> Case:
    """Read and validate a case file; raises ``CaseError`` with a one-line message."""
    path = _existing_file(path, "case file", "a .toml case file")
    where = str(path)
    try:
        with path.open("rb") as fh:
            data = tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{where}: not valid TOML: {exc}") from None
    except UnicodeDecodeError:
        raise CaseError(f"{where}: not a UTF-8 text file") from None
    except RecursionError:
        raise CaseError(f"{where}: not valid TOML: nested too deeply") from None
    return parse_case(data, where, folder=path.parent)


def example_case(name: str = "paper") -> Case:
    """A case shipped with the package, by name (see ``EXAMPLES``); works without a checkout."""
    if name not in EXAMPLES:
        raise CaseError(f"example must be one of {', '.join(EXAMPLES)}, got {name!r}")
    return load_case(EXAMPLES_DIR / f"{name}.toml")
