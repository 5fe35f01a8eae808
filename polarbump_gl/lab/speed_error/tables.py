"""Bench results as tables, CSV and the scatter plot: formatting only, nothing is measured here."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from polarbump_gl.formats.files import output_folder, write_atomic
from polarbump_gl.formats.output.frame import save_png
from polarbump_gl.lab.method_roles import (
    BASELINE,
    DERIV_TBN,
    FETCH,
    PAPER_POLAR,
    SAFE_POLAR,
    STABLE_POLAR,
    TABLE_POLAR,
    TWIST_POLAR,
    VERTEX_POLAR,
)
from polarbump_gl.lab.plot_style import method_legend, method_styles
from polarbump_gl.lab.speed_error import nir
from polarbump_gl.lab.speed_error.run import LEVEL, to_json

CSV_FIELDS = [
    "scene",
    "method",
    "median_ms",
    "min_ms",
    "max_ms",
    "frames",
    "mpix_s",
    "ratio_tbn",
    "ratio_fetch",
    "impl_max",
    "impl_p99",
    "impl_mean",
    "impl_over1_pct",
    "impl_angle_max",
    "method_max",
    "method_p99",
    "method_mean",
    "method_over1_pct",
    "method_angle_max",
    "verified",
    "bytes_per_vertex",
    *(k for k in nir.KINDS if k != "other"),  # the fragment shader's op counts, as csv_rows writes them
    "vertex_alu",
]


def csv_rows(result: dict) -> list[dict]:
    rows = []
    for sname, s in result["scenes"].items():
        for n, r in s["results"].items():
            meta = result["methods"][n]
            ops = (meta["ops"] or {}).get("fragment") or {}
            row = {
                "scene": sname,
                "method": n,
                **{
                    k: r["time"][k]
                    for k in ("median_ms", "min_ms", "max_ms", "frames", "mpix_s", "ratio_tbn", "ratio_fetch")
                },
                "verified": r["verified"],
                "bytes_per_vertex": meta["bytes_per_vertex"],
                "vertex_alu": ((meta["ops"] or {}).get("vertex") or {}).get("alu"),
            }
            for kind in ("impl", "method"):
                st = r[kind] or {}
                for k in ("max", "p99", "mean", "over1_pct", "angle_max"):
                    row[f"{kind}_{k}"] = st.get(k)
            row.update({k: ops.get(k) for k in nir.KINDS if k != "other"})
            rows.append(row)
        if s.get("peer"):
            p = s["peer"]
            rows.append(
                {
                    "scene": sname,
                    "method": "pyrender (peer)",
                    **{k: p.get(k) for k in ("median_ms", "min_ms", "max_ms", "frames", "mpix_s")},
                    "ratio_tbn": p["median_ms"] / s["results"][BASELINE]["time"]["median_ms"],
                }
            )
    return rows


def _f(x, digits=2) -> str:
    if x is None:
        return "–"
    if isinstance(x, bool):
        return "yes" if x else "**no**"
    if isinstance(x, (int, np.integer)):
        return str(x)
    return f"{x:.{digits}f}"


def _err(st) -> str:
    if st is None:
        return "no mirror"
    over = st.get("over1_pct")
    return f"{_f(st['max'])} / {_f(st['p99'])} / {_f(st['mean'], 3)}" + (
        f" / {_f(over, 3)}%" if over is not None else ""
    )


def markdown_tables(result: dict) -> str:
    lines = []
    cfg = result["meta"]["config"]
    w, h = cfg["size"]
    for sname, s in result["scenes"].items():
        lines += [
            f"### Scene `{sname}`: {s['triangles']:,} triangles, {s['vertices']:,} vertices, "
            f"{s['covered_pixels']:,} covered pixels of {w}x{h}",
            "",
            "| variant | frame ms: median (min–max) | Mpix/s | × tbn | × fetch | impl. error, levels: "
            "max / p99 / mean / pixels > 1 | method error, levels: max / p99 / mean / pixels > 1 | "
            "L'' max °: impl. / method | "
            "B/vertex | verified |",
            "| --- | --- | ---: | ---: | ---: | --- | --- | --- | ---: | --- |",
        ]
        front = set(result.get("analysis", {}).get("pareto", {}).get(sname, []))
        for n, r in s["results"].items():
            t = r["time"]
            ang = f"{_f(r['impl']['angle_max'], 3) if r['impl'] else '–'} / {_f(r['method']['angle_max'], 2)}"
            name = f"**{n}**" if n in front else n
            lines.append(
                f"| {name} | {_f(t['median_ms'])} ({_f(t['min_ms'])}–{_f(t['max_ms'])}) | "
                f"{_f(t['mpix_s'], 1)} | {_f(t['ratio_tbn'])} | {_f(t['ratio_fetch'])} | {_err(r['impl'])} | "
                f"{_err(r['method'])} | {ang} | {result['methods'][n]['bytes_per_vertex']} | "
                f"{_f(r['verified'])} |"
            )
        if s.get("peer"):
            p = s["peer"]
            lines.append(
                f"| pyrender (peer) | {_f(p['median_ms'])} ({_f(p['min_ms'])}–{_f(p['max_ms'])}) | "
                f"{_f(p['mpix_s'], 1)} | {_f(p['median_ms'] / s['results'][BASELINE]['time']['median_ms'])} | "
                f"– | not comparable | not comparable | – | 32 | – |"
            )
        lines += [
            "",
            "Bold: on the Pareto front of frame time against method error p99. Levels: linear intensity x 255, "
            "1 = 1/255; 'pixels > 1' is the share of covered pixels more than one level off.",
            "",
        ]
    lines += [ops_table(result), ""]
    return "\n".join(lines)


def ops_table(result: dict) -> str:
    rows = ["### Fragment-shader op counts (Mesa final NIR, `MESA_GLSL=dump`)", ""]
    fetch = (result["methods"].get(FETCH) or {}).get("ops")
    if not any(m["ops"] for m in result["methods"].values()):
        return "\n".join(rows + ["This driver printed no NIR for these shaders, so no op counts are given."])
    model = result.get("analysis", {}).get("model", {})
    rows += [
        "| variant | ALU | fmul | fadd | ffma | fsin+fcos | frsq+fsqrt | fdiv+frcp | atan2 | asin | tex | "
        "fddx+fddy | other | transform ALU (vs fetch) | vertex ALU | model ns/px |",
        "| --- | " + "---: | " * 15,
    ]
    for n, meta in result["methods"].items():
        ops = meta["ops"]
        if not ops:
            rows.append(f"| {n} | " + "– | " * 15)
            continue
        f = ops["fragment"]
        delta = f["alu"] - fetch["fragment"]["alu"] if fetch else None
        mod = model.get(n, {}).get("total_ns_px")
        rows.append(
            f"| {n} | "
            + " | ".join(str(f[k]) for k in nir.KINDS)
            + f" | {_f(delta)} | {ops.get('vertex', {}).get('alu', '–')} | {_f(mod)} |"
        )
    rows += [
        "",
        "ALU excludes moves (mov, vecN). atan2/asin count Mesa's polynomial expansions, whose ops are "
        "already in the other columns. 'transform' = this variant's ALU minus fetch's: the cost of building "
        "the tangent space and taking L and H into it. 'model ns/px' = the counts priced at the measured "
        "per-op costs below.",
    ]
    return "\n".join(rows)


def paper_table(result: dict) -> str:
    m = result["methods"]
    fetch = (m.get(FETCH) or {}).get("ops")
    if not fetch:
        return ""
    f0 = fetch["fragment"]
    rows = [
        "| | fmul | fadd+ffma | table look-ups (tex) | frsq (normalize) | sin/cos | atan2 / asin | all ALU |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
        "| paper, eq. 1 (tbn), L and H | 18 | 12 | 0 | 2 | 0 | 0 / 0 | – |",
        "| paper, eq. 5 (polar), L and H | 12 | 6 | 12 | 0 | 0 | not counted | – |",
    ]
    for n in m:
        if not m[n]["ops"] or not (
            n in (BASELINE, PAPER_POLAR, DERIV_TBN, VERTEX_POLAR)
            or n.startswith((TABLE_POLAR, STABLE_POLAR, TWIST_POLAR, SAFE_POLAR))
        ):
            continue
        f = m[n]["ops"]["fragment"]
        d = {k: f[k] - f0[k] for k in f}
        rows.append(
            f"| measured {n} minus fetch | {d['fmul']} | {d['fadd'] + d['ffma']} | {d['tex']} | "
            f"{d['frsq_fsqrt']} | {d['fsin_fcos']} | {d['atan']} / {d['asin']} | {d['alu']} |"
        )
    return "\n".join(rows)


def opcost_table(costs: dict | None, latency: dict | None = None) -> str:
    if not costs:
        return "Per-op costs were not measured (--no-opcost)."
    order = [
        "fmul",
        "fadd",
        "frsq",
        "fsqrt",
        "fdiv",
        "fddx",
        "fsin",
        "fcos",
        "asin",
        "atan2",
        "tex-nearest",
        "tex-linear",
    ]
    rows = [
        "| ns per op per pixel | " + " | ".join(order) + " | probe itself, per pixel |",
        "| --- | " + "---: | " * (len(order) + 1),
        "| throughput (independent ops) | "
        + " | ".join(_f(costs[k], 3) for k in order)
        + f" | {_f(costs['base'], 2)} |",
    ]
    if latency:
        rows.append(
            "| latency (dependent chain) | "
            + " | ".join(_f(latency[k], 3) for k in order)
            + f" | {_f(latency['base'], 2)} |"
        )
    return "\n".join(rows)


def write_csv(result: dict, path: Path) -> None:
    def write(tmp: Path) -> None:
        with open(tmp, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=CSV_FIELDS, extrasaction="ignore")
            w.writeheader()
            for row in csv_rows(result):
                w.writerow(row)

    write_atomic(path, write)


def plot(result: dict, path: Path) -> bool:
    """Frame time against method error p99 per scene, Pareto front marked. False without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    scenes = list(result["scenes"].items())
    cols = 2 if len(scenes) > 1 else 1
    rows_n = (len(scenes) + cols - 1) // cols
    fig, axes = plt.subplots(rows_n, cols, figsize=(7.5 * cols + 2.0, 5.2 * rows_n), squeeze=False)
    floor = 0.01
    styles = method_styles(dict.fromkeys(n for _, s in scenes for n in s["results"]))
    for ax, (sname, s) in zip(axes.flat, scenes):
        res = s["results"]
        front = result["analysis"]["pareto"][sname]
        for n, r in res.items():
            t, e = r["time"], max(r["method"]["p99"], floor)
            color, marker = styles[n]
            ax.errorbar(
                t["median_ms"],
                e,
                xerr=[[t["median_ms"] - t["min_ms"]], [t["max_ms"] - t["median_ms"]]],
                fmt=marker,
                color=color,
                ms=8 if n in front else 6,
                mec="black" if n in front else color,
                elinewidth=0.8,
                capsize=2,
            )
        pts = sorted((res[n]["time"]["median_ms"], max(res[n]["method"]["p99"], floor)) for n in front)
        if pts:
            xs, ys = zip(*pts)
            ax.step(xs, ys, where="post", color="black", lw=0.8, ls="--", label="Pareto front")
        ax.axhline(LEVEL, color="tab:green", lw=0.8, ls=":", label="1/255 (one 8-bit level)")
        if s.get("peer"):
            ax.axvline(s["peer"]["median_ms"], color="tab:purple", lw=0.8, label="pyrender frame")
        ax.set_yscale("log")
        ax.set_xlabel("frame time, ms (median, min–max bars)")
        ax.set_ylabel("method error p99 vs reference tbn, 8-bit levels")
        ax.set_title(f"{sname}: {s['triangles']:,} triangles", fontsize=10)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7, loc="best")
    for ax in list(axes.flat)[len(scenes) :]:
        ax.axis("off")
    m = result["meta"]["machine"]
    w, h = result["meta"]["config"]["size"]
    fig.suptitle(f"polarbump_gl bench, {w}x{h}, {m['gl_renderer']}, {m['threads']} threads", fontsize=11)
    fig.tight_layout(rect=(0, 0, method_legend(fig, styles, set(styles)), 1))
    write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=110, format="png"))
    plt.close(fig)
    return True


def write_outputs(result: dict, out: Path) -> dict[str, Path | None]:
    output_folder(out)
    paths = {"json": out / "bench.json", "csv": out / "bench.csv", "md": out / "bench.md", "png": out / "bench.png"}
    # atomic, and never over a file this run read (a --from-json result in the same folder)
    write_atomic(paths["json"], lambda tmp: tmp.write_text(json.dumps(to_json(result), indent=1) + "\n"))
    write_csv(result, paths["csv"])
    write_atomic(paths["md"], lambda tmp: tmp.write_text(markdown_tables(result) + "\n"))
    for s in result["scenes"].values():
        if s.get("peer_image") is not None:
            paths["peer_png"] = save_png(out / "bench_peer.png", s["peer_image"][::2, ::2])
    if not plot(result, paths["png"]):
        paths["png"] = None
    return paths
