"""The dialogue's nouns: the kin asked about when a noun is not here, and the words the robot learns.

* **Kin.** "the bear" on a table with a toy and no bear: the noun names no label here but has kin here
  (``seeask.language.kin``), so the instruction is read as its kin and the first question asks about it:
  "I don't see a bear. Do you mean the toy?". With no kin the noun is refused, as before.
* **Words the robot does not know.** "the pencil" on a table the packaged detector saw as scissors, a
  clock, a ball: no label names a pencil, but one of them may be a thing the detector has no name for
  (``seeask.perception.unnamed``). The robot says so ("I don't know what a pencil looks like.") and
  points at the likeliest objects, one at a time, until the word is bound.
* **Teaching.** A yes to pointing binds the word being learned to the object pointed at; "that's a
  stapler" (about the object under discussion) or "the pencil is the long black one" (about the one
  the words pick out) binds its word, at any time. Bound words live in the grounder (``taught``), so
  they name their objects for the rest of the session; the agent's ``words`` hands them on.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from seeask.errors import AnswerError, InstructionError
from seeask.grounding import NOTHING_MATCHES, Grounder, NothingMatchesError
from seeask.language.expression import Entity, parse_expression
from seeask.language.kin import kin_labels
from seeask.language.nouns import default_matcher, tokens
from seeask.language.replies import Naming, word_forms
from seeask.pomdp.belief import description_likelihood, update
from seeask.pomdp.questions import YES_NO, Question
from seeask.pomdp.referring import UNIQUE_LANDMARK
from seeask.pomdp.repairs import not_followed
from seeask.scene import UNKNOWN


@dataclass
class Reading:
    """What a naming says to the belief: likelihood vectors, and the yes or no it amounts to."""

    likelihoods: list[np.ndarray] = field(default_factory=list)
    response: str | None = None


class Nouns:
    """The nouns of one session's dialogues over one grounder: what each names, kin, words taught."""

    def __init__(self, grounder: Grounder):
        self.grounder = grounder
        self.noun: str | None = None  # the word the user named this dialogue's target by
        self.learning: str | None = None  # that word, while the robot does not know what it names
        self.kin: int | None = None  # the object to ask about first: kin of a noun that is not here
        self.without_noun: Entity | None = None  # the instruction read as its kin, its noun left out

    @property
    def labels(self) -> list[str]:
        """Every real label on the table (never the reserved "unknown")."""
        objects = self.grounder.scene.objects
        return sorted({k for obj in objects for k in obj.label_distribution if k != UNKNOWN})

    def kin_of(self, phrase: str | None) -> tuple[str, str] | None:
        """The noun as the robot says it and the label to ask about, when ``phrase`` names no label here
        but has kin here; else None. A compound with no kin of its own is its head's kind ("teddy bear":
        a bear, kin of a toy); words WordNet does not know are no part of the noun ("bear thingy")."""
        if phrase is None or not word_forms(phrase) or self.grounder.taught_fit(phrase) is not None:
            return None
        wordnet = default_matcher().wordnet
        forms = word_forms(" ".join(w for w in tokens(phrase) if wordnet.knows(w)) or phrase)
        for noun in dict.fromkeys([forms[0], forms[-1]] if " " in forms[0] else forms[:1]):
            kin = kin_labels(noun, self.labels, default_matcher())
            if kin:
                return forms[0], kin[0]
        return None

    def ground(self, entity: Entity, text: str | None = None) -> tuple[np.ndarray, list[str]]:
        """The belief an instruction's words give, and what the robot must say of them first: a noun
        with kin here is read as its kin ("I don't see a bear."), a noun that may name an object the
        detector has no name for is said to be unknown ("I don't know what a pencil looks like."), a
        landmark out of sight is left out ("I can't see a vase.") and words that say nothing here are
        ignored ("I didn't get 'parallel to'."): ``Grounder.settle``, the floor of one-shot grounding."""
        notices = []
        phrase = entity.phrase
        kin = self.kin_of(phrase)
        if kin is not None:
            notices.append(f"I don't see {with_article(kin[0])}.")
            entity = replace(entity, phrase=kin[1])
        elif phrase is not None and self.grounder.unnamed_fit(phrase) is not None:
            notices.append(f"I don't know what {with_article(word_forms(phrase)[0])} looks like.")
        entity, belief = self.grounder.settle(entity, text)
        self.without_noun = replace(entity, phrase=None) if kin is not None else None
        notices += [f"I can't see {with_article(p)}." for p in entity.unseen]
        notices += not_followed(entity)
        return belief, notices

    def start(self, entity: Entity) -> None:
        """A new dialogue about ``entity``: its noun, the kin to ask about, the word to learn."""
        phrase = entity.phrase
        forms = word_forms(phrase) if phrase is not None else []
        self.noun = forms[0] if forms else None
        kin = self.kin_of(phrase)
        self.kin = None
        if kin is not None:
            scene = self.grounder.scene
            fits = np.array([obj.label_distribution.get(kin[1], 0.0) for obj in scene.objects])
            self.kin = int(np.argmax(fits * scene.prior))
        unknown = kin is None and phrase is not None and self.grounder.unnamed_fit(phrase) is not None
        self.learning = self.noun if unknown else None

    def hear(self, question: Question, response: str | None, belief: np.ndarray) -> np.ndarray:
        """The belief an answer is heard against, before its evidence: ``hear_kin`` for the kin question,
        and while a word is being learned a no to a question about one object ("Is it this one?", "Do
        you mean the box?") rules that object out as the word's thing, as a no to the kin does. Heard
        only as evidence, the no could not move a belief the word put on the one object that may be a
        thing the detector has no name for (the only one with "unknown" mass): the robot asked about it
        again and then grasped it."""
        x = question.target
        if self.learning is not None and x is not None and response == YES_NO[1]:
            return update(belief, np.arange(len(belief)) != x)
        return self.hear_kin(question, response, belief)

    def hear_kin(self, question: Question, response: str | None, belief: np.ndarray) -> np.ndarray:
        """The belief the answer to the kin question is heard against, before its evidence: a yes
        settles on the kin ("Do you mean the black pen?" names one object); a no rules it out, and where
        nothing else is of the kin's kind the noun said nothing of the rest, so the rest of the
        instruction is read alone ("the black laptop", the notebook ruled out: the black things). What
        else the reply says ("no, the black marker") is evidence on top of this belief."""
        if self.kin is None or question.target != self.kin:
            return belief
        kin, self.kin = self.kin, None
        is_kin = np.arange(len(belief)) == kin
        if response == YES_NO[0]:
            return update(belief, is_kin)
        if response != YES_NO[1]:
            return belief
        kinds = np.array([obj.name for obj in self.grounder.scene.objects])
        if self.without_noun is not None and not (kinds[~is_kin] == kinds[kin]).any():
            belief = self.grounder.settle(self.without_noun)[1]
        return update(belief, ~is_kin)

    def is_new_word(self, word: str) -> bool:
        """True when a naming ("that's a stapler") teaches ``word``: the word being learned, one taught
        before, or a noun that fits nothing here ("that's a mug" on a table of cups only describes)."""
        forms = word_forms(word)
        if not forms:
            return False
        if self.learning in forms or any(f in self.grounder.taught for f in forms):
            return True
        fits = self.grounder.scorer.match([forms[0]])[0]
        return default_matcher().wordnet.knows(forms[0]) and float(fits.max()) < NOTHING_MATCHES

    def bind(self, word: str, target: int) -> None:
        """Teach ``word`` as a name of object ``target`` for the rest of the session."""
        key = word_forms(word)[0]
        self.grounder.taught[key] = self.grounder.taught.get(key, frozenset()) | {target}
        if key == self.learning:
            self.learning = None

    def name_of(self, x: int) -> str | None:
        """The target's word when it was taught for object ``x`` alone: what the robot now calls it."""
        if self.noun is not None and self.grounder.taught.get(self.noun) == frozenset({x}):
            return self.noun
        return None

    def take_back(self, grasped: int) -> None:
        """The grasp was wrong: the target's word, if taught for the grasped object, is learned anew."""
        if self.noun is not None and grasped in self.grounder.taught.get(self.noun, ()):
            self.grounder.taught[self.noun] -= {grasped}
            self.learning = self.noun

    def teach(
        self,
        named: Naming,
        question: Question,
        belief: np.ndarray,
        antecedent: int | None,
        user_error: float,
    ) -> Reading:
        """Bind a naming's word, and read it as evidence: the target's own word says yes to the object it
        names (a description is evidence as an answer's is); another word for the object asked about
        says no to it (a stapler is not the pencil meant)."""
        word = word_forms(named.word)[0]
        own = word == self.noun
        out = Reading(response=named.response)
        if named.description is not None:
            try:
                described = parse_expression(named.description, allow_anaphora=True)
            except InstructionError:
                raise AnswerError(f"could not tell which object {named.description!r} describes") from None
            try:
                fit = self.grounder.likelihood(described, antecedent, context=belief)
            except NothingMatchesError as exc:
                raise AnswerError(f"could not tell which object {named.description!r} is ({exc})") from None
            if own:  # the target's word: among what the target may be, the object the words pick out
                out.likelihoods.append(description_likelihood(fit, user_error))
                picked = update(belief, fit)
            else:  # another object's word: the object the words pick out on the table
                picked = self.grounder.posterior(described, antecedent, context=belief)
            target = int(np.argmax(picked))
            if picked[target] >= UNIQUE_LANDMARK:  # the words single it out, as a landmark's name must
                self.bind(word, target)
        else:
            if antecedent is None:
                raise AnswerError(f"which object is {with_article(word)}? Say which one by describing it")
            self.bind(word, antecedent)
            if question.target == antecedent:
                out.response = "yes" if own else "no"
        if out.response is not None and question.outcomes == YES_NO and question.target is not None:
            out.likelihoods.append(question.likelihood[YES_NO.index(out.response)])
        return out


def with_article(phrase: str) -> str:
    """ "a vase", "an apple": a noun as the robot says it when it names no particular one."""
    return f"{'an' if phrase[:1] in 'aeiou' else 'a'} {phrase}"
