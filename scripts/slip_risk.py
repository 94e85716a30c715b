"""How often a slip of a household name would be read as a colour or direction word by the parser.

Every one-letter slip (a letter dropped, two neighbours swapped, a letter changed) of every one-word
household name that is not itself English is passed to three respelling rules: any one edit; only a
dropped letter or a swap (the rule ``seeask.language.expression`` uses anywhere); and that or a changed
letter of a colour word of 5 letters or more (the rule it uses before a noun, "the grean cup"). A slip
counts against a rule when the rule reads it as exactly one closed word (a colour or a direction) other
than the name itself ("eray" for tray read as gray). The numbers are docs/text-matching.md's; run it as

    PYTHONPATH=$PWD python3 scripts/slip_risk.py
"""

from __future__ import annotations

from seeask.language.expression import CLOSED_WORDS
from seeask.language.spelling import is_changed_colour, is_dropped_or_swapped, is_english, is_slip
from seeask.vocabulary import HOUSEHOLD_OBJECTS, canonical_color


def dropped_swapped_or_colour_changed(slip: str, word: str) -> bool:
    """The parser's rule before a noun: a dropped letter or swap, or a changed letter of a long colour."""
    return is_dropped_or_swapped(slip, word) or (
        canonical_color(word) is not None and is_changed_colour(slip, word)
    )


RULES = {
    "any one edit": is_slip,
    "dropped letter or swap": is_dropped_or_swapped,
    "and, before a noun, a changed letter of a colour of 5+ letters": dropped_swapped_or_colour_changed,
}


def slips(name: str) -> set[str]:
    out = set()
    for i in range(len(name)):
        out.add(name[:i] + name[i + 1 :])
        if i + 1 < len(name):
            out.add(name[:i] + name[i + 1] + name[i] + name[i + 2 :])
        out.update(name[:i] + c + name[i + 1 :] for c in "abcdefghijklmnopqrstuvwxyz")
    return out - {name}


def main() -> None:
    misread = {rule: [] for rule in RULES}
    total = 0
    for name in (n for n in HOUSEHOLD_OBJECTS if " " not in n):
        for slip in sorted(s for s in slips(name) if not is_english(s)):
            total += 1
            for rule, test in RULES.items():
                meant = [w for w in CLOSED_WORDS if test(slip, w)]
                if len({canonical_color(w) or w for w in meant}) == 1 and meant[0] != name:
                    misread[rule].append(f"{slip} ({name}) -> {meant[0]}")
    print(f"{total} one-letter slips of one-word household names that are not English")
    for rule, found in misread.items():
        print(f"{rule}: {len(found)} read as another closed word, e.g. {', '.join(found[:6])}")


if __name__ == "__main__":
    main()
