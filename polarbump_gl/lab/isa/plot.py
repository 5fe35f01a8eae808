"""Method error against fragment busy cycles, one panel per AMD family, Pareto front marked."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.formats.files import write_atomic
from polarbump_gl.lab.isa.report import LEVEL, NAMES, busiest, fronts, methods_of, worst_p99
from polarbump_gl.lab.plot_style import method_legend, method_styles
from polarbump_gl.metrics import ERROR_BASELINE


def plot(isa: dict, bench: dict, drawn: dict, path: Path) -> bool:
    """False without matplotlib (the `plot` extra)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fams = list(isa["families"])
    front = fronts(isa, bench, drawn)
    cols = min(3, len(fams))
    rows_n = (len(fams) + cols - 1) // cols
    fig, axes = plt.subplots(
        rows_n, cols, figsize=(6.0 * cols + (0 if len(fams) % cols else 2.0), 4.8 * rows_n), squeeze=False
    )
    floor = 0.01  # p99 of 0 on a log axis
    styles = method_styles(methods_of(isa))
    shown: set[str] = set()
    for ax, fam in zip(axes.flat, fams):
        pts = {}
        for m in methods_of(isa):
            e = worst_p99(bench, m)
            if e is None:
                continue
            pts[m] = (busiest(isa, fam, drawn, m)["busy_cycles"], max(e, floor))
            on = m in front[fam]
            color, marker = styles[m]
            ax.plot(*pts[m], marker, color=color, ms=8 if on else 6, mec="black" if on else color)
            shown.add(m)
        xy = sorted(pts[m] for m in front[fam])
        if xy:
            xs, ys = zip(*xy)
            ax.step(xs, ys, where="post", color="black", lw=0.8, ls="--", label="Pareto front")
        ax.axhline(LEVEL, color="tab:green", lw=0.8, ls=":", label="1/255 (one 8-bit level)")
        ax.set_yscale("log")
        ax.set_xlabel("fragment busy cycles per wave (ACO estimate)")
        ax.set_ylabel(f"method error p99 vs {ERROR_BASELINE}, worst scene, levels")
        ax.set_title(f"{fam} ({NAMES.get(fam, '?')})", fontsize=10)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7, loc="best")
    for ax in list(axes.flat)[len(fams) :]:
        ax.axis("off")
    fig.suptitle(f"polarbump_gl: method error against AMD GPU code cost, Mesa {isa['meta']['mesa']} ACO", fontsize=11)
    spare = list(axes.flat)[len(fams) :]
    fig.tight_layout(rect=(0, 0, method_legend(fig, styles, shown, spare[0] if spare else None), 1))
    write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=100, format="png"))
    plt.close(fig)
    return True
