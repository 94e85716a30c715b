"""The `seeask` command line: ground, perceive, chat, demo, replay, ros; the bench, sim and sessions groups.

Every SeeAsk error (a bad scene, an instruction naming nothing, a missing model) is printed as one line
starting with "error:" on stderr with exit status 2; no traceback. The commands are in
``seeask.app.commands``, one module per group; each loads what it needs when it runs, so that
`seeask --help` loads typer and rich and nothing heavier.
"""

from __future__ import annotations

import os
import sys
import warnings
from typing import Annotated

import typer

from seeask.app.commands import bench, chat, ros, scenes, serving, sim
from seeask.app.commands.console import err_console
from seeask.errors import SeeAskError

# Plain click help (no Rich panels): Rich's help shows a <bool> type beside every flag and eats [brackets].
app = typer.Typer(
    add_completion=False,
    rich_markup_mode=None,
    no_args_is_help=True,
    help="SeeAsk: ground an ambiguous instruction, ask what is worth asking, grasp.",
)
for command in (scenes.ground, scenes.perceive, chat.chat, serving.demo, serving.replay):
    app.command()(command)
app.command(context_settings=ros.ROS_CONTEXT)(ros.ros)
app.add_typer(bench.bench_app, name="bench")
app.add_typer(sim.sim_app, name="sim")
app.add_typer(serving.sessions_app, name="sessions")
app.add_typer(serving.words_app, name="words")


def _print_version(value: bool) -> None:
    if value:
        from importlib.metadata import version

        typer.echo(f"seeask {version('seeask')}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool,
        typer.Option("--version", callback=_print_version, is_eager=True, help="Print the version and exit."),
    ] = False,
) -> None:
    """SeeAsk: ground an ambiguous instruction, ask what is worth asking, grasp."""


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """SeeAsk's own warnings (a scene key nothing reads) as one ``warning:`` line, not a source location."""
    from seeask.errors import SceneWarning

    if issubclass(category, SceneWarning):
        err_console.print(f"warning: {message}", highlight=False, soft_wrap=True, markup=False)
    else:
        _default_show_warning(message, category, filename, lineno, file, line)


_default_show_warning = warnings.showwarning


def main() -> None:
    """Entry point: click's own usage errors (a usage line, one error line, exit 2); SeeAsk errors as one
    ``error:`` line with exit status 2; never a traceback for a mistake a user can make."""
    os.environ.setdefault("TOKENIZERS_PARALLELISM", "false")
    warnings.showwarning = _show_warning
    try:
        app()
    except SeeAskError as exc:
        err_console.print(f"error: {exc}", highlight=False, soft_wrap=True, markup=False)
        sys.exit(2)


if __name__ == "__main__":
    main()
