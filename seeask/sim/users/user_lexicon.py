"""The simulated users' own vocabulary: what they call things, and what they take the robot's words to mean.

Kept apart from the agent's vocabulary on purpose: a person does not share the robot's word lists. A word
the robot says ("cup", "sports ball") is heard as a set of catalogue categories with how well the word
suits each (a person accepts "cup" for a mug, reluctantly); a user names things by the catalogue name, a
synonym ("soda" for a can), or a hypernym ("something to eat"). Their colour words are ``user_colors``.
"""

from __future__ import annotations

import numpy as np

from seeask.sim.world.catalogue import CATALOGUE

# what a person may call a category, besides its catalogue name
SYNONYMS: dict[str, tuple[str, ...]] = {
    "cup": ("tumbler",),
    "mug": ("coffee mug",),
    "plate": ("dish",),
    "can": ("soda", "soda can", "tin"),
    "wine glass": ("glass",),
    "donut": ("doughnut",),
    "marker": ("felt pen", "pen"),
    "book": ("notepad", "notebook"),
    "cell phone": ("phone", "mobile"),
    "remote": ("remote control", "clicker"),
    "computer mouse": ("mouse",),
    "toy car": ("little car",),
    "teddy bear": ("teddy", "stuffed animal"),
    "box": ("carton",),
}

# broader words: a user says them only when nothing else on the table fits them too
HYPERNYMS: dict[str, tuple[str, ...]] = {
    "something to eat": ("apple", "banana", "orange", "lemon", "pear", "carrot", "donut"),
    "some fruit": ("apple", "banana", "orange", "lemon", "pear"),
    "something to drink from": ("cup", "mug", "wine glass"),
    "a piece of cutlery": ("spoon", "fork", "knife"),
    "a toy": ("toy car", "ball", "teddy bear"),
}

# words a robot (a detector's label set) may use, heard as categories with how well they fit
HEARD_AS: dict[str, dict[str, float]] = {
    "cup": {"cup": 1.0, "mug": 0.5, "wine glass": 0.3},
    "mug": {"mug": 1.0, "cup": 0.5},
    "glass": {"wine glass": 1.0, "cup": 0.3},
    "sports ball": {"ball": 1.0},
    "mouse": {"computer mouse": 1.0},
    "phone": {"cell phone": 1.0},
    "teddy": {"teddy bear": 1.0},
    "doughnut": {"donut": 1.0},
    "pen": {"marker": 0.8},
    "notebook": {"book": 0.8},
    "dish": {"plate": 0.9, "bowl": 0.4},
    "bowl": {"bowl": 1.0, "plate": 0.2},
    "plate": {"plate": 1.0, "bowl": 0.2},
    "fruit": {c: 0.8 for c in HYPERNYMS["some fruit"]},
}


def heard_categories(word: str, categories: list[str]) -> np.ndarray:
    """How well a noun the robot said suits each of the given catalogue categories (0 to 1)."""
    out = np.zeros(len(categories))
    for i, name in enumerate(categories):
        if word == name or word in SYNONYMS.get(name, ()):
            out[i] = 1.0
        elif word in HEARD_AS:
            out[i] = HEARD_AS[word].get(name, 0.0)
        elif word + "s" == name or word == name + "s":  # "scissor", "forks"
            out[i] = 1.0
    return out


def nouns() -> list[str]:
    """Every noun a user recognises, longest first (so "wine glass" wins over "glass")."""
    words = {c.name for c in CATALOGUE} | set(HEARD_AS)
    for syn in SYNONYMS.values():
        words |= set(syn)
    return sorted(words, key=lambda w: (-len(w), w))


def typo(word: str, rng: np.random.Generator) -> str:
    """A plausible slip of the keyboard in a word of five letters or more ("scisors", "banaan")."""
    letters = list(word)
    inner = [i for i in range(1, len(letters) - 1) if letters[i].isalpha() and letters[i + 1].isalpha()]
    if len(word) < 5 or not inner:
        return word
    doubled = [i for i in inner if letters[i] == letters[i + 1]]
    if doubled and rng.random() < 0.5:  # "scissors" -> "scisors"
        i = doubled[int(rng.integers(len(doubled)))]
        return word[:i] + word[i + 1 :]
    i = inner[int(rng.integers(len(inner)))]
    if rng.random() < 0.5:  # swapped neighbours
        letters[i], letters[i + 1] = letters[i + 1], letters[i]
        out = "".join(letters)
    else:  # a dropped letter
        out = word[:i] + word[i + 1 :]
    return out if out != word else word[:i] + word[i + 1 :]
