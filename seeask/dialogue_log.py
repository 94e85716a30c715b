"""Dialogues as data: the one schema of a logged dialogue, and the replay that rebuilds an agent from it.

A dialogue is its scene, its AgentConfig and its turns. A turn is what the user said (an instruction or
an answer), how it was parsed, what the robot did (its words and the structured Action) and the belief
after it. The agent is deterministic, so the user's words alone rebuild it: ``replay`` feeds them to a
fresh Agent and gets the same belief, questions and next action. The HTTP sessions store this record,
``seeask sessions export`` and ``seeask bench --log`` write it one dialogue per JSONL line, and
``seeask replay`` re-runs the user's words under another config to see where decisions differ.

Schema ``seeask.dialogue/1`` (docs/sessions.md), one JSON object per line::

    {"schema": "seeask.dialogue/1", "id": ..., "source": ..., "scene": {scene JSON}, "config": {...},
     "words": {word: [id, ...]},
     "turns": [{"kind": "instruct"|"answer"|"correct", "user": ..., "parsed": {...}|null, "robot": ...,
                "action": {kind, text, question, target, args}, "belief": {id: p}, "questions_asked": n,
                "words": {word: [id, ...]}}],
     "outcome": {"finished": bool, "grasped": id|null, "questions": n, "target": id|null,
                 "success": bool|null}}

Words taught in the dialogue ("the pencil" bound to the object pointed at) are part of it: ``words`` of a
dialogue are those it started with (taught before, or kept from another session), a turn's those known
after it. A "correct" turn rejects the grasp before it ("no wait, the other one") and goes on with the
same dialogue. A replay rebuilds the words too, so a restarted server keeps them.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from seeask.action import Action
from seeask.agent import Agent
from seeask.config import AgentConfig
from seeask.errors import SeeAskError
from seeask.perception.scorer import Scorer
from seeask.scene import Scene

SCHEMA = "seeask.dialogue/1"


class ParsedAnswer(BaseModel):
    model_config = ConfigDict(extra="forbid")

    response: str | None
    description: str | None
    unsure: bool = False
    clarify: bool = False


class TurnRecord(BaseModel):
    """One exchange: the user's words, their reading, and the robot's reply with the belief after it."""

    model_config = ConfigDict(extra="forbid")

    kind: Literal["instruct", "answer", "correct"]  # correct: a rejected grasp, the dialogue goes on
    user: str
    parsed: ParsedAnswer | None = None  # answers only
    robot: str
    action: dict[str, Any]
    belief: dict[str, float]
    questions_asked: int
    words: dict[str, list[str]] = {}  # the words taught so far: {word: ids of the objects it names}


class Outcome(BaseModel):
    model_config = ConfigDict(extra="forbid")

    finished: bool
    grasped: str | None
    questions: int
    target: str | None = None  # the object meant, where it is known (the simulator's ground truth)
    success: bool | None = None


class DialogueRecord(BaseModel):
    """One dialogue: a scene, a config and the turns from one instruction to its grasp (or to now)."""

    model_config = ConfigDict(extra="forbid")

    schema_: Literal["seeask.dialogue/1"] = Field(SCHEMA, alias="schema")
    id: str
    source: str = ""
    scene: dict[str, Any]
    config: dict[str, Any]
    words: dict[str, list[str]] = {}  # words taught before the dialogue began
    turns: list[TurnRecord]
    outcome: Outcome

    def to_json(self) -> str:
        return json.dumps(self.model_dump(mode="json", by_alias=True), separators=(",", ":"))


class Dialogue:
    """A live agent that records every turn it completes; a turn that raises is not recorded."""

    def __init__(
        self,
        scene: Scene,
        config: AgentConfig | None = None,
        scorer: Scorer | None = None,
        words: dict[str, list[str]] | None = None,
    ):
        self.agent = Agent(scene, config, scorer, words)
        self.turns: list[TurnRecord] = []
        self.last_action: Action | None = None

    @classmethod
    def replay(
        cls,
        scene: Scene,
        config: AgentConfig | None,
        turns: Iterable[TurnRecord],
        scorer: Scorer | None = None,
        words: dict[str, list[str]] | None = None,
    ) -> Dialogue:
        """The agent rebuilt from the users' words of ``turns`` (``words``: those taught before them);
        SeeAskError if it no longer does what the record says it did (a record from another version of
        SeeAsk, or an edited one)."""
        dialogue = cls(scene, config, scorer, words)
        for n, turn in enumerate(turns):
            action = dialogue.say(turn.kind, turn.user)
            if action.to_dict() != turn.action:
                raise SeeAskError(
                    f"turn {n} replays differently: recorded {turn.action['text']!r}, now {action.text!r}"
                )
        return dialogue

    def say(self, kind: Literal["instruct", "answer", "correct"], text: str) -> Action:
        """Give the agent an instruction or an answer and record the turn; a turn that rejected the grasp
        before it is recorded as "correct" (and a "correct" turn is replayed as the instruction it was)."""
        action = self.agent.instruct(text) if kind in ("instruct", "correct") else self.agent.answer(text)
        parsed = None
        if self.agent.last_move == "answer":
            answer = self.agent.last_answer
            parsed = ParsedAnswer(
                response=answer.response,
                description=answer.description,
                unsure=answer.unsure,
                clarify=answer.clarify,
            )
        self.last_action = action
        self.turns.append(
            TurnRecord(
                kind=self.agent.last_move,
                user=text,
                parsed=parsed,
                robot=action.text,
                action=action.to_dict(),
                belief=self.agent.belief,
                questions_asked=self.agent.questions_asked,
                words=self.agent.words,
            )
        )
        return action


def dialogues(
    dialogue_id: str,
    source: str,
    scene: dict[str, Any],
    config: dict[str, Any],
    turns: list[TurnRecord],
    target: str | None = None,
    words: dict[str, list[str]] | None = None,
) -> list[DialogueRecord]:
    """A session's turns split into dialogues, one per instruction (a new instruction starts anew; a
    correction goes on with its dialogue). ``words``: those the session began with."""
    starts = [n for n, t in enumerate(turns) if t.kind == "instruct"]
    out = []
    for k, start in enumerate(starts):
        part = turns[start : starts[k + 1] if k + 1 < len(starts) else len(turns)]
        last = part[-1].action
        grasped = last["target"] if last["kind"] == "grasp" else None
        out.append(
            DialogueRecord(
                id=dialogue_id if len(starts) == 1 else f"{dialogue_id}/{k}",
                source=source,
                scene=scene,
                config=config,
                words=turns[start - 1].words if start > 0 else dict(words or {}),
                turns=part,
                outcome=Outcome(
                    finished=grasped is not None,
                    grasped=grasped,
                    questions=part[-1].questions_asked,
                    target=target,
                    success=None if target is None or grasped is None else grasped == target,
                ),
            )
        )
    return out


def write_jsonl(path: Path, records: Iterable[DialogueRecord]) -> int:
    """Write one dialogue per line; returns how many."""
    n = 0
    with Path(path).open("w", encoding="utf-8") as f:
        for record in records:
            f.write(record.to_json() + "\n")
            n += 1
    return n


def read_jsonl(path: Path) -> Iterator[DialogueRecord]:
    """The dialogues of a JSONL file; SeeAskError naming the line of the first bad one."""
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise SeeAskError(f"{path}: cannot read the dialogue log ({exc.strerror or exc})") from None
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            yield DialogueRecord.model_validate_json(line)
        except ValidationError as exc:
            err = exc.errors()[0]
            where = ".".join(str(p) for p in err["loc"])
            raise SeeAskError(
                f"{path}:{number}: not a {SCHEMA} dialogue ({where + ': ' if where else ''}{err['msg']})"
            ) from None


@dataclass(frozen=True)
class Divergence:
    """The first turn where another config acts differently on the same user words."""

    dialogue: str
    turn: int
    user: str
    logged: dict[str, Any]
    replayed: dict[str, Any] | None  # None when the other config rejected the user's words
    error: str | None = None


def first_divergence(record: DialogueRecord, config: AgentConfig) -> Divergence | None:
    """Feed the logged user words to an agent with ``config``; the first turn whose action differs.

    After a different action the logged answers no longer reply to what this agent asked, so the
    comparison stops there.
    """
    scene = Scene.from_dict(record.scene, source=f"dialogue {record.id}")
    dialogue = Dialogue(scene, config, words=record.words)
    for n, turn in enumerate(record.turns):
        try:
            action = dialogue.say(turn.kind, turn.user).to_dict()
        except SeeAskError as exc:
            return Divergence(record.id, n, turn.user, turn.action, None, str(exc))
        if _decision(action) != _decision(turn.action):
            return Divergence(record.id, n, turn.user, turn.action, action)
    return None


def _decision(action: dict[str, Any]) -> tuple:
    """What the robot decided, apart from its wording (the expression said, the reason given for a grasp)."""
    args = {k: v for k, v in action["args"].items() if k not in ("expression", "stop")}
    return action["kind"], action["question"], action["target"], json.dumps(args, sort_keys=True)
