"""The scanner: a cursor over an expression's tokens, and the loop that tries every construction's rules.

A construction ("left of the bowl", "the second from the right", "not the red one") is read by a Rule
that lives in the module of its construction: a function that looks at the tokens at the cursor and
either reads them (adds to the entity being described, moves the cursor past them, returns True) or
returns False. At each position the rules are tried in ascending ``order`` until one reads; a position
no rule reads is skipped. ``seeask.language.expression`` gathers the rules of every construction module
into the Grammar, with the passes that finish the structure once every token is read.

The attachment rule: words describe ``current``, the most recent entity (at first the target); a
relation opens a new entity, its landmark, which becomes ``current``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from seeask.language.entity import Entity, RelationTerm
from seeask.language.lexicon import DETERMINERS, TABLE_WORDS
from seeask.language.tokens import Token


@dataclass(frozen=True)
class Rule:
    """One way to read the tokens at the cursor. Lower ``order`` is tried first: a rule that must see a
    phrase before a more general rule would (an "edge" before any landmark) takes a lower order."""

    order: int
    read: Callable[[Scanner], bool]


@dataclass(frozen=True)
class Grammar:
    """The rules of every construction, in the order they are tried, and the passes that finish a parse."""

    rules: tuple[Rule, ...]
    finish: Callable[[Entity, frozenset[str]], Entity]

    def __post_init__(self) -> None:
        orders = [rule.order for rule in self.rules]
        if len(set(orders)) != len(orders):
            raise ValueError(
                f"two rules share an order, so which is tried first is unclear: {sorted(orders)}"
            )
        object.__setattr__(self, "rules", tuple(sorted(self.rules, key=lambda rule: rule.order)))

    def parse(self, tokens: list[Token], nouns: frozenset[str] = frozenset()) -> Entity:
        """The finished Entity that ``tokens`` describe; ``nouns`` are words of two readings that name an
        object in the scene at hand ("table" beside a table, "lighter" beside a lighter)."""
        scanner = Scanner(tokens, self, nouns)
        return self.finish(scanner.scan(), scanner.workspace)


class Scanner:
    """Left-to-right reader of one expression: the cursor and what the rules have built so far."""

    def __init__(self, tokens: list[Token], grammar: Grammar, nouns: frozenset[str] = frozenset()):
        self.tokens = tokens
        self.i = 0
        self.grammar = grammar
        self.nouns = nouns  # words of two readings read as the name of an object in the scene
        self.workspace = TABLE_WORDS - nouns  # the words that name the table or the picture here
        self.root = Entity()
        self.current = self.root
        self.negate_next = False  # a negation read, waiting for the term it negates
        self.open_between: RelationTerm | None = None  # "between the cup ..." waits for its "and ..."
        self.heads: dict[int, Entity] = {}  # an alternative reading -> the entity it is an alternative of

    def scan(self) -> Entity:
        while self.i < len(self.tokens):
            start = self.i
            for rule in self.grammar.rules:
                if rule.read(self):
                    break
            if self.i == start:
                self.i += 1
        return self.root

    def word(self, k: int = 0) -> str:
        """The word k tokens ahead of the cursor ("" past either end)."""
        j = self.i + k
        return self.tokens[j].text if 0 <= j < len(self.tokens) else ""

    def phrase(self, k: int, length: int) -> tuple[str, ...]:
        """The ``length`` words from k tokens ahead, as the lexicon writes phrases."""
        return tuple(self.word(k + j) for j in range(length))

    def content_after(self, k: int) -> str:
        """The first word from k tokens ahead that is not a determiner ("" at the end)."""
        while self.word(k) in DETERMINERS:
            k += 1
        return self.word(k)

    def skip(self, *words: str) -> None:
        while self.word() in words:
            self.i += 1

    def take_negation(self) -> bool:
        """True when a negation waits for the term being read, which takes it."""
        negated, self.negate_next = self.negate_next, False
        return negated

    def attach_relation(self, kind: str, landmark: Entity) -> None:
        """The current entity is ``kind`` of ``landmark`` (negated when a negation waits)."""
        term = RelationTerm(kind, landmark, negated=self.take_negation())
        self.current.relations.append(term)
        self.open_between = term if kind == "between" else None

    def parse_span(self, tokens: list[Token]) -> Entity:
        """A span of tokens read as an expression of its own ("the banana" in "the plate with the banana")."""
        return self.grammar.parse(tokens, self.nouns)
