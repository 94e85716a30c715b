"""The kept lexicon: words taught in one session, kept for the next (opt-in: `--remember-words`).

A word taught in a dialogue ("the pencil", bound to the black "scissors" the robot pointed at) belongs to
its session. With ``--remember-words`` (and ``--data-dir``) it is also kept here, under what the detector
saw of the object (``seeask.perception.seen_as``: its label and its colour), and every later session,
terminal or HTTP, starts with it for the objects seen the same way. ``seeask words list`` shows the
entries and ``seeask words forget WORD`` drops them; the HTTP API has ``GET /api/words`` and
``DELETE /api/words/{word}`` when the server keeps words.

One SQLite file, ``words.sqlite3`` in the data folder: several workers may add words at once, each entry
is written once (its key is the word and what was seen), and nothing else is ever stored in it.
"""

from __future__ import annotations

import sqlite3
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from seeask.app.session_sqlite import thread_connection
from seeask.errors import SeeAskError
from seeask.perception.seen_as import SeenAs, seen_as, words_for
from seeask.scene import Scene

FILENAME = "words.sqlite3"
SCHEMA = """
CREATE TABLE IF NOT EXISTS words (
    word TEXT NOT NULL,
    label TEXT NOT NULL,
    color TEXT NOT NULL,  -- '' where no colour was read
    learned REAL NOT NULL,
    PRIMARY KEY (word, label, color)
);
"""


@dataclass(frozen=True)
class KeptWord:
    word: str
    seen: SeenAs
    learned: float  # when it was first kept (Unix time)

    def to_dict(self) -> dict:
        return {
            "word": self.word,
            "label": self.seen.label,
            "color": self.seen.color,
            "learned": self.learned,
        }


class WordStore:
    """The kept words in one data folder."""

    def __init__(self, data_dir: Path):
        self.path = Path(data_dir) / FILENAME
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise SeeAskError(f"--data-dir {data_dir}: cannot keep learned words there ({exc})") from None
        self._local = threading.local()
        with self._connection() as db:
            db.executescript(SCHEMA)

    def _connection(self) -> sqlite3.Connection:
        return thread_connection(self._local, self.path)

    def entries(self) -> list[KeptWord]:
        rows = self._connection().execute(
            "SELECT word, label, color, learned FROM words ORDER BY word, label"
        )
        return [KeptWord(w, SeenAs(label, color or None), learned) for w, label, color, learned in rows]

    def words_for(self, scene: Scene) -> dict[str, list[str]]:
        """{word: ids} of the kept words that name objects of ``scene``."""
        return words_for(scene, ((e.word, e.seen) for e in self.entries()))

    def keep(self, scene: Scene, words: dict[str, list[str]]) -> int:
        """Keep each word under what was seen of each of its objects; returns how many entries are new."""
        rows = [
            (word, (seen := seen_as(scene.objects[scene.index(i)])).label, seen.color or "", time.time())
            for word, ids in words.items()
            for i in ids
        ]
        db = self._connection()
        before = db.total_changes
        db.executemany("INSERT OR IGNORE INTO words VALUES (?, ?, ?, ?)", rows)
        return db.total_changes - before

    def forget(self, word: str) -> int:
        """Drop every entry of ``word``; returns how many; SeeAskError naming the kept words when none."""
        removed = self._connection().execute("DELETE FROM words WHERE word = ?", (word,)).rowcount
        if removed == 0:
            kept = sorted({e.word for e in self.entries()})
            known = f"the kept words are: {', '.join(kept)}" if kept else "no words are kept"
            raise SeeAskError(f"no kept word {word!r}; {known}")
        return removed
