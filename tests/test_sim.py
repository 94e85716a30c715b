"""The simulated world, perception, users, baselines and benchmark harness."""

from __future__ import annotations

import inspect

import numpy as np
import pytest

import seeask.sim.users as users_module
from seeask.agent import Action
from seeask.sim.benchmark import run_benchmark, write_outputs
from seeask.sim.catalogue import CATALOGUE
from seeask.sim.env import N_ACTIONS, SeeAskEnv
from seeask.sim.episode import paper_episodes, run_episode
from seeask.sim.methods import BY_NAME, METHODS
from seeask.sim.metrics import bootstrap, summarise
from seeask.sim.perception import perceive
from seeask.sim.users import PROFILES, SimulatedUser
from seeask.sim.world import IMAGE_H, IMAGE_W, generate_world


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


def test_nearer_objects_are_lower_in_the_image():
    world = generate_world(3)
    y = np.array([o.position[1] for o in world.objects])
    bottom = np.array([world.box(i)[3] for i in range(len(world.objects))])
    assert np.corrcoef(y, bottom)[0, 1] < -0.8  # further away (larger y) sits higher up (smaller pixel y)


def top1(seeds, noise):
    category = color = total = 0
    for seed in seeds:
        world = generate_world(seed)
        truth = {o.id: o for o in world.objects}
        for obj in perceive(world, noise, seed=1).objects:
            if obj.id in truth:
                total += 1
                category += obj.name == truth[obj.id].category.name
                c = obj.attributes["color"]
                color += max(c, key=c.get) == truth[obj.id].color
    return category / total, color / total


def test_noise_levels_match_their_documented_accuracy():
    assert top1(range(20), "none") == (1.0, 1.0)
    category, color = top1(range(150), "paper")
    assert 0.85 <= category <= 0.90
    assert 0.80 <= color <= 0.85
    low, high = top1(range(60), "low"), top1(range(60), "high")
    assert low[0] > category > high[0] and low[1] > color > high[1]


def test_confusions_go_to_similar_categories():
    from seeask.sim.perception import _category_similarity, _confusion_rows

    names, sim = _category_similarity()
    rows = _confusion_rows(sim, 0.05)
    mug = names.index("mug")
    assert rows[mug, names.index("cup")] > 20 * rows[mug, names.index("banana")]


def test_closed_vocabulary_reports_only_coco_classes():
    from seeask.sim.catalogue import COCO_CLASSES

    for seed in range(10):
        scene = perceive(generate_world(seed), "paper", closed_vocabulary=True)
        assert all(label in COCO_CLASSES for obj in scene.objects for label in obj.label_distribution)


def test_users_give_both_instruction_kinds_and_vary_their_answers():
    world = generate_world(5)
    target = world.ambiguous_ids[0]
    texts = set()
    for profile in PROFILES:
        user = SimulatedUser(world, target, profile, seed=1)
        self_ref = user.instruction("self")
        relational = user.instruction("relational")
        name = world.objects[world.index(target)].category.name
        assert name in self_ref or " one" in self_ref
        for pointed in (target, next(o.id for o in world.objects if o.id != target)):
            texts.add(
                user.reply(
                    Action("point", "Is it this one?", target=pointed, args={"options": ["yes", "no"]})
                )
            )
    assert len(PROFILES) >= 10 and len(texts) >= 4
    assert any(w in relational for w in ("next to", "left of", "right of", "front of", "behind"))


def test_users_read_only_ground_truth_and_the_robots_words():
    source = inspect.getsource(users_module)
    for internal in ("belief", ".questions", "planner", "last_plan", "_asked"):
        assert internal not in source.replace("agent's belief", "")


def test_a_user_answers_a_referring_expression_the_way_it_fits():
    world = generate_world(5)
    scene = world.scene()
    target = world.index(world.ambiguous_ids[0])
    obj = world.objects[target]
    user = SimulatedUser(world, obj.id, PROFILES[0], seed=0)  # terse, never wrong, never describes
    yes = user.reply(
        Action("ask", f"Do you mean the {obj.color} {obj.category.name}?", "do_you_mean", obj.id)
    )
    assert yes in ("yes", "yep", "y")
    other = next(o for o in world.objects if o.category.name != obj.category.name)
    no = user.reply(
        Action(
            "ask", f"Do you mean the {other.category.name}?", "do_you_mean", scene.ids[world.index(other.id)]
        )
    )
    assert no in ("no", "nope")


def test_same_seed_same_results():
    specs = paper_episodes(6, seed=3)
    a = [run_episode(s, BY_NAME["SeeAsk"]).row() for s in specs]
    b = [run_episode(s, BY_NAME["SeeAsk"]).row() for s in specs]
    for ra, rb in zip(a, b, strict=True):
        ra.pop("decision_ms"), rb.pop("decision_ms")
        assert {k: str(v) for k, v in ra.items()} == {k: str(v) for k, v in rb.items()}  # nan == nan
    assert paper_episodes(6, seed=3) == specs and paper_episodes(6, seed=4) != specs


def test_benchmark_smoke_run_writes_every_output(tmp_path):
    specs = paper_episodes(4, seed=1)
    results = run_benchmark(specs, METHODS, workers=1)
    assert set(results) == {m.name for m in METHODS}
    assert all(len(rs) == 4 for rs in results.values())
    summaries = [summarise(m.name, results[m.name]) for m in METHODS]
    assert all(0 <= s.success.mean <= 1 for s in summaries)
    assert summaries[0].questions.mean == 0  # ReCLIP never asks
    assert all(r.questions <= 5 for rs in results.values() for r in rs)
    paths = write_outputs(tmp_path, results, summaries, "seeask bench --episodes 4", {"episodes": 4})
    assert {p.name for p in paths} == {
        "episodes.csv",
        "summary.json",
        "summary.md",
        "success_vs_questions.png",
        "ablations.png",
    }
    assert (tmp_path / "success_vs_questions.png").read_bytes()[:4] == b"\x89PNG"


def test_bootstrap_interval_contains_the_mean():
    est = bootstrap([1, 0, 1, 1, 0, 1, 1, 1])
    assert est.low <= est.mean <= est.high and est.mean == pytest.approx(0.75)


def test_gymnasium_environment_runs_an_episode():
    env = SeeAskEnv(episodes=paper_episodes(3, seed=2))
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
