"""The chat's own words (help, new, quit) and its help, one source for the terminal chat and the page.

Whatever else a person types is an instruction or an answer for the robot; these few words are for the
chat itself, so "help" while a question is pending shows the help instead of being read as an answer.
"""

from __future__ import annotations

from typing import Literal

HELP_WORDS = ("help", "?")
NEW_WORDS = ("new", "restart")
QUIT_WORDS = ("quit", "exit", "bye", "goodbye")  # the terminal's only: a page is left by closing it

# paragraphs without line breaks of their own: the terminal and the page each wrap them to their width
TALKING = (
    'Tell the robot what you want, as you would a person: "give me the cup", "the red mug on the left". '
    'Then answer its questions in your own words: "yes", "no, the blue one", "the one behind the bowl", '
    '"I\'m not sure". "what?" makes it repeat the question. After a grasp, "no wait, the other one" or '
    '"not that one" goes on. Teach it a word it does not know: "that\'s a stapler", "the pencil is the '
    'black one".'
)
COMMANDS = {
    "terminal": "Commands: help (this text), new or restart (a new instruction on the same scene), "
    "quit or exit (leave; Ctrl-D and Ctrl-C too).",
    "page": "Commands: help (this text), new or restart (a new instruction on the same scene). "
    "The scene menu changes the table; a photo of your own becomes one.",
}


def command_of(text: str) -> Literal["help", "new", "quit"] | None:
    """Which of the chat's own words ``text`` is, if any ("Help!", " quit." count; "help me" does not)."""
    word = text.strip().lower().rstrip(".!")
    for command, words in (("help", HELP_WORDS), ("new", NEW_WORDS), ("quit", QUIT_WORDS)):
        if word in words:
            return command
    return None


def help_text(face: Literal["terminal", "page"]) -> str:
    """The help: how to talk to the robot (the same everywhere), then the commands of this face."""
    return f"{TALKING}\n{COMMANDS[face]}"
