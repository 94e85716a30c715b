"""The grasp executor interface: what a simulated arm and a real robot driver both implement.

The dialogue ends with ``Action(kind="grasp", target=...)``; an executor turns that into motion (from a
``GraspPlan``) and says, honestly, what happened. ``GraspResult`` is plain data (JSON-ready), so a robot
stack can also build one from its own sensors and report it back through the HTTP API.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any, Literal, Protocol, get_args

from seeask.robot.grasp_plan import GraspPlan
from seeask.scene import Scene

LIFT_FOR_SUCCESS_M = 0.05  # the target must be this far above where it stood after the hold
MOVED_M, TIPPED_DEG = 0.02, 20.0  # another object moved or tipped this much was disturbed

# what happened, from best to worst; a failure names its cause so a benchmark can classify it. The one
# list of the reasons (README's "reason" values are checked against it)
Reason = Literal[
    "lifted", "disturbed", "picked_neighbour", "slipped", "missed", "collision", "unreachable", "too_wide"
]
REASONS: tuple[str, ...] = get_args(Reason)


@dataclass(frozen=True)
class GraspResult:
    """The outcome of one grasp. Success is a clean grasp: the target held and lifted, and no other object
    moved more than ``MOVED_M`` or tipped more than ``TIPPED_DEG`` (reason ``lifted``); the target lifted
    while something else was shoved or knocked over is ``disturbed``, a failure."""

    success: bool
    lifted_m: float  # how far the target rose above where it stood, after the hold
    picked_id: str | None  # the object in the gripper at the end (None: nothing held)
    disturbed_ids: list[str]  # other objects the grasp moved or knocked over
    reason: Reason
    frames: list[Any] = field(default_factory=list, repr=False)  # images of the motion (H, W, 3) uint8
    detail: str = ""  # one line for a person: what the grasp planner chose and what it saw
    plan: GraspPlan | None = None  # the plan executed (its option carried out), or the one refused

    def __post_init__(self):
        if self.reason not in REASONS:
            raise ValueError(f"reason must be one of {', '.join(REASONS)}, got {self.reason!r}")
        if self.success != (self.reason == "lifted"):
            raise ValueError(f"success={self.success} contradicts reason {self.reason!r}")
        if self.reason in ("lifted", "disturbed") and (
            self.picked_id is None or self.lifted_m < LIFT_FOR_SUCCESS_M
        ):
            raise ValueError(
                f"a lifted target is held at least {LIFT_FOR_SUCCESS_M} m up: got picked_id="
                f"{self.picked_id!r}, lifted_m={self.lifted_m}"
            )
        if self.success and self.disturbed_ids:
            raise ValueError(
                f"a clean grasp moves nothing else, but disturbed_ids names {', '.join(self.disturbed_ids)}: "
                "report it as 'disturbed'"
            )
        if self.reason == "disturbed" and not self.disturbed_ids:
            raise ValueError("reason 'disturbed' names what was moved in disturbed_ids")
        if self.reason == "picked_neighbour" and self.picked_id is None:
            raise ValueError("reason 'picked_neighbour' names the neighbour held in picked_id")

    @property
    def lifted(self) -> bool:
        """The target held and lifted, cleanly or not."""
        return self.reason in ("lifted", "disturbed")

    def to_dict(self) -> dict[str, Any]:
        """Every field but the frames, which travel as files or URLs."""
        out = {f.name: getattr(self, f.name) for f in fields(self) if f.name not in ("frames", "plan")}
        out["disturbed_ids"] = list(self.disturbed_ids)
        out["lifted_m"] = round(float(self.lifted_m), 4)
        out["plan"] = None if self.plan is None else self.plan.to_dict()
        return out


class GraspExecutor(Protocol):
    """Anything that can try to pick up one object of a scene and report what happened."""

    def execute(self, scene: Scene, target_id: str) -> GraspResult: ...
