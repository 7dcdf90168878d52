"""Hostile input for URDF robots and torque limits: one line per case."""

import sys
import tempfile
import tomllib
from pathlib import Path

import pytest
from harness import DELETE, Hostile, mutated, run, to_toml
from helpers import ROOT

pytest.importorskip("pinocchio")

NAN, INF = float("nan"), float("inf")
UR5 = ROOT / "data" / "ur5_case.toml"
EVAL = ("evaluate", "{case}", "--out", "{out}")
PLAN = ("plan", "{case}", "--iters", "3", "--pop", "4", "--no-baselines", "--out", "{out}")
_FOLDER = Path(tempfile.mkdtemp(prefix="hostile-urdf-"))


def ur5(changes: dict) -> str:
    """The UR5 case with ``changes`` (``{"robot.tip": ...}``; ``DELETE`` removes a key)."""
    with UR5.open("rb") as fh:
        return to_toml(mutated(changes, tomllib.load(fh)))


def _file(name: str, content: bytes, size: int | None = None) -> str:
    path = _FOLDER / name
    path.write_bytes(content)
    if size is not None:
        with path.open("r+b") as fh:
            fh.truncate(size)  # sparse: a huge file without writing it
    return str(path)


PRISMATIC = b"""<?xml version="1.0"?><robot name="p"><link name="a"/><link name="b"/>
<joint name="slide" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
<limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>"""


def _urdf(path: str, tip: str = "tool0") -> dict:
    return {"robot.example": DELETE, "robot.urdf": path, "robot.tip": tip}


CASES = [
    Hostile("ur5-evaluate", EVAL, case=ur5({}), expect=0, files=("result.json",
                                                                 "trajectory.csv")),
    Hostile("ur5-plan", PLAN, case=ur5({"optimizer.algorithm": "pso"}), expect=frozenset({0, 3}),
            files=("result.json", "trajectory.csv")),
    Hostile("base-sub-chain", EVAL, case=ur5({"robot.base": "wrist_1_link"}),
            message="has 2 joints (wrist_2_joint, wrist_3_joint)"),
    Hostile("urdf-missing", EVAL, case=ur5(_urdf("nope.urdf")), message="no such file"),
    Hostile("urdf-directory", EVAL, case=ur5(_urdf(".")), message="is a directory"),
    Hostile("urdf-empty-name", EVAL, case=ur5(_urdf("")), message="[robot] urdf"),
    Hostile("urdf-number", EVAL, case=ur5(_urdf(3)), message="[robot] urdf"),
    Hostile("urdf-garbage", EVAL, case=ur5(_urdf(_file("g.urdf", b"<robot><joint></robot"))),
            message="not a URDF pinocchio can read"),
    Hostile("urdf-binary", EVAL, case=ur5(_urdf(_file("b.urdf", b"\x00\xff\xfe\x81" * 64))),
            message="not a URDF pinocchio can read"),
    Hostile("urdf-huge", EVAL, case=ur5(_urdf(_file("h.urdf", b"<", size=65 * 2**20))),
            message="larger than"),
    Hostile("urdf-prismatic", EVAL, case=ur5(_urdf(_file("p.urdf", PRISMATIC), tip="b")),
            message="revolute joints only"),
    Hostile("urdf-without-tip", EVAL, case=ur5({**_urdf("x.urdf"), "robot.tip": DELETE}),
            message="needs tip"),
    Hostile("tip-unknown", EVAL, case=ur5({"robot.tip": "tool9"}), message="did you mean"),
    Hostile("tip-number", EVAL, case=ur5({"robot.tip": 3}), message="[robot] tip"),
    Hostile("tip-empty", EVAL, case=ur5({"robot.tip": ""}), message="[robot] tip"),
    Hostile("base-unknown", EVAL, case=ur5({"robot.base": "floor"}), message="[robot] base"),
    Hostile("base-not-above-tip", EVAL, case=ur5({"robot.base": "wrist_1_link",
                                                  "robot.tip": "shoulder_link"}),
            message="is not on the chain"),
    Hostile("example-unknown", EVAL, case=ur5({"robot.example": "ur6"}),
            message="valid: ur5, panda"),
    Hostile("example-number", EVAL, case=ur5({"robot.example": 5}), message="example"),
    Hostile("example-and-urdf", EVAL, case=ur5({"robot.urdf": "x.urdf"}), message="give"),
    Hostile("example-and-dh", EVAL, case=ur5({"robot.a": [0.0] * 6}), message="give"),
    Hostile("dh-with-payload", EVAL, case={"robot.payload_mass": 1.0},
            message="needs a URDF robot"),
    Hostile("payload-nan", EVAL, case=ur5({"robot.payload_mass": NAN}),
            message="payload_mass"),
    Hostile("payload-inf", EVAL, case=ur5({"robot.payload_mass": INF}),
            message="payload_mass"),
    Hostile("payload-negative", EVAL, case=ur5({"robot.payload_mass": -1.0}),
            message="payload_mass"),
    Hostile("payload-1e300", EVAL, case=ur5({"robot.payload_mass": 1e300}),
            message="payload_mass"),
    Hostile("payload-string", EVAL, case=ur5({"robot.payload_mass": "heavy"}),
            message="payload_mass"),
    Hostile("payload-com-nan", EVAL, case=ur5({"robot.payload_com": [0.0, NAN, 0.0]}),
            message="payload_com"),
    Hostile("payload-com-short", EVAL, case=ur5({"robot.payload_com": [0.0, 0.0]}),
            message="payload_com"),
    Hostile("payload-com-1e300", EVAL, case=ur5({"robot.payload_com": [1e300, 0.0, 0.0]}),
            message="payload_com"),
    Hostile("torque-nan", EVAL, case=ur5({"limits.torque": [NAN] * 6}), message="torque"),
    Hostile("torque-inf", EVAL, case=ur5({"limits.torque": [INF] * 6}), message="torque"),
    Hostile("torque-zero", EVAL, case=ur5({"limits.torque": [0.0] * 6}),
            message="must be positive"),
    Hostile("torque-negative", EVAL, case=ur5({"limits.torque": [-1.0] * 6}),
            message="must be positive"),
    Hostile("torque-1e300", EVAL, case=ur5({"limits.torque": [1e300] * 6}), message="torque"),
    Hostile("torque-1e-300", EVAL, case=ur5({"limits.torque": [1e-300] * 6}),
            message="torque"),
    Hostile("torque-short", EVAL, case=ur5({"limits.torque": [1.0] * 5}),
            message="torque has 5 entries"),
    Hostile("torque-string", EVAL, case=ur5({"limits.torque": "fast"}), message="torque"),
    Hostile("torque-off", EVAL, case=ur5({"limits.torque": "none"}), expect=0),
    Hostile("torque-on-dh", EVAL, case={"limits.torque": [10.0] * 6},
            message="needs a [robot] with dynamics"),
    Hostile("torque-penalty-nan", PLAN, case=ur5({"objective.torque_penalty": NAN}),
            message="torque_penalty"),
    Hostile("torque-penalty-1e300", PLAN, case=ur5({"objective.torque_penalty": 1e300}),
            message="torque_penalty"),
    Hostile("torque-below-gravity", PLAN, case=ur5({"limits.torque": [150.0, 10, 60, 28, 28, 28],
                                                    "optimizer.algorithm": "pso"}),
            expect=3, message="infeasible", files=("result.json",)),
    Hostile("acceleration-missing", EVAL, case=ur5({"limits.acceleration": DELETE}),
            message="a URDF has no acceleration or jerk limits"),
    Hostile("joints-mismatch", EVAL, case=ur5({"path.via_points": [[0.0] * 5] * 3,
                                                "path.reference_intervals": [1.0, 1.0]}),
            message="has 6 joints"),
    Hostile("via-outside-urdf-range", EVAL,
            case=ur5({"path.via_points": [[0, -90, 200, -90, -90, 0]] * 2,
                      "path.reference_intervals": [1.0]}),
            message="the URDF's"),
    Hostile("velocity-override-nan", EVAL, case=ur5({"limits.velocity": [NAN] * 6}),
            message="velocity"),
]


@pytest.mark.parametrize("h", CASES, ids=lambda h: h.id)
def test_hostile_robot(h, tmp_path, capsys):
    run(h, tmp_path, capsys)


def test_without_the_extra_one_line(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "pinocchio", None)
    run(Hostile("no-pinocchio", EVAL, case=ur5({}),
                message="needs the robots extra: pip install -e '.[robots]'"), tmp_path, capsys)
