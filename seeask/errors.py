"""The exceptions SeeAsk raises for bad input, so callers can catch one family and print one line.

Every message names what was wrong (the field, the text, the missing file) and, where it helps, what
would be accepted instead. The command line prints ``str(error)`` and exits non-zero; it never shows a
traceback for these.
"""


class SeeAskError(Exception):
    """Base class of every error caused by input SeeAsk was given, not by a bug in SeeAsk."""


class SceneError(SeeAskError, ValueError):
    """A scene file or dict is unreadable or invalid; the message names the bad field."""


class InstructionError(SeeAskError, ValueError):
    """An instruction is empty, is not English SeeAsk can parse, or names nothing in the scene."""


class AnswerError(SeeAskError, ValueError):
    """An answer fits no reading of the question that was asked (neither a response nor a description)."""


class DialogueError(SeeAskError, RuntimeError):
    """The agent was used out of order: an answer before an instruction, or after the grasp.

    ``problem`` names which ("not_started", "finished", or "" for any other misuse), so a face that is
    not Python (the HTTP API) can say what to send instead in its own words; ``grasped`` is the object
    of a finished dialogue.
    """

    def __init__(self, message: str, problem: str = "", grasped: str | None = None):
        super().__init__(message)
        self.problem = problem
        self.grasped = grasped


class ModelNotFoundError(SeeAskError, FileNotFoundError):
    """A model (spaCy pipeline, sentence embeddings, vision weights) is not installed or not found."""


class ImageError(SeeAskError, ValueError):
    """An image (photo or depth map) cannot be read, or its size does not fit what it is used with."""


class LabelsError(SeeAskError, ValueError):
    """A file of labels drawn by hand on real photos (boxes, names, colours, split) is unreadable or does
    not fit its photos; the message names the photo and the field."""


class SceneWarning(UserWarning):
    """A scene file holds a key SeeAsk does not know: it is kept and written back, but nothing uses it."""
