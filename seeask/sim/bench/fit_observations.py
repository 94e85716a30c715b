"""The planner's user model fitted to logged dialogues, not set by hand (``seeask bench calibrate``).

From ``seeask.dialogue/1`` records and the truth they carry (``outcome.target``, the object the simulated
user meant), each yes/no answer to a question about one object is scored against what a truthful user
would say: "Do you mean <x>?" and "(points) Is it this one?" are truthfully "yes" exactly when x is the
target. The fits are closed-form maximum likelihood, a binomial rate's MLE being its share k / n, each
with a 95% Wilson interval:

* ``user_error``: the share of yes/no answers to "Do you mean <x>?" that contradict the truth (the
  agent's symmetric yes/no model has this one parameter, so its MLE pools wrong yeses and wrong noes);
* ``pointing``: the same for "Is it this one?", and apart, how often a "yes" is wrong given the object
  pointed at (a gesture read as pointing at the target) and how often a "no" is.

Only the logs are read, never the users' configured rates. Answers the agent could not read as yes or no,
and dialogues whose target perception missed (no truth to score against), are left out and counted.
Colour and place answers are not fitted here: their truth is the user's own perception of the object
(what colour a person calls it), which a log does not hold.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from seeask.dialogue_log import DialogueRecord
from seeask.errors import SeeAskError
from seeask.sim.bench.seed_ranges import CALIBRATION

Z95 = 1.959963984540054  # the normal quantile of a two-sided 95% interval
ABOUT_ONE_OBJECT = {"do_you_mean": "user_error", "point": "pointing"}


class FitError(SeeAskError, ValueError):
    """Seeds outside the calibration range, or logs with nothing to fit."""


def check_calibration_seeds(seeds: Iterable[int]) -> list[int]:
    """The seeds, when every one lies in the calibration range; the fit never sees the held-out worlds."""
    seeds = list(seeds)
    outside = [s for s in seeds if s not in CALIBRATION]
    if not seeds or outside:
        raise FitError(
            f"the observation models are fitted on the calibration range (seeds {CALIBRATION[0]}-"
            f"{CALIBRATION[-1]}) only; got {', '.join(map(str, outside)) or 'no seeds'}"
        )
    return seeds


def wilson(k: int, n: int) -> tuple[float, float]:
    """95% Wilson score interval of a binomial rate from k successes in n trials."""
    if n == 0:
        return (0.0, 1.0)
    if k == 0:  # the closed form is 0 here; rounding would leave a 1e-17
        return (0.0, Z95**2 / (n + Z95**2))
    p = k / n
    centre = (p + Z95**2 / (2 * n)) / (1 + Z95**2 / n)
    half = Z95 * math.sqrt(p * (1 - p) / n + Z95**2 / (4 * n * n)) / (1 + Z95**2 / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


def rate(k: int, n: int) -> dict:
    """A fitted rate: its MLE k / n, counts and 95% interval (None as the rate when there is no data)."""
    low, high = wilson(k, n)
    return {"rate": k / n if n else None, "wrong": k, "n": n, "interval": [low, high]}


@dataclass
class _Tally:
    yes_right: int = 0  # truthfully "yes" (the asked object is the target), answered yes
    yes_wrong: int = 0  # answered yes about another object
    no_right: int = 0
    no_wrong: int = 0  # answered no about the target

    def add(self, said_yes: bool, truthful_yes: bool) -> None:
        name = ("yes" if said_yes else "no") + ("_right" if said_yes == truthful_yes else "_wrong")
        setattr(self, name, getattr(self, name) + 1)

    def report(self) -> dict:
        wrong = self.yes_wrong + self.no_wrong
        n = wrong + self.yes_right + self.no_right
        return {
            **rate(wrong, n),
            "wrong_yes": rate(self.yes_wrong, self.yes_right + self.yes_wrong),
            "wrong_no": rate(self.no_wrong, self.no_right + self.no_wrong),
        }


def fit(records: Iterable[DialogueRecord]) -> dict:
    """The fitted rates (``user_error``, ``pointing``) from logged dialogues, with what was left out."""
    tallies = {name: _Tally() for name in ABOUT_ONE_OBJECT.values()}
    dialogues = no_truth = unread = 0
    for record in records:
        dialogues += 1
        target = record.outcome.target
        if target is None:
            no_truth += 1
            continue
        for asked, answer in zip(record.turns, record.turns[1:], strict=False):
            kind = asked.action.get("question") or asked.action.get("kind")
            if answer.kind != "answer" or kind not in ABOUT_ONE_OBJECT:
                continue
            response = answer.parsed.response if answer.parsed is not None else None
            if response not in ("yes", "no"):
                unread += 1
                continue
            tallies[ABOUT_ONE_OBJECT[kind]].add(response == "yes", asked.action.get("target") == target)
    if not any(t.report()["n"] for t in tallies.values()):
        raise FitError(f"no yes/no answer about one object in {dialogues} dialogues: nothing to fit")
    return {
        "method": "closed-form maximum likelihood (share wrong), 95% Wilson intervals",
        "dialogues": dialogues,
        "dialogues_without_truth": no_truth,
        "answers_not_yes_or_no": unread,
        **{name: t.report() for name, t in tallies.items()},
    }
