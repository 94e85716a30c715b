"""Dialogue sessions of the HTTP API: isolated, unguessable, bounded in number, expiring when idle.

Each session owns one Agent (its scene, belief and dialogue) and a lock, so concurrent requests to the
same session are served one at a time while different sessions run in parallel. Ids are 192-bit random
tokens from ``secrets``; an id is the only way to reach a session.
"""

from __future__ import annotations

import secrets
import threading
import time
from dataclasses import dataclass, field

from seeask.agent import Action, Agent

DEFAULT_TTL_S = 30 * 60
DEFAULT_MAX_SESSIONS = 200


class SessionNotFound(KeyError):
    """No live session has this id (never created, deleted, or expired)."""


class TooManySessions(RuntimeError):
    """The server holds as many live sessions as it allows."""


@dataclass
class Session:
    id: str
    agent: Agent
    image_png: bytes | None = None  # the scene's image, served back to the page
    source: str = "example"
    last_action: Action | None = None
    grasp_frames: list[bytes] = field(default_factory=list)  # PNGs of the last simulated grasp
    lock: threading.Lock = field(default_factory=threading.Lock)
    last_used: float = field(default_factory=time.monotonic)


class SessionStore:
    def __init__(self, ttl_s: float = DEFAULT_TTL_S, max_sessions: int = DEFAULT_MAX_SESSIONS):
        self.ttl_s = ttl_s
        self.max_sessions = max_sessions
        self._sessions: dict[str, Session] = {}
        self._lock = threading.Lock()

    def create(self, agent: Agent, image_png: bytes | None, source: str) -> Session:
        with self._lock:
            self._expire()
            if len(self._sessions) >= self.max_sessions:
                raise TooManySessions(
                    f"the server already holds {self.max_sessions} sessions; try again later"
                )
            session = Session(secrets.token_urlsafe(24), agent, image_png, source)
            self._sessions[session.id] = session
            return session

    def get(self, session_id: str) -> Session:
        with self._lock:
            self._expire()
            session = self._sessions.get(session_id)
            if session is None:
                raise SessionNotFound(session_id)
            session.last_used = time.monotonic()
            return session

    def delete(self, session_id: str) -> None:
        with self._lock:
            if self._sessions.pop(session_id, None) is None:
                raise SessionNotFound(session_id)

    def __len__(self) -> int:
        with self._lock:
            self._expire()
            return len(self._sessions)

    def _expire(self) -> None:
        now = time.monotonic()
        for sid in [sid for sid, s in self._sessions.items() if now - s.last_used > self.ttl_s]:
            del self._sessions[sid]
