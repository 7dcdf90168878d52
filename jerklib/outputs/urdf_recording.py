"""The robot's own meshes in a Rerun recording, moving along a joint trajectory (Rerun 0.41).

``log_urdf_motion(rec, urdf, joint_names, t, q)`` logs a URDF robot into an open
``rerun.RecordingStream`` through Rerun's URDF support (``rerun.urdf.UrdfTree``): every link's
visual and collision geometry (meshes as ``Asset3D``, primitives as boxes, cylinders, spheres)
and the fixed transforms once, as static data; then, for each of jerklib's joints, the joint's
transform at every sample time, column-wise on the ``time`` timeline (a duration timeline, the
one ``jerklib.outputs.recording`` uses), so the arm moves with the plots. ``record_urdf_motion``
writes the same into a file of its own. No pinocchio: Rerun reads the URDF itself.

Entity paths and frames (Rerun's URDF conventions): the model under
``/{prefix}/{robot name}/visual_geometries/{link}/visual_{i}`` and
``.../collision_geometries/...``, the fixed transforms on ``/{prefix}/tf_static`` (one row per
URDF joint, frames named after the links, ``{frame_prefix}`` before each), the moving joints on
``/{prefix}/joints/{joint}``: ``Transform3D`` rows with ``parent_frame`` and ``child_frame`` set,
which move the child link's frame and everything below it; ``/{prefix}/root`` attaches the
URDF's root link to the entity ``/{prefix}`` (its implicit frame ``tf#/{prefix}``), scaled by
``scale``. Lengths are the URDF's (metres), z up; ``scale=1000`` puts the robot in the
millimetres of jerklib's stick figure.

``package://NAME/...`` mesh paths are resolved as ROS does, through ``ROS_PACKAGE_PATH``: the
folders given as ``package_dirs``, then every ancestor of the URDF file that holds a folder
``NAME`` (so the robots of ``example-robot-data`` resolve with no setting). A mesh that does
not resolve to an existing file is an error here, not a silent gap in the picture.
"""

import contextlib
import os
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from jerklib.errors import InputError
from jerklib.kinematics import check_joint_names
from jerklib.validation import finite_array

__all__ = ["MOVING_JOINT_TYPES", "UrdfEntities", "check_meshes", "eye_controls", "log_urdf_motion",
           "record_urdf_motion", "time_column"]

MOVING_JOINT_TYPES = ("revolute", "continuous", "prismatic")  # q in rad, or m for prismatic
TIMELINE = "time"
_PACKAGE_RE = re.compile(r"^package://([^/]+)/(.+)$")
# Rerun 0.41's UrdfTree escapes a '/' in its prefix into one path part: allow one part only.
_PART_RE = re.compile(r"^[A-Za-z0-9_.\-]+$")


@dataclass(frozen=True)
class UrdfEntities:
    """Where ``log_urdf_motion`` logged the robot (entity paths, for a blueprint).

    ``root``: the model (``/{prefix}/{robot}``); ``visual`` and ``collision``: the geometry
    subtrees (hide ``collision`` to see the visual meshes alone); ``joints``: one entity per
    moving joint, in jerklib's joint order; ``robot``: the URDF's robot name.
    """

    robot: str
    root: str
    visual: str
    collision: str
    joints: tuple


def time_column(rr, t: np.ndarray):
    """Sample times (M,), s, as the ``time`` duration timeline of a ``send_columns`` call,
    rounded to whole nanoseconds here (Rerun truncates float seconds * 1e9)."""
    ns = np.round(t * 1e9).astype(np.int64).astype("timedelta64[ns]")
    return rr.TimeColumn(TIMELINE, duration=ns)


def _check_urdf(urdf_path) -> tuple[Path, ET.Element]:
    if not isinstance(urdf_path, str | os.PathLike):
        raise InputError(f"urdf must be a path to a .urdf file, got {type(urdf_path).__name__}")
    path = Path(urdf_path)
    if not path.is_file():
        raise InputError(f"urdf {urdf_path} does not exist or is not a file")
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, UnicodeDecodeError, ValueError) as exc:
        raise InputError(f"urdf {urdf_path} is not valid XML ({str(exc)[:120]})") from None
    if root.tag != "robot":
        raise InputError(f"urdf {urdf_path}: the root element is <{root.tag}>, not <robot>")
    return path, root


def check_meshes(urdf_path, package_dirs=None) -> list[str]:
    """Check that ``urdf_path`` is a URDF file whose every mesh resolves to an existing file
    (``package://`` paths as in the module docstring); return the folders to put on
    ``ROS_PACKAGE_PATH`` for them.

    Raises
    ------
    InputError
        One line: not a path, not a file, not valid XML, no ``<robot>`` root, a
        ``package_dirs`` entry that is not a directory, or a mesh that does not resolve.
    """
    path, root = _check_urdf(urdf_path)
    dirs = [Path(d) for d in (package_dirs or ())]
    for d in dirs:
        if not d.is_dir():
            raise InputError(f"package_dirs entry {d} is not a directory")
    for mesh in root.iter("mesh"):
        name = mesh.get("filename") or ""
        m = _PACKAGE_RE.match(name)
        if m is None:
            file = Path(name.removeprefix("file://"))
            if not (file if file.is_absolute() else path.parent / file).is_file():
                raise InputError(f"urdf {path}: mesh {name} not found ({path.parent / file})")
            continue
        pkg, rel = m.groups()
        if not any((d / pkg / rel).is_file() for d in dirs):
            found = [a for a in path.resolve().parents if (a / pkg / rel).is_file()]
            if not found:
                raise InputError(f"urdf {path}: mesh {name} not found (package {pkg!r} is not "
                                 "in package_dirs nor beside an ancestor of the URDF file)")
            dirs.append(found[0])
    return list(dict.fromkeys(str(d) for d in dirs))


def _check_arguments(joint_names, t, q, scale, prefix) -> tuple[tuple, np.ndarray, np.ndarray]:
    """``log_urdf_motion``'s joint names, samples, scale and prefix, checked."""
    names = check_joint_names(joint_names, None)
    t, q = finite_array(t, "t", ndim=1), finite_array(q, "q", ndim=2)
    if t.size == 0:
        raise InputError("t is empty; give at least one sample time")
    if q.shape != (t.size, len(names)):
        raise InputError(f"q has shape {q.shape}; expected ({t.size}, {len(names)}) (samples "
                         "of t x joint_names)")
    if t.size > 1 and not np.all(np.diff(t) > 0):
        i = int(np.argmin(np.diff(t) > 0))
        raise InputError(f"t must increase strictly; t[{i + 1}] = {t[i + 1]:g} s follows "
                         f"t[{i}] = {t[i]:g} s")
    finite_array(scale, "scale", ndim=0, within=(1e-6, 1e6), unit="scene units per metre")
    if not isinstance(prefix, str) or not _PART_RE.match(prefix):
        raise InputError(f"entity_path_prefix must be one entity-path part (letters, digits, "
                         f"'_', '-', '.'), got {str(prefix)[:60]!r}")
    return names, t, q


def _log_model(rr, rec, path: Path, dirs: list[str], names: tuple, prefix: str,
               frame_prefix: str | None):
    """Rerun's ``UrdfTree`` of the file, its model logged into ``rec``, and the joints named
    (each a moving joint of the URDF). Rerun resolves meshes by ``ROS_PACKAGE_PATH``: ``dirs``
    go first on it for the call (``patch.dict`` restores the environment)."""
    from unittest import mock  # here: it imports asyncio, 20 ms that only URDF recordings need

    old = [os.environ["ROS_PACKAGE_PATH"]] if os.environ.get("ROS_PACKAGE_PATH") else []
    with mock.patch.dict(os.environ, ROS_PACKAGE_PATH=os.pathsep.join(dirs + old)):
        try:
            tree = rr.urdf.UrdfTree.from_file_path(
                path, prefix, frame_prefix=frame_prefix,
                static_transform_entity_path=f"/{prefix}/tf_static")
            joints = []
            for j, name in enumerate(names):
                joint = tree.get_joint_by_name(name)
                if joint is None:
                    moving = [x.name for x in tree.joints() if x.joint_type in MOVING_JOINT_TYPES]
                    raise InputError(f"joint_names[{j}] = {str(name)[:60]!r} is not a joint of "
                                     f"{path.name}; its moving joints: {', '.join(moving)}")
                if joint.joint_type not in MOVING_JOINT_TYPES:
                    raise InputError(f"joint_names[{j}] = {name!r} is a {joint.joint_type} "
                                     f"joint; jerklib drives {', '.join(MOVING_JOINT_TYPES)} "
                                     "joints")
                joints.append(joint)
            tree.log_urdf_to_recording(rec)
        except (RuntimeError, OSError) as exc:  # Rerun's own URDF parser
            raise InputError(f"urdf {path}: Rerun cannot load it ({str(exc)[:160]})") from None
    return tree, joints


def log_urdf_motion(rec, urdf_path, joint_names, t, q, *, entity_path_prefix: str = "urdf",
                    frame_prefix: str | None = None, package_dirs=None,
                    scale: float = 1.0) -> UrdfEntities:
    """Log a URDF robot's meshes into ``rec`` and move its joints along ``q(t)``.

    Parameters
    ----------
    rec : rerun.RecordingStream
        An open stream (a file sink or memory); the caller saves and closes it.
    urdf_path : str or os.PathLike
        The URDF file.
    joint_names : sequence of str, length N
        The URDF joints driven by jerklib's joints 1..N, in that order; each a revolute,
        continuous or prismatic joint of the URDF. Joints not named stay at their zero pose.
    t : array_like, shape (M,)
        Sample times, s, strictly increasing (logged as durations on the ``time`` timeline).
    q : array_like, shape (M, N)
        Joint values at ``t``: rad (revolute, continuous) or m (prismatic). Not clamped to
        the URDF's limits: the recording shows the motion as planned.
    entity_path_prefix : str
        The top-level entity under which the model and the joints are logged (``urdf``:
        ``/urdf/...``); one path part, since Rerun 0.41's ``UrdfTree`` would escape a ``/``
        inside it. Move the whole robot by logging a transform on ``/{prefix}``.
    frame_prefix : str, optional
        Prefix of every frame name (``"optimized/"``), to show the same robot twice.
    package_dirs : sequence of path, optional
        Folders that hold the packages of ``package://`` mesh paths (see the module docstring).
    scale : float
        Length unit of the scene per URDF metre: 1 (metres, the default) or 1000 to sit
        beside jerklib's stick figure in millimetres. The URDF's root link is attached to the
        entity ``/{prefix}`` by a static ``Transform3D`` of this scale, so any transform logged
        on ``/{prefix}`` or above it moves the whole robot.

    Returns
    -------
    UrdfEntities
        The entity paths logged.

    Raises
    ------
    InputError
        One line naming the field: a missing or malformed URDF, a mesh that does not resolve,
        an unknown or fixed joint name, or ``t`` and ``q`` of the wrong shape or not finite.
        Everything is checked before anything is logged.
    """
    import rerun as rr

    dirs, path = check_meshes(urdf_path, package_dirs), Path(urdf_path)
    names, t, q = _check_arguments(joint_names, t, q, scale, entity_path_prefix)
    tree, joints = _log_model(rr, rec, path, dirs, names, entity_path_prefix, frame_prefix)
    prefix = "/" + entity_path_prefix
    rec.log(f"{prefix}/root", rr.Transform3D(
        parent_frame=f"tf#{prefix}", child_frame=(frame_prefix or "") + tree.root_link().name,
        scale=float(scale)), static=True)
    time, paths = time_column(rr, t), []
    for j, joint in enumerate(joints):
        paths.append(f"{prefix}/joints/{rr.escape_entity_path_part(joint.name)}")
        rec.send_columns(paths[-1], indexes=[time],
                         columns=joint.compute_transform_columns(q[:, j].tolist(), clamp=False))
    base = f"{prefix}/{rr.escape_entity_path_part(tree.name)}"
    return UrdfEntities(robot=tree.name, root=base, visual=f"{base}/visual_geometries",
                        collision=f"{base}/collision_geometries", joints=tuple(paths))


def eye_controls(rrb, centre: np.ndarray, distance: float):
    """A 3-D camera looking at ``centre`` from the front right, above, at ``distance``; z up."""
    direction = np.array([1.0, -1.2, 0.8]) / np.linalg.norm([1.0, -1.2, 0.8])
    return rrb.EyeControls3D(position=centre + distance * direction, look_target=centre,
                             eye_up=(0.0, 0.0, 1.0))


def record_urdf_motion(path, urdf_path, joint_names, t, q, *, application_id: str = "jerklib",
                       recording_id: str | None = None, **kwargs) -> Path:
    """``log_urdf_motion`` into an ``.rrd`` file of its own, with a 3-D view blueprint.

    The file is written to a temporary sibling and renamed when complete (no partial file on
    failure); Rerun's strict mode is on for the call. The blueprint hides the collision
    geometry. ``kwargs`` go to ``log_urdf_motion``.

    Returns
    -------
    Path
        The written file.
    """
    import rerun.blueprint as rrb

    from jerklib.outputs.files import recording_file

    _, root = _check_urdf(urdf_path)  # before any file is created
    reach = 0.0  # the camera's distance: half the summed offsets (visual and joint origins)
    for origin in root.iter("origin"):
        with contextlib.suppress(ValueError):
            reach += float(np.linalg.norm([float(x) for x in (origin.get("xyz") or "0 0 0")
                                           .split()]))
    reach, scale = min(max(reach / 2, 0.3), 100.0), kwargs.get("scale", 1.0)
    with recording_file(path, application_id, recording_id) as rec:
        entities = log_urdf_motion(rec, urdf_path, joint_names, t, q, **kwargs)
        hidden = {entities.collision: rrb.EntityBehavior(visible=False)}
        eye = eye_controls(rrb, scale * np.array([0.0, 0.0, 0.4 * reach]), scale * 1.4 * reach)
        rec.send_blueprint(rrb.Blueprint(rrb.Spatial3DView(
            name=entities.robot, origin="/", overrides=hidden, eye_controls=eye)))
    return Path(path)
