import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from seeask.errors import InstructionError
from seeask.language.expression import parse_expression


@pytest.mark.parametrize(
    ("text", "structure"),
    [
        ("give me the cup", "cup"),
        ("Give me the blue cup on the left in front of the red cup", "cup blue left front of (cup red)"),
        ("the cup left of the bowl behind the bottle", "cup left of (bowl behind of (bottle))"),
        ("could you please hand me the mug at the back right", "mug back right"),
        ("give me something to drink from", "something to drink from"),
        ("the leftmost cup", "cup x-#1"),
        ("the left-most bottle", "bottle x-#1"),
        ("the cup furthest to the right", "cup x+#1"),
        ("the biggest bowl", "bowl area+#1"),
        ("the second mug from the right", "mug x+#2"),
        ("the third cup from the left", "cup x-#3"),
        ("the cup that is not red", "cup not red"),
        ("the cup which isn't on the left", "cup not left"),
        ("the cup closest to the bowl", "cup near+#1 to bowl"),
        ("the one closest to me", "<any> y-#1@me"),
        ("the cup on the left side of the table", "cup left of the table"),
        ("the bottle behind the plate on the right", "bottle behind of (plate right)"),
        ("the red can on the left", "can red left"),
        ("the green apple", "apple green"),
        ("the grey mug", "mug gray"),
        ("the orange to the right of the wine glass", "orange right of (wine glass)"),
        ("the orange cup", "cup orange"),
    ],
)
def test_decomposition(text, structure):
    assert parse_expression(text).describe() == structure


@pytest.mark.parametrize(
    ("text", "structure"),
    [
        ("the other one to the right", "other <any> right"),
        ("the one next to it", "<any> near of (<it>)"),
        ("the cup to its left", "cup left of (<it>)"),
        ("the red one", "<any> red"),
    ],
)
def test_anaphora_in_answers(text, structure):
    assert parse_expression(text, allow_anaphora=True).describe() == structure


@pytest.mark.parametrize("text", ["", "   ", "hello", "please", "the", "give me it", "?!"])
def test_empty_and_contentless_instructions_are_rejected(text):
    with pytest.raises(InstructionError):
        parse_expression(text)


@settings(max_examples=150, deadline=None)
@given(st.text(max_size=80))
def test_arbitrary_text_parses_or_raises_instruction_error(text):
    try:
        entity = parse_expression(text, allow_anaphora=True)
    except InstructionError:
        return
    assert isinstance(entity.describe(), str)
