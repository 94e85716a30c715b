"""`seeask demo --workers N`: the app built in each uvicorn worker process from one shared session store.

uvicorn starts every worker by importing ``app_from_environment``; the store to open travels in
environment variables, since a worker process receives no arguments. Responses name the worker's
process id in ``X-SeeAsk-Worker``, so an operator (and the tests) can see which worker served a request.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
from pathlib import Path

from fastapi import FastAPI, Request

from seeask.app.server import create_app
from seeask.app.sessions import open_store
from seeask.errors import SeeAskError

# uvicorn kills a worker that does not answer its health check in time (5 s by default); a worker
# importing torch and spaCy on a busy 2-core machine takes longer, and would be restarted forever
HEALTHCHECK_S = 120
STORE_ENV = "SEEASK_STORE"
DATA_DIR_ENV = "SEEASK_DATA_DIR"
WORDS_ENV = "SEEASK_REMEMBER_WORDS"  # "1": keep taught words in the data folder (--remember-words)
SUPERVISOR_ENV = "SEEASK_SUPERVISOR_PID"
WORKER_HEADER = "X-SeeAsk-Worker"
PR_SET_PDEATHSIG = 1  # linux/prctl.h


def app_from_environment() -> FastAPI:
    if os.environ.get(SUPERVISOR_ENV):
        _die_with_supervisor(int(os.environ[SUPERVISOR_ENV]))
    data_dir = os.environ.get(DATA_DIR_ENV)
    folder, remember = Path(data_dir) if data_dir else None, os.environ.get(WORDS_ENV) == "1"
    store = open_store(os.environ.get(STORE_ENV, "sqlite"), folder, remember_words=remember)
    app = create_app(store, preload=True)
    pid = str(os.getpid())

    @app.middleware("http")
    async def name_the_worker(request: Request, call_next):
        response = await call_next(request)
        response.headers[WORKER_HEADER] = pid
        return response

    return app


def _die_with_supervisor(supervisor_pid: int) -> None:
    """A worker ends when its supervisor is killed outright: SIGKILL runs no cleanup, and uvicorn's
    workers would otherwise go on serving the port as orphans. Linux's parent-death signal does it."""
    if not sys.platform.startswith("linux"):
        return
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
    if os.getppid() != supervisor_pid:  # it died before the signal was armed
        os.kill(os.getpid(), signal.SIGTERM)


def serve(
    host: str, port: int, workers: int, store: str, data_dir: Path | None, remember_words: bool = False
) -> None:
    """Run the app on ``workers`` processes sharing ``store`` (checked here first, for a clear error);
    ``remember_words`` keeps taught words in ``data_dir`` for later sessions."""
    import uvicorn

    if workers < 1:
        raise SeeAskError(f"--workers must be at least 1, got {workers}")
    if workers > 1 and store == "memory":
        raise SeeAskError("several workers cannot share the memory store: use --store sqlite or redis://...")
    open_store(store, data_dir, remember_words=remember_words)
    os.environ[STORE_ENV] = store
    os.environ[WORDS_ENV] = "1" if remember_words else "0"
    if workers > 1:
        os.environ[SUPERVISOR_ENV] = str(os.getpid())
    if data_dir is not None:
        os.environ[DATA_DIR_ENV] = str(Path(data_dir).resolve())
    uvicorn.run(
        "seeask.app.workers:app_from_environment",
        factory=True,
        host=host,
        port=port,
        workers=workers,
        timeout_worker_healthcheck=HEALTHCHECK_S,
        log_level="warning",
    )
