"""jerklib.outputs.urdf_recording: a UR5 (example-robot-data) moving along a smooth motion. The
.rrd verifies with the rerun CLI, holds every link's mesh, and its logged transforms, composed
along the chain, put tool0 where a forward kinematics written here from the URDF's XML puts it
(and pinocchio's, when installed)."""

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from jerklib.errors import InputError

rr = pytest.importorskip("rerun")
from helpers import compose, matrix, rrd_batches, urdf_frames, verify_rrd  # noqa: E402

from jerklib.outputs.urdf_recording import (  # noqa: E402
    check_meshes,
    log_urdf_motion,
    record_urdf_motion,
)

NAMES = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
         "wrist_2_joint", "wrist_3_joint"]


def _ur5() -> Path:
    from jerklib.urdf import EXAMPLE_ROBOTS, example_robots_dir

    try:
        return example_robots_dir() / EXAMPLE_ROBOTS["ur5"][0]
    except InputError:
        pytest.skip("example-robot-data is not installed")


def _motion(m: int = 41):
    """A smooth rest-to-rest motion of all six joints over 2 s, rad."""
    t = np.linspace(0.0, 2.0, m)
    s = (10 - 15 * (t / 2) + 6 * (t / 2) ** 2) * (t / 2) ** 3
    q0 = np.array([0.0, -1.57, 1.57, -1.57, -1.57, 0.0])
    q1 = np.array([1.5, -0.8, 0.9, -1.0, -1.2, 1.0])
    return t, q0 + s[:, None] * (q1 - q0)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    t, q = _motion()
    path = record_urdf_motion(tmp_path_factory.mktemp("urdf") / "ur5.rrd", _ur5(), NAMES, t, q,
                              recording_id="test")
    return path, t, q


def _xml_fk(urdf: Path, q: np.ndarray, tip: str = "tool0") -> np.ndarray:
    """tool0's pose from the URDF text: origin (xyz, rpy) then the rotation about the axis."""
    joints = {j.find("child").get("link"): j for j in ET.parse(urdf).getroot().findall("joint")}
    chain, link = [], tip
    while link in joints:
        chain.append(joints[link])
        link = joints[link].find("parent").get("link")
    T = np.eye(4)
    for j in reversed(chain):
        o = j.find("origin")
        xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
        rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
        T = T @ matrix(xyz, Rotation.from_euler("xyz", rpy).as_quat())
        if j.get("type") in ("revolute", "continuous"):
            axis = np.array([float(v) for v in j.find("axis").get("xyz").split()])
            T = T @ matrix([0, 0, 0], Rotation.from_rotvec(axis * q[NAMES.index(
                j.get("name"))]).as_quat())
    return T


def test_rrd_verifies(recorded):
    verify_rrd(recorded[0])


def test_every_link_has_its_mesh(recorded):
    chunks = rrd_batches(recorded[0])
    links = ["base_link", "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link",
             "wrist_2_link", "wrist_3_link"]
    for link in links:
        batches = chunks[f"/urdf/ur5/visual_geometries/{link}/visual_0"]
        blobs = [b for b in batches if "Asset3D:blob" in b.schema.names]
        assert len(blobs) == 1, link
        assert blobs[0].column("Asset3D:media_type").to_pylist() == [["model/vnd.collada+xml"]]
        assert len(blobs[0].column("Asset3D:blob").to_pylist()[0][0]) > 10_000, link


def test_logged_transforms_move_the_tool_as_the_urdf_says(recorded):
    path, t, q = recorded
    chunks = rrd_batches(path)
    for name in NAMES:
        b, = chunks[f"/urdf/joints/{name}"]
        assert b.num_rows == t.size
        times = np.array(b.column("time").cast("int64").to_pylist())
        np.testing.assert_array_equal(times, np.round(t * 1e9).astype(np.int64))
    urdf = _ur5()
    for k in (0, 13, t.size - 1):
        T, top = compose(urdf_frames(chunks, "urdf", k), "tool0")
        assert top == "world"
        expected = _xml_fk(urdf, q[k])
        np.testing.assert_allclose(T[:3, 3], expected[:3, 3], atol=2e-6)  # float32 in Rerun
        np.testing.assert_allclose(T[:3, :3], expected[:3, :3], atol=2e-6)
    assert not np.allclose(_xml_fk(urdf, q[0]), _xml_fk(urdf, q[-1]), atol=0.1)  # it moves


def test_agrees_with_pinocchio():
    pin = pytest.importorskip("pinocchio")
    urdf = _ur5()
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    _, q = _motion()
    idx = [model.joints[model.getJointId(n)].idx_q for n in NAMES]
    for k in (0, 20, 40):
        x = np.zeros(model.nq)
        x[idx] = q[k]
        pin.framesForwardKinematics(model, data, x)
        M = data.oMf[model.getFrameId("tool0")]
        np.testing.assert_allclose(_xml_fk(urdf, q[k])[:3, 3], M.translation, atol=1e-12)


@pytest.mark.parametrize("args, message", [
    (dict(urdf_path="/nonexistent.urdf"), "does not exist"),
    (dict(joint_names=["shoulder_pan_joint", "no_such_joint"]), "joint_names[1]"),
    (dict(joint_names=["ee_fixed_joint"]), "fixed joint"),
    (dict(joint_names="shoulder_pan_joint"), "must be a list"),
    (dict(joint_names=["elbow_joint", "elbow_joint"]), "twice"),
    (dict(q=np.zeros((41, 5))), "q has shape"),
    (dict(q=np.full((41, 6), np.nan)), "not finite"),
    (dict(q=np.full((41, 6), np.inf)), "not finite"),
    (dict(t=np.zeros(41)), "increase strictly"),
    (dict(t="abc"), "only numbers"),
])
def test_bad_input_is_one_line(tmp_path, args, message):
    t, q = _motion()
    kw = {"urdf_path": _ur5(), "joint_names": NAMES, "t": t, "q": q, **args}
    if "joint_names" in args and isinstance(args["joint_names"], list) \
            and len(args["joint_names"]) != 6 and "q" not in args:
        kw["q"] = q[:, :len(args["joint_names"])]
    with pytest.raises(InputError, match=message.replace("[", r"\[").replace("]", r"\]")):
        record_urdf_motion(tmp_path / "x.rrd", **kw)
    assert list(tmp_path.iterdir()) == []  # no partial file


def test_mesh_that_does_not_resolve(tmp_path):
    text = _ur5().read_text().replace("package://example-robot-data/", "package://nowhere/", 1)
    (tmp_path / "r.urdf").write_text(text)
    t, q = _motion()
    rec = rr.RecordingStream("t")
    with pytest.raises(InputError, match="package://nowhere/.* not found"):
        log_urdf_motion(rec, tmp_path / "r.urdf", NAMES, t, q)
    (tmp_path / "bad.urdf").write_text("<robot><link")
    with pytest.raises(InputError, match="not valid XML"):
        log_urdf_motion(rec, tmp_path / "bad.urdf", NAMES, t, q)


def test_check_meshes(tmp_path):
    dirs = check_meshes(_ur5())
    assert dirs and all(Path(d).is_dir() for d in dirs)
    assert any((Path(d) / "example-robot-data").is_dir() for d in dirs)
    text = _ur5().read_text().replace("package://example-robot-data/", "package://nowhere/", 1)
    (tmp_path / "r.urdf").write_text(text)
    with pytest.raises(InputError, match="package://nowhere/.* not found"):
        check_meshes(tmp_path / "r.urdf")
    with pytest.raises(InputError, match="not a directory"):
        check_meshes(_ur5(), [tmp_path / "missing"])
    with pytest.raises(InputError, match="must be a path"):
        check_meshes(42)


def test_prefix_frames_and_scale(tmp_path):
    """A second robot under its own entity and frames, in millimetres: the model is where
    ``UrdfEntities`` says, every frame is prefixed, and the root is attached scaled."""
    t, q = _motion(5)
    rec = rr.RecordingStream("t")
    rec.save(tmp_path / "x.rrd")
    e = log_urdf_motion(rec, _ur5(), NAMES, t, q, entity_path_prefix="optimized_urdf",
                        frame_prefix="optimized/", scale=1000.0)
    rec.flush()
    rec.disconnect()
    chunks = rrd_batches(tmp_path / "x.rrd")
    assert e.root == "/optimized_urdf/ur5" and e.joints[2] == "/optimized_urdf/joints/elbow_joint"
    assert f"{e.visual}/forearm_link/visual_0" in chunks and e.collision + \
        "/mesh/forearm_link/collision_0" in chunks
    root, = chunks["/optimized_urdf/root"]
    assert root.column("Transform3D:parent_frame").to_pylist() == [["tf#/optimized_urdf"]]
    assert root.column("Transform3D:child_frame").to_pylist() == [["optimized/world"]]
    np.testing.assert_allclose(root.column("Transform3D:scale").to_pylist()[0][0], [1000.0] * 3)
    b, = chunks["/optimized_urdf/joints/elbow_joint"]
    assert set(map(tuple, b.column("Transform3D:child_frame").to_pylist())) == \
        {("optimized/forearm_link",)}


@pytest.mark.parametrize("kw, message", [
    ({"entity_path_prefix": "a/b"}, "one entity-path part"),
    ({"entity_path_prefix": ""}, "one entity-path part"),
    ({"scale": float("nan")}, "scale"),
    ({"scale": 1e300}, "scale"),
    ({"scale": True}, "scale"),
    ({"package_dirs": ["/nonexistent-dir"]}, "not a directory"),
])
def test_bad_options(kw, message):
    t, q = _motion(3)
    with pytest.raises(InputError, match=message):
        log_urdf_motion(rr.RecordingStream("t"), _ur5(), NAMES, t, q, **kw)
