"""Exceptions raised by jerklib: one hierarchy under ``JerklibError``.

Messages are one line and name the field at fault (``[limits] jerk[2]``, ``intervals``,
``k_t``), never a command-line flag: the library does not know how it was called. The command
line maps each class to its exit status in one table (``jerklib.cli.EXIT_STATUS``).

- ``InputError`` (also a ``ValueError``): the caller's input is malformed or out of range.
  ``CaseError`` is its case-file flavour, ``UnreachablePoseError`` (``jerklib.kinematics``) an
  IK target outside the workspace.
- ``InfeasibleError``: the input is well formed but no timing meets the limits.
- ``BaselineError``: an external solver (toppra, ruckig, SLSQP) failed on a baseline.
"""

__all__ = ["BaselineError", "CaseError", "InfeasibleError", "InputError", "JerklibError"]


class JerklibError(Exception):
    """Base class of every error jerklib raises on purpose."""


class InputError(JerklibError, ValueError):
    """Malformed or out-of-range input; the message names the field."""


class CaseError(InputError):
    """A case is malformed: the message names the file (if any), the key and the problem."""


class InfeasibleError(JerklibError):
    """The limits cannot be met (within the interval bounds); the message names the limit."""


class BaselineError(JerklibError):
    """A baseline's solver failed; the message says which and why."""
