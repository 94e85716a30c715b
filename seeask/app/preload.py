"""The slow first loads done in the background while a person reads the prompt or the page loads.

A fresh process spends its first instruction's seconds importing torch, loading spaCy's pipeline and the
MiniLM embedder and embedding the household names every grounding compares a noun with; a photo adds the
detector's models. ``Preload`` starts those jobs on a daemon thread as soon as the chat or the server
starts, so an instruction typed a few seconds later finds them done. Whoever needs a job's work calls
``result(name)`` first, which waits for it: nothing is loaded twice or used half-loaded, and a job that
failed raises its own error there, where the command would have raised it anyway.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any


class Preload:
    """Named jobs run one after the other, in the order given, on one background thread."""

    def __init__(self, jobs: dict[str, Callable[[], Any]]):
        self._jobs = dict(jobs)
        self._done = {name: threading.Event() for name in self._jobs}
        self._results: dict[str, tuple[Any, Exception | None]] = {}
        threading.Thread(target=self._run, daemon=True, name="seeask-preload").start()

    def _run(self) -> None:
        for name, job in self._jobs.items():
            try:
                self._results[name] = (job(), None)
            except Exception as exc:  # kept for whoever needs the job; the thread goes on
                self._results[name] = (None, exc)
            self._done[name].set()

    def result(self, name: str) -> Any:
        """The job's return value once it has run; its exception, raised here, if it failed."""
        self._done[name].wait()
        value, error = self._results[name]
        if error is not None:
            raise error
        return value


def language_models() -> None:
    """spaCy's pipeline (one parse), the MiniLM embedder with the household names embedded, and
    WordNet's senses, compounds and contents of every household name: each grounding compares its noun
    with all of them (``SimulatedScorer``'s presence), which costs a first instruction seconds otherwise."""
    from seeask.language.expression import parse_expression
    from seeask.language.nouns import default_matcher
    from seeask.vocabulary import HOUSEHOLD_OBJECTS

    parse_expression("give me the cup on the left")
    matcher = default_matcher()
    matcher.similarity(["cup"], list(HOUSEHOLD_OBJECTS))
    matcher.wordnet.compounds("cup")
