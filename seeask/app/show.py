"""Terminal rendering of scenes and beliefs with rich (tables with probability bars)."""

from __future__ import annotations

from collections import Counter

from rich.table import Table

from seeask.scene import Scene

BAR_WIDTH = 24


def scene_summary(scene: Scene) -> str:
    counts = Counter(obj.name for obj in scene.objects)
    kinds = ", ".join(f"{name} x{k}" if k > 1 else name for name, k in counts.most_common())
    return f"[bold]Scene:[/] {len(scene)} objects ({kinds})"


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
        table.add_row(obj.id, obj.name, color_text, f"{p:.3f}", f"[green]{bar}[/]")
    return table
