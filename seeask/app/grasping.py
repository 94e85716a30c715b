"""The HTTP routes that close the loop: hand a robot the grasp, execute it, or hear a robot report its own.

    POST /api/sessions/{id}/execute                {} | {"target": "mug-2"} | {"report": {GraspResult fields}}
                                                   (Accept: application/x-ndjson: the grasp as it happens)
    GET  /api/sessions/{id}/frames/{k}?execution=n frame k of the session's execution n (PNG)

With no report: a session of a photo with depth (its scene carries a GraspPlan for every object,
``seeask.robot.grasp_planner.with_grasp_plans``) gets the target's GraspPlan, for the robot to carry
out; a session made from a seed (a simulated table) runs the simulated Panda on its world and returns
the GraspResult, with the plan it executed and the URLs of the arm's frames. A client that sends
``Accept: application/x-ndjson`` gets the simulated grasp as it happens instead, one JSON object a
line: ``started``, a ``frame`` (a JPEG data URL) as each image of the arm is rendered, then ``result``
(the same fields) or ``error`` (status and message); the page shows the arm moving this way rather than
a still table for the seconds the physics takes. A robot stack that grasped for real sends what
happened as ``report``, checked against the scene (a success holds the target 5 cm up with nothing else
moved, ``disturbed`` names what moved; the ids it names are the scene's). The session keeps every
outcome (``executions`` in its transcript), so the dialogue and what the arm did stay together. The
target is the session's last grasp unless the body names one.
"""

from __future__ import annotations

import asyncio
import base64
import io
import json
import threading
from collections import OrderedDict
from collections.abc import AsyncIterator

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse, Response, StreamingResponse
from pydantic import BaseModel, ConfigDict, Field

from seeask.app.api_errors import errors
from seeask.app.session_errors import SessionNotFound
from seeask.app.work_pool import Overloaded
from seeask.errors import SeeAskError
from seeask.robot.executor import GraspResult, Reason
from seeask.scene import Scene

WEB_FRAMES = 40
STREAM = "application/x-ndjson"  # an Accept header naming it gets the grasp as it happens
WEB_FRAME_SIZE = (400, 300)


class GraspReport(BaseModel):
    """What a robot saw happen, in GraspResult's fields."""

    model_config = ConfigDict(extra="forbid")

    success: bool
    lifted_m: float = Field(ge=-1.0, le=2.0)
    picked_id: str | None = Field(None, max_length=128)
    disturbed_ids: list[str] = Field(default_factory=list, max_length=60)
    reason: Reason
    detail: str = Field("", max_length=2048)


class ExecuteIn(BaseModel):
    model_config = ConfigDict(extra="forbid")

    target: str | None = Field(None, max_length=128, description="object to grasp (default: the last grasp)")
    report: GraspReport | None = Field(None, description="a real robot's outcome, instead of simulating")


class GraspOut(BaseModel):
    execution: int = Field(description="this outcome's index in the session's executions")
    target: str
    success: bool = Field(description="a clean grasp: the target lifted and nothing else moved")
    lifted_m: float
    picked_id: str | None
    disturbed_ids: list[str]
    reason: str
    detail: str
    simulated: bool
    plan: dict | None = Field(None, description="the GraspPlan executed (simulated grasps)")
    frames: list[str] = Field(description="URLs of the arm's frames, in order (empty for a report)")


class PlanOut(BaseModel):
    target: str
    plan: dict = Field(description="the GraspPlan (seeask.robot.grasp_plan): poses in camera and base frames")
    note: str = "carry out the plan, then POST what happened as {'report': {...}} to this route"


class GraspFrames:
    """The frames of each session's last few simulated grasps, in this process's memory, bounded.

    Frames are a picture of what happened, not dialogue state: they are not written to the session store,
    so they are served by the worker that ran the grasp and are lost with it (the result itself is in the
    store); executing again redraws them. Each execution's frames have their own URLs, so a client
    playing one grasp never gets another's frames."""

    PER_SESSION = 3

    def __init__(self, max_sessions: int):
        self.max_sessions = max_sessions
        self._frames: OrderedDict[str, dict[int, list[bytes]]] = OrderedDict()
        self._lock = threading.Lock()

    def put(self, session_id: str, execution: int, frames: list[bytes]) -> None:
        with self._lock:
            kept = self._frames.setdefault(session_id, {})
            kept[execution] = frames
            for old in sorted(kept)[: -self.PER_SESSION]:
                del kept[old]
            self._frames.move_to_end(session_id)
            while len(self._frames) > self.max_sessions:
                self._frames.popitem(last=False)

    def get(self, session_id: str, execution: int | None) -> tuple[int | None, list[bytes] | None]:
        """The frames of ``execution`` (default: the latest kept), with its index."""
        with self._lock:
            kept = self._frames.get(session_id, {})
            if execution is None:
                execution = max(kept, default=None)
            return execution, kept.get(execution)


def add_grasp_routes(app: FastAPI) -> None:
    frames_kept = GraspFrames(app.state.store.max_sessions)

    @app.post(
        "/api/sessions/{session_id}/execute",
        response_model=GraspOut | PlanOut,
        responses={200: {"content": {STREAM: {}}}, **errors(400, 404, 503)},
    )
    async def execute(session_id: str, request: Request, body: ExecuteIn | None = None):
        body = body or ExecuteIn()
        if body.report is None and STREAM in request.headers.get("accept", ""):
            chosen = await app.state.dialogue_pool.run(_chosen, session_id, body)  # errors before the stream
            return StreamingResponse(_live(session_id, *chosen), media_type=STREAM)
        # a simulated grasp is seconds of physics: it queues with perception, never with the dialogue
        return await app.state.perception_pool.run(_execute, session_id, body)

    def _chosen(session_id: str, body: ExecuteIn) -> tuple[Scene, str]:
        """The scene and the object to grasp; SeeAskError when there is none, or nothing can run it."""
        from seeask.robot.grasp_planner import stored_plan

        session = app.state.store.get(session_id)
        target = body.target or _last_grasp(session)
        scene = session.agent.scene
        if target not in scene.ids:
            raise SeeAskError(f"no object {target!r} in this session's scene to grasp")
        if body.report is None and stored_plan(scene, target) is None:
            _world_seed(scene)
        return scene, target

    def _execute(session_id: str, body: ExecuteIn, on_frame=None) -> GraspOut | PlanOut:
        from seeask.robot.grasp_planner import stored_plan

        scene, target = _chosen(session_id, body)
        plan = stored_plan(scene, target)
        if body.report is not None:
            result, frames = _checked_report(body.report, target, scene.ids), []
        elif plan is not None:
            return PlanOut(target=target, plan=plan.to_dict())
        else:
            result, frames = _simulate(scene, target, on_frame)
        simulated = body.report is None
        out = result.to_dict()
        n = app.state.store.record_execution(session_id, {"target": target, "simulated": simulated, **out})
        frames_kept.put(session_id, n, frames)
        out.pop("success")
        return GraspOut(
            execution=n,
            target=target,
            success=result.success,
            simulated=simulated,
            frames=[f"/api/sessions/{session_id}/frames/{k}?execution={n}" for k in range(len(frames))],
            **out,
        )

    async def _live(session_id: str, scene: Scene, target: str) -> AsyncIterator[str]:
        """The simulated grasp as NDJSON lines: "started", a "frame" (a JPEG data URL) as each image of
        the arm is rendered, then "result" (the GraspOut) or "error" (its status and message)."""
        loop = asyncio.get_running_loop()
        frames: asyncio.Queue[str] = asyncio.Queue()

        def on_frame(image) -> None:  # on the physics thread: encode there, hand over to the event loop
            loop.call_soon_threadsafe(frames.put_nowait, _jpeg_data_url(image))

        body = ExecuteIn(target=target)
        job = asyncio.ensure_future(app.state.perception_pool.run(_execute, session_id, body, on_frame))
        yield _line(event="started", target=target)
        k = 0
        while not (job.done() and frames.empty()):
            waiting = asyncio.ensure_future(frames.get())
            await asyncio.wait({waiting, job}, return_when=asyncio.FIRST_COMPLETED)
            if not waiting.done():
                waiting.cancel()
                continue
            yield _line(event="frame", k=k, image=waiting.result())
            k += 1
        try:
            yield _line(event="result", **job.result().model_dump())
        except Exception as exc:  # the stream has begun (200): the failure travels as its last line
            status, message = _status_of(exc)
            yield _line(event="error", status=status, error=message)

    @app.get(
        "/api/sessions/{session_id}/frames/{k}",
        responses={200: {"content": {"image/png": {}}}, **errors(404)},
    )
    def frame(session_id: str, k: int, execution: int | None = None):
        app.state.store.get(session_id)  # 404 for a session that is gone
        execution, frames = frames_kept.get(session_id, execution)
        if frames is None:
            message = "no frames of that execution here (a report has none; old ones are dropped)"
            return JSONResponse({"error": message}, status_code=404)
        if not 0 <= k < len(frames):
            message = f"no frame {k}: execution {execution} has {len(frames)}"
            return JSONResponse({"error": message}, status_code=404)
        return Response(frames[k], media_type="image/png")


def _checked_report(report: GraspReport, target: str, ids: list[str]) -> GraspResult:
    """A robot's report as a GraspResult, refused when it contradicts itself or names what is not there."""
    try:
        result = GraspResult(**report.model_dump())
    except ValueError as exc:
        raise SeeAskError(f"report: {exc}") from None
    named = [i for i in [result.picked_id, *result.disturbed_ids] if i is not None and i not in ids]
    if named:
        raise SeeAskError(f"report: {', '.join(map(repr, named))} is not an object of this scene")
    if result.success and result.picked_id != target:
        raise SeeAskError(
            f"report: a success holds the target {target!r}, but picked_id is {result.picked_id!r}"
        )
    if result.reason == "picked_neighbour" and result.picked_id == target:
        raise SeeAskError("report: 'picked_neighbour' holds another object than the target")
    return result


def _last_grasp(session) -> str:
    action = session.last_action
    if action is None or action.kind != "grasp":
        raise SeeAskError("nothing to execute yet: finish the dialogue with a grasp, or name a target")
    return action.target


def _world_seed(scene: Scene) -> int:
    """The seed of the simulated world the session's scene came from; SeeAskError for any other scene."""
    seed = (scene.model_extra or {}).get("world_seed")
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise SeeAskError(
            "only a session made from a seed (a simulated table) can be executed here, and only a photo "
            "uploaded with its depth and camera gets a grasp plan; a robot stack sends what happened as "
            "'report'"
        )
    return seed


def _simulate(scene: Scene, target: str, on_frame=None) -> tuple[GraspResult, list[bytes]]:
    """The simulated Panda on the world the session's scene came from."""
    seed = _world_seed(scene)
    from PIL import Image

    from seeask.sim.arm.grasp import PandaExecutor
    from seeask.sim.world.tabletop import generate_world

    world = generate_world(seed)
    with PandaExecutor(world, frames=WEB_FRAMES, frame_size=WEB_FRAME_SIZE, on_frame=on_frame) as executor:
        result = executor.execute(scene, target)
    frames = []
    for image in result.frames:
        buffer = io.BytesIO()
        Image.fromarray(image).save(buffer, format="PNG")
        frames.append(buffer.getvalue())
    return result, frames


def _jpeg_data_url(image) -> str:
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(image).save(buffer, format="JPEG", quality=80)
    return "data:image/jpeg;base64," + base64.b64encode(buffer.getvalue()).decode("ascii")


def _line(**fields) -> str:
    return json.dumps(fields) + "\n"


def _status_of(exc: Exception) -> tuple[int, str]:
    """The status and message a failed grasp would have had as a plain response."""
    if isinstance(exc, SessionNotFound):
        return 404, "no such session (it may have expired); create one with POST /api/sessions"
    if isinstance(exc, Overloaded):
        return 503, str(exc)
    if isinstance(exc, SeeAskError):
        return 400, str(exc)
    raise exc
