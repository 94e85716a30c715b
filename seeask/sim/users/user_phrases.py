"""What the simulated people say: their words for yes and no, for places and directions, and instructions.

The old users' templates, spoken word for word by the "literal" profile, are kept beside the new ones.
"""

from __future__ import annotations

import numpy as np

YES = {
    "terse": ["yes", "yep", "y"],
    "casual": ["yeah", "yep, that one", "yes that one", "that's right"],
    "formal": ["yes", "yes, that is the one", "that's correct", "correct"],
}
NO = {
    "terse": ["no", "nope"],
    "casual": ["nope", "no", "nah"],
    "formal": ["no", "no, it is not", "that's not it"],
}
FILLERS = ["uh, ", "um, ", "well, ", "hmm, "]
UNSURE = ["I'm not sure", "hmm, I don't know", "not sure"]
CANNOT_TELL = ["I don't know", "hard to say", "I can't tell"]
NOT_THERE = ["I don't see that", "I don't see {p} on the table", "there's no {n} here"]
WHICH = ["which one?", "which {n}?", "I'm not sure which one you mean", "there are several, which one?"]
LITERAL_WHICH = ["I'm not sure", "I don't know which one you mean"]  # the old users' words for it
OFF_TOPIC = ["sorry, what was the question?", "can you hurry up a bit?", "hold on, my phone is ringing"]
COLOR_ANSWERS = ["{c}", "it's {c}", "the {c} one", "{c}, I think", "it is {c}"]
SAID_DIRECTION = {
    "left": ["to the left of {x}", "left of {x}", "on the left of {x}"],
    "right": ["to the right of {x}", "right of {x}", "on the right of {x}"],
    "front": ["in front of {x}", "in front of {x}, closer to you"],
    "behind": ["behind {x}", "behind {x}, further from you"],
}
TABLE_PLACES = {  # where on the real table, in a person's words
    "left": ["on the left side of the table", "on the left of the table"],
    "right": ["on the right side of the table", "on the right of the table"],
    "front": ["near the front edge", "at the front of the table"],
    "back": ["at the back of the table", "near the far edge"],
    "middle": ["in the middle of the table"],
}
GROUP_PLACES = {  # where among the things of its kind
    ("left",): ["the one on the left", "the leftmost one", "the left one"],
    ("right",): ["the one on the right", "the rightmost one", "the right one"],
    ("front",): ["the one nearest to you", "the front one", "the one at the front"],
    ("back",): ["the one at the back", "the one furthest from you", "the back one"],
    ("back", "left"): ["the one at the back on the left"],
    ("back", "right"): ["the one at the back on the right"],
    ("front", "left"): ["the one at the front on the left"],
    ("front", "right"): ["the one at the front on the right"],
    ("middle",): ["the one in the middle", "the middle one"],
}
ITSELF_ANSWERS = ["that's the one", "it is that one", "yes, that one itself"]

# the old users' phrasing, spoken word for word by the "literal" profile
LITERAL_RELATION = {
    "left": "to the left of {x}",
    "right": "to the right of {x}",
    "front": "in front of {x}",
    "behind": "behind {x}",
}
LITERAL_CELLS = {
    "back left": ["back left", "at the back on the left", "far left corner"],
    "back centre": ["at the back in the middle", "back, in the middle"],
    "back right": ["back right", "at the back on the right", "far right corner"],
    "middle left": ["on the left", "left side, in the middle"],
    "centre": ["in the middle", "in the centre of the table"],
    "middle right": ["on the right", "right side, in the middle"],
    "front left": ["front left", "at the front on the left", "near me on the left"],
    "front centre": ["at the front in the middle", "front, in the middle"],
    "front right": ["front right", "at the front on the right", "near me on the right"],
}
LITERAL_INSTRUCTIONS = [
    "give me {p}",
    "pick up {p}",
    "can you hand me {p}",
    "{p}, please",
    "I want {p}",
    "could you pass me {p}",
]
INSTRUCTIONS = [*LITERAL_INSTRUCTIONS, "um, get me {p}", "I need {p}", "grab {p} for me", "{p}"]


def pick(rng: np.random.Generator, options: list):
    """One of ``options``, drawn from the person's own random stream."""
    return options[int(rng.integers(len(options)))]
