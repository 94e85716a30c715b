"""A truthful user who understands the robot from its words alone, answering from ground truth.

It reads the scene's annotations (labels, colours, boxes) and the robot's sentence, never the Action's ids
(except the object pointed at, which a person sees) nor the agent's belief, and shares no code with the
agent's parser or grounding: its reading of a phrase is its own (label, colour and place words; "furthest
to the left" picks among the objects the phrase names, as people mean it), its places are image thirds of
box centres, and its directions the dominant axis between two box centres.
A phrase it cannot pin down to one object gets "which one?", and then "I'm not sure".
"""

from __future__ import annotations

import re

import seeask

COLOUR_WORDS = {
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
    "gray",
    "grey",
    "beige",
    "silver",
}
ROW_OF = {"back": 0, "front": 2}
COL_OF = {"left": 0, "right": 2}
ROWS = ("at the back", "in the middle", "at the front")
COLS = ("on the left", "in the middle", "on the right")
SAID_DIRECTION = {
    "to the left of": "left",
    "to the right of": "right",
    "in front of": "front",
    "behind": "behind",
}
SAY_DIRECTION = {v: f"{k} it" for k, v in SAID_DIRECTION.items()}


class SpokenUser:
    def __init__(self, scene: seeask.Scene, target: str):
        self.scene = scene
        self.target = scene.index(target)
        self.asked_which: set[str] = set()

    # -- ground truth ---------------------------------------------------------------------------------

    def colour(self, i: int) -> str:
        c = self.scene.objects[i].attributes["color"]
        return max(c, key=c.get) if isinstance(c, dict) else c

    def centre(self, i: int) -> tuple[float, float]:
        x0, y0, x1, y1 = self.scene.objects[i].box
        return (x0 + x1) / 2, (y0 + y1) / 2  # image y grows towards the front

    def cell(self, i: int) -> tuple[int, int]:
        x0, y0, x1, y1 = self.scene.objects[i].box
        w, h = self.scene.image_size
        return min(int((y0 + y1) / 2 / (h / 3)), 2), min(int((x0 + x1) / 2 / (w / 3)), 2)

    def direction(self, i: int, landmark: int) -> str:
        (ax0, ay0, ax1, ay1), (bx0, by0, bx1, by1) = (
            self.scene.objects[i].box,
            self.scene.objects[landmark].box,
        )
        dx, dy = (ax0 + ax1 - bx0 - bx1) / 2, (ay0 + ay1 - by0 - by1) / 2  # image y grows towards the front
        if abs(dx) >= abs(dy):
            return "right" if dx > 0 else "left"
        return "front" if dy > 0 else "behind"

    def place_fits(self, i: int, words: set[str]) -> bool:
        row, col = self.cell(i)
        rows = {ROW_OF[w] for w in words if w in ROW_OF}
        cols = {COL_OF[w] for w in words if w in COL_OF}
        if words & {"middle", "centre", "center"}:
            if not rows and not cols:
                rows, cols = {1}, {1}  # "in the middle": the centre cell
            elif not rows:
                rows = {1}  # "on the left in the middle"
            elif not cols:
                cols = {1}  # "at the back in the middle"
        return (not rows or row in rows) and (not cols or col in cols)

    # -- reading the robot's words ----------------------------------------------------------------------

    def resolve(self, phrase: str) -> int | None:
        """The one object the phrase names, by its label, colour and place words, its rank among the
        objects it names ("the middle cup", "the second cup from the left") or a landmark ("the cup
        nearest the fork", "the cup to the left of the fork"); None when not one."""
        lowered = phrase.lower()
        first = lowered.split(",")[0]  # "..., the one at the front on the left": a rephrasing's help
        m = re.search(
            r" (nearest(?: to)?|to the left of|to the right of|in front of|behind) (the .+)$", first
        )
        if m and m.group(1).startswith("nearest") and m.group(2).split()[1:2] in (["front"], ["back"]):
            m = None  # "nearest the front" is a place, not a landmark
        if m:
            landmark = self.resolve(m.group(2))
            named = self._named(first[: m.start()])
            if landmark is not None and named and m.group(1).startswith("nearest"):
                lx, ly = self.centre(landmark)
                return min(named, key=lambda i: (self.centre(i)[0] - lx) ** 2 + (self.centre(i)[1] - ly) ** 2)
            if landmark is not None:
                way = SAID_DIRECTION[m.group(1)]
                fits = [i for i in named if i != landmark and self.direction(i, landmark) == way]
                if len(fits) == 1:
                    return fits[0]
        return self._resolve_plain(lowered)

    def _named(self, phrase: str) -> list[int]:
        """The objects whose label and colour the words name."""
        words = set(re.findall(r"[a-z]+", phrase))
        named = [i for i, o in enumerate(self.scene.objects) if set(o.name.split()) <= words]
        colours = words & COLOUR_WORDS
        if colours:
            named = [
                i for i in named if self.colour(i) in colours | ({"gray"} if "grey" in colours else set())
            ]
        return named

    def _resolve_plain(self, phrase: str) -> int | None:
        words = set(re.findall(r"[a-z]+", phrase.lower()))
        named = self._named(phrase)
        counted = re.search(r"\b(second|third|fourth) .*from the (left|right|front|back)", phrase)
        if len(named) > 1 and counted:
            way = counted.group(2)
            sign = {"left": 1, "right": -1, "front": -1, "back": 1}[way]
            axis = 0 if way in ("left", "right") else 1
            order = sorted(named, key=lambda i: sign * self.centre(i)[axis])
            rank = ("second", "third", "fourth").index(counted.group(1)) + 1
            return order[rank] if rank < len(order) else None
        if len(named) >= 3 and len(named) % 2 == 1 and re.search(r"\bthe middle\b", phrase):
            xs, ys = zip(*(self.centre(i) for i in named), strict=True)
            axis = 0 if max(xs) - min(xs) >= max(ys) - min(ys) else 1
            return sorted(named, key=lambda i: self.centre(i)[axis])[len(named) // 2]
        extreme = re.search(
            r"(?:furthest|nearest) (?:to )?the (left|right|front)|furthest back", phrase.lower()
        )
        if len(named) > 1 and extreme:  # among the objects named, as people mean "the left one"
            way = extreme.group(1) or "back"
            sign = {"left": -1, "right": 1, "front": 1, "back": -1}[way]
            axis = 0 if way in ("left", "right") else 1
            return max(named, key=lambda i: sign * self.centre(i)[axis])
        if len(named) > 1:
            named = [i for i in named if self.place_fits(i, words)]
        return named[0] if len(named) == 1 else None

    def reply(self, action: seeask.Action) -> str:
        sentence = next(s for s in re.findall(r"[^.?]*\?", action.text) if s.strip()).strip().lower()
        if action.kind == "point":
            return "yes" if self.scene.index(action.target) == self.target else "no"
        if sentence.startswith("what colo"):
            return f"it's {self.colour(self.target)}"
        if sentence.startswith("where is it on the table"):
            row, col = self.cell(self.target)
            return "in the middle" if (row, col) == (1, 1) else f"{ROWS[row]} {COLS[col]}"
        m = re.match(r"where is it relative to (.+?)[?:]", sentence)
        if m:
            landmark = self.resolve(m.group(1))
            if landmark is None:
                return self._which(sentence)
            return (
                "it is that one"
                if landmark == self.target
                else SAY_DIRECTION[self.direction(self.target, landmark)]
            )
        m = re.match(r"is it (to the left of|to the right of|in front of|behind) (.+?)\?", sentence)
        if m:
            landmark = self.resolve(m.group(2))
            if landmark is None:
                return self._which(sentence)
            return "yes" if self.direction(self.target, landmark) == SAID_DIRECTION[m.group(1)] else "no"
        m = re.match(r"do you mean (.+?)\?", sentence)
        if m:
            meant = self.resolve(m.group(1))
            if meant is None:
                return self._which(sentence)
            return "yes" if meant == self.target else "no"
        m = re.match(r"is it (\w+)\?", sentence)
        if m and m.group(1) in COLOUR_WORDS:
            return "yes" if self.colour(self.target) == m.group(1) else "no"
        m = re.match(r"is it (.+?)\?", sentence)
        if m:
            return "yes" if self.place_fits(self.target, set(m.group(1).split())) else "no"
        raise AssertionError(f"the spoken user cannot read {action.text!r}")

    def _which(self, sentence: str) -> str:
        """A person asks once which object is meant, then gives up on the question."""
        key = sentence.split(",")[0]
        if key in self.asked_which:
            return "I'm not sure"
        self.asked_which.add(key)
        return "which one?"


def ask_matching(agent: seeask.Agent, kind: str, **fields) -> seeask.Action:
    """Ask the first question of ``kind`` whose fields match (an outside policy's choice)."""
    index = next(
        i
        for i, q in enumerate(agent.questions)
        if q.kind == kind and all(getattr(q, k) == v for k, v in fields.items())
    )
    return agent.ask(index)


def finish_dialogue(agent: seeask.Agent, action: seeask.Action, user: SpokenUser, limit: int = 20):
    """Answer until the robot grasps; returns (grasped id, transcript of (robot, user) turns)."""
    transcript = []
    for _ in range(limit):
        if action.kind == "grasp":
            return action.target, transcript
        reply = user.reply(action)
        transcript.append((action.text, reply))
        action = agent.answer(reply)
    raise AssertionError(f"no grasp after {limit} turns: {transcript}")
