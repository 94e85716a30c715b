"""The ROS 2 face of SeeAsk: a node a robot stack talks to over topics and services.

    seeask ros --ros-args -p color_topic:=/camera/color/image_raw ...     (or python -m seeask.app.ros_node)

Subscribes to a colour image, a depth image registered to it and the colour camera's CameraInfo
(parameters ``color_topic``, ``depth_topic``, ``camera_info_topic``), paired by stamp within
``sync_tolerance_s`` (``seeask.app.frame_sync``), and to ``~/utterance`` (``std_msgs/String``: the
person's instruction or answer, as a speech recogniser would publish it); ``max_wrong_grasp`` is the
wrong-grasp rate its dialogues keep (as ``seeask chat --risk``). Publishes ``~/say`` (the robot's
question or grasp sentence), ``~/belief`` (JSON: the belief, the action, the session, that rate),
``~/detections`` (``visualization_msgs/MarkerArray``: a labelled box per object), ``~/grasp_pose`` and
``~/point_pose`` (``geometry_msgs/PoseStamped``, in the base frame when ``camera_to_base`` is set, else
the camera's optical frame). Services: ``~/perceive`` (perceive the newest frame and start afresh on
it) and ``~/reset`` (end the dialogue; the next utterance is a new instruction), both ``std_srvs/Trigger``.

It is a thin adapter: perception is ``seeask.perception`` plus ``seeask.robot.rgbd``, the dialogue is a
session of ``seeask.app.sessions`` (the HTTP server's; the colour image is stored with it, so a CLIP
scorer is rebuilt on replay), and the grasp pose is the best option of the robot planner's GraspPlan
(``seeask.robot.grasp_planner``), which ``~/belief`` carries whole. An instruction perceives the newest
frame when one has come since the last perception; an answer never does, so the scene does not change
under a dialogue. Bad input (an instruction that names nothing, an answer that fits no reading) is said
on ``~/say`` and the dialogue stays where it was.
"""

from __future__ import annotations

import io
import json
import sys
from dataclasses import dataclass

import rclpy
from geometry_msgs.msg import PoseStamped
from PIL import Image as PILImage
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile, qos_profile_sensor_data
from rich.text import Text
from sensor_msgs.msg import CameraInfo, Image
from std_msgs.msg import Header, String
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray

from seeask.app.frame_sync import ApproximateSync
from seeask.app.photo_scorer import photo_scorer
from seeask.app.ros_messages import (
    camera_of,
    depth_of,
    detection_markers,
    pose_stamped,
    rgb_of,
    stamp_seconds,
)
from seeask.app.sessions import open_store
from seeask.app.show import scene_summary
from seeask.config import AgentConfig
from seeask.errors import SeeAskError
from seeask.perception.pipeline import Perceiver, Perception
from seeask.pomdp.risk import check_rate
from seeask.robot.grasp_planner import plan_grasp
from seeask.robot.pointing import point_pose
from seeask.robot.rgbd import RGBDFrame, perceive_rgbd
from seeask.robot.transform import load_transform

STREAMS = ("color", "depth", "info")
PARAMETERS = {
    "color_topic": "/camera/camera/color/image_raw",
    "depth_topic": "/camera/camera/aligned_depth_to_color/image_raw",
    "camera_info_topic": "/camera/camera/color/camera_info",
    "sync_tolerance_s": 0.02,
    "sync_queue_size": 10,
    "depth_scale": 0.0,  # metres per unit of 16-bit depth; 0: REP 118's millimetres
    "camera_to_base": [0.0],  # x y z qx qy qz qw of the camera's optical frame in the base; [0.0]: none
    "base_frame": "base_link",
    "detector": "",  # as seeask perceive --detector; "": the default tier
    "clip": "",
    "device": "auto",
    "session_store": "memory",  # memory, sqlite or a redis:// URL, as seeask demo --store
    "max_wrong_grasp": 0.0,  # at most this share of dialogues grasps wrong, as chat --risk; 0.0: none
}


@dataclass(frozen=True)
class Seen:
    """A perceived frame: the stamp and header it was taken at, what was perceived, and its depth."""

    stamp: float
    header: Header
    perception: Perception
    frame: RGBDFrame
    image_png: bytes  # the colour image, kept with the session


class SeeAskNode(Node):
    """Topics and services over one SessionStore and Perceiver; callbacks run one at a time (rclpy.spin's
    single-threaded executor), so no state needs a lock."""

    def __init__(self):
        super().__init__("seeask")
        for name, default in PARAMETERS.items():
            self.declare_parameter(name, default)
        param = self._param
        self.sync = ApproximateSync(STREAMS, param("sync_tolerance_s"), int(param("sync_queue_size")))
        scale = float(param("depth_scale"))
        self.depth_scale = scale if scale > 0 else None
        pose = [float(v) for v in param("camera_to_base")]
        self.camera_to_base = None if pose == [0.0] else load_transform(pose, str(param("base_frame")))
        risk = float(param("max_wrong_grasp")) or None
        check_rate(risk)  # a rate out of (0, 1), or one the calibration cannot certify, stops the node
        self.config = AgentConfig(max_wrong_grasp=risk)
        self.store = open_store(str(param("session_store")))
        self.perceiver = Perceiver(
            param("detector") or None, param("clip") or None, device=str(param("device"))
        )
        self.store.scorer_for = photo_scorer(lambda: self.perceiver)
        self.get_logger().info(self.perceiver.tier.summary)
        self._newest: tuple[float, dict] | None = None  # the newest synced frame's stamp and messages
        self._seen: Seen | None = None
        self._session: str | None = None  # the session of the dialogue under way, None between dialogues

        sensor = qos_profile_sensor_data
        self.create_subscription(Image, str(param("color_topic")), self._on("color"), sensor)
        self.create_subscription(Image, str(param("depth_topic")), self._on("depth"), sensor)
        self.create_subscription(CameraInfo, str(param("camera_info_topic")), self._on("info"), sensor)
        self.create_subscription(String, "~/utterance", self._on_utterance, QoSProfile(depth=10))
        self.say = self.create_publisher(String, "~/say", 10)
        self.belief = self.create_publisher(String, "~/belief", 10)
        self.detections = self.create_publisher(MarkerArray, "~/detections", 10)
        self.grasp_pose = self.create_publisher(PoseStamped, "~/grasp_pose", 10)
        self.point_pose = self.create_publisher(PoseStamped, "~/point_pose", 10)
        self.create_service(Trigger, "~/perceive", self._on_perceive)
        self.create_service(Trigger, "~/reset", self._on_reset)

    def _param(self, name: str):
        return self.get_parameter(name).value

    # -- frames --------------------------------------------------------------------------------------

    def _on(self, stream: str):
        def receive(msg) -> None:
            matched = self.sync.add(stream, stamp_seconds(msg.header), msg)
            if matched is not None:
                self._newest = (stamp_seconds(matched["color"].header), matched)

        return receive

    def _perceive_newest(self, instruction: str | None) -> Seen:
        """Perceive the newest synced frame, unless it is the one already perceived."""
        newest = self._newest
        if newest is None:
            raise SeeAskError(
                "I have not seen the table yet: no colour image, depth image and camera info have arrived "
                "together"
            )
        if self._seen is not None and self._seen.stamp == newest[0]:
            return self._seen
        stamp, msgs = newest
        camera = camera_of(msgs["info"], self.depth_scale)
        frame = RGBDFrame.read(depth_of(msgs["depth"]), camera, self.camera_to_base)
        rgb = rgb_of(msgs["color"])
        perception = perceive_rgbd(self.perceiver, rgb, frame, instruction)
        buffer = io.BytesIO()
        PILImage.fromarray(rgb).save(buffer, format="PNG")
        self._seen = Seen(stamp, msgs["color"].header, perception, frame, buffer.getvalue())
        self.detections.publish(detection_markers(perception.scene, msgs["color"].header))
        return self._seen

    # -- services ------------------------------------------------------------------------------------

    def _on_perceive(self, request, response):
        try:
            seen = self._perceive_newest(None)
        except SeeAskError as exc:
            response.success, response.message = False, str(exc)
            return response
        self._session = None
        scene = seen.perception.scene
        unknown = [obj.id for obj in scene.objects if obj.position is None]
        response.success = True
        response.message = Text.from_markup(scene_summary(scene)).plain
        if unknown:
            response.message += f"; depth unknown for {', '.join(unknown)}"
        return response

    def _on_reset(self, request, response):
        self._session = None
        response.success, response.message = True, "ready for a new instruction"
        return response

    # -- the dialogue --------------------------------------------------------------------------------

    def _on_utterance(self, msg: String) -> None:
        text = msg.data
        try:
            if self._session is None:
                seen = self._perceive_newest(text)
                session = self.store.create(
                    seen.perception.scene, seen.image_png, "ros", self.config, seen.perception.scorer
                )
                step = self.store.step(session.id, "instruct", text)
                self._session = session.id
            else:
                step = self.store.step(self._session, "answer", text)
        except SeeAskError as exc:
            self.say.publish(String(data=str(exc)))
            self.get_logger().warning(f"{text!r}: {exc}")
            return
        seen, action, said = self._seen, step.action, step.action.text
        record = {"session": self._session, "belief": step.belief, "action": action.to_dict()}
        record["max_wrong_grasp"] = self.config.max_wrong_grasp
        if action.kind == "grasp":
            plan = plan_grasp(seen.perception.scene, seen.frame, action.target)
            record["grasp_plan"] = plan.to_dict()
            if plan.graspable:
                pose = plan.base.grasp if plan.base is not None else plan.camera.grasp
                self.grasp_pose.publish(pose_stamped(pose, seen.header))
            else:
                said = f"{said} But I cannot grasp it: {plan.reason}."
            self._session = None  # the next utterance is a new instruction
        elif action.kind == "point":
            try:
                pointing = point_pose(seen.perception.scene, action.target)
            except SeeAskError as exc:  # its depth is unknown: the question is still asked
                self.get_logger().warning(f"no pointing pose: {exc}")
            else:
                pose = pointing.base if pointing.base is not None else pointing.camera
                self.point_pose.publish(pose_stamped(pose, seen.header))
        self.say.publish(String(data=said))
        self.belief.publish(String(data=json.dumps(record | {"finished": step.finished})))


def main(argv: list[str] | None = None) -> int:
    rclpy.init(args=sys.argv if argv is None else argv)
    try:
        node = SeeAskNode()
    except (SeeAskError, ValueError) as exc:  # a bad parameter: one line, as the command line says it
        print(f"error: {exc}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
