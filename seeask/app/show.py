"""Terminal rendering of scenes and beliefs with rich (tables with probability bars)."""

from __future__ import annotations

from collections import Counter

from rich.markup import escape
from rich.table import Table

from seeask.probability import percent
from seeask.scene import Scene

BAR_WIDTH = 24
CHART_TOP = 5  # the chat's belief chart shows the most likely few; the rest are summed in one line
CHART_FLOOR = 0.01  # objects less likely than this are left to the summary line even among the top few


def scene_summary(scene: Scene) -> str:
    counts = Counter(obj.name for obj in scene.objects)
    kinds = ", ".join(f"{name} x{k}" if k > 1 else name for name, k in counts.most_common())
    return f"[bold]Scene:[/] {len(scene)} object{'s' if len(scene) != 1 else ''} ({kinds})"


def belief_table(scene: Scene, probs: dict[str, float], title: str = "belief") -> Table:
    table = Table(title=title, title_justify="left", show_edge=False)
    table.add_column("object")
    table.add_column("label")
    table.add_column("colour")
    table.add_column("P", justify="right")
    table.add_column("")
    for obj in scene.objects:
        p = probs[obj.id]
        color = obj.attributes.get("color")
        color_text = max(color, key=color.get) if isinstance(color, dict) else ""
        bar = "█" * round(p * BAR_WIDTH)
        table.add_row(escape(obj.id), escape(obj.name), escape(color_text), f"{p:.3f}", f"[green]{bar}[/]")
    return table


def belief_chart(scene: Scene, probs: dict[str, float], top: int = CHART_TOP) -> Table:
    """The belief as a compact bar chart, most likely first: id, what it is, a bar, a percentage. Only
    the first ``top`` objects at CHART_FLOOR or above get a bar; the rest are one summary line, so a
    30-object scene stays a few lines."""
    chart = Table.grid(padding=(0, 1))
    for _ in range(3):
        chart.add_column()
    chart.add_column(justify="right")
    ranked = sorted(scene.objects, key=lambda obj: -probs[obj.id])
    shown = [obj for k, obj in enumerate(ranked[:top]) if k == 0 or probs[obj.id] >= CHART_FLOOR]
    for obj in shown:
        p = probs[obj.id]
        filled = round(p * BAR_WIDTH)
        color = obj.attributes.get("color")
        what = f"{max(color, key=color.get)} {obj.name}" if isinstance(color, dict) else obj.name
        bar = f"[green]{'█' * filled}[/][dim]{'░' * (BAR_WIDTH - filled)}[/]"
        chart.add_row(escape(obj.id), escape(what), bar, percent(p))
    rest = ranked[len(shown) :]
    if rest:
        others = sum(probs[obj.id] for obj in rest)
        chart.add_row("", f"[dim]{len(rest)} more[/]", "", f"[dim]{percent(others)}[/]")
    return chart
