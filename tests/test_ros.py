"""ROS 2 across processes, inside a network namespace that has only loopback (DDS never leaves the machine).

Each test runs its processes under ``unshare --net`` with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
(``tests/loopback_namespace.py``). The tests are skipped, saying why, where no namespace can be made or
rclpy is not installed; CI installs the ``[ros]`` extra and runs them as root.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from loopback_namespace import namespace_unavailable, ros_unavailable, run_in_namespace
from synthetic_rgbd import render_frames

from seeask.pomdp.risk import grasp_threshold

pytestmark = [
    pytest.mark.skipif(
        namespace_unavailable() is not None, reason=f"no loopback namespace: {namespace_unavailable()}"
    ),
]
needs_ros = pytest.mark.skipif(ros_unavailable() is not None, reason=f"no ROS 2: {ros_unavailable()}")


def beside(background: str, foreground: str) -> str:
    """A script running ``background`` while ``foreground`` runs, then stopping it."""
    return f"{background} & other=$!\n{foreground}\nkill $other\nwait $other || true"


def last_json(stdout: str) -> dict:
    return json.loads([line for line in stdout.splitlines() if line.startswith("{")][-1])


def test_the_namespace_has_no_interface_but_loopback():
    result = run_in_namespace(
        'python3 -c "import json, socket; print(json.dumps([name for _, name in socket.if_nameindex()]))"\n'
        "ip -o link show up",
        timeout=30,
    )
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout.splitlines()[0]) == ["lo"]
    assert "lo:" in result.stdout and "UP" in result.stdout  # loopback is up, so local DDS can run


def heard_three_in_a_row(got: dict) -> bool:
    """The listener joins while the talker counts: three of its messages in a row, from any."""
    numbers = [int(text.removeprefix("hello ")) for text in got["got"]]
    return len(numbers) == 3 and numbers == list(range(numbers[0], numbers[0] + 3))


def called_twice(got: dict) -> bool:
    return got["ready"] and got["replies"] == [[True, "triggered 1"], [True, "triggered 2"]]


@needs_ros
@pytest.mark.parametrize(
    "background, foreground, check",
    [("talk", "listen", heard_three_in_a_row), ("serve", "call", called_twice)],
    ids=["publisher-subscriber", "trigger-service"],
)
def test_topics_and_services_work_across_two_processes(background, foreground, check):
    pair = 'python3 "$PROGRAMS/pair.py"'
    result = run_in_namespace(beside(f"{pair} {background}", f"{pair} {foreground}"), timeout=60)
    assert result.returncode == 0, result.stderr
    assert check(last_json(result.stdout)), result.stdout + result.stderr


@pytest.fixture(scope="module")
def rendered_world(tmp_path_factory):
    """Seed 7's table: six balls and oranges the packaged detector calls sports balls, one of them blue."""
    return render_frames(tmp_path_factory.mktemp("ros-frames"), seed=7)


@needs_ros
def test_the_node_perceives_a_frame_holds_a_dialogue_and_hands_back_the_grasp_pose(rendered_world, tmp_path):
    """Node and client in two processes: frames, CameraInfo and the utterances in; markers, questions and
    a PoseStamped in the base frame out, on the blue ball that the person wants. Then the simulated Panda
    carries out that pose on the same table: the ball is lifted and nothing else moves."""
    transform = json.loads((rendered_world / "camera-to-base.json").read_text())
    t, r = transform["translation"], transform["rotation"]
    pose = ", ".join(str(v) for v in (t["x"], t["y"], t["z"], r["x"], r["y"], r["z"], r["w"]))
    node = (
        "python3 -m seeask ros --ros-args -p color_topic:=/sim/color/image_raw "
        "-p depth_topic:=/sim/depth/image_raw -p camera_info_topic:=/sim/color/camera_info "
        f'-p "camera_to_base:=[{pose}]" -p max_wrong_grasp:=0.1 2> "{tmp_path}/node.err"'
    )
    client = f'python3 "$PROGRAMS/seeask_client.py" "{rendered_world}" ball-2 "give me the ball"'
    result = run_in_namespace(beside(node, client), timeout=300, env={"HF_HUB_OFFLINE": "1"})
    node_log = (tmp_path / "node.err").read_text() if (tmp_path / "node.err").exists() else ""
    assert result.returncode == 0, result.stderr + node_log
    out = last_json(result.stdout)
    # every thing on the table, the knife, remote and wine glass the detector misses found in depth
    on_table = len(json.loads((rendered_world / "truth.json").read_text()))
    assert out["perceive"][0] and out["perceive"][1].startswith(f"Scene: {on_table} objects"), out["perceive"]
    markers = out["markers"]
    assert markers[0][1] == 3  # the action DELETEALL first: the previous scene's boxes go
    boxes = [m for m in markers if m[0] == "seeask_objects"]
    labels = [m for m in markers if m[0] == "seeask_labels"]
    assert len(boxes) == len(labels) == on_table and all(m[3] == "base_link" for m in markers)
    assert sum("sports ball" in m[2] for m in labels) >= 2  # the look-alikes the dialogue is about
    assert "xylophone" in out["refused"]  # said on ~/say; the dialogue did not start
    turns = out["turns"]
    assert turns[0][1].endswith("?") and 2 <= len(turns) <= 6, turns
    # sure of it, or sure enough for the node's rate; which ball, the pose below says
    assert turns[-1][1].startswith(("Grasping ", "I'm sure enough for the risk")), turns
    grasp = out["grasp_pose"]
    assert grasp["frame_id"] == "base_link" and out["grasp_stamp"][0] > 0
    centre = np.array(out["target_centre_base"])
    assert np.abs(np.array(grasp["position"][:2]) - centre[:2]).max() < 0.02  # over the blue ball
    assert 0.0 < grasp["position"][2] < 0.07  # between the table and the ball's top
    x, y, z, w = grasp["orientation"]
    approach = np.array([2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)])
    assert approach @ [0.0, 0.0, -1.0] > 0.99  # the hand comes straight down
    assert out["reset"] == [True, "ready for a new instruction"]
    assert out["last_belief"]["max_wrong_grasp"] == 0.1  # the node's rate, which its sessions keep
    needs = grasp_threshold(0.1)
    assert out["last_belief"]["action"]["args"]["confidence"] >= needs
    plan = out["last_belief"]["grasp_plan"]  # the whole GraspPlan, on ~/belief
    assert plan["graspable"] and plan["target_id"] == out["last_belief"]["action"]["target"]
    assert plan["planner"].startswith("depth footprint")
    assert np.allclose(plan["base"]["grasp"]["position"], grasp["position"], atol=1e-4)
    result = execute_pose_stamped(grasp, plan["gripper_opening_m"], transform, "ball-2", seed=7)  # world id
    assert result.success and result.reason == "lifted", (result.reason, result.detail)
    assert result.picked_id == "ball-2" and result.disturbed_ids == []


def execute_pose_stamped(pose: dict, opening: float, transform: dict, target: str, seed: int):
    """The simulated Panda carrying out a received PoseStamped (base frame) on world ``seed``: straight in
    along the pose's z axis from 10 cm back, the hand opened as the plan says."""
    pytest.importorskip("pybullet", reason="the simulated arm needs pybullet")
    from seeask.robot.grasp_plan import GraspOption, GraspPlan, GraspPoses
    from seeask.robot.transform import load_transform, quaternion_to_matrix
    from seeask.sim.arm.grasp import PandaExecutor
    from seeask.sim.world.tabletop import generate_world

    to_base = load_transform(transform)
    position, rotation = np.array(pose["position"]), quaternion_to_matrix(pose["orientation"])
    base = GraspPoses.of(pose["frame_id"], position, rotation, 0.10)
    in_camera = to_base.rotation.T @ (position - to_base.translation)
    camera = GraspPoses.of("camera_color_optical_frame", in_camera, to_base.rotation.T @ rotation, 0.10)
    plan = GraspPlan(target, (GraspOption("top", camera, base, opening, 1.0),), None, "a PoseStamped")
    with PandaExecutor(generate_world(seed)) as executor:
        return executor.execute_plan(plan)


@needs_ros
@pytest.mark.parametrize(
    "parameter, message",
    [
        ('"camera_to_base:=[1.0, 2.0]"', "error: a transform is 7 numbers x y z qx qy qz qw"),
        ("max_wrong_grasp:=1.5", "error: max_wrong_grasp must lie in (0, 1), got 1.5"),
        ("max_wrong_grasp:=0.001", "error: a wrong-grasp rate of 0.001 (max_wrong_grasp, --risk) is strict"),
    ],
    ids=["transform", "rate-out-of-range", "rate-not-certifiable"],
)
def test_a_bad_parameter_stops_the_node_with_one_line(parameter, message):
    result = run_in_namespace(
        f'python3 -m seeask.app.ros_node --ros-args -p {parameter} || echo "exit $?"', timeout=60
    )
    assert message in result.stderr, result.stderr
    assert "exit 2" in result.stdout and "Traceback" not in result.stderr
