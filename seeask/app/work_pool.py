"""Bounded worker pools for the HTTP API: a fixed number of threads and a fixed queue, so load is refused
early (503 with Retry-After) instead of piling up as an unbounded backlog of threads, memory and latency.

The server keeps two pools: one for perception (decoding and perceiving a photo: seconds of torch and
hundreds of MB at a time) and one for the dialogue (building an agent, instruct and answer: tens of
milliseconds of numpy and spaCy). Each has its own threads and queue, so a slow photo never takes the
place of another session's question. A job that waits in the queue longer than ``max_wait_s`` is refused
when its turn comes (30 s by default, a common client timeout): its client has most likely given up.
"""

from __future__ import annotations

import asyncio
import math
import os
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

T = TypeVar("T")


class Overloaded(RuntimeError):
    """The pool is full (all workers busy and the queue at its limit), or a job waited too long."""

    def __init__(self, message: str, retry_after_s: int):
        super().__init__(message)
        self.retry_after_s = retry_after_s


class WorkPool:
    """``await pool.run(fn, *args)``: run ``fn`` on one of ``workers`` threads, at most ``queue`` waiting."""

    def __init__(self, name: str, workers: int, queue: int, max_wait_s: float = 30.0):
        if workers < 1 or queue < 0 or max_wait_s <= 0:
            raise ValueError(f"{name} pool needs workers >= 1, queue >= 0, max_wait_s > 0")
        self.name, self.workers, self.queue, self.max_wait_s = name, workers, queue, max_wait_s
        self._executor = ThreadPoolExecutor(max_workers=workers, thread_name_prefix=f"seeask-{name}")
        self._lock = threading.Lock()
        self._admitted = 0  # running plus waiting
        self._mean_s = 0.05  # moving average of a job's run time, for Retry-After

    def retry_after_s(self) -> int:
        """Whole seconds until the queue ahead has most likely drained (at least 1)."""
        return max(1, math.ceil(self._mean_s * (self._admitted + 1) / self.workers))

    async def run(self, fn: Callable[..., T], *args) -> T:
        with self._lock:
            if self._admitted >= self.workers + self.queue:
                raise Overloaded(
                    f"the server is busy ({self.name}: {self.workers} running, {self.queue} waiting); "
                    "try again shortly",
                    self.retry_after_s(),
                )
            self._admitted += 1
        queued_at = time.monotonic()
        try:
            return await asyncio.wrap_future(self._executor.submit(self._timed, queued_at, fn, *args))
        finally:
            with self._lock:
                self._admitted -= 1

    def _timed(self, queued_at: float, fn: Callable[..., T], *args) -> T:
        started = time.monotonic()
        if started - queued_at > self.max_wait_s:
            raise Overloaded(
                f"the server is busy ({self.name}: waited {started - queued_at:.0f} s for a worker); "
                "try again shortly",
                self.retry_after_s(),
            )
        try:
            return fn(*args)
        finally:
            elapsed = time.monotonic() - started
            with self._lock:
                self._mean_s = 0.8 * self._mean_s + 0.2 * elapsed


def pools_from_env() -> tuple[WorkPool, WorkPool]:
    """(perception, dialogue) pools sized by ``$SEEASK_PERCEPTION_WORKERS`` / ``_QUEUE`` and
    ``$SEEASK_DIALOGUE_WORKERS`` / ``_QUEUE``. One perception worker by default: the models are shared and
    a photo already uses every core torch is given; four dialogue workers keep answers flowing meanwhile."""
    env = _env_int
    return (
        WorkPool("perception", env("SEEASK_PERCEPTION_WORKERS", 1), env("SEEASK_PERCEPTION_QUEUE", 8)),
        WorkPool("dialogue", env("SEEASK_DIALOGUE_WORKERS", 4), env("SEEASK_DIALOGUE_QUEUE", 64)),
    )


def _env_int(name: str, default: int) -> int:
    raw = os.environ.get(name)
    if raw is None:
        return default
    if not raw.strip().isdigit():
        raise ValueError(f"${name} must be a whole number, got {raw!r}")
    return int(raw)


def limit_torch_threads() -> None:
    """One torch thread per worker (``$SEEASK_TORCH_THREADS``, default 1): the pools give the parallelism,
    and torch's own intra-op threads on top of them oversubscribe the cores. Measured on the shared 2-core
    machine: a simulated user's instruct took 6.5-7.3 s with torch's default 2 threads, 1.7 s with 1."""
    import torch

    torch.set_num_threads(_env_int("SEEASK_TORCH_THREADS", 1) or 1)
