"""The tree is the architecture: the numerical core imports nothing from the periphery, nor any
plotting, recording, baseline solver or notebook library."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "jerklib"
PERIPHERY = ("baselines", "experiments", "paper", "outputs", "cli")
FORBIDDEN = ("plotly", "rerun", "toppra", "ruckig", "marimo", "jinja2")
CORE = sorted(
    p for p in PACKAGE.rglob("*.py")
    if p.relative_to(PACKAGE).parts[0] not in PERIPHERY
    and p.name not in ("__init__.py", "__main__.py") or p.parent.name == "optimizers"
)


def _imports(path: Path) -> set[str]:
    """Every module named in an import statement of ``path``, at any depth."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
            if node.module == "jerklib":
                names.update(f"jerklib.{a.name}" for a in node.names)
    return names


def test_core_modules_found():
    names = {p.relative_to(PACKAGE).as_posix() for p in CORE}
    assert {"spline.py", "kinematics.py", "case.py", "limits.py", "motion.py", "objective.py",
            "evaluation.py", "planning.py", "optimizers/base.py"} <= names


@pytest.mark.parametrize("path", CORE, ids=lambda p: p.relative_to(PACKAGE).as_posix())
def test_core_imports_no_periphery(path):
    for name in _imports(path):
        top = name.split(".")
        assert top[0] not in FORBIDDEN, f"{path.name} imports {name}"
        if top[0] == "jerklib" and len(top) > 1:
            assert top[1] not in PERIPHERY, f"{path.name} imports {name}"


def test_importing_the_public_api_loads_no_periphery():
    code = ("import sys, jerklib; bad = sorted(m for m in sys.modules if m.split('.')[0] in "
            f"{FORBIDDEN!r} or any(m.startswith('jerklib.' + p) for p in {PERIPHERY!r})); "
            "print(','.join(bad))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == ""


def test_public_api():
    import jerklib

    for name in ("load_case", "example_case", "plan", "evaluate", "minimize", "Case", "Robot",
                 "Trajectory", "Limits", "Motion", "JerklibError"):
        assert name in jerklib.__all__ and hasattr(jerklib, name), name


def test_notebooks_folder_holds_only_notebooks():
    folder = PACKAGE.parent / "notebooks"
    for path in folder.glob("*.py"):
        assert "marimo.App(" in path.read_text(encoding="utf-8"), f"{path.name} is no notebook"


ALL_MODULES = sorted(PACKAGE.rglob("*.py"))


@pytest.mark.parametrize("path", ALL_MODULES, ids=lambda p: p.relative_to(PACKAGE).as_posix())
def test_no_module_imports_another_modules_private_names(path):
    """A name another module needs is public there (in its ``__all__`` or at least without the
    underscore): private names stay private to their module."""
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("jerklib"):
            private = [a.name for a in node.names
                       if a.name.startswith("_") and not a.name.startswith("__")]
            assert not private, f"{path.name} imports {node.module}.{private[0]}"


ROBOT_TYPES = ("Robot", "UrdfRobot")


@pytest.mark.parametrize("path", ALL_MODULES, ids=lambda p: p.relative_to(PACKAGE).as_posix())
def test_one_robot_interface(path):
    """Every robot is a ``kinematics.SerialRobot`` with the same methods and attributes: no
    module branches on which kind of robot it has (``isinstance(r, UrdfRobot)``)."""
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "isinstance" \
                and len(node.args) == 2:
            names = {getattr(n, "id", getattr(n, "attr", "")) for n in ast.walk(node.args[1])}
            assert not names & set(ROBOT_TYPES), f"{path.name}:{node.lineno} branches on a robot type"
