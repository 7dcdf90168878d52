import marimo

__generated_with = "0.26.0"
app = marimo.App(
    width="medium",
    app_title="07 · Your robot: a UR5 from its URDF, with torque limits",
    html_head_file="head.html",
)


@app.cell(hide_code=True)
def _():
    import marimo as mo

    from jerklib.case import load_case
    from jerklib.dynamics import sampled_torques
    from jerklib.outputs import plots, recording, ros2
    from jerklib.planning import plan

    return load_case, mo, plan, plots, recording, ros2, sampled_torques


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    # Your robot: a UR5 from its URDF, with torque limits

    Robotics engineers describe their arms in URDF and check joint torques before a trajectory
    goes to hardware. `data/ur5_case.toml` takes the UR5 of `example-robot-data` by name
    (`[robot] example = "ur5"`, a 3 kg payload at the tool), its position, velocity and torque
    limits from the URDF, and the acceleration and jerk limits a URDF does not have. Two of the
    torque limits are set below the URDF's (shoulder lift 88 N·m, elbow 60 N·m) so that one
    binds on this path. Needs the robots extra: `pip install -e '.[robots]'`.
    """)
    return


@app.cell
def _(load_case, mo):
    case = load_case(mo.notebook_dir().parent / "data" / "ur5_case.toml")
    return (case,)


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## The plan with and without the torque limits

    Both by SLSQP with exact gradients (`[optimizer] algorithm = "slsqp"`); with torque limits
    the planner has one more constraint per segment and joint, max |τ| ≤ limit, its maximum
    found on a grid refined by golden-section search (`jerklib.dynamics`).
    """)
    return


@app.cell
def _(case, plan):
    limited = plan(case)
    return (limited,)


@app.cell
def _(case, plan):
    unlimited = plan(case.with_limits(torque=None))
    return (unlimited,)


@app.cell(hide_code=True)
def _(case, limited, mo, unlimited):
    _tau = case.limits.torque
    _rows = [f"| joint {j + 1} ({case.robot.joint_names[j]}) | {_tau[j]:g} | "
             f"{unlimited.evaluation.max_torque[j]:.2f} | {limited.evaluation.max_torque[j]:.2f} |"
             for j in range(case.n_joints)]
    mo.md("\n".join([
        f"Without the torque limits the plan takes T = "
        f"{unlimited.evaluation.metrics.total_time:.3f} s; with them T = "
        f"{limited.evaluation.metrics.total_time:.3f} s. The largest |τ| per joint (N·m):", "",
        "| joint | limit | without torque limits | with torque limits |", "|---|---|---|---|",
        *_rows]))
    return


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## Torques against the limits

    pinocchio's inverse dynamics (RNEA: gravity, the links' inertias and the payload) along both
    plans, sampled at 100 Hz; dashed lines at ± the case's torque limits.
    """)
    return


@app.cell
def _(case, limited, plots, sampled_torques, unlimited):
    torque_figure = plots.joint_derivative_figure(
        {"without torque limits": sampled_torques(case.robot, unlimited.evaluation.trajectory),
         "with torque limits": sampled_torques(case.robot, limited.evaluation.trajectory)},
        "torque", case.limits.torque)
    torque_figure
    return


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## The arm moving

    The tool path of both plans from forward kinematics through pinocchio, with the arm (a stick
    figure through the joint frames) at the start and the end; below, the Rerun viewer with the
    UR5's own meshes moving along the torque-limited plan, over the stick figures, and a torque
    panel per joint.
    """)
    return


@app.cell
def _(case, limited, plots, unlimited):
    path_figure = plots.tool_path_figure(
        case.robot, {"without torque limits": unlimited.evaluation.trajectory.sample(50).q,
                     "with torque limits": limited.evaluation.trajectory.sample(50).q},
        via_points=case.via_points)
    path_figure
    return


@app.cell(hide_code=True)
def _(mo, recording):
    # the viewer needs a browser connected to the notebook (marimo edit or marimo run)
    live = mo.app_meta().request is not None
    rerun_viewer = recording.viewer() if live else None
    rerun_viewer if live else mo.md(
        "*This static page cannot run the Rerun viewer. Run the notebook to see it here: "
        "`.venv/bin/marimo run notebooks/07_your_robot.py` from the repository's folder, or "
        "write the recording with `.venv/bin/jerklib plan data/ur5_case.toml --out out/ur5` "
        "and open it with `.venv/bin/rerun out/ur5/recording.rrd`.*")
    return live, rerun_viewer


@app.cell
def _(case, limited, live, recording, rerun_viewer):
    shown_recording = recording.show_plan(rerun_viewer, case, limited) if live else None
    return (shown_recording,)


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## The ROS 2 export

    What `jerklib export RESULT_DIR --format ros2` writes for the torque-limited plan: a
    `trajectory_msgs/msg/JointTrajectory` sampled at 20 Hz (the last point at T), with the
    URDF's joint names and positions in radians, as YAML for `ros2 topic pub` (and, in the
    command, a `FollowJointTrajectory` goal for `ros2 action send_goal`) and as an MCAP file
    holding that one message. Here into a temporary folder, removed afterwards.
    """)
    return


@app.cell
def _(case, limited, ros2):
    ros2_message = ros2.joint_trajectory(limited.evaluation.trajectory, 20.0,
                                         ros2.joint_names(case.robot, case.n_joints))
    return (ros2_message,)


@app.cell
def _(ros2, ros2_message):
    import tempfile
    from pathlib import Path

    from mcap.reader import make_reader

    with tempfile.TemporaryDirectory(prefix="jerklib-07-") as _folder:
        ros2.write_mcap(Path(_folder) / "trajectory.mcap", ros2_message)
        with open(Path(_folder) / "trajectory.mcap", "rb") as _fh:
            mcap_messages = make_reader(_fh).get_summary().statistics.message_count
    ros2_yaml = ros2.message_yaml(ros2_message)
    return mcap_messages, ros2_yaml


@app.cell(hide_code=True)
def _(mcap_messages, mo, ros2_message, ros2_yaml):
    _head = "\n".join(ros2_yaml.splitlines()[:14])
    mo.md(f"{ros2_message.n_points} points of {len(ros2_message.joint_names)} joints; the "
          f"MCAP file holds {mcap_messages} message. The YAML's first lines:\n\n"
          f"```yaml\n{_head}\n...\n```")
    return


if __name__ == "__main__":
    app.run()
