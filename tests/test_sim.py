"""The simulated world, perception, users, baselines and benchmark harness."""

from __future__ import annotations

import csv
import json
from collections import Counter

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import seeask
import seeask.sim.bench.episode as episode_module
from seeask.agent import Action
from seeask.errors import SeeAskError
from seeask.sim.bench import strict_json
from seeask.sim.bench.benchmark import run_benchmark, write_outputs
from seeask.sim.bench.comparisons import Comparison, claim, compare, holm, paired_difference
from seeask.sim.bench.env import N_ACTIONS, SeeAskEnv
from seeask.sim.bench.episode import EpisodeResult, entropy_bits, run_episode, truth_gain_bits
from seeask.sim.bench.methods import ATTRIBUTES, BY_NAME, CONFIRM_ONLY, METHODS
from seeask.sim.bench.metrics import Estimate, cluster_bootstrap, summarise
from seeask.sim.bench.protocol import PEOPLE, protocol_episodes
from seeask.sim.bench.simulated_perception import perceive
from seeask.sim.users.simulated_user import Gesture, SimulatedUser
from seeask.sim.users.user_lexicon import SYNONYMS
from seeask.sim.users.user_profiles import PROFILES
from seeask.sim.world.catalogue import CATALOGUE
from seeask.sim.world.tabletop import IMAGE_H, IMAGE_W, generate_world


@pytest.fixture(scope="module")
def small_run():
    """Every method on 8 episodes (2 worlds) of the calibrated paper protocol, in this process."""
    specs = protocol_episodes("paper", seed=1, n_episodes=8)
    return specs, run_benchmark(specs, METHODS, workers=1)


def test_worlds_are_seeded_ambiguous_and_exact():
    assert len(CATALOGUE) >= 25
    for seed in range(30):
        world = generate_world(seed)
        assert 4 <= len(world.objects) <= 12
        assert len(world.ambiguous_ids) >= 2
        scene = world.scene()
        assert scene.has_positions and len(scene) == len(world.objects)
        for i in range(len(world.objects)):
            x0, y0, x1, y1 = world.box(i)
            assert 0 <= x0 < x1 <= IMAGE_W and 0 <= y0 < y1 <= IMAGE_H
            mask = world.mask(i)
            ys, xs = np.nonzero(mask)
            assert mask.any() and xs.min() >= x0 - 1 and xs.max() <= x1 + 1 and ys.min() >= y0 - 1
    assert generate_world(7) == generate_world(7)
    assert generate_world(7) != generate_world(8)


def test_severe_worlds_hold_many_look_alikes_sharing_few_colours():
    easy_groups, severe_groups = [], []
    for seed in range(40):
        for style, groups in (("easy", easy_groups), ("severe", severe_groups)):
            world = generate_world(seed, style=style)
            names = Counter(o.category.name for o in world.objects)
            name, size = names.most_common(1)[0]
            groups.append(size)
            if style == "severe":
                assert 6 <= size <= 8 and 8 <= len(world.objects) <= 13
                assert len({o.color for o in world.objects if o.category.name == name}) <= 2
    assert min(easy_groups) >= 2 and max(easy_groups) <= 4
    assert np.mean(severe_groups) > np.mean(easy_groups) + 2


HOLDERS = {"tray", "plate", "book", "box", "bowl"}


def _stacked_worlds(n: int = 150):
    for style in ("easy", "severe"):
        for seed in range(n):
            world = generate_world(seed, style=style)
            if world.stacked:
                yield style, world


def _crowded(a, b) -> bool:
    """Footprints' bounding circles overlap by more than 2 cm."""
    gap = np.hypot(*np.subtract(a.position[:2], b.position[:2]))
    return gap < 0.5 * max(a.category.size[:2]) + 0.5 * max(b.category.size[:2]) - 0.02


def test_some_worlds_stack_one_object_on_another_consistently_in_3d():
    share = {style: 0 for style in ("easy", "severe")}
    for style, world in _stacked_worlds():
        share[style] += 1
        assert len(world.stacked) == 1
        item_id, holder_id = world.stacked[0]
        item, holder = world.objects[world.index(item_id)], world.objects[world.index(holder_id)]
        names = Counter(o.category.name for o in world.objects)
        assert holder.category.name in HOLDERS and holder.position[2] == 0.0
        # a look-alike rests on or holds a thing of another kind: resting tells it apart from its kind
        assert item.category != holder.category, world.stacked
        assert names[item.category.name] > 1 or names[holder.category.name] > 1, world.stacked
        # standing on its holder: over the footprint's middle, its base on the top (in a bowl: lower)
        w, d, h = holder.category.size
        assert np.hypot(*np.subtract(item.position[:2], holder.position[:2])) < 0.25 * min(w, d)
        assert max(item.category.size[:2]) < min(w, d)
        floor = h / 3 if holder.category.name == "bowl" else h
        assert item.position[2] == pytest.approx(floor, abs=1e-4)
        hx0, hy0, hx1, hy1 = world.box(world.index(holder_id))
        ((u, v),) = world.camera.project(np.array([item.position]))
        assert hx0 <= u <= hx1 and hy0 <= v <= hy1  # the image shows its base on the holder
        for o in world.objects:  # everything else stands on the table; the item crowds none of it
            if o.id != item_id:
                assert o.position[2] == 0.0
            if o.id not in (item_id, holder_id) and _crowded(item, o):
                assert _crowded(holder, o), (item_id, o.id)  # a crowded holder, not the item, is the cause
    assert all(0.15 <= k / 150 <= 0.45 for k in share.values()), share
    flat = next(generate_world(s) for s in range(50) if not generate_world(s).stacked)
    assert all(o.rests_on is None and o.position[2] == 0.0 for o in flat.objects)


def test_perception_sees_a_resting_object_raised_and_the_agent_grounds_it():
    """The agent's stacking concept works on what simulated perception reports of a stacked world."""
    grounded = tried = 0
    for _, world in list(_stacked_worlds(60))[:30]:
        item_id, holder_id = world.stacked[0]
        seen = perceive(world, "paper", seed=1)
        if seen.index_of(item_id) is None or seen.index_of(holder_id) is None:
            continue
        lifted = seen.scene.objects[seen.index_of(item_id)].position[2]
        assert lifted == pytest.approx(world.objects[world.index(item_id)].position[2], abs=0.02)
        names = {o.id: o.category.name for o in world.objects}
        word = "in" if names[holder_id] == "bowl" else "on"
        truth = world.scene()
        for text, meant in (
            (f"the {names[item_id]} {word} the {names[holder_id]}", item_id),
            (f"the {names[holder_id]} under the {names[item_id]}", holder_id),
        ):
            tried += 1
            p = seeask.ground(truth, text)
            grounded += max(p, key=p.get) == meant
    assert tried >= 30 and grounded >= 0.9 * tried, (grounded, tried)


def test_nearer_objects_are_lower_in_the_image():
    world = generate_world(3)
    y = np.array([o.position[1] for o in world.objects])
    bottom = np.array([world.box(i)[3] for i in range(len(world.objects))])
    assert np.corrcoef(y, bottom)[0, 1] < -0.8  # further away (larger y) sits higher up (smaller pixel y)


def test_users_give_both_instruction_kinds_and_vary_their_answers():
    world = generate_world(5)
    target = world.ambiguous_ids[0]
    texts = set()
    for profile in PROFILES:
        user = SimulatedUser(world, target, profile, seed=1)
        self_ref = user.instruction("self")
        relational = user.instruction("relational")
        name = world.objects[world.index(target)].category.name
        assert any(word in self_ref for word in (name, *SYNONYMS.get(name, ()), " one")), self_ref
        for pointed in (target, next(o.id for o in world.objects if o.id != target)):
            texts.add(
                user.reply(
                    Action("point", "Is it this one?", target=pointed, args={"options": ["yes", "no"]}),
                    Gesture(world.objects[world.index(pointed)].position),
                )
            )
    assert len(PROFILES) >= 10 and len(texts) >= 4
    assert any(w in relational for w in ("next to", "left of", "right of", "front of", "behind"))


def test_same_seed_same_results():
    specs = protocol_episodes("easy", seed=3, n_episodes=6)
    a = [run_episode(s, BY_NAME["SeeAsk"]).row() for s in specs]
    b = [run_episode(s, BY_NAME["SeeAsk"]).row() for s in specs]
    for ra, rb in zip(a, b, strict=True):
        ra.pop("decision_ms"), rb.pop("decision_ms")
        assert {k: str(v) for k, v in ra.items()} == {k: str(v) for k, v in rb.items()}  # nan == nan
    assert protocol_episodes("easy", seed=3, n_episodes=6) == specs
    assert protocol_episodes("easy", seed=4, n_episodes=6) != specs


def test_protocol_draws_200_episodes_from_50_worlds_disjoint_across_seeds():
    specs = protocol_episodes("paper")
    worlds = Counter(s.world_seed for s in specs)
    assert len(specs) == 200 and len(worlds) == 50 and set(worlds.values()) == {4}
    assert Counter(s.kind for s in specs) == {"self": 100, "relational": 100}
    assert Counter(s.profile for s in specs) == {name: 20 for name in PEOPLE}  # "literal" only on request
    assert all(s.world_style == "severe" for s in specs)
    other = protocol_episodes("paper", seed=1)
    assert not set(worlds) & {s.world_seed for s in other}
    easy = protocol_episodes("easy", n_episodes=12, kinds=["self"], profiles=["terse", "careless"])
    assert {s.kind for s in easy} == {"self"} and {s.profile for s in easy} == {"terse", "careless"}
    with pytest.raises(SeeAskError, match="unknown user profiles"):
        protocol_episodes("paper", profiles=["nobody"])
    with pytest.raises(SeeAskError, match="--protocol must be one of"):
        protocol_episodes("hard")
    with pytest.raises(SeeAskError, match="instruction kind 'shouted'"):
        protocol_episodes("paper", kinds=["self", "shouted"])


def test_calibrated_paper_protocol_leaves_reclip_near_the_papers_22_percent():
    results = [run_episode(s, BY_NAME["ReCLIP"]) for s in protocol_episodes("paper", seed=0)]
    success = np.mean([r.success for r in results])
    assert 0.12 <= success <= 0.32
    assert np.mean([r.fitting_objects for r in results]) >= 4.5


ALLOWED = {
    "ReCLIP": set(),
    "SeeAsk w/o interaction": set(),
    "Greedy Asking": set(CONFIRM_ONLY),
    "INGRESS": set(CONFIRM_ONLY),
    "INGRESS-POMDP": set(CONFIRM_ONLY),
    "Open INGRESS": set(CONFIRM_ONLY),
    "Open Attr-POMDP": set(ATTRIBUTES),
}
RELATIONAL = {"where_relative", "is_relative"}


def test_each_method_asks_only_its_own_question_types(small_run):
    _, results = small_run
    asked = {name: Counter(q for r in rs for q in r.question_types) for name, rs in results.items()}
    for name, allowed in ALLOWED.items():
        assert set(asked[name]) <= allowed, name
    assert ALLOWED["Open Attr-POMDP"] == {"what_color", "is_color", "where", "is_location", "do_you_mean"}
    assert "point" not in asked["SeeAsk w/o pointing"]
    assert not RELATIONAL & set(asked["SeeAsk w/o relations"])
    assert sum(asked["SeeAsk"].values()) > 0 and sum(asked["Greedy Asking"].values()) > 0
    for rs in results.values():
        assert all(len(r.question_types) == r.questions for r in rs)


def test_benchmark_smoke_run_writes_every_output(small_run, tmp_path):
    specs, results = small_run
    assert set(results) == {m.name for m in METHODS}
    order = [(s.seed, s.index) for s in specs]
    assert all([(r.seed, r.index) for r in rs] == order for rs in results.values())
    summaries = [summarise(m.name, results[m.name]) for m in METHODS]
    for s in summaries:
        rs = results[s.method]
        assert s.success.mean == pytest.approx(np.mean([r.grasped == r.target for r in rs]))
        assert s.reward.mean == pytest.approx(np.mean([(10 if r.success else -10) - r.questions for r in rs]))
        assert s.worlds == 2 and s.episodes == 8
    assert summaries[0].questions.mean == 0  # ReCLIP never asks
    assert all(r.questions <= 5 for rs in results.values() for r in rs)
    for r in results["SeeAsk"]:
        world = episode_module.world_of(specs[r.index])
        name = world.objects[world.index(r.target)].category.name
        assert r.fitting_objects == sum(o.category.name == name for o in world.objects) >= 2
    paths = write_outputs(tmp_path, results, summaries, "seeask bench --episodes 8", {"episodes": 8})
    assert {p.name for p in paths} == {
        "episodes.csv",
        "summary.json",
        "summary.md",
        "success_vs_questions.png",
        "paired_differences.png",
        "ablations.png",
        "reliability.png",
    }
    assert (tmp_path / "success_vs_questions.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "reliability.png").read_bytes()[:4] == b"\x89PNG"
    calibration = json.loads((tmp_path / "summary.json").read_text())["grasp_calibration"]
    assert calibration["bins"] == 10 and set(calibration["methods"]) == {m.name for m in METHODS}
    for name, rep in calibration["methods"].items():  # every grasp logged its belief, and the ECE is of those
        grasps = [r for r in results[name] if r.grasped_detection is not None]
        assert rep["n"] == len(grasps) and all(0 < r.grasp_belief <= 1 for r in grasps)
        assert rep["top1"] == pytest.approx(np.mean([r.success for r in grasps]))
    with (tmp_path / "episodes.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 8 * len(METHODS)
    assert {
        "truth_gain_bits",
        "entropy_drop_bits",
        "first_entropy_bits",
        "fitting_objects",
        "grasp_belief",
    } <= set(rows[0])
    text = (tmp_path / "summary.md").read_text()
    assert text.count("| Greedy Asking | success |") == 1


def test_the_user_hears_the_robots_words_exactly(monkeypatch):
    heard = []
    reply = SimulatedUser.reply

    def listening(self, action, gesture=None):
        heard.append(action.text)
        return reply(self, action, gesture)

    monkeypatch.setattr(SimulatedUser, "reply", listening)
    for spec in protocol_episodes("paper", seed=2, n_episodes=3):
        heard.clear()
        result = run_episode(spec, BY_NAME["SeeAsk"])
        said = [text for who, text in result.transcript if who == "robot"][:-1]  # the last one is the grasp
        assert heard[: len(said)] == said and len(said) == result.questions


def test_information_about_the_truth_counts_an_overconfident_wrong_update_negative():
    before = np.array([0.4, 0.3, 0.3])
    wrong = np.array([0.94, 0.03, 0.03])  # sure of object 0; the target is object 1
    assert entropy_bits(before) - entropy_bits(wrong) > 1.0  # the agent's own entropy fell a lot
    gain = truth_gain_bits(before, wrong, 1)
    assert gain == pytest.approx(np.log2(0.03 / 0.3)) and gain < -3  # but it moved away from the truth
    right = np.array([0.03, 0.94, 0.03])
    assert truth_gain_bits(before, right, 1) == pytest.approx(np.log2(0.94 / 0.3))
    assert np.isnan(truth_gain_bits(before, right, None))  # perception missed the target


@given(st.lists(st.floats(0.01, 1.0), min_size=2, max_size=8), st.lists(st.floats(0.01, 1.0), min_size=2))
def test_truth_gains_add_up_over_a_dialogue(a, b):
    n = min(len(a), len(b))
    p, q = np.array(a[:n]) / sum(a[:n]), np.array(b[:n]) / sum(b[:n])
    r = (p + q) / 2
    total = truth_gain_bits(p, r, 0) + truth_gain_bits(r, q, 0)
    assert total == pytest.approx(truth_gain_bits(p, q, 0), abs=1e-9)


def test_world_clustered_interval_is_wider_when_a_world_decides_its_episodes():
    rng = np.random.default_rng(0)
    worlds = np.repeat(np.arange(30), 8)
    outcome = np.repeat(rng.random(30) < 0.5, 8).astype(float)  # every episode of a world alike
    clustered = cluster_bootstrap(outcome, worlds)
    naive = cluster_bootstrap(outcome, np.arange(len(outcome)))  # each episode its own cluster
    assert clustered.low <= outcome.mean() <= clustered.high
    width = (clustered.high - clustered.low) / (naive.high - naive.low)
    assert 2.0 < width < 4.0  # about sqrt(8)
    assert np.isnan(cluster_bootstrap([np.nan, np.nan], [1, 2]).mean)
    with pytest.raises(ValueError, match="cluster labels"):
        cluster_bootstrap([1.0, 0.0], [1])


def _result(index, world, success, questions):
    r = EpisodeResult("m", 0, index, world, "terse", "self", "cup-1", "the cup", 3)
    r.success, r.questions = success, questions
    r.reward = (10.0 if success else -10.0) - questions
    return r


def test_paired_difference_and_the_claim_it_allows():
    a = [_result(i, i // 2, True, 1) for i in range(40)]
    b = [_result(i, i // 2, i % 4 == 0, 1) for i in range(40)]
    d, p = paired_difference(a, b, "success")
    assert d.mean == pytest.approx(0.75) and d.low > 0 and p < 0.001
    assert claim(Comparison("A", "B", "success", d)).startswith("A beats B on success (A - B = +75.0 [")
    same, p_same = paired_difference(a, a, "success")
    assert same.mean == 0 and p_same == 1.0
    fewer = Comparison("A", "B", "questions", Estimate(-0.5, -0.8, -0.2))  # fewer questions is better
    assert claim(fewer).startswith("A beats B on questions")
    worse = Comparison("A", "B", "reward", Estimate(-2.0, -3.0, -1.0))
    assert claim(worse).startswith("B beats A on reward")
    unsure = Comparison("A", "B", "success", Estimate(0.05, -0.01, 0.1))
    assert "beats" not in claim(unsure) and "includes zero" in claim(unsure)
    with pytest.raises(ValueError, match="same episodes"):
        paired_difference(a, [_result(i, 99, True, 1) for i in range(40)], "success")
    # a clear interval is still no "beats" when the Holm-adjusted p of its family is not under 0.05
    corrected = Comparison("A", "B", "success", Estimate(0.05, 0.01, 0.1), 0.03, 0.09)
    assert "beats" not in claim(corrected) and "not after the Holm correction" in claim(corrected)
    kept = Comparison("A", "B", "success", Estimate(0.05, 0.01, 0.1), 0.001, 0.004)
    assert claim(kept).startswith("A beats B on success") and "Holm-adjusted p = 0.004" in claim(kept)


def test_holm_adjusts_by_rank_and_keeps_the_order_of_the_p_values():
    # sorted 0.01, 0.02, 0.03, 0.04: 4 x 0.01, 3 x 0.02, 2 x 0.03, then the running maximum
    assert holm([0.03, 0.01, 0.04, 0.02]) == pytest.approx([0.06, 0.04, 0.06, 0.06])
    assert holm([0.5, 0.9]) == pytest.approx([1.0, 1.0])  # capped at 1
    assert holm([0.001, 0.2, 0.0125]) == pytest.approx([0.003, 0.2, 0.025])


def test_the_primary_comparison_is_uncorrected_and_every_other_one_holm_corrected():
    a = [_result(i, i // 2, True, 1) for i in range(40)]
    b = [_result(i, i // 2, i % 4 == 0, 2) for i in range(40)]
    c = [_result(i, i // 2, i % 2 == 0, 1) for i in range(40)]
    out = compare({"A": a, "B": b, "C": c}, "A", ["B", "C"], primary="B")
    primary = [x for x in out if x.primary]
    assert [(x.baseline, x.metric) for x in primary] == [("B", "success")]
    assert primary[0].adjusted_p is None and "the primary comparison" in claim(primary[0])
    family = [x for x in out if not x.primary and np.isfinite(x.p_value)]
    assert len(family) == 5 and all(x.adjusted_p >= x.p_value for x in family)
    assert [x.adjusted_p for x in family] == pytest.approx(holm([x.p_value for x in family]))


def test_gymnasium_environment_runs_an_episode():
    env = SeeAskEnv(episodes=protocol_episodes("easy", seed=2, n_episodes=3))
    obs, info = env.reset(options={"episode": 0})
    assert env.action_space.n == N_ACTIONS and info["action_mask"].any()
    assert obs["instruction"] and abs(obs["belief"].sum() - 1) < 1e-6
    total, done, steps = 0.0, False, 0
    while not done:
        mask = info["action_mask"]
        questions = np.flatnonzero(mask[16:]) + 16
        action = int(questions[0]) if steps < 2 and len(questions) else int(np.argmax(obs["belief"]))
        obs, reward, done, _truncated, info = env.step(action)
        total += reward
        steps += 1
    assert "success" in info and total in (10.0 - (steps - 1), -10.0 - (steps - 1))
    assert env.render().count("robot:") >= 1


# -- strict JSON: never NaN or Infinity -------------------------------------------------------------------


def _refuse(constant: str):
    raise ValueError(f"{constant} is not JSON")


def test_summary_json_holds_no_nan_and_says_why_a_value_is_null(small_run, tmp_path):
    _, results = small_run
    summaries = [summarise(m.name, results[m.name]) for m in METHODS]
    assert np.isnan(next(s for s in summaries if s.method == "ReCLIP").truth_gain_bits.mean)  # never asks
    write_outputs(tmp_path, results, summaries, "seeask bench --episodes 8", {"episodes": 8})
    summary = json.loads((tmp_path / "summary.json").read_text(), parse_constant=_refuse)
    reclip = next(m for m in summary["methods"] if m["method"] == "ReCLIP")
    assert reclip["truth_gain_bits"]["mean"] is None
    assert "asked nothing" in reclip["truth_gain_bits"]["null_reasons"]["mean"]
    seeask_row = next(m for m in summary["methods"] if m["method"] == "SeeAsk")
    assert isinstance(seeask_row["truth_gain_bits"]["mean"], float)  # a real value stays a number


finite_or_not = st.floats(allow_nan=True, allow_infinity=True)
nested = st.recursive(
    finite_or_not | st.integers() | st.text(max_size=3) | st.none(),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text("abc", max_size=3), inner, max_size=4)
    ),
    max_leaves=20,
)


def _nulls_expected(data) -> int:
    if isinstance(data, float):
        return int(not np.isfinite(data))
    if isinstance(data, dict):
        return sum(_nulls_expected(v) for v in data.values())
    if isinstance(data, list):
        return sum(_nulls_expected(v) for v in data)
    return 0


def _nulls_from_numbers(original, cleaned) -> int:
    """How many finite-or-not floats of ``original`` came out as None in ``cleaned``."""
    if isinstance(original, float):
        if np.isfinite(original):
            assert cleaned == original
            return 0
        assert cleaned is None
        return 1
    if isinstance(original, dict):
        return sum(_nulls_from_numbers(v, cleaned[k]) for k, v in original.items())
    if isinstance(original, list):
        return sum(_nulls_from_numbers(v, c) for v, c in zip(original, cleaned, strict=True))
    assert cleaned == original
    return 0


@given(nested)
def test_strict_json_turns_every_non_finite_number_into_a_null_with_a_reason(data):
    text = strict_json.dumps({"data": data})
    loaded = json.loads(text, parse_constant=_refuse)["data"]
    assert _nulls_from_numbers(data, loaded) == _nulls_expected(data)
    if isinstance(data, dict):
        nulls = [k for k, v in data.items() if isinstance(v, float) and not np.isfinite(v)]
        assert set(nulls) <= set(loaded.get("null_reasons", {}))


def test_strict_json_reasons_are_specific():
    out = json.loads(
        strict_json.dumps({"SeeAsk": {"truth_gain_bits": {"mean": float("nan")}}, "x": float("-inf")}),
        parse_constant=_refuse,
    )
    assert out["SeeAsk"]["truth_gain_bits"]["null_reasons"]["mean"] == strict_json.REASONS["truth_gain_bits"]
    assert out["x"] is None and out["null_reasons"]["x"] == strict_json.INFINITE
