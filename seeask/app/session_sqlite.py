"""Sessions in one SQLite file (the standard library's sqlite3): the default store of `seeask demo`.

Every worker process opens the same file. WAL journaling lets readers run beside the one writer, each
write is one transaction (a turn is stored whole or not at all), and a turn's write is a single
``UPDATE ... WHERE version = ?``, which is the compare-and-set the session store retries on.
"""

from __future__ import annotations

import sqlite3
import threading
from pathlib import Path

from seeask.app.session_errors import SessionNotFound, TooManySessions

FILENAME = "sessions.sqlite3"
SCHEMA = """
CREATE TABLE IF NOT EXISTS sessions (
    id TEXT PRIMARY KEY,
    version INTEGER NOT NULL,
    data TEXT NOT NULL,
    image BLOB,
    last_used REAL NOT NULL
);
CREATE INDEX IF NOT EXISTS sessions_last_used ON sessions (last_used);
"""


def default_data_dir() -> Path:
    """The per-user data folder (platformdirs), e.g. ~/.local/share/seeask on Linux."""
    from platformdirs import user_data_dir

    return Path(user_data_dir("seeask", appauthor=False))


def thread_connection(local: threading.local, path: Path) -> sqlite3.Connection:
    """This thread's connection to ``path`` (sqlite3 connections are not shared between threads), in
    autocommit mode with WAL journaling, opened on first use."""
    db = getattr(local, "db", None)
    if db is None:
        db = sqlite3.connect(path, timeout=30, isolation_level=None)
        db.execute("PRAGMA journal_mode=WAL")
        db.execute("PRAGMA synchronous=NORMAL")  # WAL + NORMAL: a committed write survives a crash
        local.db = db
    return db


class SqliteBackend:
    def __init__(self, data_dir: Path):
        self.path = Path(data_dir) / FILENAME
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._local = threading.local()  # one connection per thread: sqlite3 connections are not shared
        with self._connection() as db:
            db.executescript(SCHEMA)

    def _connection(self) -> sqlite3.Connection:
        return thread_connection(self._local, self.path)

    def insert(self, sid: str, data: str, image: bytes | None, now: float, ttl_s: float, cap: int) -> None:
        db = self._connection()
        db.execute("BEGIN IMMEDIATE")  # the count and the insert see no other writer between them
        try:
            db.execute("DELETE FROM sessions WHERE last_used < ?", (now - ttl_s,))
            (live,) = db.execute("SELECT COUNT(*) FROM sessions").fetchone()
            if live >= cap:
                raise TooManySessions(f"the server already holds {cap} sessions; try again later")
            db.execute(
                "INSERT INTO sessions (id, version, data, image, last_used) VALUES (?, 1, ?, ?, ?)",
                (sid, data, image, now),
            )
            db.execute("COMMIT")
        except BaseException:
            db.execute("ROLLBACK")
            raise

    def fetch(self, sid: str, now: float, ttl_s: float, touch: bool = True) -> tuple[int, str]:
        db = self._connection()
        if touch:
            row = db.execute(
                "UPDATE sessions SET last_used = ? WHERE id = ? AND last_used >= ? RETURNING version, data",
                (now, sid, now - ttl_s),
            ).fetchone()
        else:
            row = db.execute(
                "SELECT version, data FROM sessions WHERE id = ? AND last_used >= ?", (sid, now - ttl_s)
            ).fetchone()
        if row is None:
            raise SessionNotFound(sid)
        return row[0], row[1]

    def swap(self, sid: str, version: int, data: str, now: float) -> bool:
        cursor = self._connection().execute(
            "UPDATE sessions SET data = ?, version = version + 1, last_used = ? WHERE id = ? AND version = ?",
            (data, now, sid, version),
        )
        return cursor.rowcount == 1

    def image(self, sid: str) -> bytes | None:
        row = self._connection().execute("SELECT image FROM sessions WHERE id = ?", (sid,)).fetchone()
        return None if row is None else row[0]

    def remove(self, sid: str) -> None:
        if self._connection().execute("DELETE FROM sessions WHERE id = ?", (sid,)).rowcount == 0:
            raise SessionNotFound(sid)

    def live_ids(self, now: float, ttl_s: float) -> list[str]:
        db = self._connection()
        db.execute("DELETE FROM sessions WHERE last_used < ?", (now - ttl_s,))
        return [r[0] for r in db.execute("SELECT id FROM sessions ORDER BY last_used")]
