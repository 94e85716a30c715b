"""See, Ask, Grasp in one run on a simulated table: render, perceive, talk, execute, and keep the evidence.

``run(seed, ...)`` renders the world from the robot's camera, turns it into the Scene a robot would see
(simulated perception), holds the dialogue (a person at the terminal, or the scripted user of
``seeask.sim.users``, which knows only the world and the robot's words), executes the chosen grasp with
the simulated Panda, and writes into ``out``: the camera image, the arm's frames, an animated GIF of the
grasp and ``result.json`` with the dialogue and the GraspResult fields.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np

from seeask.agent import Agent
from seeask.errors import AnswerError, SeeAskError
from seeask.sim.arm.grasp import PandaExecutor
from seeask.sim.bench.episode import gesture_of
from seeask.sim.bench.simulated_perception import perceive
from seeask.sim.users.simulated_user import SimulatedUser
from seeask.sim.users.user_profiles import PROFILES
from seeask.sim.world.tabletop import generate_world

SCRIPTED_PROFILE = next(p for p in PROFILES if p.name == "casual")
GIF_FRAME_S = 0.1  # seconds per frame in the animation: simulated time, played at real speed


def write_animation(frames: list[np.ndarray], out: Path, stem: str = "arm") -> tuple[list[str], str | None]:
    """PNG frames and an animated GIF of them; their file names (relative to ``out``)."""
    import imageio.v3 as iio
    from PIL import Image

    for old in (*out.glob(f"{stem}-[0-9][0-9][0-9].png"), out / f"{stem}.gif"):
        old.unlink(missing_ok=True)  # a rerun into the same folder leaves no frames of the last run
    names = []
    for k, frame in enumerate(frames):
        name = f"{stem}-{k:03d}.png"
        Image.fromarray(frame).save(out / name)
        names.append(name)
    if not frames:
        return names, None
    gif = f"{stem}.gif"
    iio.imwrite(out / gif, np.stack(frames), duration=int(GIF_FRAME_S * 1000), loop=0)
    return names, gif


def run(
    seed: int,
    out: Path,
    user: str = "scripted",
    instruction: str | None = None,
    noise: str = "paper",
    frames: int = 40,
    say: Callable[[str, str], None] = lambda who, text: None,
    ask: Callable[[str], str] = input,
) -> dict:
    """One See-Ask-Grasp run; returns what result.json holds. ``say(who, text)`` shows each turn;
    ``ask(prompt)`` reads a person's line when ``user`` is "terminal"."""
    from seeask.sim.world.render import write_rendering

    if user not in ("scripted", "terminal"):
        raise SeeAskError(f"--user must be 'scripted' or 'terminal', got {user!r}")
    out.mkdir(parents=True, exist_ok=True)
    world = generate_world(seed)
    image_path, _, _ = write_rendering(world, out)
    scene = perceive(world, noise, seed=seed)
    target = None
    if user == "scripted":
        targets = world.ambiguous_ids or [o.id for o in world.objects]
        target = str(np.random.default_rng(seed).choice(targets))
        person = SimulatedUser(world, target, SCRIPTED_PROFILE, seed=seed)
        instruction = instruction or person.instruction("self")

        def reply(action):
            return person.reply(action, gesture_of(action, scene))  # a pointing gesture is seen, not read
    else:
        instruction = instruction or ask("You (instruction): ")  # the prompts of `seeask chat`

        def reply(action):
            return ask("You: ")

    if user == "scripted":  # a person's own words are already on their terminal
        say("user", instruction)
    agent = Agent(scene)
    transcript = [{"who": "user", "text": instruction}]
    action = agent.instruct(instruction)
    while action.kind != "grasp":
        say("robot", action.text)
        transcript.append({"who": "robot", "text": action.text})
        answer = reply(action)
        say("user", answer) if user == "scripted" else None
        transcript.append({"who": "user", "text": answer})
        try:
            action = agent.answer(answer)
        except AnswerError as exc:
            say("robot", str(exc))
            transcript.append({"who": "robot", "text": str(exc)})
    say("robot", action.text)
    transcript.append({"who": "robot", "text": action.text})
    with PandaExecutor(world, frames=frames) as executor:
        grasp = executor.execute(scene, action.target)
    frame_names, gif = write_animation(grasp.frames, out)
    result = {
        "seed": seed,
        "image": image_path.name,
        "instruction": instruction,
        "user": user,
        "target": target,  # the scripted user's choice; None for a person at the terminal
        "grasped": action.target,
        "choice_success": None if target is None else action.target == target,
        "questions": agent.questions_asked,
        "dialogue": transcript,
        "grasp": grasp.to_dict(),
        "frames": frame_names,
        "animation": gif,
    }
    (out / "result.json").write_text(json.dumps(result, indent=2) + "\n")
    return result
