"""Dialogue sessions of the HTTP API: stored as data, unguessable, bounded in number, expiring when idle.

A session is its scene (for a photo, the perception result), its AgentConfig and its transcript of turns
(seeask.dialogue_log); a photo session also keeps its image, from which ``scorer_for`` (set by the
server) rebuilds the CLIP scorer of the open-vocabulary tier in whichever worker replays it. The agent
is never stored: it is rebuilt by replaying the transcript, which is deterministic, so any worker or a
restarted server can go on with any session. Each process keeps the agents it has built, with the
version they belong to, and replays only when another worker moved the session on.

Every turn is written through to a backend (memory, SQLite, Redis) in one compare-and-set on the
session's version: two answers sent at once to one session, through one worker or two, are applied
one after the other, the loser of the race rebuilding from the winner's state and trying again. A turn
sent with an idempotency key is applied once; a retry with the same key gets the first reply back.
Ids are 192-bit random tokens from ``secrets``; an id is the only way to reach a session.

Words taught in a session are in its transcript (each turn's ``words``), so a replay keeps them. A store
given a ``WordStore`` (``--remember-words``) also starts every session with the kept words that name its
objects, stored with the session as the words it began with, and keeps each word a stored turn teaches.
"""

from __future__ import annotations

import secrets
import threading
import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, Protocol

from pydantic import BaseModel, ConfigDict

from seeask.action import Action
from seeask.agent import Agent
from seeask.app.session_errors import IdempotencyConflict, SessionBusy, SessionNotFound, TooManySessions
from seeask.app.word_store import WordStore
from seeask.config import AgentConfig
from seeask.dialogue_log import Dialogue, DialogueRecord, TurnRecord, dialogues
from seeask.errors import SeeAskError
from seeask.perception.scorer import Scorer
from seeask.scene import Scene

DEFAULT_TTL_S = 30 * 60
DEFAULT_MAX_SESSIONS = 200
MAX_TRIES = 50  # compare-and-set attempts of one turn before the server gives up (409)
MAX_IDEMPOTENCY_KEY = 200


class KeyUse(BaseModel):
    model_config = ConfigDict(extra="forbid")

    kind: Literal["instruct", "answer"]
    text: str
    turn: int  # index of the turn it produced


class SessionData(BaseModel):
    """What a backend stores of a session (its image aside), as JSON."""

    model_config = ConfigDict(extra="forbid")

    id: str
    source: str
    scene: dict[str, Any]
    config: dict[str, Any]
    has_image: bool = False
    words: dict[str, list[str]] = {}  # words taught before the session began (a kept lexicon's)
    turns: list[TurnRecord] = []
    keys: dict[str, KeyUse] = {}
    executions: list[dict[str, Any]] = []  # grasps executed or reported, with the turn count then

    def dialogues(self) -> list[DialogueRecord]:
        return dialogues(self.id, self.source, self.scene, self.config, self.turns, words=self.words)


class SessionBackend(Protocol):
    """Where sessions live. Versions start at 1; every method is atomic on its own."""

    def insert(self, sid: str, data: str, image: bytes | None, now: float, ttl_s: float, cap: int) -> None:
        """Store a new session after dropping the expired ones; TooManySessions when ``cap`` are live."""

    def fetch(self, sid: str, now: float, ttl_s: float, touch: bool = True) -> tuple[int, str]:
        """(version, data) of a live session, marking it used when ``touch``; SessionNotFound otherwise."""

    def swap(self, sid: str, version: int, data: str, now: float) -> bool:
        """Replace the data and bump the version if it is still ``version``; False if it moved on."""

    def image(self, sid: str) -> bytes | None: ...

    def remove(self, sid: str) -> None:
        """Delete a session; SessionNotFound when there is none."""

    def live_ids(self, now: float, ttl_s: float) -> list[str]:
        """Ids of the sessions not expired, after dropping the expired ones."""


class MemoryBackend:
    """Sessions in this process's memory: fast, gone with the process, unseen by other workers."""

    def __init__(self) -> None:
        self._rows: dict[str, list] = {}  # sid -> [version, data, image, last_used]
        self._lock = threading.Lock()

    def insert(self, sid: str, data: str, image: bytes | None, now: float, ttl_s: float, cap: int) -> None:
        with self._lock:
            self._expire(now, ttl_s)
            if len(self._rows) >= cap:
                raise TooManySessions(f"the server already holds {cap} sessions; try again later")
            self._rows[sid] = [1, data, image, now]

    def fetch(self, sid: str, now: float, ttl_s: float, touch: bool = True) -> tuple[int, str]:
        with self._lock:
            row = self._rows.get(sid)
            if row is None or now - row[3] > ttl_s:
                raise SessionNotFound(sid)
            if touch:
                row[3] = now
            return row[0], row[1]

    def swap(self, sid: str, version: int, data: str, now: float) -> bool:
        with self._lock:
            row = self._rows.get(sid)
            if row is None or row[0] != version:
                return False
            row[:2], row[3] = [version + 1, data], now
            return True

    def image(self, sid: str) -> bytes | None:
        with self._lock:
            row = self._rows.get(sid)
            return None if row is None else row[2]

    def remove(self, sid: str) -> None:
        with self._lock:
            if self._rows.pop(sid, None) is None:
                raise SessionNotFound(sid)

    def live_ids(self, now: float, ttl_s: float) -> list[str]:
        with self._lock:
            self._expire(now, ttl_s)
            return list(self._rows)

    def _expire(self, now: float, ttl_s: float) -> None:
        for sid in [sid for sid, row in self._rows.items() if now - row[3] > ttl_s]:
            del self._rows[sid]


@dataclass
class Session:
    """A session as a request sees it: the rebuilt agent and what the store says of it."""

    id: str
    source: str
    agent: Agent
    last_action: Action | None
    has_image: bool
    version: int


@dataclass(frozen=True)
class Step:
    """The reply to one turn; ``repeated`` when it is the stored reply to a retried idempotency key."""

    action: Action
    belief: dict[str, float]
    finished: bool
    repeated: bool = False
    words: dict[str, list[str]] | None = None  # the words taught so far, {word: object ids}


class SessionStore:
    """Sessions over a backend: creation with the cap, turns by compare-and-set, agents rebuilt on demand."""

    def __init__(
        self,
        backend: SessionBackend | None = None,
        ttl_s: float = DEFAULT_TTL_S,
        max_sessions: int = DEFAULT_MAX_SESSIONS,
        word_store: WordStore | None = None,
    ):
        self.backend = backend if backend is not None else MemoryBackend()
        self.word_store = word_store  # None: taught words stay in their session
        self.ttl_s = ttl_s
        self.max_sessions = max_sessions
        self._agents: OrderedDict[str, tuple[int, Dialogue]] = OrderedDict()  # sid -> (version, dialogue)
        self._locks: dict[str, threading.Lock] = {}
        self._lock = threading.Lock()
        self.replays = 0  # agents rebuilt from a transcript (another worker's turn, or a restart)
        # the scorer of a photo session's scene and image (None: the annotation scorer)
        self.scorer_for: Callable[[Scene, bytes], Scorer | None] = lambda scene, image_png: None

    def create(
        self,
        scene: Scene,
        image_png: bytes | None,
        source: str,
        config: AgentConfig | None = None,
        scorer: Scorer | None = None,
    ) -> Session:
        config = config or AgentConfig()
        data = SessionData(
            id=secrets.token_urlsafe(24),
            source=source,
            scene=scene.to_dict(),
            config=config.model_dump(mode="json"),
            has_image=image_png is not None,
            words=self.word_store.words_for(scene) if self.word_store is not None else {},
        )
        dialogue = Dialogue(scene, config, scorer, data.words)  # a config it refuses stores nothing
        self.backend.insert(
            data.id, data.model_dump_json(), image_png, time.time(), self.ttl_s, self.max_sessions
        )
        self._keep(data.id, 1, dialogue)
        return self._session(data, 1, dialogue)

    def get(self, session_id: str) -> Session:
        with self._session_lock(session_id):
            version, data = self._fetch(session_id)
            return self._session(data, version, self._dialogue(data, version))

    def step(
        self, session_id: str, kind: Literal["instruct", "answer"], text: str, key: str | None = None
    ) -> Step:
        """Apply one instruction or answer and store it; the stored reply when ``key`` was seen."""
        if key is not None and not 0 < len(key) <= MAX_IDEMPOTENCY_KEY:
            raise SeeAskError(f"an Idempotency-Key must have 1 to {MAX_IDEMPOTENCY_KEY} characters")

        def apply(version: int, data: SessionData):
            if key is not None and key in data.keys:
                return self._stored_reply(data, key, kind, text), None
            dialogue = self._dialogue(data, version, take=True)  # kept again only once stored
            before = data.turns[-1].words if data.turns else data.words
            action = dialogue.say(kind, text)  # a SeeAskError leaves nothing stored
            data.turns.append(dialogue.turns[-1])
            if key is not None:
                data.keys[key] = KeyUse(kind=kind, text=text, turn=len(data.turns) - 1)
            step = Step(action, dialogue.agent.belief, dialogue.agent.finished, words=dialogue.agent.words)
            taught = _taught(before, dialogue.turns[-1].words)

            def once_stored(stored: int) -> None:
                self._keep(session_id, stored, dialogue)
                if taught and self.word_store is not None:
                    self.word_store.keep(dialogue.agent.scene, taught)

            return step, once_stored

        return self._update(session_id, apply, "send the turn again")

    def record_execution(self, session_id: str, execution: dict[str, Any]) -> int:
        """Keep a grasp's outcome with the dialogue that chose it; returns its index in the session."""

        def apply(version: int, data: SessionData):
            data.executions.append({**execution, "after_turn": len(data.turns)})
            return len(data.executions) - 1, lambda stored: self._carry_agent(session_id, version, stored)

        return self._update(session_id, apply, "send the report again")

    def transcript(self, session_id: str) -> SessionData:
        return self._fetch(session_id)[1]

    def image(self, session_id: str) -> bytes | None:
        self._fetch(session_id)
        return self.backend.image(session_id)

    def delete(self, session_id: str) -> None:
        self.backend.remove(session_id)
        self._forget(session_id)

    def all(self) -> list[SessionData]:
        """Every live session's data (for export), read without extending its life; sessions deleted
        meanwhile are left out."""
        out = []
        now = time.time()
        for sid in self.backend.live_ids(now, self.ttl_s):
            try:
                out.append(
                    SessionData.model_validate_json(self.backend.fetch(sid, now, self.ttl_s, touch=False)[1])
                )
            except SessionNotFound:
                continue
        return out

    def __len__(self) -> int:
        return len(self.backend.live_ids(time.time(), self.ttl_s))

    # -- internals ------------------------------------------------------------------------------------

    def _update(self, session_id: str, apply, again: str):
        """``apply(version, data)`` edits the stored data and returns (reply, once_stored), or (reply, None)
        to write nothing; the edit is stored by compare-and-set on the version, and applied again to the
        newer state when another worker wrote first. ``once_stored(new_version)`` runs after the write."""
        with self._session_lock(session_id):
            for _ in range(MAX_TRIES):
                version, data = self._fetch(session_id)
                reply, once_stored = apply(version, data)
                if once_stored is None:
                    return reply
                if self.backend.swap(session_id, version, data.model_dump_json(), time.time()):
                    once_stored(version + 1)
                    return reply
                time.sleep(secrets.randbelow(20) / 1000)  # another worker won: redo on its state
        raise SessionBusy(f"the session kept changing during {MAX_TRIES} tries; {again}")

    def _carry_agent(self, sid: str, version: int, stored: int) -> None:
        """A write that left the dialogue as it was: this process's agent of ``version`` is ``stored``'s."""
        with self._lock:
            kept = self._agents.get(sid)
        if kept is not None and kept[0] == version:
            self._keep(sid, stored, kept[1])

    def _fetch(self, session_id: str) -> tuple[int, SessionData]:
        version, data = self.backend.fetch(session_id, time.time(), self.ttl_s)
        return version, SessionData.model_validate_json(data)

    def _dialogue(self, data: SessionData, version: int, take: bool = False) -> Dialogue:
        """This process's agent for the session at ``version``, replayed from the transcript if stale.

        ``take`` removes it from the cache, so an agent about to change is never shared by two threads.
        """
        with self._lock:
            kept = self._agents.pop(data.id, None) if take else self._agents.get(data.id)
        if kept is not None and kept[0] == version:
            return kept[1]
        scene = Scene.from_dict(data.scene, source=f"session {data.id}")
        image = self.backend.image(data.id) if data.has_image else None
        scorer = self.scorer_for(scene, image) if image is not None else None
        config = AgentConfig.model_validate(data.config)
        dialogue = Dialogue.replay(scene, config, data.turns, scorer, data.words)
        self.replays += 1
        if not take:
            self._keep(data.id, version, dialogue)
        return dialogue

    def _keep(self, sid: str, version: int, dialogue: Dialogue) -> None:
        with self._lock:
            self._agents[sid] = (version, dialogue)
            self._agents.move_to_end(sid)
            while len(self._agents) > self.max_sessions:
                self._agents.popitem(last=False)

    def _forget(self, sid: str) -> None:
        with self._lock:
            self._agents.pop(sid, None)

    def _session_lock(self, sid: str) -> threading.Lock:
        """One turn at a time per session within this process (across processes the version decides)."""
        with self._lock:
            if len(self._locks) > 4 * self.max_sessions:
                self._locks = {k: v for k, v in self._locks.items() if v.locked()}
            return self._locks.setdefault(sid, threading.Lock())

    def _session(self, data: SessionData, version: int, dialogue: Dialogue) -> Session:
        last = dialogue.last_action
        return Session(data.id, data.source, dialogue.agent, last, data.has_image, version)

    def _stored_reply(self, data: SessionData, key: str, kind: str, text: str) -> Step:
        use = data.keys[key]
        if (use.kind, use.text) != (kind, text):
            raise IdempotencyConflict(
                f"Idempotency-Key {key!r} was first used for another request ({use.kind} {use.text!r})"
            )
        turn = data.turns[use.turn]
        action = Action(**turn.action)
        return Step(action, turn.belief, action.kind == "grasp", repeated=True, words=turn.words)


def _taught(before: dict[str, list[str]], after: dict[str, list[str]]) -> dict[str, list[str]]:
    """The objects each word names after a turn and did not before it."""
    out = {w: sorted(set(ids) - set(before.get(w, []))) for w, ids in after.items()}
    return {w: ids for w, ids in out.items() if ids}


def open_store(
    store: str = "sqlite",
    data_dir: Path | None = None,
    ttl_s: float = DEFAULT_TTL_S,
    max_sessions: int = DEFAULT_MAX_SESSIONS,
    remember_words: bool = False,
) -> SessionStore:
    """The store named on the command line: ``sqlite`` (one file under ``data_dir``), ``memory``, or a
    ``redis://`` URL; ``remember_words`` keeps taught words in ``data_dir`` (``seeask.app.word_store``)."""
    if store == "memory":
        backend: SessionBackend = MemoryBackend()
    elif store == "sqlite":
        from seeask.app.session_sqlite import SqliteBackend, default_data_dir

        backend = SqliteBackend(data_dir if data_dir is not None else default_data_dir())
    elif store.startswith(("redis://", "rediss://", "unix://")):
        from seeask.app.session_redis import RedisBackend

        backend = RedisBackend(store)
    else:
        raise SeeAskError(f"unknown session store {store!r}: use sqlite, memory or a redis:// URL")
    return SessionStore(backend, ttl_s, max_sessions, kept_words(data_dir) if remember_words else None)


def kept_words(data_dir: Path | None) -> WordStore:
    """The kept lexicon of ``data_dir`` (default: the per-user data folder)."""
    from seeask.app.session_sqlite import default_data_dir

    return WordStore(data_dir if data_dir is not None else default_data_dir())
