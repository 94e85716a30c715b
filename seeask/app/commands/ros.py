"""`seeask ros`: the ROS 2 node (``seeask.app.ros_node``), its parameters passed as ROS passes them.

seeask ros --ros-args -p camera_to_base:="[0.05, 0.0, 0.62, -0.5, 0.5, -0.5, 0.5]"
"""

from __future__ import annotations

import sys

import typer

from seeask.errors import ModelNotFoundError

ROS_CONTEXT = {"allow_extra_args": True, "ignore_unknown_options": True}


def ros(ctx: typer.Context) -> None:
    """Run the ROS 2 node (topics and services in docs/ros.md); arguments after it go to ROS, e.g.
    --ros-args -p color_topic:=/camera/color/image_raw."""
    try:
        from seeask.app.ros_node import main
    except ImportError as exc:
        raise ModelNotFoundError(
            f"the ROS 2 node needs rclpy and the ROS 2 messages ({exc.name} is missing): "
            "pip install -e '.[ros]', or source a ROS 2 install"
        ) from None
    code = main(["seeask", *ctx.args])
    if code:
        sys.exit(code)
