"""Numbers in the docs come from the runs: docs/results.md and the README's result paragraphs are
rendered from templates (docs/templates/) and the JSON the benchmarks wrote.

A template is Markdown with placeholders:

* ``{{ SOURCE:PATH | FORMAT }}``: a value of a JSON source. PATH is dot-separated keys or list
  positions; a list is narrowed by ``[key=value]`` filters until one element is left
  (``methods[method=SeeAsk].success.mean``).
* ``{{ SOURCE:PATH - SOURCE:PATH | FORMAT }}``: the difference of two values (or ``+``, their sum).
* ``{{ table:SOURCE }}``, ``{{ paired:SOURCE }}``, ``{{ ambiguity:SOURCE }}``: a benchmark summary's
  tables, as its summary.md has them.

Its first line names the sources, paths relative to the docs folder:
``<!-- sources: main=results/summary.json knowno=../seeask/sim/bench/data/knowno.json -->``, and a line
``<!-- fixed numbers: 22.0 92.0 -->`` lists the numbers its prose may state without a placeholder (the
paper's own; tests/test_docs_numbers.py checks that no other number is written in by hand). In the README,
each region from ``<!-- rendered from templates/NAME.md ... -->`` to ``<!-- end rendered -->`` is the
template NAME rendered. ``seeask bench render-docs`` renders them all (``--check``: only say what
differs); ``seeask bench --render-docs`` renders them after a run.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from functools import cache
from pathlib import Path

from seeask.errors import SeeAskError
from seeask.sim.bench.benchmark import ambiguity_markdown, comparison_table, estimate_text, markdown_table
from seeask.sim.bench.comparisons import p_text

PLACEHOLDER = re.compile(r"\{\{(.*?)\}\}", re.S)
SOURCES = re.compile(r"<!-- sources: (.*?) -->")
FIXED = re.compile(r"<!-- fixed numbers: (.*?) -->")
REGION = re.compile(
    r"(<!-- rendered from templates/([\w.-]+\.md)[^>]*-->\n)(.*?)(<!-- end rendered -->)", re.S
)
TEMPLATES = "templates"
RESULTS = "results.md"

FORMATS: dict[str, Callable] = {
    "pct": lambda v: f"{100 * v:.1f}",
    "pct0": lambda v: f"{100 * v:.0f}",
    "spct": lambda v: f"{100 * v:+.1f}",
    "f1": lambda v: f"{v:.1f}",
    "f2": lambda v: f"{v:.2f}",
    "f3": lambda v: f"{v:.3f}",
    "f4": lambda v: f"{v:.4f}",
    "g6": lambda v: f"{v:.6g}",
    "sf2": lambda v: f"{v:+.2f}",
    "int": lambda v: f"{round(v):d}",
    "min": lambda v: f"{v / 60:.1f}",
    "ci": lambda v: estimate_text(v, "{:.1f}", 100),
    "ci2": lambda v: estimate_text(v),
    "sci": lambda v: estimate_text(v, "{:+.1f}", 100),
    "sci2": lambda v: estimate_text(v, "{:+.2f}"),
    "p": p_text,
    "str": str,
    "range": lambda v: f"{100 * v['min']:.1f} - {100 * v['max']:.1f}",
    "len": lambda v: str(len(v)),
    "span": lambda v: f"{v[0]}-{v[-1]}" if len(v) > 1 else str(v[0]),
    "family": lambda paired: str(sum(not c["primary"] and c["holm_adjusted_p"] is not None for c in paired)),
}
TABLES: dict[str, Callable[[dict], str]] = {
    "table": lambda s: markdown_table(s["methods"]),
    "paired": lambda s: comparison_table(s["paired"]),
    "ambiguity": lambda s: ambiguity_markdown(s["ambiguity"]),
}


class TemplateError(SeeAskError):
    """A docs template that names an unknown source, path or format."""


def sources_of(template: str, docs: Path) -> dict[str, Path]:
    found = SOURCES.search(template)
    if not found:
        raise TemplateError("a docs template starts with <!-- sources: name=path ... -->")
    pairs = [item.split("=", 1) for item in found.group(1).split()]
    return {name: (docs / path).resolve() for name, path in pairs}


def fixed_numbers(template: str) -> set[str]:
    found = FIXED.search(template)
    return set(found.group(1).split()) if found else set()


@cache
def _load(path: Path) -> dict:
    if not path.is_file():
        raise TemplateError(f"{path} is missing: run the benchmark that writes it")
    return json.loads(path.read_text(encoding="utf-8"))


def lookup(data, path: str, where: str):
    """The value at ``path`` (module docstring) in ``data``."""
    value = data
    segments = path.split(".")
    while segments:
        segment = segments.pop(0)
        while isinstance(value, dict) and segment.split("[")[0] not in value and segments:
            segment += "." + segments.pop(0)  # a key with a dot in it, such as a rate "0.05"
        key, *filters = re.findall(r"[^\[\]]+", segment)
        if isinstance(value, list) and key.isdigit() and int(key) < len(value):
            value = value[int(key)]  # a list's element by position
            continue
        if not isinstance(value, dict) or key not in value:
            raise TemplateError(f"{where}: no {key!r} in {path!r}")
        value = value[key]
        for f in filters:
            field, _, wanted = f.partition("=")
            value = [item for item in value if str(item.get(field)) == wanted]
        if filters:
            if len(value) != 1:
                raise TemplateError(f"{where}: {segment!r} selects {len(value)} entries, not one")
            value = value[0]
    return value


def _value(term: str, sources: dict[str, Path], where: str):
    name, _, path = term.strip().partition(":")
    if name not in sources:
        raise TemplateError(f"{where}: unknown source {name!r} (the template names {', '.join(sources)})")
    return lookup(_load(sources[name]), path, where)


def _placeholder(body: str, sources: dict[str, Path], where: str) -> str:
    body = " ".join(body.split())
    kind, _, rest = body.partition(":")
    if kind in TABLES and rest in sources:
        return TABLES[kind](_load(sources[rest]))
    expression, _, fmt = body.partition("|")
    fmt = fmt.strip() or "str"
    if fmt not in FORMATS:
        raise TemplateError(f"{where}: unknown format {fmt!r}; use {', '.join(FORMATS)}")
    terms = re.split(r"\s([+-])\s", expression)
    value = _value(terms[0], sources, where)
    for sign, term in zip(terms[1::2], terms[2::2], strict=True):
        other = _value(term, sources, where)
        value = value + other if sign == "+" else value - other
    return FORMATS[fmt](value)


def render(template: str, docs: Path, name: str = "template") -> str:
    """The template with every placeholder replaced, its sources and fixed-numbers lines dropped."""
    sources = sources_of(template, docs)
    body = FIXED.sub("", SOURCES.sub("", template, count=1), count=1).lstrip("\n")

    def one(match: re.Match) -> str:
        return _placeholder(match.group(1), sources, f"{name}, {{{{{match.group(1).strip()}}}}}")

    return PLACEHOLDER.sub(one, body)


def rendered_docs(docs: Path, readme: Path) -> dict[Path, str]:
    """Every rendered file's path and its new text."""
    _load.cache_clear()
    templates = docs / TEMPLATES
    out = {docs / RESULTS: render((templates / RESULTS).read_text(encoding="utf-8"), docs, RESULTS)}
    text = readme.read_text(encoding="utf-8")

    def region(match: re.Match) -> str:
        rendered = render((templates / match.group(2)).read_text(encoding="utf-8"), docs, match.group(2))
        return match.group(1) + rendered.rstrip("\n") + "\n" + match.group(4)

    out[readme] = REGION.sub(region, text)
    return out


def render_docs(docs: Path, readme: Path, write: bool = True) -> list[Path]:
    """Render the docs; the files whose text changes (written unless ``write`` is False)."""
    changed = []
    for path, text in rendered_docs(docs, readme).items():
        if not path.is_file() or path.read_text(encoding="utf-8") != text:
            changed.append(path)
            if write:
                path.write_text(text, encoding="utf-8")
    return changed
