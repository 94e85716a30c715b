"""`seeask bench colour-words`: does the agent understand the colour words the simulated users say?

The users name colours with the XKCD colour survey's names (``seeask.sim.users.user_colors``): for each
colour the renderer paints, its basic term and the survey names nearest to it, as many as the
finest-naming profile chooses among. Each such word meets the agent on a table of one cup per painted
colour, twice: as the answer to "What colour is it?" ("it's <word>", after the instruction "the cup"),
and inside an instruction ("the <word> cup"). The word is read right when the agent's belief then peaks
on the cup painted that colour; a belief left flat means the agent took no colour from it.

Each word also has the share of the protocol's users who would say it of that colour (the people-like
profiles rotate evenly; a profile choosing among k names says each with probability 1/k; a profile that
puts no name to the colour is left out), so the report
gives both the share of distinct words read right and the share of colour answers, as said, read right.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from seeask.agent import Agent
from seeask.errors import AnswerError, InstructionError
from seeask.scene import Scene
from seeask.sim.users.user_colors import nearest_names, seen_basic
from seeask.sim.users.user_profiles import PROFILES
from seeask.sim.world.catalogue import CATALOGUE
from seeask.sim.world.tabletop import paint
from seeask.vocabulary import COLOR_RGB

PEOPLE = [p for p in PROFILES if not p.literal]
FLAT = 1.01  # a belief whose largest value is within this factor of its smallest took no colour


@dataclass(frozen=True)
class WordReading:
    painted: str  # the colour the cup is painted (the catalogue's name)
    word: str  # what a user says of it
    said_share: float  # share of the protocol's users who say this word of this colour
    answer: str | None  # the colour the agent took from "it's <word>"; None: none
    instruction: str | None  # the colour it took from "the <word> cup"; None: none

    @property
    def answer_right(self) -> bool:
        return self.answer == self.painted

    @property
    def instruction_right(self) -> bool:
        return self.instruction == self.painted


def painted_colours() -> list[str]:
    """The colours the world's catalogue paints objects with, in the agent's order."""
    used = {c for category in CATALOGUE for c in category.colors}
    return [c for c in COLOR_RGB if c in used]


def spoken_words(painted: str) -> dict[str, float]:
    """The words the protocol's users say of a painted colour, with the share of users saying each."""
    rgb = paint(painted)
    naming = [p for p in PEOPLE if seen_basic(rgb) not in p.unnamed_colors]  # others say "I can't tell"
    shares: dict[str, float] = {}
    for profile in naming:
        k = profile.color_names
        words = nearest_names(rgb, k) if k else (seen_basic(rgb),)
        for word in words:
            shares[word] = shares.get(word, 0.0) + 1.0 / (len(words) * len(naming))
    return shares


def _table(colours: list[str]) -> Scene:
    width = 640 / len(colours)
    return Scene.from_dict(
        {
            "image": {"width": 640, "height": 480},
            "objects": [
                {
                    "id": f"cup-{c}",
                    "label": "cup",
                    "box": [k * width + 4, 200, (k + 1) * width - 4, 280],
                    "attributes": {"color": c},
                }
                for k, c in enumerate(colours)
            ],
        }
    )


def _peak(belief: np.ndarray, colours: list[str]) -> str | None:
    return None if belief.max() <= FLAT * belief.min() else colours[int(np.argmax(belief))]


def read_words(words: dict[str, dict[str, float]] | None = None) -> list[WordReading]:
    """The agent's reading of each word (``words[painted][word]`` = the share saying it; default: every
    painted colour's ``spoken_words``)."""
    colours = painted_colours()
    words = words if words is not None else {c: spoken_words(c) for c in colours}
    agent = Agent(_table(colours))
    agent.listen("the cup")
    what_colour = next(i for i, q in enumerate(agent.questions) if q.kind == "what_color")
    out = []
    for painted, said in words.items():
        for word, share in said.items():
            agent.listen("the cup")
            agent.ask(what_colour)
            try:
                agent.observe(f"it's {word}")
                answer = _peak(agent.belief_vector, colours)
            except AnswerError:
                answer = None
            try:
                agent.listen(f"the {word} cup")
                instruction = _peak(agent.belief_vector, colours)
            except InstructionError:
                instruction = None
            out.append(WordReading(painted, word, share, answer, instruction))
    return out


def summary(readings: list[WordReading]) -> dict:
    """Shares read right: of distinct (colour, word) pairs, and of colour words as the users say them."""
    said = np.array([r.said_share for r in readings])
    out: dict = {"pairs": len(readings), "colours": len({r.painted for r in readings})}
    for place in ("answer", "instruction"):
        right = np.array([getattr(r, f"{place}_right") for r in readings])
        out[place] = {
            "distinct_words_right": float(right.mean()),
            "as_said_right": float((said * right).sum() / said.sum()),
        }
    return out


def markdown(readings: list[WordReading], command: str) -> str:
    s = summary(readings)
    lines = [
        f"<!-- generated by `{command}` -->",
        f"{s['pairs']} (colour, word) pairs over {s['colours']} painted colours. Read right: "
        f'as an answer to "What colour is it?" {100 * s["answer"]["distinct_words_right"]:.1f}% of the '
        f"words ({100 * s['answer']['as_said_right']:.1f}% of colour answers as the users say them); in an "
        f"instruction {100 * s['instruction']['distinct_words_right']:.1f}% "
        f"({100 * s['instruction']['as_said_right']:.1f}%).",
        "",
        "| painted | word | share of users saying it | agent's colour from the answer "
        "| from the instruction |",
        "|---|---|---:|---|---|",
    ]
    for r in sorted(readings, key=lambda r: (r.painted, -r.said_share, r.word)):
        lines.append(
            f"| {r.painted} | {r.word} | {100 * r.said_share:.0f}% | {_verdict(r.answer, r.painted)} "
            f"| {_verdict(r.instruction, r.painted)} |"
        )
    return "\n".join(lines) + "\n"


def _verdict(read: str | None, painted: str) -> str:
    if read == painted:
        return read
    return "**none**" if read is None else f"**{read}**"


def to_json(readings: list[WordReading], command: str) -> dict:
    return {
        "command": command,
        "summary": summary(readings),
        "readings": [{**asdict(r), "answer_right": r.answer_right} for r in readings],
    }
