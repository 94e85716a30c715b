"""The numbers of docs/results.md and the README's result paragraphs are the runs' numbers.

Both are rendered from templates (docs/templates/) and the JSON the benchmarks wrote
(``seeask.app.bench.docs_render``). These tests fail when a committed page disagrees with what its
template renders from the committed JSON (a number edited by hand, or a run committed without
rendering), and when a template writes a number into its prose by hand instead of taking it from a run.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from seeask.app.bench.docs_render import (
    FIXED,
    PLACEHOLDER,
    REGION,
    SOURCES,
    TemplateError,
    fixed_numbers,
    lookup,
    render,
    rendered_docs,
)

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
TEMPLATES = sorted((DOCS / "templates").glob("*.md"))
# a number as results are written: a decimal, a percentage, a signed difference
RESULT_NUMBER = re.compile(r"(?<![\w.])[+-]?\d+(?:\.\d+)?%|(?<![\w.])[+-]?\d+\.\d+(?![\w.])")


def test_every_rendered_page_is_what_its_template_gives_from_the_committed_runs():
    for path, text in rendered_docs(DOCS, ROOT / "README.md").items():
        committed = path.read_text(encoding="utf-8")
        if committed != text:
            diff = next(
                (f"line {i + 1}:\n  committed: {a}\n  rendered:  {b}")
                for i, (a, b) in enumerate(zip(committed.splitlines(), text.splitlines(), strict=False))
                if a != b
            )
            where = path.relative_to(ROOT)
            pytest.fail(f"{where} disagrees with its runs (seeask bench render-docs): {diff}")


def test_the_readme_renders_its_result_paragraphs():
    regions = REGION.findall((ROOT / "README.md").read_text(encoding="utf-8"))
    assert {name for _, name, _, _ in regions} == {"readme-intro.md", "readme-results.md"}


def _prose(template: str) -> str:
    """The template without placeholders, HTML comments, code spans and tables' header rules."""
    text = PLACEHOLDER.sub(" ", FIXED.sub("", SOURCES.sub("", template)))
    text = re.sub(r"<!--.*?-->", " ", text, flags=re.S)
    return re.sub(r"`[^`]*`", " ", text)


@pytest.mark.parametrize("template", TEMPLATES, ids=lambda p: p.name)
def test_no_template_writes_a_result_number_by_hand(template):
    text = template.read_text(encoding="utf-8")
    allowed = fixed_numbers(text)
    by_hand = sorted({n for n in RESULT_NUMBER.findall(_prose(text)) if n.lstrip("+-") not in allowed})
    assert not by_hand, f"{template.name} states {by_hand} without a placeholder or a fixed-numbers entry"


def test_a_number_edited_by_hand_is_caught(tmp_path):
    """The check above is not vacuous: a page with one number changed no longer matches its render."""
    results = (DOCS / "results.md").read_text(encoding="utf-8")
    template = (DOCS / "templates" / "results.md").read_text(encoding="utf-8")
    rendered = render(template, DOCS, "results.md")
    assert rendered == results
    first = RESULT_NUMBER.search(results.split("## Table II")[0])
    edited = results[: first.start()] + "99.9" + results[first.end() :]
    assert edited != rendered


def test_the_template_language_by_hand(tmp_path):
    (tmp_path / "run.json").write_text(
        '{"methods": [{"method": "A", "success": {"mean": 0.871, "low": 0.85, "high": 0.892}}, '
        '{"method": "B", "success": {"mean": 0.725, "low": 0.7, "high": 0.75}}], "rows": {"0.05": {"x": 2}}}'
    )
    template = (
        "<!-- sources: run=run.json -->\n<!-- fixed numbers: 22% -->\n"
        "A {{ run:methods[method=A].success.mean | pct }}% {{ run:methods[method=A].success | ci }}, "
        "lead {{ run:methods[method=A].success.mean - run:methods[method=B].success.mean | spct }}, "
        "{{ run:rows.0.05.x | int }}\n"
    )
    assert render(template, tmp_path) == "A 87.1% 87.1 [85.0, 89.2], lead +14.6, 2\n"
    with pytest.raises(TemplateError, match="unknown source 'nope'"):
        render("<!-- sources: run=run.json -->\n{{ nope:x }}", tmp_path)
    with pytest.raises(TemplateError, match="selects 0 entries"):
        render("<!-- sources: run=run.json -->\n{{ run:methods[method=C].success.mean }}", tmp_path)
    with pytest.raises(TemplateError, match="unknown format"):
        render("<!-- sources: run=run.json -->\n{{ run:methods[method=A].success.mean | pct9 }}", tmp_path)
    assert lookup({"a": [{"k": "x", "v": 1}]}, "a[k=x].v", "here") == 1
    assert lookup({"a": [3, 4]}, "a.1", "here") == 4
