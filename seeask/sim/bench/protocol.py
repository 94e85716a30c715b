"""Benchmark protocols: which worlds, targets, users and instruction kinds make up the episodes.

The paper ran 10 scenes x 10 volunteers x 2 instruction kinds. Ten worlds are too few to tell seed luck
from skill (episodes of one world share its layout and their outcomes correlate), so both protocols here
draw their 200 episodes from 50 worlds per seed: two targets per world, each given in every instruction
kind by one user, the users rotating through the profiles. Different seeds get disjoint worlds.

* ``paper``: the paper's severe ambiguity (``severe`` worlds: 3-5 look-alikes of one category sharing
  few colours), calibrated so the never-asking ReCLIP lands near the paper's 22%.
* ``easy``: the earlier, milder mix (``easy`` worlds: 2-4 look-alikes, mostly distinct colours).

``kinds`` is a parameter: the users module decides which kinds it phrases ("self", "relational", and
after the users' rewrite "category", which names only the category).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from seeask.errors import SeeAskError
from seeask.sim.bench.episode import PROFILE_BY_NAME, EpisodeSpec, world_for_seed
from seeask.sim.bench.seed_ranges import check_allowed
from seeask.sim.users.simulated_user import SimulatedUser
from seeask.sim.users.user_profiles import PROFILES
from seeask.sim.world.tabletop import World

PEOPLE = tuple(p.name for p in PROFILES if not p.literal)  # the default users
WORLDS_PER_SEED_LIMIT = 1000  # world seeds are seed * 1000 + w, so seeds never share a world
TARGETS_PER_WORLD = 2


@dataclass(frozen=True)
class Protocol:
    name: str
    world_style: str
    episodes: int
    kinds: tuple[str, ...] = ("self", "relational")


PROTOCOLS: dict[str, Protocol] = {
    "paper": Protocol("paper", "severe", 200),
    "easy": Protocol("easy", "easy", 200),
}


def protocol_episodes(
    protocol: str | Protocol = "paper",
    seed: int = 0,
    n_episodes: int | None = None,
    kinds: Sequence[str] | None = None,
    profiles: Sequence[str] | None = None,
) -> list[EpisodeSpec]:
    """Worlds x targets x instruction kinds, in that order, cut to ``n_episodes``.

    Each world gives ``TARGETS_PER_WORLD`` distinct ambiguous targets; each target is asked for once per
    kind by the same user; users rotate through ``profiles`` (by default the people-like ones, without
    the "literal" profile that replays the old users' templates)."""
    check_allowed(seed)
    proto = _protocol(protocol)
    kinds = tuple(kinds or proto.kinds)
    names = tuple(profiles or PEOPLE)
    unknown = [n for n in names if n not in PROFILE_BY_NAME]
    if unknown:
        raise SeeAskError(f"unknown user profiles {unknown}; choose from {', '.join(PROFILE_BY_NAME)}")
    if not kinds:
        raise SeeAskError("a protocol needs at least one instruction kind")
    total = proto.episodes if n_episodes is None else n_episodes
    if total < 1:
        raise SeeAskError(f"the number of episodes must be at least 1, got {total}")
    _check_kinds(kinds, world_for_seed(seed * WORLDS_PER_SEED_LIMIT, proto.world_style))
    specs: list[EpisodeSpec] = []
    w = user = 0
    while len(specs) < total:
        if w >= WORLDS_PER_SEED_LIMIT:
            raise SeeAskError(f"at most {WORLDS_PER_SEED_LIMIT} worlds per seed")
        world = world_for_seed(seed * WORLDS_PER_SEED_LIMIT + w, proto.world_style)
        rng = np.random.default_rng([seed, w])
        ambiguous = world.ambiguous_ids
        targets = rng.choice(ambiguous, size=min(TARGETS_PER_WORLD, len(ambiguous)), replace=False)
        for target in targets:
            profile = names[user % len(names)]
            user += 1
            for kind in kinds:
                specs.append(
                    EpisodeSpec(len(specs), world.seed, profile, str(target), kind, seed, proto.world_style)
                )
        w += 1
    return specs[:total]


def _check_kinds(kinds: Sequence[str], world: World) -> None:
    """Ask a user for each kind once, so an unknown kind fails here with its name, not in a worker."""
    target = world.ambiguous_ids[0]
    for kind in kinds:
        try:
            SimulatedUser(world, target, PROFILES[0]).instruction(kind)
        except ValueError as exc:
            raise SeeAskError(f"instruction kind {kind!r} is unknown to the simulated users: {exc}") from None


def _protocol(protocol: str | Protocol) -> Protocol:
    if isinstance(protocol, Protocol):
        return protocol
    if protocol not in PROTOCOLS:
        raise SeeAskError(f"--protocol must be one of {', '.join(PROTOCOLS)}, got {protocol!r}")
    return PROTOCOLS[protocol]
