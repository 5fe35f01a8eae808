"""One marker and colour per method, shared by every scatter plot of methods (the benchmark's and the
GPU code's), and keyed in one legend beside the panels: labels written beside the points printed on
top of each other where methods measure alike (polar-world, polar-world-lean, tbn-world, ...)."""

from __future__ import annotations

MARKERS = "osD^vP*Xhd<>"  # 12 shapes
COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#4d4d4d", "#bcbd22", "#17becf"]


def method_styles(names) -> dict[str, tuple[str, str]]:
    """{method: (colour, marker)} by position in `names` (the registry's order): the i-th gets colour
    i mod 10 and shape i mod 12, so no two of the first 60 methods share both, and neighbours
    differ in each."""
    return {n: (COLOURS[i % len(COLOURS)], MARKERS[i % len(MARKERS)]) for i, n in enumerate(names)}


def method_legend(fig, styles: dict[str, tuple[str, str]], shown: set[str], spare_ax=None) -> float:
    """The key of every method drawn: in `spare_ax` (an empty panel) when there is one, else to the
    right of the panels; returns the share of the figure's width the panels keep (tight_layout's rect)."""
    from matplotlib.lines import Line2D

    handles = [
        Line2D([], [], ls="", marker=marker, color=colour, ms=6, label=name)
        for name, (colour, marker) in styles.items()
        if name in shown
    ]
    handles.append(Line2D([], [], ls="", marker="o", mfc="none", mec="black", ms=8, label="on the Pareto front"))
    if spare_ax is not None:
        spare_ax.legend(handles=handles, loc="center", fontsize=8, frameon=False, title="method", ncol=2)
        return 1.0
    fig.legend(handles=handles, loc="center right", fontsize=8, frameon=False, title="method", title_fontsize=9)
    return 0.87
