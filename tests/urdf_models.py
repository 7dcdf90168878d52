"""Small URDF files written for tests: a DH table as a URDF, and a one-joint pendulum."""

from __future__ import annotations

import math
from pathlib import Path


def dh_urdf(robot, masses: bool = True, continuous: tuple = ()) -> str:
    """The standard-DH ``robot`` (zero offsets) as URDF text: joint i turns about z of link
    i-1 after the fixed transform Tz(d) Tx(a) Rx(alpha) of DH row i-1; the tool is ``tool``.
    Links get masses and inertias when ``masses``; joints in ``continuous`` (0-based) are
    URDF ``continuous``."""
    assert not any(robot.offset)
    a = [float(x) / 1000 for x in robot.a]
    d = [float(x) / 1000 for x in robot.d]
    alpha = [math.radians(x) for x in robot.alpha]
    lines = ['<?xml version="1.0"?>', '<robot name="dh">', '  <link name="link0"/>']

    def inertial(k: int) -> str:
        if not masses:
            return ""
        m = 1.0 + 0.5 * k
        return (f'<inertial><origin xyz="{0.01 * k!r} {0.02!r} {0.03 * k!r}" rpy="0 0 0"/>'
                f'<mass value="{m!r}"/><inertia ixx="{0.01 * m!r}" ixy="0" ixz="0" '
                f'iyy="{0.02 * m!r}" iyz="0" izz="{0.015 * m!r}"/></inertial>')

    def origin(i: int) -> str:
        if i < 0:
            return '<origin xyz="0 0 0" rpy="0 0 0"/>'
        return f'<origin xyz="{a[i]!r} 0 {d[i]!r}" rpy="{alpha[i]!r} 0 0"/>'

    for i in range(robot.n_joints):
        kind = "continuous" if i in continuous else "revolute"
        limit = '<limit effort="50" velocity="2"/>' if kind == "continuous" else \
            f'<limit lower="{-math.pi!r}" upper="{math.pi!r}" effort="{50.0 + i!r}" ' \
            f'velocity="{2.0 + 0.1 * i!r}"/>'
        lines += [f'  <link name="link{i + 1}">{inertial(i + 1)}</link>',
                  f'  <joint name="j{i + 1}" type="{kind}"><parent link="link{i}"/>'
                  f'<child link="link{i + 1}"/>{origin(i - 1)}<axis xyz="0 0 1"/>{limit}'
                  '</joint>']
    n = robot.n_joints
    lines += ['  <link name="tool"/>',
              f'  <joint name="tool_joint" type="fixed"><parent link="link{n}"/>'
              f'<child link="tool"/>{origin(n - 1)}</joint>', '</robot>']
    return "\n".join(lines) + "\n"


def pendulum_urdf(mass: float, length: float) -> str:
    """One revolute joint about x; a point mass ``mass`` kg at ``length`` m along y of its
    link: tau = m l² q'' + m g l cos(q), q in rad from the horizontal."""
    return f"""<?xml version="1.0"?>
<robot name="pendulum">
  <link name="base"/>
  <link name="arm"><inertial><origin xyz="0 {length!r} 0" rpy="0 0 0"/><mass value="{mass!r}"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="tip"/>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="arm"/><child link="tip"/>
    <origin xyz="0 {length!r} 0" rpy="0 0 0"/></joint>
</robot>
"""


def write(folder: Path, name: str, text: str) -> Path:
    path = Path(folder) / name
    path.write_text(text, encoding="utf-8")
    return path
