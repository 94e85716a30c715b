"""The HTTP API for robot stacks, and the page of `seeask demo`, as one FastAPI app.

    POST /api/sessions                 {"example": "three_cups"} | {"scene": {...}} | {"seed": 7} | {}
    POST /api/sessions/photo           multipart "image" (OWLv2 + CLIP if present, else the packaged detector)
                                       and optionally "depth", "camera", "camera_to_base", "depth_scale"
    POST /api/sessions/{id}/instruct   {"text": "give me the cup"}          -> {"action": ..., "belief": ...}
    POST /api/sessions/{id}/answer     {"text": "no, the one behind it"}    -> {"action": ..., "belief": ...}
    GET  /api/sessions/{id}            the scene, belief, last action and dialogue
    GET  /api/sessions/{id}/image      the scene's image (PNG), when it has one
    GET  /api/sessions/{id}/transcript the session as data: scene, config, turns (seeask.dialogue_log)
    POST /api/sessions/{id}/execute    {} | {"target": ...} | {"report": {...}} -> the GraspResult, frame URLs
                                       (for a photo with depth: the GraspPlan a robot is to carry out;
                                       Accept: application/x-ndjson: each frame as it is rendered, then that)
    GET  /api/sessions/{id}/frames/{k} frame k of the simulated arm's grasp (PNG)
    DELETE /api/sessions/{id}
    GET  /api/words                    the kept words (`seeask demo --remember-words`)
    DELETE /api/words/{word}           forget a kept word

Actions have the shape of the Python ``Action`` (kind, text, question, target, args); objects come both
as SeeAsk boxes and as ROS 2 ``vision_msgs/Detection2D`` (centre and size in pixels). Limits: a request
body of at most 20 MB (the image), texts of at most 2 kB, scenes of at most 60 objects; no file-system
path is ever taken from a request (a scene's ``image.path`` is dropped, examples are chosen by name).
Photos are untrusted input (``seeask.perception.image_input``): JPEG, PNG or WebP, at most 40 MP
declared (``$SEEASK_MAX_PIXELS``), made upright from EXIF, perceived at most 1280 px on the long side.
Perception and the dialogue run in bounded worker pools (``work_pool``), so overload is refused early.
Errors are JSON ``{"error": message}`` with 400 (bad input), 404 (no such session), 413 (too large),
409 (a turn lost too many races), 415 (an image format that is not accepted), 422 (an Idempotency-Key
reused for another request), 429 (too many sessions) or 503 (perception weights missing, or the server
busy: then with Retry-After). An answer before the instruction, or after the grasp, is a 400 that names
the route to call instead. Instruct and answer take an optional ``Idempotency-Key`` header: a retried
request with the same key is applied once and gets the first reply. OpenAPI at /openapi.json.
"""

from __future__ import annotations

import io
import json
import sys
import threading
from pathlib import Path
from typing import Annotated

from fastapi import FastAPI, File, Form, Header, Request, UploadFile
from fastapi.exceptions import RequestValidationError
from fastapi.responses import HTMLResponse, JSONResponse, Response
from starlette.exceptions import HTTPException as StarletteHTTPException

from seeask.agent import Agent
from seeask.app.api_errors import errors
from seeask.app.api_shapes import (
    CreateSession,
    ExamplesOut,
    ForgotOut,
    SessionOut,
    StepOut,
    TextIn,
    TranscriptOut,
    WordsOut,
    objects_out,
    session_out,
    step_out,
)
from seeask.app.chat_words import HELP_WORDS, NEW_WORDS, help_text
from seeask.app.grasping import add_grasp_routes
from seeask.app.photo_scorer import photo_scorer
from seeask.app.preload import Preload, language_models
from seeask.app.session_errors import IdempotencyConflict, SessionBusy, SessionNotFound, TooManySessions
from seeask.app.sessions import SessionStore
from seeask.app.work_pool import Overloaded, WorkPool, limit_torch_threads, pools_from_env
from seeask.config import AgentConfig
from seeask.errors import DialogueError, ModelNotFoundError, SeeAskError
from seeask.perception.image_input import ImageTooLarge, UnsupportedImageFormat
from seeask.pomdp.risk import check_rate
from seeask.scene import Scene, unused_keys_note

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
STATIC = Path(__file__).resolve().parent / "static"
MAX_BODY = 20 * 1024 * 1024
MAX_OBJECTS = 60
DEFAULT_EXAMPLE = "three_cups"  # the table the page draws before its first request
PHOTO_SIDE = 1280  # OWLv2 sees 960 px and CLIP 224; more pixels would only cost memory per proposal


def scaled_note(data: bytes, size: tuple[int, int]) -> str | None:
    """Says that a photo larger than PHOTO_SIDE was perceived smaller, so a client reading the boxes
    knows their frame (the CLI perceives at full size); None when it was not scaled."""
    from seeask.perception.image_input import upright_size

    w, h = upright_size(data)
    if (w, h) == tuple(size):
        return None
    return (
        f"the photo ({w}x{h}) was perceived at {size[0]}x{size[1]}, at most {PHOTO_SIDE} px on its long "
        "side: boxes and the image are in that frame"
    )


IdempotencyKey = Annotated[
    str | None,
    Header(max_length=200, description="a client's id for this turn: a retry with it is applied once"),
]


# -- the app ----------------------------------------------------------------------------------------


def create_app(
    store: SessionStore | None = None,
    *,
    pools: tuple[WorkPool, WorkPool] | None = None,
    preload: bool = False,
) -> FastAPI:
    """The app; ``pools`` is (perception, dialogue), by default sized from the environment. ``preload``
    (`seeask demo`) loads the language models and the photo detector in the background from the start,
    so the page's first instruction finds them loaded rather than waiting for them."""
    app = FastAPI(
        title="SeeAsk",
        version="0.1.0",
        description="Interactive disambiguation for robotic grasping: ground, ask, grasp.",
    )
    app.state.store = store if store is not None else SessionStore()
    app.state.perceiver = None
    perceiver_lock = threading.Lock()
    jobs: dict = {}
    if pools is None:  # importing torch takes seconds: with preload, after the port is open
        jobs["torch threads"] = limit_torch_threads
    perception_pool, dialogue_pool = pools if pools is not None else pools_from_env()
    app.state.perception_pool, app.state.dialogue_pool = perception_pool, dialogue_pool

    @app.middleware("http")
    async def limit_body(request: Request, call_next):
        length = request.headers.get("content-length")
        if length is not None and length.isdigit() and int(length) > MAX_BODY:
            return _error(413, f"request body of {int(length)} bytes is over the limit of {MAX_BODY} bytes")
        return await call_next(request)

    @app.exception_handler(RequestValidationError)
    async def _invalid(request: Request, exc: RequestValidationError):
        try:
            body = await request.body()
        except RuntimeError:  # a multipart form was parsed from the stream, which cannot be read again
            body = b""
        problem = _request_problem(request.headers.get("content-type"), body, exc, request.url.path)
        return _error(422, problem)

    @app.exception_handler(SeeAskError)
    async def _seeask_error(request: Request, exc: SeeAskError):
        if isinstance(exc, DialogueError) and exc.problem:
            return _error(400, _dialogue_problem(exc, request.path_params.get("session_id", "{id}")))
        for kind, status in ((ModelNotFoundError, 503), (ImageTooLarge, 413), (UnsupportedImageFormat, 415)):
            if isinstance(exc, kind):
                return _error(status, str(exc))
        return _error(400, str(exc))

    @app.exception_handler(StarletteHTTPException)
    async def _http_error(_, exc: StarletteHTTPException):
        # Starlette's own refusals (a malformed multipart form, an unknown route) in the API's error shape
        message = exc.detail if isinstance(exc.detail, str) else str(exc.detail)
        if message == "Invalid multipart data.":
            message = "the multipart form is malformed: send the photo as the form field 'image'"
        return JSONResponse({"error": message}, status_code=exc.status_code, headers=exc.headers)

    @app.exception_handler(Overloaded)
    async def _overloaded(_, exc: Overloaded):
        response = _error(503, str(exc))
        response.headers["Retry-After"] = str(exc.retry_after_s)
        return response

    @app.exception_handler(SessionNotFound)
    async def _no_session(_, exc: SessionNotFound):
        return _error(404, "no such session (it may have expired); create one with POST /api/sessions")

    @app.exception_handler(IdempotencyConflict)
    async def _key_reused(_, exc: IdempotencyConflict):
        return _error(422, str(exc))

    @app.exception_handler(SessionBusy)
    async def _busy(_, exc: SessionBusy):
        return _error(409, str(exc))

    @app.exception_handler(TooManySessions)
    async def _too_many(_, exc: TooManySessions):
        return _error(429, str(exc))

    @app.get("/", response_class=HTMLResponse, include_in_schema=False)
    def page(scene: str = DEFAULT_EXAMPLE) -> HTMLResponse:
        return HTMLResponse(_page(scene if scene in _example_names() else DEFAULT_EXAMPLE))

    @app.get("/api/examples", response_model=ExamplesOut)
    def examples() -> ExamplesOut:
        return ExamplesOut(examples=_example_names())

    @app.post("/api/sessions", response_model=SessionOut, status_code=201, responses=errors(400, 429, 503))
    async def create_session(body: CreateSession) -> SessionOut:
        return await dialogue_pool.run(_create_session, body)

    def _create_session(body: CreateSession) -> SessionOut:
        given = [k for k in ("example", "scene", "seed") if getattr(body, k) is not None]
        if len(given) > 1:
            raise SeeAskError(f"give one of example, scene or seed, not {' and '.join(given)}")
        image, notes = None, []
        if body.example is not None:
            if body.example not in _example_names():
                raise SeeAskError(
                    f"unknown example {body.example!r}; choose from {', '.join(_example_names())}"
                )
            scene, source = Scene.load(EXAMPLES / f"{body.example}.json"), f"example {body.example}"
        elif body.scene is not None:
            data = dict(body.scene)
            if isinstance(data.get("image"), dict):
                data["image"] = {k: v for k, v in data["image"].items() if k != "path"}  # never a server path
            scene, source = Scene.from_dict(data, source="scene"), "uploaded scene"
            if unused := unused_keys_note(data, source="scene"):
                notes.append(unused)
        else:
            scene, image, source = _generated(body.seed)
        if len(scene) > MAX_OBJECTS:
            raise SeeAskError(f"a scene may have at most {MAX_OBJECTS} objects, this one has {len(scene)}")
        config = AgentConfig(max_wrong_grasp=body.max_wrong_grasp)
        session = app.state.store.create(scene, image, source, config)
        out = session_out(session)
        out.warnings.extend(notes)
        return out

    @app.post(
        "/api/sessions/photo",
        response_model=SessionOut,
        status_code=201,
        responses=errors(400, 413, 415, 429, 503),
    )
    async def create_photo_session(
        image: Annotated[UploadFile, File(description="a JPEG, PNG or WebP photo, at most 20 MB and 40 MP")],
        depth: Annotated[
            UploadFile | None,
            File(description="depth registered to the photo: 16-bit PNG (with its scale) or float TIFF"),
        ] = None,
        camera: Annotated[str | None, Form(description="the camera model as JSON (CameraInfo)")] = None,
        camera_to_base: Annotated[
            str | None, Form(description="the camera's pose in the robot's base, JSON")
        ] = None,
        depth_scale: Annotated[str | None, Form(description="metres per depth unit, or mm, tum, m")] = None,
        max_wrong_grasp: Annotated[
            float | None, Form(gt=0.0, lt=1.0, description="the wrong-grasp rate, as in JSON")
        ] = None,
    ) -> SessionOut:
        data = await image.read(MAX_BODY + 1)
        depth_data = None if depth is None else await depth.read(MAX_BODY + 1)
        if len(data) + len(depth_data or b"") > MAX_BODY:
            return _error(413, f"the image is over the limit of {MAX_BODY} bytes")
        rgbd = None if depth_data is None else (depth_data, camera, camera_to_base, depth_scale)
        config = AgentConfig(max_wrong_grasp=max_wrong_grasp)
        check_rate(max_wrong_grasp)  # refused before the photo is perceived
        return await perception_pool.run(_perceive_photo, data, config, rgbd)

    def _perceiver():
        from seeask.perception.pipeline import Perceiver

        with perceiver_lock:
            if app.state.perceiver is None:
                app.state.perceiver = Perceiver()
                print(app.state.perceiver.tier.summary, file=sys.stderr)
        return app.state.perceiver

    def _perceive_photo(data: bytes, config: AgentConfig, rgbd: tuple | None = None) -> SessionOut:
        from seeask.perception.image_input import decode_image

        picture = decode_image(data, max_side=PHOTO_SIDE)
        scaled = scaled_note(data, picture.size)
        perceiver = _perceiver()
        if rgbd is None:
            perception = perceiver.perceive(picture)
        else:  # in metres, with a grasp plan for every object (the session keeps no depth)
            from seeask.app.photo_depth import depth_frame
            from seeask.robot.grasp_planner import with_grasp_plans
            from seeask.robot.rgbd import perceive_rgbd

            frame = depth_frame(*rgbd, picture.size)
            perception = perceive_rgbd(perceiver, picture, frame)
            perception = type(perception)(with_grasp_plans(perception.scene, frame), perception.scorer)
        buffer = io.BytesIO()
        picture.save(buffer, format="PNG")  # lossless: a replay's CLIP scorer sees the same pixels
        source = f"photo, {perceiver.tier.label}"  # the page's status line names the tier
        # the stored scene is the perception result (labels, scores, colours): any worker rebuilds it
        session = app.state.store.create(
            perception.scene, buffer.getvalue(), source, config, scorer=perception.scorer
        )
        out = session_out(session)
        out.warnings.extend([scaled] if scaled else [])
        return out

    app.state.store.scorer_for = photo_scorer(_perceiver)

    def _photo_models() -> None:
        """The photo tier's models, unless choosing it would download weights nobody asked for yet."""
        from seeask.perception.tiers import downloads_weights

        if not downloads_weights():
            _perceiver()

    if preload:
        jobs |= {"language": language_models, "photo models": _photo_models}
        app.state.preload = Preload(jobs)
    else:
        for job in jobs.values():
            job()
        app.state.preload = None

    def _step(session_id: str, kind: str, text: str, key: str | None):
        if app.state.preload is not None:  # the models are loading: wait for them, never load them twice
            app.state.preload.result("language")
        return app.state.store.step(session_id, kind, text, key)

    @app.get("/api/sessions/{session_id}", response_model=SessionOut, responses=errors(404))
    def get_session(session_id: str) -> SessionOut:
        return session_out(app.state.store.get(session_id))

    @app.get(
        "/api/sessions/{session_id}/image", responses={200: {"content": {"image/png": {}}}, **errors(404)}
    )
    def get_image(session_id: str):
        image = app.state.store.image(session_id)
        if image is None:
            return _error(404, "this session's scene has no image")
        return Response(image, media_type="image/png")

    @app.get("/api/sessions/{session_id}/transcript", response_model=TranscriptOut, responses=errors(404))
    def get_transcript(session_id: str) -> TranscriptOut:
        data = app.state.store.transcript(session_id)
        return TranscriptOut(
            session_id=data.id,
            source=data.source,
            scene=data.scene,
            config=data.config,
            words=data.words,
            turns=[t.model_dump(mode="json") for t in data.turns],
            dialogues=[d.model_dump(mode="json", by_alias=True) for d in data.dialogues()],
            executions=data.executions,
        )

    @app.delete("/api/sessions/{session_id}", status_code=204, responses=errors(404))
    def delete_session(session_id: str) -> Response:
        app.state.store.delete(session_id)
        return Response(status_code=204)

    @app.post(
        "/api/sessions/{session_id}/instruct", response_model=StepOut, responses=errors(400, 404, 409, 503)
    )
    async def instruct(session_id: str, body: TextIn, idempotency_key: IdempotencyKey = None) -> StepOut:
        step = await dialogue_pool.run(_step, session_id, "instruct", body.text, idempotency_key)
        return step_out(step)

    @app.post(
        "/api/sessions/{session_id}/answer", response_model=StepOut, responses=errors(400, 404, 409, 503)
    )
    async def answer(session_id: str, body: TextIn, idempotency_key: IdempotencyKey = None) -> StepOut:
        step = await dialogue_pool.run(_step, session_id, "answer", body.text, idempotency_key)
        return step_out(step)

    no_words = "this server keeps no words: start it with `seeask demo --remember-words`"

    @app.get("/api/words", response_model=WordsOut, responses=errors(404))
    def kept_words() -> WordsOut:
        words = app.state.store.word_store
        if words is None:
            return _error(404, no_words)
        return WordsOut(words=[e.to_dict() for e in words.entries()])

    @app.delete("/api/words/{word}", response_model=ForgotOut, responses=errors(404))
    def forget_word(word: str) -> ForgotOut:
        words = app.state.store.word_store
        if words is None:
            return _error(404, no_words)
        try:
            return ForgotOut(word=word, forgot=words.forget(word.strip().lower()))
        except SeeAskError as exc:  # no such kept word
            return _error(404, str(exc))

    add_grasp_routes(app)
    return app


def _request_problem(
    content_type: str | None, body: bytes, exc: RequestValidationError, path: str = ""
) -> str:
    """What is wrong with a request body, in words that name it (not pydantic's or FastAPI's jargon)."""
    first = exc.errors()[0]
    kind, loc = first["type"], [p for p in first["loc"] if p != "body"]
    if path.endswith("/photo") and not (content_type or "").startswith("multipart/form-data"):
        sent = f"a {content_type!r} body" if content_type else "a body without a content type"
        how = "send the photo as a multipart/form-data upload in the field 'image' (curl -F image=@photo.jpg)"
        return f"{how}, not {sent}"
    if body and not content_type:
        return "the request has no content type: send the JSON body with 'content-type: application/json'"
    if body and "json" not in content_type.lower() and not content_type.startswith("multipart/"):
        return f"content type {content_type!r} is not JSON: send the body as application/json"
    if kind == "json_invalid":
        at = int(loc[0]) if loc and str(loc[0]).isdigit() else 0
        line = body[:at].count(b"\n") + 1
        column = at - (body.rfind(b"\n", 0, at) + 1) + 1
        detail = first.get("ctx", {}).get("error")
        return f"request body is not valid JSON (line {line}, column {column})" + (
            f": {detail}" if detail else ""
        )
    if kind == "missing" and not loc:
        return "request body is missing: send a JSON object (the fields are in /openapi.json)"
    if kind in ("model_attributes_type", "dict_type"):
        return "request body must be a JSON object ({...})"
    where = ".".join(str(p) for p in loc)
    if kind == "missing":
        return f"field {where!r} is missing"
    if kind == "extra_forbidden":
        return f"unknown field {where!r}"
    return f"field {where!r}: {first['msg']}" if where else first["msg"]


def _dialogue_problem(exc: DialogueError, session_id: str) -> str:
    """An answer out of order, in the API's words: the route to call, not the Python method."""
    route = f"POST /api/sessions/{session_id}/instruct"
    if exc.problem == "finished":
        return f"the dialogue is over (grasped {exc.grasped!r}): {route} with a new instruction to start anew"
    return f'no instruction yet: {route} first, with a body such as {{"text": "give me the cup"}}'


def _error(status: int, message: str) -> JSONResponse:
    return JSONResponse({"error": message}, status_code=status)


def _example_names() -> list[str]:
    return sorted(p.stem for p in EXAMPLES.glob("*.json"))


def _generated(seed: int | None) -> tuple[Scene, bytes | None, str]:
    """A fresh simulated world, rendered when the render extra is installed."""
    import secrets

    from seeask.sim.world.tabletop import generate_world

    seed = secrets.randbelow(2**31) if seed is None else seed
    world = generate_world(seed)
    scene = world.scene()
    try:
        from PIL import Image

        from seeask.sim.world.render import render

        buffer = io.BytesIO()
        Image.fromarray(render(world).rgb).save(buffer, format="PNG")
        image = buffer.getvalue()
    except ModelNotFoundError:
        image = None
    return scene, image, f"generated world {seed}"


def _page(example: str) -> str:
    """The demo page with the example's objects inlined, so it draws the table before any request."""
    scene = Scene.load(EXAMPLES / f"{example}.json")
    initial = {
        "example": example,
        "source": f"example {example}",
        "image": {"width": scene.image.width, "height": scene.image.height} if scene.image else None,
        "objects": [o.model_dump() for o in objects_out(scene)],
        "belief": Agent(scene).belief,  # what a new session starts from
        "help": help_text("page"),  # the chat's help and its own words, read where the terminal reads them
        "commands": {"help": HELP_WORDS, "new": NEW_WORDS},
    }
    inline = json.dumps(initial).replace("</", "<\\/")  # never closes the script element early
    return (STATIC / "index.html").read_text(encoding="utf-8").replace("/*INITIAL*/null", inline)
