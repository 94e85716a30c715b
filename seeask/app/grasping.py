"""The HTTP routes that close the loop: execute the chosen grasp, or hear a robot report its own.

    POST /api/sessions/{id}/execute          {} | {"target": "mug-2"} | {"report": {GraspResult fields}}
    GET  /api/sessions/{id}/frames/{k}       frame k of the last simulated grasp (PNG)

With no report, a session made from a seed (a simulated table) runs the simulated Panda on its world and
returns the GraspResult with the URLs of the arm's frames. A robot stack that grasped for real sends what
happened as ``report`` instead; the session keeps it either way, so the dialogue and its outcome stay
together. The target is the session's last grasp unless the body names one.
"""

from __future__ import annotations

import io
import threading
from collections import OrderedDict
from typing import Literal

from fastapi import FastAPI
from fastapi.responses import JSONResponse, Response
from pydantic import BaseModel, ConfigDict, Field

from seeask.errors import SeeAskError
from seeask.robot.executor import REASONS, GraspResult

WEB_FRAMES = 40
WEB_FRAME_SIZE = (400, 300)


class GraspReport(BaseModel):
    """What a robot saw happen, in GraspResult's fields."""

    model_config = ConfigDict(extra="forbid")

    success: bool
    lifted_m: float = Field(ge=-1.0, le=2.0)
    picked_id: str | None = Field(None, max_length=128)
    disturbed_ids: list[str] = Field(default_factory=list, max_length=60)
    reason: Literal[REASONS]  # type: ignore[valid-type]
    detail: str = Field("", max_length=2048)


class ExecuteIn(BaseModel):
    model_config = ConfigDict(extra="forbid")

    target: str | None = Field(None, max_length=128, description="object to grasp (default: the last grasp)")
    report: GraspReport | None = Field(None, description="a real robot's outcome, instead of simulating")


class GraspOut(BaseModel):
    target: str
    success: bool
    lifted_m: float
    picked_id: str | None
    disturbed_ids: list[str]
    reason: str
    detail: str
    simulated: bool
    frames: list[str] = Field(description="URLs of the arm's frames, in order (empty for a report)")


class GraspFrames:
    """The last simulated grasp's frames per session, in this process's memory and bounded in number.

    Frames are a picture of what happened, not dialogue state: they are not written to the session store,
    so they are served by the worker that ran the grasp and are lost with it (the result itself is in the
    reply); executing again redraws them."""

    def __init__(self, max_sessions: int):
        self.max_sessions = max_sessions
        self._frames: OrderedDict[str, list[bytes]] = OrderedDict()
        self._lock = threading.Lock()

    def put(self, session_id: str, frames: list[bytes]) -> None:
        with self._lock:
            self._frames[session_id] = frames
            self._frames.move_to_end(session_id)
            while len(self._frames) > self.max_sessions:
                self._frames.popitem(last=False)

    def get(self, session_id: str) -> list[bytes]:
        with self._lock:
            return self._frames.get(session_id, [])


def add_grasp_routes(app: FastAPI) -> None:
    frames_kept = GraspFrames(app.state.store.max_sessions)

    @app.post("/api/sessions/{session_id}/execute", response_model=GraspOut)
    async def execute(session_id: str, body: ExecuteIn | None = None) -> GraspOut:
        # a simulated grasp is seconds of physics: it queues with perception, never with the dialogue
        return await app.state.perception_pool.run(_execute, session_id, body or ExecuteIn())

    def _execute(session_id: str, body: ExecuteIn) -> GraspOut:
        session = app.state.store.get(session_id)
        target = body.target or _last_grasp(session)
        scene = session.agent.scene
        if target not in scene.ids:
            raise SeeAskError(f"no object {target!r} in this session's scene to grasp")
        if body.report is not None:
            try:
                result = GraspResult(**body.report.model_dump())
            except ValueError as exc:
                raise SeeAskError(f"report: {exc}") from None
            frames: list[bytes] = []
        else:
            result, frames = _simulate(scene, target)
        frames_kept.put(session_id, frames)
        out = result.to_dict()
        out.pop("success")
        return GraspOut(
            target=target,
            success=result.success,
            simulated=body.report is None,
            frames=[f"/api/sessions/{session_id}/frames/{k}" for k in range(len(frames))],
            **out,
        )

    @app.get("/api/sessions/{session_id}/frames/{k}", responses={200: {"content": {"image/png": {}}}})
    def frame(session_id: str, k: int):
        app.state.store.get(session_id)  # 404 for a session that is gone
        frames = frames_kept.get(session_id)
        if not 0 <= k < len(frames):
            return JSONResponse({"error": f"no frame {k}: the last grasp has {len(frames)}"}, status_code=404)
        return Response(frames[k], media_type="image/png")


def _last_grasp(session) -> str:
    action = session.last_action
    if action is None or action.kind != "grasp":
        raise SeeAskError("nothing to execute yet: finish the dialogue with a grasp, or name a target")
    return action.target


def _simulate(scene, target: str) -> tuple[GraspResult, list[bytes]]:
    """The simulated Panda on the world the session's scene came from."""
    seed = (scene.model_extra or {}).get("world_seed")
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise SeeAskError(
            "only a session made from a seed (a simulated table) can be executed here; "
            "a robot stack sends what happened as 'report'"
        )
    from PIL import Image

    from seeask.sim.grasp import PandaExecutor
    from seeask.sim.world import generate_world

    with PandaExecutor(generate_world(seed), frames=WEB_FRAMES, frame_size=WEB_FRAME_SIZE) as executor:
        result = executor.execute(scene, target)
    frames = []
    for image in result.frames:
        buffer = io.BytesIO()
        Image.fromarray(image).save(buffer, format="PNG")
        frames.append(buffer.getvalue())
    return result, frames
