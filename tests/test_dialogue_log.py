"""Dialogues as data: a replayed transcript rebuilds the live agent; logs round-trip; replay compares."""

from __future__ import annotations

import contextlib
import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_cli import run_main

import seeask
from seeask.config import AgentConfig
from seeask.dialogue_log import (
    Dialogue,
    DialogueRecord,
    TurnRecord,
    dialogues,
    first_divergence,
    read_jsonl,
    write_jsonl,
)
from seeask.errors import SeeAskError

SCENES = ("three_cups", "mugs_and_bowls", "fruit_table", "annotated_photo")
INSTRUCTIONS = ("give me the cup", "the mug on the left", "the red one", "pass me the banana", "the stapler")
ANSWERS = (
    "yes",
    "no",
    "no, the other one",
    "the red one",
    "on the left",
    "it's the one on the right",
    "what?",
    "I'm not sure",
    "blue",
    "behind it",
    "the second one",
    "yes, that one",
    "qwerty zxcv",
)
turns = st.lists(
    st.one_of(
        st.tuples(st.just("answer"), st.sampled_from(ANSWERS)),
        st.tuples(st.just("instruct"), st.sampled_from(INSTRUCTIONS)),
    ),
    min_size=1,
    max_size=7,
)


def _through_json(turns: list[TurnRecord]) -> list[TurnRecord]:
    """The turns as a store keeps them: JSON text, parsed back."""
    return [TurnRecord.model_validate_json(t.model_dump_json()) for t in turns]


def _say_all(dialogue: Dialogue, said: list[tuple[str, str]]) -> None:
    for kind, text in said:
        with contextlib.suppress(SeeAskError):  # a turn the agent rejects is not recorded
            dialogue.say(kind, text)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(scene_name=st.sampled_from(SCENES), said=turns)
def test_a_replayed_transcript_is_the_live_agent(example_scenes, scene_name, said):
    scene = example_scenes[scene_name]
    live = Dialogue(scene)
    _say_all(live, [("instruct", INSTRUCTIONS[0]), *said])
    rebuilt_scene = seeask.Scene.from_dict(json.loads(json.dumps(scene.to_dict())))
    replayed = Dialogue.replay(rebuilt_scene, AgentConfig(), _through_json(live.turns))

    assert np.array_equal(replayed.agent.belief_vector, live.agent.belief_vector)
    assert replayed.agent.asked == live.agent.asked
    assert replayed.agent.history == live.agent.history
    assert replayed.last_action == live.last_action
    assert replayed.agent.finished == live.agent.finished
    # the next action agrees too: both agents take one more answer alike (or reject it alike)
    outcomes = []
    for d in (live, replayed):
        try:
            outcomes.append((d.say("answer", "no, the one on the left").to_dict(), d.agent.belief))
        except SeeAskError as exc:
            outcomes.append(str(exc))
    assert outcomes[0] == outcomes[1]


def test_replay_refuses_a_transcript_the_agent_no_longer_follows(three_cups):
    live = Dialogue(three_cups)
    live.say("instruct", "give me the cup")
    edited = [live.turns[0].model_copy(update={"action": {**live.turns[0].action, "text": "Hello?"}})]
    with pytest.raises(SeeAskError, match="turn 0 replays differently"):
        Dialogue.replay(three_cups, AgentConfig(), edited)


def test_turns_record_what_was_said_parsed_and_believed(three_cups):
    d = Dialogue(three_cups)
    first = d.say("instruct", "give me the cup")
    assert first.kind != "grasp"
    d.say("answer", "no, the red one")
    instruct, answer = d.turns
    assert instruct.kind == "instruct" and instruct.parsed is None and instruct.robot == first.text
    assert answer.user == "no, the red one"
    assert answer.parsed.response == "red" or "red" in (answer.parsed.description or "")
    assert answer.belief == d.agent.belief and answer.questions_asked == d.agent.questions_asked
    assert max(answer.belief, key=answer.belief.get) == "cup-red"


def test_a_session_splits_into_one_dialogue_per_instruction(three_cups):
    d = Dialogue(three_cups)
    d.say("instruct", "give me the cup")
    while d.last_action.kind != "grasp":
        d.say("answer", "the red one")
    d.say("instruct", "the blue cup")
    records = dialogues("s1", "test", three_cups.to_dict(), AgentConfig().model_dump(mode="json"), d.turns)
    assert [r.id for r in records] == ["s1/0", "s1/1"]
    assert records[0].outcome.finished and records[0].outcome.grasped == "cup-red"
    assert [t.kind for t in records[1].turns] == ["instruct"] and records[1].turns[0].user == "the blue cup"


def test_jsonl_round_trip_and_bad_lines_are_named(three_cups, tmp_path):
    d = Dialogue(three_cups)
    d.say("instruct", "give me the cup")
    record = dialogues("s", "t", three_cups.to_dict(), {}, d.turns, target="cup-red")[0]
    path = tmp_path / "log.jsonl"
    assert write_jsonl(path, [record, record]) == 2
    assert json.loads(path.read_text().splitlines()[0])["schema"] == "seeask.dialogue/1"
    assert list(read_jsonl(path)) == [record, record]
    path.write_text(path.read_text() + '{"schema": "seeask.dialogue/1", "id": 3}\n')
    with pytest.raises(SeeAskError, match=r"log.jsonl:3: not a seeask.dialogue/1 dialogue"):
        list(read_jsonl(path))


def _logged(scene: seeask.Scene, said: list[str]) -> DialogueRecord:
    d = Dialogue(scene)
    d.say("instruct", said[0])
    for text in said[1:]:
        d.say("answer", text)
    return dialogues("d", "t", scene.to_dict(), AgentConfig().model_dump(mode="json"), d.turns)[0]


def test_first_divergence_finds_where_another_policy_acts_otherwise(three_cups):
    record = _logged(three_cups, ["give me the cup", "the red one"])
    assert first_divergence(record, AgentConfig()) is None  # the same config decides alike throughout
    blind = first_divergence(record, AgentConfig(interaction=False))
    assert blind.turn == 0 and blind.replayed["kind"] == "grasp" and blind.logged["kind"] != "grasp"


def test_cli_replay_reports_divergences(three_cups, tmp_path, capsys, monkeypatch):
    path = tmp_path / "log.jsonl"
    write_jsonl(path, [_logged(three_cups, ["give me the cup", "the red one"])])
    code, out, _ = run_main(
        monkeypatch, capsys, "replay", str(path), "--config", '{"interaction": false}', "--json"
    )
    report = json.loads(out)
    assert code == 0 and report["dialogues"] == 1 and report["differ"] == 1
    assert report["divergences"][0]["turn"] == 0
    code, out, _ = run_main(monkeypatch, capsys, "replay", str(path), "--method", "SeeAsk")
    assert code == 0 and "1 dialogues: 1 decide alike throughout, 0 differ" in out
    code, _, err = run_main(monkeypatch, capsys, "replay", str(path), "--config", '{"depth": 9}')
    assert code == 2 and "--config: depth:" in err and "Traceback" not in err


def test_the_benchmark_logs_dialogues_that_replay_alike(tmp_path, capsys, monkeypatch):
    log = tmp_path / "bench.jsonl"
    code, _, err = run_main(
        monkeypatch, capsys, "bench", "--range", "calibration", "--episodes", "3", "--methods", "SeeAsk",
        "--workers", "1",
        "--out", str(tmp_path / "out"), "--log", str(log),
    )  # fmt: skip
    assert code == 0, err
    records = list(read_jsonl(log))
    assert [r.id for r in records] == ["SeeAsk/0/0", "SeeAsk/0/1", "SeeAsk/0/2"]
    for r in records:
        assert r.outcome.target is not None and r.outcome.success == (r.outcome.grasped == r.outcome.target)
        assert r.turns[0].kind == "instruct" and r.turns[-1].action["kind"] == "grasp"
    code, out, _ = run_main(monkeypatch, capsys, "replay", str(log), "--json")
    assert code == 0 and json.loads(out)["differ"] == 0  # the logged config decides alike on replay
