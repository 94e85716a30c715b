"""Simulated users: independent of the agent, they read the robot's words against the true table.

Every expectation here is computed in the test from the world's ground truth (positions, colours,
categories), never with the users' own reading code.
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import seeask
from seeask.action import Action
from seeask.sim.users.simulated_user import Gesture, SimulatedUser
from seeask.sim.users.user_language import parse_phrase
from seeask.sim.users.user_profiles import PROFILES, UserProfile
from seeask.sim.world.catalogue import BY_NAME as CATEGORIES
from seeask.sim.world.catalogue import CATALOGUE
from seeask.sim.world.tabletop import TABLE_X, TABLE_Y, TrueObject, World, generate_world

PACKAGE = Path(seeask.__file__).parent
FORBIDDEN = ("seeask.language", "seeask.grounding", "seeask.perception", "seeask.pomdp", "seeask.agent")
BY_NAME = {p.name: p for p in PROFILES}
PEOPLE = [p for p in PROFILES if p.name != "literal"]
DIRECTIONS = ("left", "right", "front", "behind")
RELATIVE = ["left", "right", "front", "behind", "itself"]

# -- the test's own reading of answers (not the agent's parser, not the users' code) -----------------

_FILLER = re.compile(r"^(uh|um|well|hmm),?\s+")
_YES = ("yes", "yeah", "yep", "y", "that's right", "correct", "that's correct")
_NO = ("no", "nope", "nah", "that's not it")
_DESCRIPTION = ("the ", "it's the ", "i mean ")
_UNSURE = ("which", "i'm not sure", "not sure", "there are several", "hmm, i don't know")


def classify(reply: str) -> str:
    """yes | no | other, the way a reader of the transcript would take the reply."""
    text = _FILLER.sub("", reply.strip().lower())
    first = re.split(r"[,.!?]", text)[0].strip()
    if first in _YES or text.startswith(("yes", "yep, ", "yeah, ")):
        return "yes"
    if first in _NO or text.startswith(_DESCRIPTION):
        return "no"
    return "other"


def off_topic(reply: str) -> bool:
    """The remarks a user makes that answer nothing (profiles allow a few)."""
    return any(w in reply for w in ("hurry up", "what was the question", "ringing"))


def worlds(n: int, start: int = 100) -> list[World]:
    return [generate_world(seed) for seed in range(start, start + n)]


def xy(world: World, i: int) -> np.ndarray:
    return np.array(world.objects[i].position[:2])


def dominant_direction(world: World, i: int, landmark: int) -> tuple[str, float]:
    """Where object i lies relative to the landmark, and how many degrees that is off the axis."""
    dx, dy = xy(world, i) - xy(world, landmark)
    angle = np.degrees(np.arctan2(dy, dx))  # 0 = right, 90 = behind (away from the robot)
    axes = {"right": 0.0, "behind": 90.0, "left": 180.0, "front": -90.0}
    off = {d: abs((angle - a + 180) % 360 - 180) for d, a in axes.items()}
    best = min(off, key=off.get)
    return best, off[best]


# -- independence --------------------------------------------------------------------------------------


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> set[str]:
    """seeask modules a source file imports (absolute and relative), at any depth in the file."""
    tree = ast.parse(path.read_text())
    here = _module_name(path).split(".")
    package = here if path.name == "__init__.py" else here[:-1]
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package[: len(package) - node.level + 1] + ([base] if base else []))
            out.add(base)
            out |= {f"{base}.{a.name}" for a in node.names}  # "from seeask.sim import users"
    return {m for m in out if m == "seeask" or m.startswith("seeask.")}


def import_graph() -> dict[str, set[str]]:
    modules = {_module_name(p): p for p in PACKAGE.rglob("*.py")}
    return {name: {m for m in _imports(path) if m in modules} for name, path in modules.items()}


def reachable(graph: dict[str, set[str]], start: str) -> dict[str, list[str]]:
    """Every module reachable from ``start``, each with the import chain that reaches it."""
    chains = {start: [start]}
    todo = [start]
    while todo:
        module = todo.pop()
        for dep in graph.get(module, ()):
            if dep not in chains:
                chains[dep] = [*chains[module], dep]
                todo.append(dep)
    return chains


USER_FILES = {_module_name(p): p for p in (PACKAGE / "sim" / "users").glob("*.py")}
USER_MODULES = sorted(USER_FILES)


def test_user_modules_exist_and_are_found_by_the_analysis():
    people = ("simulated_user", "user_profiles", "user_phrases", "user_descriptions", "user_language")
    assert {f"seeask.sim.users.{m}" for m in (*people, "user_geometry", "user_lexicon")} <= set(USER_MODULES)
    graph = import_graph()
    # the analysis follows imports
    assert "seeask.sim.world.tabletop" in reachable(graph, "seeask.sim.users.simulated_user")
    assert "seeask.language.answer" in reachable(graph, "seeask.agent")  # and would see a forbidden one


@pytest.mark.parametrize("module", USER_MODULES)
def test_users_never_reach_the_agents_code(module):
    """Transitively, by the import statements (a package's own __init__ runs too, but is not a choice)."""
    chains = reachable(import_graph(), module)
    leaks = {m: " -> ".join(chain) for m, chain in chains.items() if m.startswith(FORBIDDEN) or m == "seeask"}
    assert not leaks, f"{module} reaches the agent's code: {leaks}"
    direct = _imports(USER_FILES[module])
    assert "seeask.vocabulary" not in direct, f"{module} must use its own vocabulary, not seeask.vocabulary"


def test_importing_the_users_loads_none_of_the_agents_code():
    """At run time too: a fresh interpreter that imports every module of seeask.sim.users holds no module of
    the agent's layers afterwards (a package's __init__ that pulled them in would show here)."""
    code = (
        "import importlib, pkgutil, sys\n"
        "import seeask.sim.users as users\n"
        "for m in pkgutil.iter_modules(users.__path__, 'seeask.sim.users.'):\n"
        "    importlib.import_module(m.name)\n"
        "print('\\n'.join(sys.modules))"
    )
    root = PACKAGE.parent
    run = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    loaded = set(run.stdout.split())
    assert set(USER_MODULES) <= loaded  # every user module was imported
    leaks = sorted(m for m in loaded if m.startswith(FORBIDDEN))
    assert not leaks, f"importing the users loads the agent's code: {leaks}"


def test_action_type_stands_alone():
    assert seeask.Action is Action
    chains = reachable(import_graph(), "seeask.action")
    assert set(chains) == {"seeask.action"}


# -- words, not ids ----------------------------------------------------------------------------------


def _relational_cases(n_worlds: int = 60):
    """(world, target, landmark, decoy): the landmark's words name it alone; the decoy lies elsewhere."""
    for world in worlds(n_worlds):
        names = [o.category.name for o in world.objects]
        for target_id in world.ambiguous_ids:
            t = world.index(target_id)
            for lm, obj in enumerate(world.objects):
                if lm == t or names.count(obj.category.name) != 1 or obj.category.name in ("cup", "mug"):
                    continue
                direction, off = dominant_direction(world, t, lm)
                if off > 15:
                    continue
                for decoy in range(len(world.objects)):
                    if decoy in (t, lm):
                        continue
                    d2, off2 = dominant_direction(world, t, decoy)
                    if d2 != direction and off2 < 15:
                        yield world, t, lm, decoy, direction, d2
                        break


def test_a_landmark_is_what_the_words_name_not_the_agents_reference():
    cases = list(_relational_cases())
    assert len(cases) >= 20
    answered = 0
    for k, (world, t, lm, decoy, direction, decoy_direction) in enumerate(cases[:40]):
        user = SimulatedUser(world, world.objects[t].id, BY_NAME["formal"], seed=k, error_rate=0.0)
        name = world.objects[lm].category.name
        action = Action(
            "ask",
            f"Where is it relative to the {name}?",
            "where_relative",
            args={"reference": world.objects[decoy].id, "options": RELATIVE},  # the agent meant the decoy
        )
        reply = user.reply(action).lower()
        said = {d for d in DIRECTIONS if re.search(rf"\b{d}\b", reply)}
        if said:
            answered += 1
            assert direction in said and decoy_direction not in said, (reply, direction, decoy_direction)
        else:
            assert any(w in reply for w in ("not sure", "which", "don't know")), reply
    assert answered >= 0.8 * min(len(cases), 40)


def test_an_ambiguous_landmark_gets_which_one():
    asked = 0
    for world in worlds(40):
        names = [o.category.name for o in world.objects]
        for target_id in world.ambiguous_ids:
            t = world.index(target_id)
            repeated = {n for n in names if names.count(n) > 1 and n != names[t] and n not in ("cup", "mug")}
            for name in sorted(repeated):
                user = SimulatedUser(world, target_id, BY_NAME["casual"], seed=asked, error_rate=0.0)
                action = Action(
                    "ask",
                    f"Where is it relative to the {name}?",
                    "where_relative",
                    args={"reference": world.objects[names.index(name)].id, "options": RELATIVE},
                )
                reply = user.reply(action).lower()
                asked += 1
                assert any(w in reply for w in ("which", "not sure", "several")), reply
    assert asked >= 5


def test_do_you_mean_the_category_with_look_alikes_gets_which_one():
    n = 0
    for world in worlds(30):
        for target_id in world.ambiguous_ids:
            name = world.objects[world.index(target_id)].category.name
            if name in ("cup", "mug", "bowl", "plate"):
                continue
            for profile in PEOPLE:
                user = SimulatedUser(world, target_id, profile, seed=n, error_rate=0.0)
                reply = user.reply(Action("ask", f"Do you mean the {name}?", "do_you_mean", target_id))
                n += 1
                if off_topic(reply):
                    continue
                assert any(w in reply.lower() for w in ("which", "not sure", "several")), (
                    profile.name,
                    reply,
                )
    assert n >= 50


def test_a_phrase_that_names_nothing_gets_a_no():
    world = generate_world(7)
    present = {o.category.name for o in world.objects}
    absent = next(c for c in ("vase", "clock", "stapler", "toothbrush", "sponge") if c not in present)
    for k, profile in enumerate(PEOPLE):
        user = SimulatedUser(world, world.ambiguous_ids[0], profile, seed=k, error_rate=0.0)
        reply = user.reply(Action("ask", f"Do you mean the {absent}?", "do_you_mean", world.objects[0].id))
        assert classify(reply) == "no" or "don't see" in reply or "there's no" in reply, reply


def test_a_notice_before_the_question_never_changes_the_answer():
    """The old users failed to strip "Do you mean" after "I can't see a vase." and flipped the answer."""
    compared = 0
    for world in worlds(12):
        for target_id in world.ambiguous_ids[:2]:
            for k, profile in enumerate(PROFILES):
                actions = [
                    Action("ask", f"Do you mean the {o.color} {o.category.name}?", "do_you_mean", o.id)
                    for o in world.objects[:4]
                ]
                actions += [
                    Action("ask", "Is it red?", "is_color", args={"color": "red", "options": ["yes", "no"]}),
                    Action(
                        "ask", "Is it at the back on the left?", "is_location", args={"location": "back left"}
                    ),
                    Action(
                        "ask", "What colour is it?", "what_color", args={"options": ["red", "blue", "green"]}
                    ),
                    Action(
                        "ask",
                        f"Where is it relative to the {world.objects[0].category.name}?",
                        "where_relative",
                        args={"options": RELATIVE},
                    ),
                    Action(
                        "ask",
                        f"Is it behind the {world.objects[1].category.name}?",
                        "is_relative",
                        args={"relation": "behind"},
                    ),
                ]
                plain = SimulatedUser(world, target_id, profile, seed=k)
                noticed = SimulatedUser(world, target_id, profile, seed=k)
                helped = SimulatedUser(world, target_id, profile, seed=k)
                for action in actions:
                    with_notice = replace(action, text=f"I can't see a vase. {action.text}")
                    with_help = replace(action, text=f"{action.text} Yes or no?")  # a repeated question
                    answer = plain.reply(action)
                    assert answer == noticed.reply(with_notice), action.text
                    assert answer == helped.reply(with_help), action.text
                    compared += 1
    assert compared > 500


def _bare_table(world: World) -> Gesture:
    """A gesture at a spot of the table 5 cm or more from every object's outline (a false detection's)."""
    for x in np.arange(TABLE_X[0] + 0.02, TABLE_X[1], 0.01):
        for y in np.arange(TABLE_Y[0] + 0.02, TABLE_Y[1], 0.01):
            if all(
                np.hypot(x - o.position[0], y - o.position[1]) > 0.05 + 0.5 * max(o.category.size[:2])
                for o in world.objects
            ):
                return Gesture((float(x), float(y), 0.0))
    raise AssertionError("no bare spot on the table")


def _pointing_at(world: World, i: int, rng: np.random.Generator | None = None) -> Gesture:
    """The robot pointing at object ``i``'s footprint centre, 1 cm off with ``rng`` (a detection's error)."""
    x, y, z = world.objects[i].position
    if rng is not None:
        x, y = x + rng.normal(0, 0.01), y + rng.normal(0, 0.01)
    return Gesture((float(x), float(y), float(z)))


def test_pointing_is_understood_from_the_gesture_not_the_id():
    rng = np.random.default_rng(0)
    for k, world in enumerate(worlds(15)):
        target_id = world.ambiguous_ids[0]
        t = world.index(target_id)
        other = next(i for i, o in enumerate(world.objects) if i != t)
        for profile in PEOPLE:
            user = SimulatedUser(world, target_id, profile, seed=k, error_rate=0.0, gesture_error=0.0)
            # the Action's id says the opposite of the gesture each time: only the gesture may count
            point = Action("point", "Is it this one?", target=world.objects[other].id)
            at_target = user.reply(point, _pointing_at(world, t, rng))
            at_other = user.reply(replace(point, target=target_id), _pointing_at(world, other, rng))
            at_nothing = user.reply(replace(point, target=target_id), _bare_table(world))
            assert classify(at_target) in ("yes", "other"), at_target
            assert classify(at_other) in ("no", "other") and classify(at_nothing) in ("no", "other")
            if not off_topic(at_target) and not off_topic(at_other):
                assert classify(at_target) == "yes" and classify(at_other) == "no", (at_target, at_other)
    user = SimulatedUser(world, target_id, PEOPLE[0])
    with pytest.raises(ValueError, match="pass the gesture"):
        user.reply(Action("point", "Is it this one?", target=target_id))


# -- the literal profile speaks the old users' templates ---------------------------------------------

_OLD_YES = {"yeah", "yep, that one", "yes that one", "that's right"}
_OLD_NO = {"nope", "no", "nah"}
_OLD_COLOR = [r"{c}", r"it's {c}", r"the {c} one", r"{c}, I think", r"it is {c}"]
_OLD_CELLS = {
    "back left",
    "at the back on the left",
    "far left corner",
    "at the back in the middle",
    "back, in the middle",
    "back right",
    "at the back on the right",
    "far right corner",
    "on the left",
    "left side, in the middle",
    "in the middle",
    "in the centre of the table",
    "on the right",
    "right side, in the middle",
    "front left",
    "at the front on the left",
    "near me on the left",
    "at the front in the middle",
    "front, in the middle",
    "front right",
    "at the front on the right",
    "near me on the right",
}
_OLD_REL = r"(to the left of|to the right of|in front of|behind)"
_OLD_DESCRIPTION = re.compile(
    rf"the ([a-z]+ one|one on the (left|right)|one ({'|'.join(map(re.escape, _OLD_CELLS))})"
    rf"|one ({_OLD_REL}|next to) the [a-z ]+)"
)
_OLD_INSTRUCTION = re.compile(
    r"^(give me|pick up|can you hand me|I want|could you pass me) (?P<p>.+)$|^(?P<q>.+), please$"
)


def _is_old_reply(reply: str) -> bool:
    if reply in _OLD_YES | _OLD_NO | {"I'm not sure", "I don't know which one you mean"}:
        return True
    if reply in _OLD_CELLS or reply in {"that's the one", "it is that one", "yes, that one itself"}:
        return True
    no, _, rest = reply.partition(", ")
    if no in _OLD_NO and _OLD_DESCRIPTION.fullmatch(rest):
        return True
    if any(re.fullmatch(t.format(c="[a-z]+"), reply) for t in _OLD_COLOR):
        return True
    return bool(re.fullmatch(rf"(it's )?{_OLD_REL} it(, I'd say)?", reply))


def test_the_literal_profile_speaks_the_old_templates():
    literal = BY_NAME["literal"]
    replies = set()
    for k, world in enumerate(worlds(25)):
        for target_id in world.ambiguous_ids[:2]:
            user = SimulatedUser(world, target_id, literal, seed=k)
            for kind in ("self", "relational", "category"):
                m = _OLD_INSTRUCTION.match(user.instruction(kind))
                assert m, user.instruction(kind)
                phrase = m.group("p") or m.group("q")
                assert re.fullmatch(rf"the ([a-z ]+|[a-z]+ one)( ({_OLD_REL}|next to) the [a-z ]+)?", phrase)
            t = world.index(target_id)
            for o in world.objects:
                replies.add(
                    user.reply(
                        Action("ask", f"Do you mean the {o.color} {o.category.name}?", "do_you_mean", o.id)
                    )
                )
                replies.add(
                    user.reply(Action("point", "Is it this one?"), _pointing_at(world, world.index(o.id)))
                )
            replies.add(
                user.reply(
                    Action(
                        "ask",
                        "What colour is it?",
                        "what_color",
                        args={"options": ["red", world.objects[t].color]},
                    )
                )
            )
            replies.add(
                user.reply(
                    Action(
                        "ask", "Where is it on the table?", "where", args={"options": ["back left", "centre"]}
                    )
                )
            )
            lm = next(i for i in range(len(world.objects)) if i != t)
            replies.add(
                user.reply(
                    Action(
                        "ask",
                        f"Where is it relative to the {world.objects[lm].category.name}?",
                        "where_relative",
                        args={"options": RELATIVE},
                    )
                )
            )
    odd = sorted(r for r in replies if not _is_old_reply(r))
    assert not odd, odd
    assert len(replies) >= 15  # and they vary, as the old users did


# -- truthful at error rate 0, wrong at the rate asked ------------------------------------------------


def _table_truth(world: World, t: int, place: str) -> bool | None:
    """The test's own thirds of the real table; None within 4 cm of an edge (the test will not judge)."""
    x, y = xy(world, t)
    x3, y3 = (TABLE_X[1] - TABLE_X[0]) / 3, (TABLE_Y[1] - TABLE_Y[0]) / 3
    edge = {
        "left": TABLE_X[0] + x3 - x,
        "right": x - (TABLE_X[1] - x3),
        "front": TABLE_Y[0] + y3 - y,
        "back": y - (TABLE_Y[1] - y3),
    }[place]
    return None if abs(edge) < 0.04 else edge > 0


def _group_truth(world: World, t: int, place: str) -> bool | None:
    """Is it the leftmost (etc.) of its kind? None when a look-alike is within 10 cm of as far."""
    kin = [i for i, o in enumerate(world.objects) if o.category == world.objects[t].category]
    axis = {"left": (-1, 0), "right": (1, 0), "front": (0, -1), "back": (0, 1)}[place]
    v = {i: float(xy(world, i) @ np.array(axis)) for i in kin}
    others = [v[i] for i in kin if i != t]
    if abs(v[t] - max(others)) < 0.10:
        return None
    return v[t] > max(others)


def _yes_no_answers(error_rate: float, n_worlds: int):
    """(truth, reply) for is_color, is_location and do_you_mean over many worlds and every profile."""
    out = []
    for k, world in enumerate(worlds(n_worlds)):
        pairs = [(o.color, o.category.name) for o in world.objects]
        for target_id in world.ambiguous_ids:
            t = world.index(target_id)
            for profile in PROFILES:
                user = SimulatedUser(world, target_id, profile, seed=k, error_rate=error_rate)
                for color in ("red", "blue", "green", "yellow", world.objects[t].color):
                    action = Action("ask", f"Is it {color}?", "is_color", args={"color": color})
                    out.append(("color", world.objects[t].color == color, user.reply(action)))
                for place in ("left", "right", "front", "back"):
                    frame = _group_truth if profile.frame == "group" else _table_truth
                    truth = frame(world, t, place)
                    words = {
                        "left": "on the left",
                        "right": "on the right",
                        "front": "at the front",
                        "back": "at the back",
                    }[place]
                    reply = user.reply(
                        Action("ask", f"Is it {words}?", "is_location", args={"location": place})
                    )
                    if truth is not None:
                        out.append(("location", truth, reply))
                for i, (color, name) in enumerate(pairs):
                    if pairs.count((color, name)) == 1 and name not in ("cup", "mug"):
                        action = Action(
                            "ask", f"Do you mean the {color} {name}?", "do_you_mean", world.objects[i].id
                        )
                        out.append(("mean", i == t, user.reply(action)))
    return out


def test_with_error_rate_zero_every_yes_or_no_is_true():
    answers = _yes_no_answers(0.0, 25)
    judged = [(kind, truth, classify(r), r) for kind, truth, r in answers]
    wrong = [(kind, truth, r) for kind, truth, c, r in judged if c != "other" and (c == "yes") != truth]
    assert not wrong, wrong[:10]
    for kind in ("color", "location", "mean"):
        of_kind = [c for k, _, c, _ in judged if k == kind]
        assert len(of_kind) > 100 and sum(c == "other" for c in of_kind) / len(of_kind) < 0.15, kind


def test_error_rate_flips_that_share_of_answers():
    answers = _yes_no_answers(0.2, 12)
    judged = [(truth, classify(r)) for kind, truth, r in answers if kind == "color"]
    decided = [(truth, c) for truth, c in judged if c != "other"]
    flips = sum((c == "yes") != truth for truth, c in decided) / len(decided)
    sd = np.sqrt(0.2 * 0.8 / len(decided))
    assert len(decided) > 400 and abs(flips - 0.2) < 4 * sd, (flips, len(decided))


# -- they talk like people, at their profile's rates ------------------------------------------------------


def _edit_distance(a: str, b: str) -> int:
    row = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        prev, row[0] = row[0], i
        for j, cb in enumerate(b, 1):
            prev, row[j] = row[j], min(row[j] + 1, row[j - 1] + 1, prev + (ca != cb))
    return row[-1]


def _category_instructions(profile: UserProfile, names: set[str], n_worlds: int = 150):
    out = []
    for world in worlds(n_worlds, start=2000):
        for target_id in world.ambiguous_ids:
            name = world.objects[world.index(target_id)].category.name
            if name in names:
                for seed in range(4):
                    out.append(
                        (name, SimulatedUser(world, target_id, profile, seed=seed).instruction("category"))
                    )
    return out


def test_typos_appear_at_the_profiles_rate():
    hurried = BY_NAME["hurried"]
    plain = {"banana", "carrot", "stapler", "scissors", "sponge", "lemon", "bottle", "toothbrush", "apple"}
    said = _category_instructions(hurried, plain)
    missing = [(name, text) for name, text in said if name not in text]
    rate = len(missing) / len(said)
    sd = np.sqrt(hurried.typo_rate * (1 - hurried.typo_rate) / len(said))
    assert len(said) > 150 and abs(rate - hurried.typo_rate) < 4 * sd, (rate, len(said))
    for name, text in missing:  # each one a slip of a letter or two, not another word
        assert min(_edit_distance(name, w) for w in re.findall(r"[a-z]+", text.lower())) <= 2, text


def test_synonyms_appear_at_the_profiles_rate_and_the_literal_user_never_uses_one():
    casual = BY_NAME["casual"]
    has_synonyms = {"cell phone", "donut", "teddy bear", "book", "plate"}
    said = _category_instructions(casual, has_synonyms)
    other_word = sum(name not in text for name, text in said) / len(said)
    expected = 1 - (1 - casual.synonym_rate) * (1 - casual.typo_rate)
    sd = np.sqrt(expected * (1 - expected) / len(said))
    assert len(said) > 100 and abs(other_word - expected) < 4 * sd, (other_word, expected, len(said))
    literal = _category_instructions(BY_NAME["literal"], has_synonyms, n_worlds=60)
    assert literal and all(name in text for name, text in literal)


def test_profiles_and_bad_arguments():
    assert len(PEOPLE) >= 10 and len({p.name for p in PROFILES}) == len(PROFILES)
    world = generate_world(1)
    with pytest.raises(ValueError, match="instruction kind"):
        SimulatedUser(world, world.ambiguous_ids[0], PROFILES[0]).instruction("rude")
    with pytest.raises(ValueError, match="not in world"):
        SimulatedUser(world, "unicorn-1", PROFILES[0])
    with pytest.raises(ValueError, match="error_rate"):
        SimulatedUser(world, world.ambiguous_ids[0], PROFILES[0], error_rate=1.5)


# -- the users' own phrase reading, as a property ---------------------------------------------------------

_NOUNS = sorted(c.name for c in CATALOGUE)
_COLOURS = [
    "red",
    "orange",
    "yellow",
    "green",
    "blue",
    "purple",
    "pink",
    "brown",
    "black",
    "white",
    "grey",
    "gray",
]
_PLACE_WORDS = {
    "": set(),
    "on the left": {"left"},
    "at the back on the right": {"back", "right"},
    "nearest to you": {"front"},
    "in the middle": {"middle"},
    "at the front on the left": {"front", "left"},
}
_RELATION_WORDS = {
    "to the left of": "left",
    "right of": "right",
    "in front of": "front",
    "behind": "behind",
    "next to": "next to",
}


@given(
    noun=st.sampled_from(_NOUNS),
    colour=st.sampled_from(["", *_COLOURS]),
    place=st.sampled_from(sorted(_PLACE_WORDS)),
    relation=st.sampled_from(["", *_RELATION_WORDS, "between"]),
    landmarks=st.lists(
        st.tuples(st.sampled_from(["", *_COLOURS]), st.sampled_from(_NOUNS)), min_size=2, max_size=2
    ),
)
def test_a_phrase_is_split_into_the_parts_it_was_made_of(noun, colour, place, relation, landmarks):
    def named(c: str, n: str) -> str:
        return f"the {c + ' ' if c else ''}{n}"

    text = " ".join(w for w in (named(colour, noun), place) if w)
    if relation == "between":
        text += f" between {named(*landmarks[0])} and {named(*landmarks[1])}"
    elif relation:
        text += f" {relation} {named(*landmarks[0])}"
    phrase = parse_phrase(text)
    grey = {"gray": "grey"}  # the users spell it as the colour survey does
    assert (phrase.noun, phrase.color) == (noun, grey.get(colour, colour) or None), text
    assert set(phrase.places) == _PLACE_WORDS[place], text
    expected_relation = {"": None, "between": "between", **_RELATION_WORDS}[relation]
    assert phrase.relation == expected_relation, text
    for (c, n), landmark in zip(landmarks, phrase.landmarks, strict=False):
        assert (landmark.noun, landmark.color) == (n, grey.get(c, c) or None), text
    assert len(phrase.landmarks) == {"": 0, "between": 2}.get(relation, 1)


# -- only the words: every question the agent asks, read from its text alone -------------------------

_SIDES = {
    "left": "left",
    "right": "right",
    "front": "front",
    "back": "back",
    "behind": "back",
    "far": "back",
    "furthest": "back",
    "nearest": "front",
}
_OPPOSITE = {"left": "right", "right": "left", "front": "behind", "behind": "front"}


def _said_sides(reply: str) -> set[str]:
    return {_SIDES[w] for w in re.findall(rf"\b({'|'.join(_SIDES)})\b", reply.lower())}


def _judged_reply(world: World, t: int, action: Action, reply: str) -> bool | None:
    """Whether a reply is right about the target, by the test's own geometry; None: the test won't judge."""
    names = [o.category.name for o in world.objects]
    kind = "point" if action.kind == "point" else action.question
    said = classify(reply)
    if kind == "is_color":
        return said == ("yes" if world.objects[t].color == action.args["color"] else "no")
    if kind == "what_color":  # a plain namer says the painted colour's own word (the survey spells it grey)
        return world.objects[t].color.replace("gray", "grey") in reply.lower()
    if kind == "is_location":
        places = action.args["location"].split()
        if not set(places) <= set(_SIDES):
            return None
        truths = [_table_truth(world, t, p) for p in places]
        return None if None in truths else said == ("yes" if all(truths) else "no")
    if kind == "where":
        holder = world.objects[t].rests_on
        if holder is not None and re.search(rf"\b(on|in) the {names[world.index(holder)]}\b", reply):
            return True
        sides = _said_sides(reply)
        if re.search(r"\b(of|next to|between|behind) the\b", reply) and "table" not in reply:
            return None  # a relation to a landmark: other tests judge those
        if re.search(r"\bone\b", reply):  # "the leftmost one": among the things of its kind
            if "middle" in reply or len(sides) != 1:  # a diagonal extreme: the test won't judge it
                return None
            return _group_truth(world, t, sides.pop()) is not False
        if not sides and "middle" in reply:  # in the middle: in no side's third
            return all(_table_truth(world, t, s) is not True for s in ("left", "right", "front", "back"))
        return bool(sides) and all(_table_truth(world, t, s) is not False for s in sides)
    if kind in ("where_relative", "is_relative"):
        ref = world.index(action.args["reference"])
        if (
            names.count(names[ref]) != 1
            or ref == t
            or world.objects[t].rests_on
            or world.objects[ref].rests_on
        ):
            return None
        direction, off = dominant_direction(world, t, ref)
        if off > 15:
            return None
        if kind == "where_relative":
            return _said_sides(reply) == {_SIDES[direction]} or "and a bit" in reply
        if action.args["relation"] == direction:
            return said == "yes"
        return said == "no" if action.args["relation"] == _OPPOSITE[direction] else None
    if kind == "do_you_mean":
        asked = world.index(action.target)
        if asked == t:
            return said != "no"
        return None if names[asked] == names[t] else said != "yes"
    if kind == "point":
        return said == ("yes" if world.index(action.target) == t else "no")
    raise AssertionError(f"unexpected question {kind}")


def _scrambled(action: Action, world: World) -> Action:
    """The same words with every structured field changed: kind, target, colour, place, landmark, options."""
    other = world.objects[-1].id if action.target != world.objects[-1].id else world.objects[0].id
    args = {
        "color": "purple",
        "location": "front right",
        "relation": "left",
        "reference": other,
        "options": ["x"],
    }
    question = "what_color" if action.question != "what_color" else "where"
    return replace(action, question=question, target=other, args=args)


def test_users_answer_every_agent_question_from_its_text_alone():
    faithful = replace(BY_NAME["formal"], synonym_rate=0.0, color_names=0)
    judged: dict[str, list[bool]] = {}
    for world in worlds(16, start=300):
        agent = seeask.Agent(world.scene())
        agent.listen("something")
        actions = [agent.ask(i) for i in range(len(agent.questions))]
        for target_id in world.ambiguous_ids[:2]:
            t = world.index(target_id)
            for k, action in enumerate(actions):
                gesture = _pointing_at(world, world.index(action.target)) if action.kind == "point" else None
                a = SimulatedUser(world, target_id, faithful, seed=k, error_rate=0.0, gesture_error=0.0)
                b = SimulatedUser(world, target_id, faithful, seed=k, error_rate=0.0, gesture_error=0.0)
                reply = a.reply(action, gesture)
                assert reply == b.reply(_scrambled(action, world), gesture), action.text
                verdict = _judged_reply(world, t, action, reply)
                if verdict is not None:
                    judged.setdefault(action.question or "point", []).append(verdict)
                    assert verdict, (action.text, world.objects[t], reply)
    kinds = {"what_color", "is_color", "where", "is_location", "where_relative", "is_relative", "do_you_mean"}
    assert set(judged) == kinds | {"point"}
    assert all(len(v) >= 10 for v in judged.values()), {k: len(v) for k, v in judged.items()}


# -- the robot's referring expressions: ranks, landmarks, ordinals, read on a hand-made table ----------


def _table(*things: tuple[str, str, float, float]) -> World:
    """A hand-made world of (id, colour, x, y); the category is the id's prefix ("cup-2": a cup)."""
    objects = [
        TrueObject(oid, CATEGORIES[oid.rsplit("-", 1)[0]], color, (x, y, 0.0), 0.0)
        for oid, color, x, y in things
    ]
    return World(902, tuple(objects))


# a row of four cups across the table, the two on the left at the back, a fork and a plate at the front
_ROW = _table(
    ("cup-1", "red", -0.36, 0.84),
    ("cup-2", "blue", -0.14, 0.78),
    ("cup-3", "red", 0.10, 0.45),
    ("cup-4", "red", 0.34, 0.30),
    ("fork-1", "silver", 0.30, 0.22),
    ("plate-1", "white", -0.30, 0.30),
)


def _answers(world: World, words: str) -> dict[str, str]:
    """How each object's owner answers "Do you mean <words>?": yes | no | other."""
    action = Action("ask", f"Do you mean {words}?", "do_you_mean", world.objects[0].id)
    terse = replace(BY_NAME["terse"], synonym_rate=0.0)
    return {
        o.id: classify(SimulatedUser(world, o.id, terse, seed=3, error_rate=0.0).reply(action))
        for o in world.objects
    }


def _only_yes(world: World, words: str, meant: str) -> None:
    answers = _answers(world, words)
    assert answers[meant] == "yes", (words, answers)
    assert all(a == "no" for oid, a in answers.items() if oid != meant), (words, answers)


@pytest.mark.parametrize(
    ("words", "meant"),
    [
        ("the cup furthest to the left", "cup-1"),
        ("the cup furthest to the right", "cup-4"),
        ("the cup nearest the front", "cup-4"),
        ("the cup furthest back", "cup-1"),
    ],
)
def test_the_cup_furthest_to_a_side_is_the_extreme_of_the_cups(words, meant):
    _only_yes(_ROW, words, meant)


def test_the_middle_cup_is_halfway_along_the_line_the_cups_stand_on():
    row = _table(
        ("cup-1", "red", -0.45, 0.5),
        ("cup-2", "red", -0.35, 0.5),
        ("cup-3", "red", -0.25, 0.45),
        ("cup-4", "red", -0.2, 0.58),
        ("cup-5", "red", 0.45, 0.5),
    )
    _only_yes(row, "the middle cup", "cup-3")  # the third of five, not cup-4 nearest the cups' centre
    column = _table(("cup-1", "red", 0.0, 0.3), ("cup-2", "red", 0.02, 0.55), ("cup-3", "red", -0.01, 0.85))
    _only_yes(column, "the middle cup", "cup-2")
    pair = _table(("cup-1", "red", -0.2, 0.5), ("cup-2", "red", 0.2, 0.5))
    assert "yes" not in _answers(pair, "the middle cup").values()  # two cups have no middle one


def test_the_cup_nearest_a_landmark_of_another_kind():
    _only_yes(_ROW, "the cup nearest the fork", "cup-4")
    _only_yes(_ROW, "the cup closest to the plate", "cup-3")
    # the failing case of the text-only test: the landmark's name is a colour word too
    world = _table(
        ("carrot-1", "orange", -0.25, 0.5),
        ("carrot-2", "orange", 0.25, 0.5),
        ("orange-1", "orange", 0.12, 0.7),
    )
    _only_yes(world, "the carrot nearest the orange", "carrot-2")


def test_the_cup_to_the_left_of_a_landmark():
    world = _table(("cup-1", "red", -0.2, 0.5), ("cup-2", "red", 0.2, 0.5), ("plate-1", "white", 0.0, 0.5))
    _only_yes(world, "the cup to the left of the plate", "cup-1")
    _only_yes(world, "the cup to the right of the plate", "cup-2")


@pytest.mark.parametrize(
    ("words", "meant"),
    [
        ("the second cup from the left", "cup-2"),
        ("the third cup from the left", "cup-3"),
        ("the second cup from the right", "cup-3"),
        ("the second cup from the front", "cup-3"),
    ],
)
def test_an_ordinal_counts_the_cups_from_a_side(words, meant):
    _only_yes(_ROW, words, meant)


@pytest.mark.parametrize(
    ("words", "meant"),
    [
        ("the blue cup furthest to the left", "cup-2"),  # among the blue cups, not all the cups
        ("the red cup furthest back", "cup-1"),
        ("the second red cup from the left", "cup-3"),  # the blue one is not counted
        ("the middle red cup", "cup-3"),
        ("the red cup nearest the fork", "cup-4"),
        ("the cup at the front furthest to the left", "cup-3"),  # of the cups at the front of the table
        ("the cup at the back nearest the fork", "cup-2"),
    ],
)
def test_a_pair_of_attributives_ranks_among_what_the_other_words_name(words, meant):
    _only_yes(_ROW, words, meant)


def test_the_robots_ranks_and_landmarks_are_parsed_apart():
    rank = parse_phrase("the second red cup from the left at the back")
    assert (rank.noun, rank.color, rank.rank, rank.places, rank.relation) == (
        "cup",
        "red",
        ("left", 2),
        ("back",),
        None,
    )
    near = parse_phrase("the bottle nearest the brown pear on the left")
    assert (near.noun, near.places, near.relation) == ("bottle", (), "nearest")
    assert (near.landmarks[0].noun, near.landmarks[0].color, near.landmarks[0].places) == (
        "pear",
        "brown",
        ("left",),
    )
    front = parse_phrase("the cup nearest to the front")  # a side of the table, not a landmark
    assert (front.rank, front.relation, front.landmarks) == (("front", 1), None, ())
    assert parse_phrase("the cup in the middle").rank is None  # a place, read as before
    assert parse_phrase("the middle cup").rank == ("middle", 1)


# -- stacked objects: "the cup on the tray", "the apple in the bowl", "the tray under the mug" ---------


def _stacked_cases(n_worlds: int = 200):
    """(world, resting index, holder index, the look-alike of the two) where the holder's kind is unique."""
    for style in ("easy", "severe"):
        for seed in range(n_worlds):
            world = generate_world(seed, style=style)
            names = [o.category.name for o in world.objects]
            for item_id, holder_id in world.stacked:
                i, h = world.index(item_id), world.index(holder_id)
                over = [  # a crowded world may leave the item over another footprint too: not judged
                    j
                    for j, o in enumerate(world.objects)
                    if j not in (i, h)
                    and np.linalg.norm(xy(world, i) - xy(world, j)) < 0.5 * max(o.category.size[:2])
                ]
                if over:
                    continue
                if names.count(names[i]) > 1 and names.count(names[h]) == 1:
                    yield world, i, h, i
                elif names.count(names[h]) > 1 and names.count(names[i]) == 1:
                    yield world, i, h, h


def test_users_say_what_a_look_alike_rests_on_or_holds():
    describer = replace(BY_NAME["describer"], synonym_rate=0.0)
    cases = list(_stacked_cases())
    assert len(cases) >= 40
    for k, (world, i, h, alike) in enumerate(cases):
        item, holder = world.objects[i].category.name, world.objects[h].category.name
        said = rf"\b(on|in) the ([a-z]+ )?{holder}\b" if alike == i else rf"\bunder the ([a-z]+ )?{item}\b"
        user = SimulatedUser(world, world.objects[alike].id, describer, seed=k, error_rate=0.0)
        where = user.reply(Action("ask", "Where is it on the table?"))
        assert re.search(said, where), (where, world.stacked)
        other = next(
            j
            for j, o in enumerate(world.objects)
            if j != alike and o.category == world.objects[alike].category
        )
        no = user.reply(
            Action(
                "ask", f"Do you mean the {world.objects[other].color} {world.objects[other].category.name}?"
            )
        )
        if world.objects[other].color != world.objects[alike].color:  # the words name the other one alone
            assert classify(no) == "no" and (re.search(said, no) or "the other one" in no), no
        if alike == i:
            relative = user.reply(Action("ask", f"Where is it relative to the {holder}?"))
            assert re.search(rf"\b(on|in) (it|the {holder})\b", relative), relative
            assert not _said_sides(relative), relative


def test_users_understand_the_robot_naming_a_resting_object():
    asked = 0
    for k, (world, i, h, alike) in enumerate(_stacked_cases()):
        item, holder = world.objects[i].category.name, world.objects[h].category.name
        word = "in" if holder == "bowl" else "on"
        question = (
            f"Do you mean the {item} {word} the {holder}?"
            if alike == i
            else f"Do you mean the {holder} under the {item}?"
        )
        for j, o in enumerate(world.objects):
            if o.category != world.objects[alike].category:
                continue
            user = SimulatedUser(world, o.id, BY_NAME["formal"], seed=k, error_rate=0.0)
            reply = user.reply(Action("ask", question))
            asked += 1
            assert classify(reply) == ("yes" if j == alike else "no"), (question, o.id, reply)
    assert asked >= 100
