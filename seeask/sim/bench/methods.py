"""The methods of the paper's Table II and Fig. 6, each a configuration of the same agent.

Every method runs the same code on the same episodes; what differs is written here, with how each follows
its own paper's description:

* ReCLIP: zero-shot grounding (head noun, attributes, relations, superlatives by heuristics), no location
  part and no asking: it grasps the most likely object at once.
* Greedy Asking: asks "Do you mean <the most likely object>?" until the user says yes, updating the belief
  from every answer (responses and descriptions), then grasps it; at most 5 questions.
* INGRESS: closed-set perception (COCO classes only; the original used DenseCap), and its heuristic:
  grasp at once when the grounding is clear (belief >= 0.9), otherwise ask "Do you mean ...?" about the
  candidates in order of belief until a yes.
* INGRESS-POMDP: the same closed-set perception and "Do you mean" questions, chosen by the POMDP.
* Open INGRESS: INGRESS's heuristic on SeeAsk's open-world perception.
* Open Attr-POMDP: open-world perception and the POMDP with attribute questions (colour, location) plus
  "Do you mean", no relational questions or relational expressions, no pointing.
* KnowNo (Ren et al., CoRL 2023): SeeAsk's perception and grounding, and its own decision rule: a
  conformal threshold calibrated on the calibration worlds (``knowno``) so the prediction set holds the
  target in 95% of them; it points at (or asks "Do you mean ...?" about) the set's likeliest member
  while the set holds more than one object, then grasps (``seeask.pomdp.conformal``).
* SeeAsk: everything (Table I's seven question types, pointing, relations, the depth-3 POMDP).
* SeeAsk without interaction / without pointing / without relations: the ablations of Fig. 6.
"""

from __future__ import annotations

from dataclasses import dataclass

from seeask.config import AgentConfig
from seeask.pomdp.risk import GRID
from seeask.sim.bench.knowno import KNOWNO, threshold

CONFIRM_ONLY = ("do_you_mean",)
ATTRIBUTES = ("what_color", "is_color", "where", "is_location", "do_you_mean")


@dataclass(frozen=True)
class Method:
    name: str
    config: AgentConfig
    closed_vocabulary: bool = False
    ablation: bool = False

    def agent_config(self, max_questions: int) -> AgentConfig:
        """The agent's settings for one episode. KnowNo's threshold is read from its calibration here,
        not at import, so that ``seeask bench knowno`` can calibrate it before there is one."""
        update: dict = {"max_questions": max_questions}
        if self.config.policy == "conformal":
            update["conformal_threshold"] = threshold()
        return self.config.model_copy(update=update)


METHODS: tuple[Method, ...] = (
    Method("ReCLIP", AgentConfig(interaction=False, grounding_location=False)),
    Method("Greedy Asking", AgentConfig(policy="greedy", question_types=CONFIRM_ONLY, pointing=False)),
    Method(
        "INGRESS",
        AgentConfig(policy="greedy", greedy_confidence=0.9, question_types=CONFIRM_ONLY, pointing=False),
        closed_vocabulary=True,
    ),
    Method("INGRESS-POMDP", AgentConfig(question_types=CONFIRM_ONLY, pointing=False), closed_vocabulary=True),
    Method(
        "Open INGRESS",
        AgentConfig(policy="greedy", greedy_confidence=0.9, question_types=CONFIRM_ONLY, pointing=False),
    ),
    Method("Open Attr-POMDP", AgentConfig(question_types=ATTRIBUTES, relations=False, pointing=False)),
    Method(
        KNOWNO,
        AgentConfig(policy="conformal", question_types=CONFIRM_ONLY),
    ),
    Method("SeeAsk", AgentConfig()),
    Method("SeeAsk w/o interaction", AgentConfig(interaction=False), ablation=True),
    Method("SeeAsk w/o pointing", AgentConfig(pointing=False), ablation=True),
    Method("SeeAsk w/o relations", AgentConfig(relations=False), ablation=True),
)

# SeeAsk under the strictest stop rule: the calibration dialogues `seeask bench risk` replays for every
# looser one (seeask.pomdp.risk); no method of the tables
STRICTEST = float(GRID[0])
STOP_CALIBRATION = Method(f"SeeAsk, stop at {STRICTEST:g}", AgentConfig(stop_belief=STRICTEST), ablation=True)

BY_NAME: dict[str, Method] = {m.name: m for m in (*METHODS, STOP_CALIBRATION)}
