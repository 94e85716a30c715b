"""How the simulated people talk: one profile per kind of person, from terse to chatty to careless.

Profiles set how people talk: terse or chatty, synonyms and typos, fillers ("uh, yes"), descriptions
without a yes or no, "I don't know" on a boundary or for a colour they would not name, off-topic
remarks, wrong answers at a rate, how finely they name colours (basic words, or the XKCD survey's names:
"scarlet", "battleship grey"), and whether they say "which one?" to a gesture they cannot place. The
"literal" profile speaks with the old users' templates (and is truthful), so results with the old
phrasing and the new can be compared.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class UserProfile:
    name: str
    verbosity: float  # probability of adding a description to a "no" or a "which one?"
    style: str  # "terse" | "casual" | "formal"
    unsure_rate: float = 0.0  # "I'm not sure" to an open question about the target
    error_rate: float = 0.0  # a wrong yes/no or a wrong option
    prefers: tuple[str, ...] = ("color", "location", "relation")  # how they like to describe things
    synonym_rate: float = 0.0  # "soda" for a can, "notepad" for a book
    hypernym_rate: float = 0.0  # "something to eat", in an instruction that names only the kind
    typo_rate: float = 0.0  # a slip in a typed noun ("scisors")
    filler_rate: float = 0.0  # "uh, yes", "well, no"
    bare_rate: float = 0.0  # a description instead of a "no" ("it's the red one")
    off_topic_rate: float = 0.0  # a remark that answers nothing
    frame: str = "table"  # "Is it on the left?": of the table, or among the things of its kind ("group")
    unnamed_colors: tuple[str, ...] = ()  # basic colours they would not put a name to
    color_names: int = 0  # 0: basic colour words; k: one of the k survey names nearest the seen colour
    gesture_doubt: float = 0.6  # "which one?" when a gesture's error cone holds the target and another
    literal: bool = False  # the old users' templates, nothing else


PROFILES: tuple[UserProfile, ...] = (
    UserProfile("terse", 0.0, "terse", synonym_rate=0.1),
    UserProfile(
        "casual",
        0.3,
        "casual",
        synonym_rate=0.2,
        typo_rate=0.05,
        filler_rate=0.2,
        frame="group",
        color_names=3,
    ),
    UserProfile("formal", 0.3, "formal", synonym_rate=0.1, color_names=1),
    UserProfile(
        "chatty",
        0.8,
        "casual",
        synonym_rate=0.3,
        hypernym_rate=0.3,
        filler_rate=0.4,
        bare_rate=0.2,
        off_topic_rate=0.03,
        frame="group",
        color_names=5,
    ),
    UserProfile(
        "describer",
        1.0,
        "formal",
        prefers=("relation", "location", "color"),
        bare_rate=0.4,
        color_names=1,
        gesture_doubt=0.8,
    ),
    UserProfile(
        "colour-minded",
        0.5,
        "casual",
        prefers=("color", "relation", "location"),
        synonym_rate=0.2,
        color_names=5,
    ),
    UserProfile("place-minded", 0.5, "terse", prefers=("location", "relation", "color")),
    UserProfile(
        "hesitant",
        0.2,
        "casual",
        unsure_rate=0.15,
        filler_rate=0.5,
        unnamed_colors=("beige", "grey", "silver"),
        gesture_doubt=0.9,
    ),
    UserProfile("hurried", 0.1, "terse", error_rate=0.03, typo_rate=0.15, frame="group", gesture_doubt=0.3),
    UserProfile(
        "careless",
        0.4,
        "casual",
        error_rate=0.08,
        synonym_rate=0.3,
        hypernym_rate=0.2,
        typo_rate=0.1,
        off_topic_rate=0.05,
        frame="group",
        color_names=3,
        gesture_doubt=0.3,
    ),
    UserProfile("literal", 0.3, "casual", literal=True),
)
