"""Text matchers side by side on a labelled suite of (what a person says, an object's label) pairs.

Each pair says whether the person's noun names that kind of object ("tumbler" / glass: yes; "wrench" /
screwdriver: no, a near kind; "stapler" / cup: no). A matcher calls a pair the same kind when its
similarity reaches the scorer's SAME_KIND (0.6, on MiniLM's cosine scale). The table it prints is
docs/text-matching.md's; run it as

    PYTHONPATH=$PWD python3 scripts/text_matching_bench.py [--errors]

The pairs were written for this bench, not taken from the tests or the issue's held-out photos.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable

import numpy as np
from rapidfuzz import fuzz

from seeask.language.embeddings import default_embedder
from seeask.language.nouns import NounMatcher, tokens
from seeask.perception.simulated import SAME_KIND
from seeask.vocabulary import NOUN_SYNONYMS

SAME, NOT = True, False
PAIRS: dict[str, list[tuple[str, str, bool]]] = {
    "synonym": [
        ("notepad", "notebook", SAME),
        ("TV remote", "remote control", SAME),
        ("remote", "remote control", SAME),
        ("stuffed animal", "teddy bear", SAME),
        ("teddy", "teddy bear", SAME),
        ("soda", "can", SAME),
        ("tin", "can", SAME),
        ("tumbler", "glass", SAME),
        ("drinking glass", "glass", SAME),
        ("bin", "basket", SAME),
        ("spanner", "wrench", SAME),
        ("cellphone", "phone", SAME),
        ("mobile phone", "phone", SAME),
        ("cell phone", "smartphone", SAME),
        ("sofa cushion", "pillow", SAME),
        ("beaker", "glass", SAME),
        ("skillet", "frying pan", SAME),
        ("frypan", "frying pan", SAME),
        ("shades", "sunglasses", SAME),
        ("spectacles", "glasses", SAME),
        ("mobile", "phone", SAME),
        ("handset", "phone", SAME),
        ("clicker", "remote control", SAME),
        ("tote", "bag", SAME),
        ("rucksack", "backpack", SAME),
        ("knapsack", "backpack", SAME),
        ("carafe", "jug", SAME),
        ("mouse", "computer mouse", SAME),
        ("aubergine", "eggplant", SAME),
        ("courgette", "cucumber", NOT),
        ("pop can", "soda can", SAME),
        ("sticky note", "sticky notes", SAME),
    ],
    "hypernym": [
        ("fruit", "apple", SAME),
        ("fruit", "banana", SAME),
        ("tool", "hammer", SAME),
        ("container", "jar", SAME),
        ("vessel", "bowl", SAME),
        ("utensil", "spoon", SAME),
        ("cutlery", "fork", SAME),
        ("book", "notebook", SAME),
        ("toy", "teddy bear", SAME),
        ("drink", "bottle", SAME),
        ("vegetable", "carrot", SAME),
        ("glass", "wine glass", SAME),
        ("bottle", "water bottle", SAME),
        ("ball", "tennis ball", SAME),
        ("cup", "teacup", SAME),
        ("pan", "frying pan", SAME),
        ("box", "cereal box", SAME),
        ("bag", "paper bag", SAME),
    ],
    "typo": [
        ("scisors", "scissors", SAME),
        ("botle", "bottle", SAME),
        ("bananna", "banana", SAME),
        ("noteboook", "notebook", SAME),
        ("carot", "carrot", SAME),
        ("spon", "spoon", SAME),
        ("mugg", "mug", SAME),
        ("staplr", "stapler", SAME),
        ("screwdiver", "screwdriver", SAME),
        ("hamer", "hammer", SAME),
        ("tomatoe", "tomato", SAME),
        ("pinapple", "pineapple", SAME),
        ("strawbery", "strawberry", SAME),
        ("keybord", "keyboard", SAME),
        ("calculater", "calculator", SAME),
        ("toothbrish", "toothbrush", SAME),
        ("sissors", "scissors", SAME),
        ("lemmon", "lemon", SAME),
        ("cofee mug", "mug", SAME),
        ("watter bottle", "bottle", SAME),
    ],
    "plural": [
        ("mugs", "mug", SAME),
        ("cups", "cup", SAME),
        ("knives", "knife", SAME),
        ("glasses", "glass", SAME),
        ("boxes", "box", SAME),
        ("strawberries", "strawberry", SAME),
        ("bananas", "banana", SAME),
        ("dishes", "dish", SAME),
        ("batteries", "battery", SAME),
        ("tomatoes", "tomato", SAME),
        ("brushes", "brush", SAME),
        ("markers", "marker", SAME),
    ],
    "compound": [
        ("coffee mug", "mug", SAME),
        ("water bottle", "bottle", SAME),
        ("soup bowl", "bowl", SAME),
        ("dinner plate", "plate", SAME),
        ("kitchen knife", "knife", SAME),
        ("soup spoon", "spoon", SAME),
        ("plastic cup", "cup", SAME),
        ("tea cup", "teacup", SAME),
        ("wine bottle", "bottle", SAME),
        ("paper towel", "towel", SAME),
        ("toy car", "car", SAME),
        ("soda can", "can", SAME),
        ("pencil case", "case", SAME),
        ("cereal box", "box", SAME),
    ],
    "unrelated": [
        ("stapler", "cup", NOT),
        ("stapler", "mug", NOT),
        ("banana", "bowl", NOT),
        ("hammer", "apple", NOT),
        ("phone", "spoon", NOT),
        ("keyboard", "bottle", NOT),
        ("scissors", "plate", NOT),
        ("teddy bear", "knife", NOT),
        ("laptop", "orange", NOT),
        ("shoe", "cup", NOT),
        ("asdf", "cup", NOT),
        ("lorem ipsum", "bowl", NOT),
        ("umbrella", "fork", NOT),
        ("candle", "remote control", NOT),
        ("wallet", "carrot", NOT),
        ("pencil", "glass", NOT),
        ("towel", "hammer", NOT),
        ("notebook", "banana", NOT),
        ("cap", "cup", NOT),
        ("pen", "pan", NOT),
        ("pear", "bear", NOT),
        ("bowl", "ball", NOT),
        ("mug", "rug", NOT),
        ("plate", "plant", NOT),
    ],
    "near_kind": [
        ("wrench", "screwdriver", NOT),
        ("ladle", "spoon", NOT),
        ("fork", "spoon", NOT),
        ("knife", "fork", NOT),
        ("cup", "bowl", NOT),
        ("mug", "glass", NOT),
        ("plate", "bowl", NOT),
        ("pear", "apple", NOT),
        ("lemon", "orange", NOT),
        ("marker", "pen", NOT),
        ("pencil", "pen", NOT),
        ("hammer", "screwdriver", NOT),
        ("stapler", "scissors", NOT),
        ("bottle", "jar", NOT),
        ("spatula", "ladle", NOT),
        ("kettle", "teapot", NOT),
        ("tennis ball", "baseball", NOT),
        ("laptop", "tablet", NOT),
        ("book", "folder", NOT),
        ("plum", "peach", NOT),
    ],
}


def minilm(queries: list[str], names: list[str]) -> np.ndarray:
    e = default_embedder()
    return np.array([e.similarity([q], [n])[0, 0] for q, n in zip(queries, names, strict=True)])


def spelling(queries: list[str], names: list[str]) -> np.ndarray:
    """rapidfuzz's normalised Indel similarity of the cleaned phrases, best of whole and head word."""
    out = []
    for q, n in zip(queries, names, strict=True):
        qt, nt = tokens(q), tokens(n)
        pairs = [(" ".join(qt), " ".join(nt)), (qt[-1], nt[-1])] if qt and nt else [(q, n)]
        out.append(max(fuzz.ratio(a, b) for a, b in pairs) / 100)
    return np.array(out)


def wordnet(queries: list[str], names: list[str]) -> np.ndarray:
    """WordNet alone: synonyms, plurals, compound heads, kinds within two steps, sibling kinds."""
    m = NounMatcher(synonyms={})
    return np.array([m.lexical(q, n, spelling=False) for q, n in zip(queries, names, strict=True)])


def combined(queries: list[str], names: list[str], synonyms=NOUN_SYNONYMS) -> np.ndarray:
    m = NounMatcher(synonyms=synonyms)
    return np.array([m.similarity([q], [n])[0, 0] for q, n in zip(queries, names, strict=True)])


def combined_uncurated(queries: list[str], names: list[str]) -> np.ndarray:
    """The same without vocabulary.NOUN_SYNONYMS, whose few pairs ("bin"/basket) this suite also holds."""
    return combined(queries, names, synonyms={})


MATCHERS: dict[str, Callable[[list[str], list[str]], np.ndarray]] = {
    "MiniLM cosine (before)": minilm,
    "rapidfuzz spelling": spelling,
    "WordNet (wordnet-base)": wordnet,
    "max(MiniLM, WordNet, spelling), no curated synonyms": combined_uncurated,
    "max(MiniLM, WordNet, spelling) + curated synonyms (chosen)": combined,
}


def main() -> None:
    rows = [(cls, q, n, same) for cls, pairs in PAIRS.items() for q, n, same in pairs]
    queries, names = [r[1] for r in rows], [r[2] for r in rows]
    truth = np.array([r[3] for r in rows])
    classes = list(PAIRS)
    # Load the model and map WordNet outside the timings; embeddings are cached per phrase, as in use,
    # so the latency column is the per-pair cost once a scene's phrases are embedded.
    default_embedder().encode([*queries, *names])
    NounMatcher().lexical("cup", "mug")
    print(f"{len(rows)} pairs, {int(truth.sum())} same-kind; threshold {SAME_KIND}\n")
    header = "| matcher | precision | recall | accuracy | " + " | ".join(classes) + " | ms / pair |"
    print(header)
    print("|" + "---|" * (header.count("|") - 1))
    for name, matcher in MATCHERS.items():
        start = time.perf_counter()
        said = matcher(queries, names) >= SAME_KIND
        ms = 1000 * (time.perf_counter() - start) / len(rows)
        tp = int((said & truth).sum())
        precision = tp / max(int(said.sum()), 1)
        recall = tp / int(truth.sum())
        accuracy = float((said == truth).mean())
        per_class = []
        for cls in classes:
            mask = np.array([r[0] == cls for r in rows])
            per_class.append(f"{float((said[mask] == truth[mask]).mean()):.2f}")
        print(
            f"| {name} | {precision:.2f} | {recall:.2f} | {accuracy:.2f} | "
            + " | ".join(per_class)
            + f" | {ms:.2f} |"
        )
    if "--errors" in sys.argv:
        said = combined(queries, names)
        for (cls, q, n, same), s in zip(rows, said, strict=True):
            if (s >= SAME_KIND) != same:
                print(f"  wrong: {cls:10s} {q!r} / {n!r}: {s:.2f} (same={same})")


if __name__ == "__main__":
    main()
