"""A wrong-grasp rate the user sets (AgentConfig.max_wrong_grasp): the calibrated threshold, the agent
asking until the rule holds, the budget line, and that nothing of the simulated users reaches the agent."""

import ast
import io
import json
import math
from dataclasses import replace
from pathlib import Path

import pytest
from PIL import Image
from pydantic import ValidationError
from truthful_user import TruthfulUser

import seeask
import seeask.pomdp.risk as risk
from seeask.config import AgentConfig
from seeask.pomdp.risk import RiskError, binomial_p_value, calibrated_threshold

ROOT = Path(__file__).resolve().parent.parent


def test_the_binomial_p_value_matches_the_hand_computation():
    assert binomial_p_value(0, 30, 0.1) == pytest.approx(0.9**30)
    assert binomial_p_value(1, 10, 0.1) == pytest.approx(0.9**10 + 10 * 0.1 * 0.9**9)
    assert binomial_p_value(0, 0, 0.1) == 1.0  # no grasps certify nothing


def test_the_replay_of_a_small_synthetic_set_matches_the_hand_computation():
    # three dialogues, (top belief, top is the target, questions asked) per step:
    #   A: 0.40 wrong, 0.70 right, 0.995 right      B: 0.60 wrong, 0.95 wrong, 0.98 right
    #   C: 0.50 right, 0.80 right, and no question left that tells them apart: it offers to try
    a = [(0.40, False, 0), (0.70, True, 1), (0.995, True, 2)]
    b = [(0.60, False, 0), (0.95, False, 1), (0.98, True, 2)]
    c = [(0.50, True, 0), (0.80, True, 1)]
    got = risk.replay([a, b, c, []], [0.99, 0.96, 0.9, 0.65, 0.55, 0.5])
    # t = 0.99: A grasps right after 2 questions; B and C never reach it (B asked 2, C 1); the fourth
    # dialogue grounded nothing. 0.96: B grasps right at 0.98. 0.9: B grasps wrong at 0.95. 0.65: A at
    # 0.70 right, B at 0.95 wrong, C at 0.80 right. 0.55: B wrong at 0.60 at once, C still at 0.80.
    # 0.5: C right at once.
    assert got.grasped.tolist() == [
        [True, False, False, False],
        [True, True, False, False],
        [True, True, False, False],
        [True, True, True, False],
        [True, True, True, False],
        [True, True, True, False],
    ]
    assert got.wrong.sum(axis=1).tolist() == [0, 0, 1, 1, 1, 1]
    asked = [[2, 2, 1, 0], [2, 2, 1, 0], [2, 1, 1, 0], [1, 1, 1, 0], [1, 0, 1, 0], [1, 0, 0, 0]]
    assert got.questions.tolist() == asked


def test_the_threshold_on_a_small_synthetic_set_matches_the_hand_computation():
    # 30 dialogues grasp right at 0.995 after one question; 10 reach 0.85 after one question, five of
    # them wrong there, and are right at 0.995 after two. For eps = 0.1 every t from 0.99 down to 0.86
    # grasps all 40 right: P(Binom(40, 0.1) = 0) = 0.9^40 = 0.015 <= 0.05, rejected; at 0.85 five grasp
    # wrong: P(Binom(40, 0.1) <= 5) = 0.79, not rejected, the sequence stops. t = 0.86.
    sure = [[(0.6, True, 0), (0.995, True, 1)]] * 30
    unsure = [[(0.6, True, 0), (0.85, ok, 1), (0.995, True, 2)] for ok in [True, False] * 5]
    assert 0.9**40 < risk.DELTA < binomial_p_value(5, 40, 0.1)
    assert calibrated_threshold(sure + unsure, 0.1) == pytest.approx(0.86)
    # 28 dialogues are not enough (0.9^28 = 0.052 > 0.05), though no grasp of theirs was wrong: the
    # finite-sample correction refuses what the point estimate 0/28 <= 0.1 would allow
    assert risk.DELTA < 0.9**28 and calibrated_threshold(sure[:28], 0.1) is None
    # a looser rate certifies a lower threshold from the same dialogues: 5/40 wrong is fine for 0.3
    assert calibrated_threshold(sure + unsure, 0.3) == pytest.approx(0.5)
    assert risk.smallest_certified_rate(sure + unsure) == 0.08  # 0.92^40 = 0.036; 0.93^40 = 0.055
    with pytest.raises(RiskError, match="max_wrong_grasp must lie in"):
        calibrated_threshold(sure, 0.0)


@pytest.fixture
def strict_calibration(tmp_path, monkeypatch):
    """Calibration dialogues that give t = 0.99 for eps = 0.05: 100 right at 0.999 after one question
    (0.95^125 = 0.002 at t = 0.99), then 25 wrong at 0.985 before they are right at 0.999."""
    data = tmp_path / "stop_risk.json"
    right = [[[0.5, True, 0], [0.999, True, 1]]] * 100
    wrong = [[[0.985, False, 0], [0.999, True, 1]]] * 25
    data.write_text(json.dumps({"stop_belief": 0.99, "trajectories": right + wrong}))
    monkeypatch.setattr(risk, "DATA", data)
    risk._calibration.cache_clear()
    risk.grasp_threshold.cache_clear()
    assert risk.grasp_threshold(0.05) == pytest.approx(0.99)
    yield
    risk._calibration.cache_clear()
    risk.grasp_threshold.cache_clear()


def _dialogue(scene, config, target="cup-green"):
    user, agent = TruthfulUser(scene, target), seeask.Agent(scene, config)
    action = agent.instruct("give me the cup")
    while action.kind != "grasp":
        action = agent.answer(user.reply(action))
    return agent, action


def test_with_a_wrong_grasp_rate_the_agent_asks_until_the_calibrated_rule_holds(
    three_cups, strict_calibration
):
    _, plain = _dialogue(three_cups, AgentConfig())
    assert plain.args["confidence"] < 0.99  # "green" alone leaves the planner 98% sure, and it grasps
    agent, ruled = _dialogue(three_cups, AgentConfig(max_wrong_grasp=0.05))
    assert ruled.target == "cup-green" and ruled.args["confidence"] >= 0.99
    assert agent.questions_asked > 1  # the planner's next best question, asked because the rule said so
    assert AgentConfig().max_wrong_grasp is None  # the default is today's behaviour


def test_when_the_budget_ends_before_the_rule_holds_the_robot_says_so_and_asks_to_try(
    three_cups, strict_calibration
):
    config = AgentConfig(max_wrong_grasp=0.05, max_questions=1)
    agent = seeask.Agent(three_cups, config)
    assert agent.instruct("give me the cup").question == "what_color"
    offer = agent.answer("green")
    assert offer.kind == "ask" and offer.question == "try_anyway" and offer.target == "cup-green"
    assert offer.text == "I've used up my questions and I'm still not sure; shall I try the green cup anyway?"
    with pytest.raises(seeask.AnswerError, match="answer yes or no"):
        agent.answer("the mug")
    grasp = agent.answer("yes, go ahead")
    assert grasp.kind == "grasp" and grasp.target == "cup-green" and grasp.args["stop"] == "asked_to_try"
    assert grasp.text.startswith("All right, I'll try the green cup (98")

    agent = seeask.Agent(three_cups, config)
    agent.instruct("give me the cup")
    agent.answer("green")
    declined = agent.answer("no")
    assert declined.kind == "ask" and declined.target is None and not agent.finished
    assert "won't grasp anything" in declined.text
    again = agent.answer("the green cup")  # the instruction said again: a new dialogue, a new budget
    assert agent.history[0] == seeask.agent.Turn("user", "the green cup") and again.kind in (
        "ask",
        "point",
        "grasp",
    )


def test_a_rate_the_calibration_cannot_certify_is_refused_in_one_line(three_cups, strict_calibration):
    refused = r"rate of 0.001 \(max_wrong_grasp, --risk\) is stricter than the 125 calibration dialogues"
    with pytest.raises(RiskError, match=refused):
        seeask.Agent(three_cups, AgentConfig(max_wrong_grasp=0.001)).instruct("give me the cup")
    with pytest.raises(ValidationError, match="max_wrong_grasp needs policy 'pomdp'"):
        AgentConfig(policy="greedy", max_wrong_grasp=0.05)


def test_under_the_rule_the_agent_grasps_at_the_first_step_its_belief_reaches_it(three_cups):
    # "give me the cup" leaves a third on each cup: the planner asks, the rule at 0.3 grasps at once
    assert seeask.Agent(three_cups).instruct("give me the cup").kind == "ask"
    agent = seeask.Agent(three_cups, AgentConfig(stop_belief=0.3))
    now = agent.instruct("give me the cup")
    assert now.kind == "grasp" and agent.questions_asked == 0 and now.args["stop"] == "rule_met"
    assert now.text.startswith("I'm sure enough for the risk I may take; I'll take the ")
    for t in (0.9, 0.99, 0.999):  # "green" gives 98%, the next answer 99.9%, the one after 99.99%
        agent = seeask.Agent(three_cups, AgentConfig(stop_belief=t))
        user = TruthfulUser(three_cups, "cup-green")
        action, tops = agent.instruct("give me the cup"), [max(agent.belief.values())]
        while action.kind != "grasp":
            action = agent.answer(user.reply(action))
            tops.append(max(agent.belief.values()))
        assert action.target == "cup-green" and tops[-1] >= t and max(tops[:-1]) < t, (t, tops)
    with pytest.raises(ValidationError, match="max_wrong_grasp or stop_belief, not both"):
        AgentConfig(max_wrong_grasp=0.05, stop_belief=0.9)


def test_the_replay_of_logged_episodes_is_what_the_agent_does_under_each_rule():
    """The strictest rule's trajectories, replayed at t, give the grasp, its outcome and the questions of
    the same episodes run under t itself: the calibration measures the rule that is deployed."""
    from seeask.sim.bench.episode import run_episode
    from seeask.sim.bench.methods import STOP_CALIBRATION, Method
    from seeask.sim.bench.protocol import protocol_episodes

    specs = protocol_episodes("paper", 0, 4)
    strict = [run_episode(spec, STOP_CALIBRATION) for spec in specs]
    ts = (0.9, 0.6)
    replayed = risk.replay([r.trajectory for r in strict], ts)
    for row, t in enumerate(ts):
        ruled = [run_episode(spec, Method("SeeAsk", AgentConfig(stop_belief=t))) for spec in specs]
        assert [r.grasp_belief is not None for r in ruled] == replayed.grasped[row].tolist()
        assert [r.grasp_belief is not None and not r.success for r in ruled] == replayed.wrong[row].tolist()
        assert [r.questions for r in ruled] == replayed.questions[row].tolist()
        assert all(r.grasp_belief is None or r.grasp_belief >= t for r in ruled)
    assert replayed.grasped.any() and (replayed.questions[0] >= replayed.questions[1]).all()


def test_the_committed_calibration_dialogues_give_the_thresholds_their_run_wrote():
    data = json.loads(risk.DATA.read_text())
    trajectories = data["trajectories"]
    assert data["seeds"] == [0, 1, 2, 3, 4] and len(trajectories) == data["episodes"] >= 500
    assert data["stop_belief"] == risk.GRID[0] and data["command"].startswith("seeask bench risk")
    assert data["delta"] == risk.DELTA and data["grid"] == [risk.GRID[0], risk.GRID[-1]]
    for rate, t in data["thresholds"].items():
        assert calibrated_threshold(trajectories, float(rate)) == t
    replayed = risk.replay(trajectories)
    assert [r["wrong"] for r in data["replay"]] == replayed.wrong_counts.tolist()
    least = risk.smallest_certified_rate(trajectories)
    assert least == data["smallest_certified_rate"]
    t = risk.grasp_threshold(least)  # the guarantee's own test holds at the threshold the agent uses
    wrong = int(risk.replay(trajectories, [t]).wrong_counts[0])
    assert binomial_p_value(wrong, len(trajectories), least) <= risk.DELTA
    with pytest.raises(RiskError, match=f"the smallest rate they certify is {least:g}"):
        risk.grasp_threshold(round(least - 0.01, 2))


# -- the agent never reads the simulated users' settings -------------------------------------------------

AGENT_SIDE = [
    ROOT / "seeask" / "agent.py",
    ROOT / "seeask" / "config.py",
    *(ROOT / "seeask" / "pomdp").glob("*.py"),
]


def test_no_module_of_the_agent_imports_the_simulated_users_or_the_simulator():
    for path in AGENT_SIDE:
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
            names += [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            assert not [n for n in names if n.startswith("seeask.sim")], path


def test_changing_a_users_error_rate_changes_nothing_the_agent_uses(monkeypatch):
    import seeask.sim.users.user_profiles as profiles

    before = AgentConfig().model_dump()
    trajectories = risk._calibration()
    erring = tuple(replace(p, error_rate=0.4) for p in profiles.PROFILES)
    monkeypatch.setattr(profiles, "PROFILES", erring)
    risk._calibration.cache_clear()
    risk.grasp_threshold.cache_clear()
    assert AgentConfig().model_dump() == before
    assert risk._calibration() == trajectories  # the dialogues the rule is calibrated on, read afresh
    assert not math.isclose(AgentConfig().user_error, 0.4)


def test_bench_risk_writes_the_dialogues_of_the_calibration_episodes(monkeypatch, tmp_path):
    import seeask.app.bench.knowno as knowno_app
    from seeask.app.bench.risk import run_risk
    from seeask.app.commands.console import console
    from seeask.sim.bench.protocol import protocol_episodes

    monkeypatch.setattr(knowno_app, "benchmark_specs", lambda *args: protocol_episodes("paper", 0, 3))
    run_risk("paper", "paper", 1, tmp_path / "risk.json", console)
    data = json.loads((tmp_path / "risk.json").read_text())
    assert data["episodes"] == len(data["trajectories"]) == 3 and data["seeds"] == [0]
    for steps in data["trajectories"]:
        beliefs, asked = [b for b, _, _ in steps], [q for _, _, q in steps]
        assert all(0 < b <= 1 for b in beliefs) and asked[0] == 0 and asked == sorted(asked)
        assert max(beliefs[:-1], default=0) < data["stop_belief"]  # the strict rule stopped at its first
    assert [r["t"] for r in data["replay"]] == risk.GRID.tolist()
    for rate, t in data["thresholds"].items():
        assert t == calibrated_threshold(data["trajectories"], float(rate))


def _http_dialogue(clients, scene, body):
    """A session created through the first client and answered through the others in turn (each server
    rebuilds the agent from the stored session); returns the grasp and the stored transcript."""
    from seeask.action import Action

    created = clients[0].post("/api/sessions", json=body)
    assert created.status_code == 201, created.text
    sid, user = created.json()["session_id"], TruthfulUser(scene, "cup-green")
    step = clients[0].post(f"/api/sessions/{sid}/instruct", json={"text": "give me the cup"}).json()
    turn = 1
    while not step["finished"]:
        reply = user.reply(Action(**step["action"]))
        step = clients[turn % len(clients)].post(f"/api/sessions/{sid}/answer", json={"text": reply}).json()
        turn += 1
    return step["action"], clients[0].get(f"/api/sessions/{sid}/transcript").json()


def test_a_wrong_grasp_rate_set_on_an_http_session_is_kept_by_every_server(three_cups, strict_calibration):
    """max_wrong_grasp in the session's create request holds for the whole dialogue, also on a second
    server that rebuilds the session from the shared store (the rate is stored with the session)."""
    from fastapi.testclient import TestClient

    from seeask.app.server import create_app
    from seeask.app.sessions import MemoryBackend, SessionStore

    backend = MemoryBackend()
    clients = [TestClient(create_app(SessionStore(backend))) for _ in range(2)]
    plain, _ = _http_dialogue(clients, three_cups, {"example": "three_cups"})
    assert plain["kind"] == "grasp" and plain["args"]["confidence"] < 0.99
    body = {"example": "three_cups", "max_wrong_grasp": 0.05}
    ruled, transcript = _http_dialogue(clients, three_cups, body)
    assert ruled["target"] == "cup-green" and ruled["args"]["confidence"] >= 0.99
    assert transcript["config"]["max_wrong_grasp"] == 0.05
    asked = [t for t in transcript["turns"] if t["action"]["kind"] in ("ask", "point")]
    assert len(asked) > 1  # the rule made it ask on, as the agent does (the test above)


@pytest.mark.parametrize(
    "value, status, message",
    [
        (1.5, 422, "field 'max_wrong_grasp': Input should be less than 1"),
        (0, 422, "field 'max_wrong_grasp': Input should be greater than 0"),
        ("often", 422, "field 'max_wrong_grasp': Input should be a valid number"),
        (0.001, 400, "a wrong-grasp rate of 0.001 (max_wrong_grasp, --risk) is stricter than the 125"),
    ],
)
def test_a_bad_or_uncertifiable_rate_over_http_is_refused_naming_it(
    strict_calibration, value, status, message
):
    from fastapi.testclient import TestClient

    from seeask.app.server import create_app

    app = create_app()
    client = TestClient(app)
    response = client.post("/api/sessions", json={"example": "three_cups", "max_wrong_grasp": value})
    assert response.status_code == status and message in response.json()["error"], response.text
    photo = io.BytesIO()
    Image.new("RGB", (64, 48), "white").save(photo, format="PNG")
    response = client.post(
        "/api/sessions/photo",
        files={"image": ("t.png", photo.getvalue(), "image/png")},
        data={"max_wrong_grasp": str(value)},
    )
    assert response.status_code == status and message in response.json()["error"], response.text
    assert len(app.state.store) == 0 and app.state.perceiver is None  # nothing stored, nothing perceived
