"""What the robot does next, as data: the one type users, environments and robot stacks share.

It lives apart from the agent so that a simulated user, the Gymnasium environment or a robot driver can
read an Action without importing the planner, the grounding or the language models.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal


@dataclass(frozen=True)
class Action:
    """What the robot does next: ask a question, point at an object and ask, or grasp."""

    kind: Literal["ask", "point", "grasp"]
    text: str
    question: str | None = None  # what_color | is_color | where | is_location | where_relative | ...
    target: str | None = None  # object grasped, pointed at, or asked about by do_you_mean
    args: dict[str, Any] = field(default_factory=dict)  # color, location, relation, reference, options

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "text": self.text,
            "question": self.question,
            "target": self.target,
            "args": dict(self.args),
        }
