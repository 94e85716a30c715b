"""`seeask demo`, `seeask sessions export`, `seeask replay`: the HTTP API, its sessions, their dialogues."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from seeask.app.commands.console import console
from seeask.errors import SeeAskError

sessions_app = typer.Typer(no_args_is_help=True, help="The HTTP API's stored sessions.")

StoreOpt = Annotated[
    str, typer.Option(help="Session store: sqlite (a file in --data-dir), memory, redis://...")
]
DataDirOpt = Annotated[
    Path | None,
    typer.Option(
        help="Folder of the SQLite session store and the kept words (default: the per-user data folder)."
    ),
]
RememberWordsOpt = Annotated[
    bool,
    typer.Option(
        help='Keep the words people teach ("that\'s a stapler") in --data-dir for later sessions (off by '
        "default; `seeask words` lists and forgets them)."
    ),
]
words_app = typer.Typer(no_args_is_help=True, help="Words people taught, kept with --remember-words.")


def demo(
    host: Annotated[str, typer.Option(help="Address to listen on (loopback by default).")] = "127.0.0.1",
    port: Annotated[int, typer.Option(min=1, max=65535, help="Port.")] = 8000,
    workers: Annotated[int, typer.Option(help="Worker processes, all serving the same sessions.")] = 1,
    store: StoreOpt = "sqlite",
    data_dir: DataDirOpt = None,
    remember_words: RememberWordsOpt = False,
) -> None:
    """Start the web demo and the HTTP API on http://127.0.0.1:8000 (Ctrl-C stops it)."""
    import socket

    from seeask.app.workers import serve

    with socket.socket() as probe:  # a port in use is one error line, not uvicorn's log and exit 3
        try:
            probe.bind((host, port))
        except OSError as exc:
            raise SeeAskError(f"cannot listen on {host}:{port}: {exc.strerror or exc}") from None
    console.print(f"SeeAsk demo on http://{host}:{port}/  (API: http://{host}:{port}/openapi.json)")
    serve(host, port, workers, store, data_dir, remember_words)


@sessions_app.command("export")
def sessions_export(
    out: Annotated[Path, typer.Option(help="The JSONL file to write (one dialogue a line).")],
    store: StoreOpt = "sqlite",
    data_dir: DataDirOpt = None,
) -> None:
    """Write every live session's dialogues as JSONL (schema seeask.dialogue/1, docs/sessions.md)."""
    from seeask.app.sessions import open_store
    from seeask.dialogue_log import write_jsonl

    if out.is_dir() or not out.parent.is_dir():
        raise SeeAskError(f"--out {out}: no such folder to write the dialogues in, or it is a folder")
    if store == "sqlite":  # exporting reads a store: a mistyped folder must not become a new, empty one
        from seeask.app.session_sqlite import FILENAME, default_data_dir

        folder = data_dir if data_dir is not None else default_data_dir()
        if not (folder / FILENAME).is_file():
            raise SeeAskError(f"--data-dir {folder}: no session store there ({FILENAME} not found)")
    sessions = open_store(store, data_dir).all()
    n = write_jsonl(out, (d for s in sessions for d in s.dialogues()))
    console.print(f"wrote {n} dialogues of {len(sessions)} sessions to {out}")


def replay(
    log: Annotated[
        Path, typer.Argument(metavar="LOG", help="A JSONL dialogue log (sessions export, bench --log).")
    ],
    config: Annotated[
        str | None, typer.Option(help="AgentConfig fields to change, as JSON or a JSON file.")
    ] = None,
    method: Annotated[str | None, typer.Option(help="Replay as this benchmark method instead.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the report as JSON.")] = False,
) -> None:
    """Re-run logged dialogues' user words under another config; report where the decisions differ."""
    from seeask.app.replay import config_changes, print_report, replay_log

    total, found = replay_log(log, config_changes(config, method))
    print_report(total, found, console, as_json)


@words_app.command("list")
def words_list(
    data_dir: DataDirOpt = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the entries as JSON.")] = False,
) -> None:
    """The kept words: each word, and the label and colour the detector saw of the object it names."""
    import json

    from rich.table import Table

    entries = _word_store(data_dir).entries()
    if as_json:
        console.print_json(json.dumps([e.to_dict() for e in entries]))
        return
    if not entries:
        console.print("no words are kept")
        return
    table = Table("word", "seen as", "colour")
    for e in entries:
        table.add_row(e.word, e.seen.label, e.seen.color or "-")
    console.print(table)


@words_app.command("forget")
def words_forget(
    word: Annotated[str, typer.Argument(help="The word to forget (every object it was kept for).")],
    data_dir: DataDirOpt = None,
) -> None:
    """Forget a kept word; later sessions no longer know it (running ones keep what they were taught)."""
    removed = _word_store(data_dir).forget(word.strip().lower())
    console.print(f"forgot {word!r} ({removed} {'entry' if removed == 1 else 'entries'})")


def _word_store(data_dir: Path | None):
    """The kept words of a folder that has them: a mistyped folder is an error, not a new, empty one."""
    from seeask.app.session_sqlite import default_data_dir
    from seeask.app.word_store import FILENAME, WordStore

    folder = data_dir if data_dir is not None else default_data_dir()
    if not (folder / FILENAME).is_file():
        raise SeeAskError(f"--data-dir {folder}: no kept words there ({FILENAME} not found)")
    return WordStore(folder)
