"""`seeask chat`: a dialogue on the terminal, and the line reader that `seeask sim run` shares with it."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from seeask.app.chat_words import command_of, help_text
from seeask.app.commands.console import console, err_console
from seeask.app.commands.depth_options import (
    CameraOpt,
    CameraToBaseOpt,
    DepthOpt,
    DepthScaleOpt,
    IntrinsicsOpt,
    depth_frame,
)
from seeask.app.commands.scenes import (
    ClipOpt,
    DetectorOpt,
    DeviceOpt,
    ThresholdOpt,
    ViewpointOpt,
    checked_viewpoint,
    load_scene,
    perceive_photo,
    photo_perceiver,
)
from seeask.app.commands.serving import DataDirOpt, RememberWordsOpt
from seeask.app.preload import Preload, language_models
from seeask.errors import SeeAskError


def chat(
    scene: Annotated[
        Path | None, typer.Argument(metavar="SCENE", help="Scene JSON file (or use --image).")
    ] = None,
    image: Annotated[
        Path | None, typer.Option(help="Perceive this photo instead of reading a scene.")
    ] = None,
    viewpoint: ViewpointOpt = "robot",
    max_questions: Annotated[int, typer.Option(min=0, help="Most questions before grasping.")] = 5,
    pointing: Annotated[bool, typer.Option(help="Allow pointing at an object.")] = True,
    risk: Annotated[
        float | None,
        typer.Option(help="At most this share of grasps wrong (0.05: 5 in 100); asks until it may grasp."),
    ] = None,
    show_belief: Annotated[
        bool, typer.Option(help="Show the belief after every turn as a bar chart of the likeliest objects.")
    ] = False,
    depth: DepthOpt = None,
    camera: CameraOpt = None,
    intrinsics: IntrinsicsOpt = None,
    depth_scale: DepthScaleOpt = None,
    camera_to_base: CameraToBaseOpt = None,
    detector: DetectorOpt = None,
    clip: ClipOpt = None,
    device: DeviceOpt = "auto",
    threshold: ThresholdOpt = None,
    data_dir: DataDirOpt = None,
    remember_words: RememberWordsOpt = False,
) -> None:
    """A dialogue on the terminal: type the instruction, then answer the robot until it grasps."""
    from seeask.config import AgentConfig

    if (scene is None) == (image is None):
        raise SeeAskError("give a scene file or --image photo.jpg (one of them)")
    if risk is not None and not 0 < risk < 1:
        raise SeeAskError(f"--risk must lie between 0 and 1 (a share of grasps), got {risk:g}")
    config = AgentConfig(
        viewpoint=checked_viewpoint(viewpoint),
        max_questions=max_questions,
        pointing=pointing,
        max_wrong_grasp=risk,
    )
    options = (detector, clip, device, threshold)
    frame = depth_frame(image, depth, camera, intrinsics, depth_scale, camera_to_base, "--image")
    loaded = load_scene(scene) if scene is not None else None
    jobs = {"language": language_models}  # loaded while the person reads the prompt and types
    if image is not None:
        from seeask.perception.images import load_image
        from seeask.perception.tiers import PACKAGED, expected_tier

        load_image(image)  # an unreadable photo is an error now, not after the instruction is typed
        if expected_tier(detector, clip) != PACKAGED:  # its detector takes the instruction's nouns
            jobs["perceiver"] = lambda: photo_perceiver(*options)
    words = None
    if remember_words:
        from seeask.app.sessions import kept_words

        words = kept_words(data_dir)
    session = _ChatSession(config, show_belief, (image, frame), options, Preload(jobs), words)
    if loaded is not None:
        session.start(loaded)
    elif "perceiver" not in jobs:  # the packaged detector takes no queries: it looks at the photo now
        perception = perceive_photo(image, None, *options, frame)
        session.start(perception.scene, perception.scorer)
    console.print("[dim]Type help for what you can say; quit or Ctrl-D to leave.[/]")
    try:
        while True:
            try:
                session.dialogue()
            except Restart:
                console.print("[dim]Starting over on the same scene.[/]")
    except EndChat:
        console.print("Goodbye.")


class EndChat(Exception):
    """The user left (quit, exit, Ctrl-D, Ctrl-C)."""


class Restart(Exception):
    """The user asked for a new instruction on the same scene."""


class _ChatSession:
    """One terminal conversation: instructions and answers until the user leaves; the scene stays."""

    def __init__(self, config, show_belief: bool, photo: tuple, options: tuple, preload, words=None):
        self.config = config
        self.show_belief = show_belief
        self.image, self.frame = photo  # the photo's path (None for a scene file) and its RGB-D frame
        self.perception_options = options
        self.preload = preload
        self.word_store = words  # the kept words (--remember-words), or None
        self.scene = self.agent = None

    def start(self, scene, scorer=None) -> None:
        from seeask.agent import Agent
        from seeask.app.show import scene_summary

        self.scene = scene
        kept = self.word_store.words_for(scene) if self.word_store is not None else {}
        self.agent = Agent(scene, self.config, scorer=scorer, words=kept)
        console.print(scene_summary(scene))
        if kept:
            console.print(f"[dim]Words I remember here: {escape(', '.join(kept))}[/]")

    def said(self, action):
        """The action, once any word it taught is kept (--remember-words)."""
        if self.word_store is not None and self.agent.words:
            self.word_store.keep(self.scene, self.agent.words)
        return action

    def dialogue(self) -> None:
        """One instruction, the questions and answers, and the grasp."""
        from seeask.app.show import belief_chart

        action = None
        while action is None:
            text = read_line("You (instruction): ")
            try:
                if self.agent is None:  # perceive with the instruction's nouns among the queries
                    with console.status("Looking at the photo..."):
                        perceiver = self.preload.result("perceiver")
                        perception = perceive_photo(
                            self.image, text, *self.perception_options, self.frame, perceiver
                        )
                    self.start(perception.scene, perception.scorer)
                with console.status("Thinking..."):
                    self.preload.result("language")
                    action = self.said(self.agent.instruct(text))
            except SeeAskError as exc:
                if self.agent is None:
                    raise
                err_console.print(str(exc), style="yellow", soft_wrap=True, markup=False)
        while True:
            if self.show_belief:
                console.print(belief_chart(self.scene, self.agent.belief))
            if action.kind == "grasp":
                sure = action.args["confidence"] >= self.config.sure_belief  # else a try, shown in yellow
                speaker = "[bold green]Robot:[/]" if sure else "[bold yellow]Robot:[/]"
                console.print(f"{speaker} {escape(action.text)}  [dim](grasped {escape(action.target)})[/]")
                console.print("[dim]Say another instruction, or quit.[/]")
                return
            pointed = f"  [dim](pointing at {escape(action.target)})[/]" if action.kind == "point" else ""
            console.print(f"[bold cyan]Robot:[/] {escape(action.text)}{pointed}")
            while True:
                reply = read_line("You: ")
                try:
                    with console.status("Thinking..."):
                        action = self.said(self.agent.answer(reply))
                    break
                except SeeAskError as exc:
                    err_console.print(str(exc), style="yellow", soft_wrap=True, markup=False)


def read_line(prompt: str) -> str:
    """A line the user typed; the chat's own commands (help, new, quit) are handled here."""
    while True:
        try:
            text = input(prompt)
        except (EOFError, KeyboardInterrupt):
            console.print()
            raise EndChat from None
        if not sys.stdin.isatty():  # piped lines are not echoed by a terminal: show them, as typed
            console.print(text, markup=False, highlight=False)
        command = command_of(text)
        if command == "quit":
            raise EndChat
        if command == "new":
            raise Restart
        if command is None:
            return text
        console.print(help_text("terminal"), markup=False, highlight=False)
