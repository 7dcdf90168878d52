"""``jerklib export RESULT_DIR --format ros2``: the YAML and MCAP files against the exact spline
the plan's result.json describes (rebuilt independently here), and against trajectory.csv."""

import csv
import json
import math
from types import SimpleNamespace

import numpy as np
import pytest
import yaml
from helpers import ROOT

from jerklib.case import example_case
from jerklib.cli import main
from jerklib.kinematics import check_joint_names
from jerklib.outputs import ros2
from jerklib.spline import Interpolator


@pytest.fixture(scope="module")
def evaluated(tmp_path_factory):
    """The paper's case at its reference timing (evaluate), exported at 100 Hz."""
    root = tmp_path_factory.mktemp("export")
    res = root / "ev"
    assert main(["evaluate", "--example", "paper", "--out", str(res)]) == 0
    assert main(["export", str(res), "--format", "ros2"]) == 0
    return res


def _load(path):
    """YAML through PyYAML's safe loader (libyaml's when built, for speed)."""
    return yaml.load(path.read_text(), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))


@pytest.fixture(scope="module")
def message(evaluated):
    return _load(evaluated / "ros2" / "trajectory.yaml")


def _exact(result_dir):
    """The spline of result.json, built here from the case file, not from the export code."""
    data = json.loads((result_dir / "result.json").read_text())
    case = example_case("paper")
    np.testing.assert_array_equal(data["case"]["via_points"], case.via_points)
    return Interpolator(case.via_points, **case.boundary).trajectory(data["intervals"])


def _seconds(point):
    d = point["time_from_start"]
    assert isinstance(d["sec"], int) and isinstance(d["nanosec"], int)
    assert 0 <= d["nanosec"] < 1_000_000_000
    return d["sec"] + d["nanosec"] * 1e-9


def test_yaml_parses_back_to_the_exact_spline_in_radians(evaluated, message):
    msg = message
    assert msg["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}
    assert msg["joint_names"] == [f"joint{j}" for j in range(1, 7)]
    traj = _exact(evaluated)
    pts = msg["points"]
    assert len(pts) == 3001  # T = 30 s at 100 Hz, both ends
    t = np.array([_seconds(p) for p in pts])
    assert t[0] == 0 and t[-1] == 30.0 and np.all(np.diff(t) > 0)
    np.testing.assert_allclose(np.diff(t), 0.01, atol=1e-9)
    for key, k in (("positions", 0), ("velocities", 1), ("accelerations", 2)):
        got = np.array([p[key] for p in pts])
        assert got.dtype == float and got.shape == (3001, 6), key
        np.testing.assert_allclose(got, traj(t, k) * math.pi / 180, rtol=1e-13, atol=1e-15)
    assert all(p["effort"] == [] for p in pts)
    # the last point is the last via point, in rad
    np.testing.assert_allclose(pts[-1]["positions"], np.radians(example_case().via_points[-1]),
                               rtol=1e-13, atol=1e-15)


def test_yaml_agrees_with_trajectory_csv_in_degrees(evaluated, message):
    """The CSV (deg) is written by another code path: same times, positions x pi/180."""
    with (evaluated / "trajectory.csv").open() as fh:
        rows = np.array(list(csv.reader(fh))[1:], dtype=float)
    msg = message
    q = np.array([p["positions"] for p in msg["points"]])
    t = np.array([_seconds(p) for p in msg["points"]])
    np.testing.assert_allclose(t, rows[:, 0], atol=1e-9)
    np.testing.assert_allclose(np.degrees(q), rows[:, 1:7], rtol=1e-9, atol=1e-8)  # %.10g


def test_goal_wraps_the_message(evaluated, message):
    goal = _load(evaluated / "ros2" / "goal.yaml")
    assert list(goal) == ["trajectory"] and goal["trajectory"] == message


def test_mcap_holds_one_joint_trajectory(evaluated, message):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    with (evaluated / "ros2" / "trajectory.mcap").open("rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        decoded = list(reader.iter_decoded_messages())
    assert len(decoded) == 1
    schema, channel, _, m = decoded[0]
    assert schema.name == "trajectory_msgs/msg/JointTrajectory" and schema.encoding == "ros2msg"
    assert channel.topic == "/joint_trajectory" and channel.message_encoding == "cdr"
    assert list(m.joint_names) == [f"joint{j}" for j in range(1, 7)] and len(m.points) == 3001
    assert m.header.frame_id == "" and m.header.stamp.sec == 0
    msg = message
    for i in (0, 1, 1234, 3000):
        p, y = m.points[i], msg["points"][i]
        assert list(p.positions) == y["positions"]  # the same doubles
        assert list(p.velocities) == y["velocities"]
        assert list(p.accelerations) == y["accelerations"] and list(p.effort) == []
        assert (p.time_from_start.sec, p.time_from_start.nanosec) == \
            (y["time_from_start"]["sec"], y["time_from_start"]["nanosec"])


def test_degrees_to_radians_on_a_known_motion(tmp_path):
    """One joint 0 -> 180 deg -> -90 deg: the ends are exactly 0, pi and -pi/2 rad, and the
    middle via point is pi."""
    (tmp_path / "c.toml").write_text(
        'name = "deg"\n[path]\nvia_points = [[0.0], [180.0], [-90.0]]\n'
        "reference_intervals = [2.0, 2.0]\n"
        "[limits]\nvelocity = [1000.0]\nacceleration = [1000.0]\njerk = [10000.0]\n")
    assert main(["evaluate", str(tmp_path / "c.toml"), "--out", str(tmp_path / "r")]) == 0
    assert main(["export", str(tmp_path / "r"), "--format", "ros2", "--rate", "4"]) == 0
    pts = yaml.safe_load((tmp_path / "r" / "ros2" / "trajectory.yaml").read_text())["points"]
    assert len(pts) == 17 and [_seconds(p) for p in pts[:2]] == [0.0, 0.25]
    assert pts[0]["positions"] == [0.0] and pts[8]["positions"] == pytest.approx([math.pi],
                                                                                 abs=1e-14)
    assert pts[-1]["positions"] == pytest.approx([-math.pi / 2], abs=1e-14)
    assert pts[8]["time_from_start"] == {"sec": 2, "nanosec": 0}


def test_plan_output_exports_and_a_new_plan_replaces_the_export(tmp_path):
    res = tmp_path / "plan"
    assert main(["plan", "--example", "paper", "--algorithm", "slsqp", "--no-baselines",
                 "--out", str(res)]) == 0
    assert main(["export", str(res), "--format", "ros2", "--rate", "10", "--topic", "/arm/jt",
                 "--out", str(tmp_path / "x")]) == 0
    assert not (res / "ros2").exists()
    files = sorted(p.name for p in (tmp_path / "x").iterdir())
    assert files == [".jerklib-run.json", "goal.yaml", "trajectory.mcap", "trajectory.yaml"]
    from mcap.reader import make_reader

    with (tmp_path / "x" / "trajectory.mcap").open("rb") as fh:
        assert [c.topic for c in make_reader(fh).get_summary().channels.values()] == ["/arm/jt"]
    pts = yaml.safe_load((tmp_path / "x" / "trajectory.yaml").read_text())["points"]
    T = json.loads((res / "result.json").read_text())["total_time"]
    assert len(pts) == math.floor(T * 10) + 2 and abs(_seconds(pts[-1]) - T) < 1e-9
    assert main(["export", str(res), "--format", "ros2"]) == 0  # default: RESULT_DIR/ros2
    assert (res / "ros2" / "trajectory.mcap").is_file()
    assert main(["plan", "--example", "paper", "--algorithm", "slsqp", "--no-baselines",
                 "--out", str(res)]) == 0  # the folder is still jerklib's; the stale export goes
    assert not (res / "ros2").exists()


def test_large_yaml_gets_a_note_on_the_argument_limit(evaluated, tmp_path, capsys):
    assert (evaluated / "ros2" / "goal.yaml").stat().st_size > ros2.ARG_MAX_BYTES
    capsys.readouterr()
    assert main(["export", str(evaluated), "--format", "ros2", "--out", str(tmp_path / "a")]) == 0
    assert "128 KiB" in capsys.readouterr().err
    assert main(["export", str(evaluated), "--format", "ros2", "--rate", "5", "--out",
                 str(tmp_path / "b")]) == 0
    assert capsys.readouterr().err == ""
    assert (tmp_path / "b" / "goal.yaml").stat().st_size < ros2.ARG_MAX_BYTES


def test_joint_names_from_the_robot():
    assert ros2.joint_names(None, 2) == ("joint1", "joint2")
    urdf_like = SimpleNamespace(joint_names=["shoulder_pan_joint", "elbow_joint"])
    assert ros2.joint_names(urdf_like, 2) == ("shoulder_pan_joint", "elbow_joint")
    with pytest.raises(ValueError, match="2 entries; expected 3"):
        ros2.joint_names(urdf_like, 3)
    with pytest.raises(ValueError, match="twice"):
        check_joint_names(["a", "a"], 2)
    with pytest.raises(ValueError, match=r"joint_names\[1\]"):
        check_joint_names(["a", "b\nc"], 2)
    assert check_joint_names(["a", "b", "c"], None) == ("a", "b", "c")  # any number
    with pytest.raises(ValueError, match="0 entries; expected at least 1"):
        check_joint_names([], None)


def test_joint_names_of_the_record_reach_the_message(evaluated, tmp_path):
    data = json.loads((evaluated / "result.json").read_text())
    names = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist 1 'joint'",
             'wrist_2_"joint"', "wrist_3_joint_ü"]
    data["case"]["joint_names"] = names
    (tmp_path / "r").mkdir()
    (tmp_path / "r" / "result.json").write_text(json.dumps(data))
    assert main(["export", str(tmp_path / "r"), "--format", "ros2", "--rate", "1"]) == 0
    msg = yaml.safe_load((tmp_path / "r" / "ros2" / "trajectory.yaml").read_text())
    assert msg["joint_names"] == names


@pytest.mark.parametrize("x", [0.0, -0.0, 1e-05, -1e-05, 1e16, 1.5e-07, 5e-324, 1e300,
                               1.7976931348623157e308, 0.1, 1 / 3, -2.5e-320, 123456789.0])
def test_floats_read_back_exactly_as_floats(x):
    text = ros2._float(x)
    back = yaml.safe_load(f"v: {text}")["v"]
    assert isinstance(back, float) and back == x and math.copysign(1, back) == math.copysign(1, x)
    assert float(text) == x


@pytest.mark.parametrize("T, rate, count, last", [
    (2.0, 100.0, 201, 2_000_000_000),  # T on the grid: no extra point
    (2.005, 100.0, 202, 2_005_000_000),
    (1e-6 + 4e-10, 1e9, 1001, 1000),  # T within 1 ns of the last grid point: one point
    (1e-6 + 6e-10, 1e9, 1001, 1000),  # T is never passed: 1000.6 ns floors to 1000
    (30.0, 1e-300, 2, 30_000_000_000),
])
def test_sample_times(T, rate, count, last):
    ns = ros2.sample_times_ns(T, rate)
    assert ns.size == count and ns[0] == 0 and ns[-1] == last and np.all(np.diff(ns) > 0)


def test_rerun_reads_the_mcap(evaluated, tmp_path):
    """Rerun's own MCAP importer (0.41): check passes, and the converted .rrd verifies with the
    message decoded by reflection from the schema shipped here."""
    import subprocess
    import sys
    from pathlib import Path

    rerun = Path(sys.executable).with_name("rerun")
    if not rerun.exists():
        pytest.skip("no rerun executable beside this Python")
    mcap = evaluated / "ros2" / "trajectory.mcap"
    subprocess.run([rerun, "mcap", "check", mcap], check=True, capture_output=True, timeout=60)
    rrd = tmp_path / "t.rrd"
    subprocess.run([rerun, "mcap", "convert", mcap, "-o", rrd], check=True,
                   capture_output=True, timeout=60)
    subprocess.run([rerun, "rrd", "verify", rrd], check=True, capture_output=True, timeout=60)
    printed = subprocess.run([rerun, "rrd", "print", rrd], check=True, capture_output=True,
                             text=True, timeout=60).stdout
    assert "/joint_trajectory" in printed and "trajectory_msgs.msg.JointTrajectory" in printed


def test_a_torque_limited_urdf_plan_exports(tmp_path):
    """The UR5 case (URDF joint names, [limits] torque): plan then export, the new user's way."""
    pytest.importorskip("pinocchio")
    case_file = ROOT / "data" / "ur5_case.toml"
    res = tmp_path / "ur5"
    assert main(["plan", str(case_file), "--duration", "12", "--no-baselines", "--rate", "10",
                 "--out", str(res)]) == 0
    assert "torque" in json.loads((res / "result.json").read_text())["limits"]
    assert main(["export", str(res), "--format", "ros2", "--rate", "5"]) == 0
    msg = yaml.safe_load((res / "ros2" / "trajectory.yaml").read_text())
    assert msg["joint_names"][0] == "shoulder_pan_joint" and len(msg["points"]) == 61
    np.testing.assert_allclose(msg["points"][-1]["positions"],
                               np.radians([180, -90, 90, -90, -90, 180]), atol=1e-12)


@pytest.mark.parametrize("flags", [(), ("--duration", "25")], ids=["optimum", "duration"])
def test_a_free_states_plan_exports(tmp_path, flags):
    """An unedited free_states folder exports the quintic pieces themselves: the YAML's
    positions are trajectory.csv's (sampled from the pieces by the plan) in radians."""
    res = tmp_path / "fs"
    assert main(["plan", "--example", "paper", "--family", "free_states", "--no-baselines",
                 *flags, "--out", str(res)]) == 0
    assert main(["export", str(res), "--format", "ros2", "--rate", "100"]) == 0
    pts = _load(res / "ros2" / "trajectory.yaml")["points"]
    with (res / "trajectory.csv").open() as fh:
        rows = np.array(list(csv.reader(fh))[1:], dtype=float)
    t = np.array([_seconds(p) for p in pts])
    np.testing.assert_allclose(t, rows[:, 0], atol=1e-9)
    np.testing.assert_allclose(np.degrees([p["positions"] for p in pts]), rows[:, 1:7],
                               rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(np.degrees([p["velocities"] for p in pts]), rows[:, 7:13],
                               rtol=1e-9, atol=1e-6)


def _rewrite(res, **changes):
    data = json.loads((res / "result.json").read_text())
    data.update(changes)
    (res / "result.json").write_text(json.dumps(data))
    return data


def test_export_checks_the_rebuilt_trajectory_against_the_limits(tmp_path, capsys):
    """The feasible flag is not trusted: a plan below the minimum time marked feasible by
    hand, or limits lowered in the file, exit 3 naming the limit, joint and excess; no files."""
    res = tmp_path / "d13"
    argv = ["plan", "--example", "paper", "--duration", "13", "--no-baselines", "--out", str(res)]
    assert main(argv) == 3
    _rewrite(res, feasible=True)
    capsys.readouterr()
    assert main(["export", str(res), "--format", "ros2", "--out", str(tmp_path / "a")]) == 3
    err = capsys.readouterr().err
    assert "exceeds the jerk limit of joint 4 by 19.7% (83.82 > 70 deg/s³)" in err, err
    limits = json.loads((res / "result.json").read_text())["limits"]
    assert main(["plan", "--example", "paper", "--duration", "25", "--no-baselines", "--out",
                 str(res)]) == 0
    _rewrite(res, limits={**limits, "jerk": [1.0] * 6})
    assert main(["export", str(res), "--format", "ros2", "--out", str(tmp_path / "b")]) == 3
    assert "jerk limit of joint" in capsys.readouterr().err
    _rewrite(res, limits={**limits, "torque": [5.0] * 6}, max_torque=[1.0, 6.0, 1, 1, 1, 1])
    assert main(["export", str(res), "--format", "ros2", "--out", str(tmp_path / "c")]) == 3
    assert "torque limit of joint 2 by 20% (6 > 5 N·m)" in capsys.readouterr().err
    via = np.array(example_case().via_points)  # a range no wider than the via points'
    data = _rewrite(res, limits={**limits, "position": np.stack([via.min(0), via.max(0)], 1)
                                 .tolist()}, max_torque=None)
    j = int(np.argmax(np.array(data["position_swing"]) / np.ptp(via, axis=0)))
    assert main(["export", str(res), "--format", "ros2", "--out", str(tmp_path / "d")]) == 3
    assert f"exceeds the position limit of joint {j + 1} by" in capsys.readouterr().err
    assert not [p for p in tmp_path.iterdir() if p.name in "abcd"]


def test_every_yaml_file_over_the_argument_limit_is_named_with_its_command(evaluated, tmp_path,
                                                                         capsys):
    """At 13 Hz both YAML files of the 30 s plan exceed 128 KiB, at 8.75 Hz only goal.yaml
    (the larger): each is named with the ros2 command that reads it from standard input."""
    capsys.readouterr()
    assert main(["export", str(evaluated), "--format", "ros2", "--rate", "13", "--out",
                 str(tmp_path / "a")]) == 0
    err = capsys.readouterr().err
    assert "trajectory.yaml is 188 KiB" in err and "goal.yaml is 192 KiB" in err
    assert (f"ros2 topic pub --once /joint_trajectory trajectory_msgs/msg/JointTrajectory "
            f"--stdin < {tmp_path}/a/trajectory.yaml") in err
    assert ("ros2 action send_goal /CONTROLLER/follow_joint_trajectory "
            f"control_msgs/action/FollowJointTrajectory --stdin < {tmp_path}/a/goal.yaml") in err
    assert "--yaml-file" not in err and len(err.splitlines()) == 3
    assert main(["export", str(evaluated), "--format", "ros2", "--rate", "8.75", "--out",
                 str(tmp_path / "b")]) == 0
    err = capsys.readouterr().err
    sizes = {p.name: p.stat().st_size for p in (tmp_path / "b").glob("*.yaml")}
    assert sizes["trajectory.yaml"] < ros2.ARG_MAX_BYTES < sizes["goal.yaml"]
    assert "goal.yaml is" in err and "trajectory.yaml" not in err
    rate = float(err.split("--rate ")[1].split()[0])
    assert main(["export", str(evaluated), "--format", "ros2", "--rate", str(rate), "--out",
                 str(tmp_path / "c")]) == 0
    assert capsys.readouterr().err == ""
