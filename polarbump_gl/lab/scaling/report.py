"""docs/scaling.md from the JSON that `python render.py scaling run|compare|goals` wrote."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from polarbump_gl.lab.method_roles import BASELINE
from polarbump_gl.lab.scaling.cases import MESH_KINDS

MESH_STAGES = [
    ("load_s", "load"),
    ("normals_s", "normals"),
    ("tangents_s", "tangents"),
    ("upload_s", "upload"),
    ("first_frame_s", "first frame"),
    ("frame_s", "steady frame"),
]
MAP_STAGES = [("read_s", "read"), ("decode_s", "decode"), ("upload_s", "upload"), ("mipmaps_s", "mipmaps")]


def exponent(sizes, values) -> float | None:
    """b in value ~ size^b: the least-squares slope of log(value) over log(size)."""
    pts = [(math.log(s), math.log(v)) for s, v in zip(sizes, values) if v and v > 0 and math.isfinite(v)]
    if len(pts) < 2:
        return None
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


def _s(v) -> str:
    if v is None:
        return "-"
    return f"{v * 1e3:.1f} ms" if v < 1 else f"{v:.2f} s"


def _mb(v) -> str:
    return "-" if v is None else f"{v / 1e6:.0f}"


def _exp(b) -> str:
    """Two decimals, and never "-0.00": a constant stage's fitted slope is 0 within the last bits
    of the least-squares fit, whose sign depends on the machine's BLAS and SIMD rounding."""
    if b is None:
        return "-"
    text = f"{b:.2f}"
    return "0.00" if text == "-0.00" else text


def mesh_section(rows: list[dict]) -> list[str]:
    out = []
    for kind, title in MESH_KINDS.items():
        sel = [r for r in rows if r["kind"] == kind and "error" not in r]
        bad = [r for r in rows if r["kind"] == kind and "error" in r]
        if not sel and not bad:
            continue
        out += [f"### {title}", ""]
        head = ["size", "triangles"] + [t for _, t in MESH_STAGES] + ["peak MB", "mesh MB", "peak / mesh", "max RSS MB"]
        out += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for r in sel:
            cells = [r["size"], f"{r['triangles']:,}"] + [_s(r.get(k)) for k, _ in MESH_STAGES]
            ratio = r["traced_peak_bytes"] / r["mesh_bytes"]
            cells += [_mb(r["traced_peak_bytes"]), _mb(r["mesh_bytes"]), f"{ratio:.1f}x", _mb(r["maxrss_bytes"])]
            out.append("| " + " | ".join(cells) + " |")
        tri = [r["triangles"] for r in sel]
        exps = [_exp(exponent(tri, [r.get(k) for r in sel])) for k, _ in MESH_STAGES]
        out.append(
            "| **exponent** | | "
            + " | ".join(exps)
            + f" | {_exp(exponent(tri, [r['traced_peak_bytes'] for r in sel]))} | | | |"
        )
        for r in bad:
            out.append(f"\n{r['size']}: {r['error']}")
        out.append("")
        out.append("Dominant stage: " + "; ".join(f"{r['size']} {dominant(r)}" for r in sel) + ".")
        out.append("")
    return out


def dominant(r: dict) -> str:
    """The costliest stage of loading and showing the mesh once (the steady frame is part of
    the first, so the first frame counts only its excess over a steady one)."""
    stages = {t: r.get(k) or 0.0 for k, t in MESH_STAGES if k not in ("frame_s", "first_frame_s")}
    stages["load"] -= r.get("normals_s") or 0.0  # the normals are timed inside the load too
    stages["frame (steady)"] = r.get("frame_s") or 0.0
    stages["first-frame extra (shader compile)"] = max((r.get("first_frame_s") or 0.0) - stages["frame (steady)"], 0.0)
    name = max(stages, key=stages.get)
    return f"{name} ({_s(stages[name])})"


def map_section(rows: list[dict]) -> list[str]:
    head = ["map", "texels"] + [t for _, t in MAP_STAGES] + ["peak MB", "map MB (float32)", "max RSS MB"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    ok = [r for r in rows if "error" not in r]
    for r in rows:
        if "error" in r:
            out.append(f"| {r['side']}^2 {r['bits']}-bit | error: {r['error']} |")
            continue
        cells = [f"{r['side']}^2 {r['bits']}-bit", f"{r['side'] ** 2:,}"] + [_s(r.get(k)) for k, _ in MAP_STAGES]
        cells += [_mb(r["traced_peak_bytes"]), _mb(r["map_bytes"]), _mb(r["maxrss_bytes"])]
        out.append("| " + " | ".join(cells) + " |")
    eight = [r for r in ok if r["bits"] == 8]
    tx = [r["side"] ** 2 for r in eight]
    exps = [_exp(exponent(tx, [r.get(k) for r in eight])) for k, _ in MAP_STAGES]
    out.append("| **exponent (8-bit)** | | " + " | ".join(exps) + " | | | |")
    out.append("")
    out.append(
        "Dominant stage: "
        + "; ".join(
            f"{r['side']}^2 {r['bits']}-bit {max(MAP_STAGES, key=lambda kt, r=r: r.get(kt[0], 0))[1]}" for r in ok
        )
        + "."
    )
    return out + [""]


def compare_section(data: dict) -> list[str]:
    out = []
    if data.get("obj"):
        out += ["### OBJ readers (same file, interleaved, median of the rounds)", ""]
        out += ["| file | reader | time | MB/s | vs obj_fast |", "|---|---|---|---|---|"]
        for size in dict.fromkeys(r["size"] for r in data["obj"]):
            sel = [r for r in data["obj"] if r["size"] == size]
            ref = next(r["s"] for r in sel if "obj_fast" in r["reader"])
            for r in sorted(sel, key=lambda r: r["s"]):
                out.append(
                    f"| {size} triangles ({r['mb']:.0f} MB) | {r['reader']} | {_s(r['s'])} | {r['mb'] / r['s']:.0f} | {r['s'] / ref:.2f}x |"
                )
        out.append("")
    if data.get("obj"):
        big = [r for r in data["obj"] if r["size"] == list(dict.fromkeys(x["size"] for x in data["obj"]))[-1]]
        best = min(big, key=lambda r: r["s"])
        ours = next(r for r in big if "obj_fast" in r["reader"])
        if best is ours:
            rank = "the fastest measured; the compiled readers would add a large dependency (open3d, pymeshlab) for no gain"
        else:
            rank = (
                f"{ours['s'] / best['s']:.2f}x the time of {best['reader']}, which is faster at this size: kept all the "
                "same for now, since a compiled reader is a large dependency (open3d, pymeshlab) and its time here is "
                "the read alone, before its mesh is turned into ours (per-corner UVs and normals); see the smaller sizes"
            )
        out += [
            f"Chosen: the NumPy reader (formats/obj/reader.py), no new dependency: at {ours['size']} triangles it reads "
            f"{ours['mb'] / ours['s']:.0f} MB/s, {rank}. trimesh keeps PLY, OFF, STL and every OBJ the fast reader "
            "declines (see its docstring).",
            "",
        ]
    if data.get("png"):
        out += ["### PNG decoders (interleaved, median)", "", "| map | decoder | time |", "|---|---|---|"]
        for r in data["png"]:
            out.append(f"| {r['map']} | {r['reader']} | {_s(r['s'])} |")
        out.append("")
    return out


def goals_section(data: dict) -> list[str]:
    out = [f"| job | baseline ({data.get('baseline_commit') or '01b9536'}) | now | speed-up |", "|---|---|---|---|"]
    for g in data["goals"]:
        out.append(f"| {g['job']} | {_s(g['baseline'])} | {_s(g['new'])} | {g['baseline'] / g['new']:.1f}x |")
    return out + [""]


def _row(data: dict, size: str, kind: str) -> dict | None:
    return next(
        (r for r in data.get("meshes", []) if r["size"] == size and r["kind"] == kind and "error" not in r), None
    )


def _stages(r: dict) -> str:
    """The stages of one load-and-show, largest first."""
    parts = {
        "parse/read": (r.get("load_s") or 0.0) - (r.get("normals_s") or 0.0),
        "normals": r.get("normals_s") or 0.0,
        "tangents": r.get("tangents_s") or 0.0,
        "upload": r.get("upload_s") or 0.0,
        "first frame": r.get("first_frame_s") or 0.0,
    }
    return ", ".join(f"{k} {_s(v)}" for k, v in sorted(parts.items(), key=lambda kv: -kv[1]) if v > 0)


def _peak_holders(data: dict, ratio: float) -> str:
    """What holds the peak above the goal: MikkTSpace's own working set, and the OBJ reader's,
    which the flat case (no tangents built) shows alone."""
    if ratio <= 3:
        return ""
    out = (
        " What holds it: MikkTSpace's working set, 360 bytes a face at its peak on the 1M grid"
        " (`python -m polarbump_gl.lab.mikk_memory 700`: the edge keys `neighbours` sorts, 3 x 24 B a face,"
        " and `_accumulate`'s (3, 3F) float64 sums beside the corner contributions, 72 + 72 B a face)"
    )
    flat = _row(data, "1M", "obj+vn:flat")
    if flat:
        out += (
            f"; and the OBJ reader: drawn with flat, which builds no tangents, the 1M OBJ still peaks at "
            f"{flat['traced_peak_bytes'] / flat['mesh_bytes']:.1f}x its mesh ({_mb(flat['traced_peak_bytes'])} MB),"
            " in its parse"
        )
    return out + "."


def goals_verdicts(data: dict) -> list[str]:
    """Each goal: met or not, from the figures, and what stops it (the child-process stages)."""
    out = []
    goals = {g["job"].split(" (")[0].split(",")[0]: g for g in data.get("goals", [])}
    limits = [
        ("default run", 0.6, None),
        ("1M-triangle OBJ", 3.0, "obj+vn"),
        ("1M-triangle OBJ flat", 2.0, "obj+vn:flat"),
        ("1M-triangle GLB", 1.5, "glb+n"),
    ]
    for key, limit, kind in limits:
        g = next((v for k, v in goals.items() if k.startswith(key)), None)
        if g is None:
            continue
        verdict = "met" if g["new"] <= limit else "not met"
        line = f"- {g['job']}: {_s(g['new'])} median (goal <= {limit} s): **{verdict}**; baseline {_s(g['baseline'])}."
        r = _row(data, "1M", kind) if kind else None
        if r and verdict == "not met":
            line += (
                f" Stages at 1M (table below, one process): {_stages(r)}; the CLI then renders a second (timed) frame."
            )
        out.append(line)
    worst = max(
        (r for r in data.get("meshes", []) if "error" not in r and r["size"] in ("1M", "4M")),
        default=None,
        key=lambda r: r["traced_peak_bytes"] / r["mesh_bytes"],
    )
    if worst:
        ratio = worst["traced_peak_bytes"] / worst["mesh_bytes"]
        out.append(
            f"- Peak memory <= 3x the mesh's own arrays at 1M and 4M: worst {ratio:.1f}x ({MESH_KINDS[worst['kind']]}, "
            f"{worst['size']}): **{'met' if ratio <= 3 else 'not met'}**." + _peak_holders(data, ratio)
        )
    for kind in MESH_KINDS:
        a, b = _row(data, "100k", kind), _row(data, "1M", kind)
        if a and b:
            ratio = b["frame_s"] / a["frame_s"]
            out.append(
                f"- Steady 1080p frame at 1M within 1.5x of 100k ({MESH_KINDS[kind]}): {_s(b['frame_s'])} / "
                f"{_s(a['frame_s'])} = {ratio:.1f}x: **{'met' if ratio <= 1.5 else 'not met'}**"
                + (
                    ""
                    if ratio <= 1.5
                    else "; the steady frame is the GL draw alone (render + finish), not broken down further"
                )
                + "."
            )
    return out + [""]


def write_report(data: dict, path: Path) -> None:
    lines = [
        "# Scaling: how each cost grows with the mesh and the map",
        "",
        "Generated by `python render.py scaling` (see its docstring for the four steps; the",
        "JSON it wrote for this page is in docs/scaling_data/, from which `report` rebuilds the page);",
        "do not edit by hand. Every figure is a measurement on the machine named below: Mesa llvmpipe",
        "(OpenGL on the CPU) over EGL, 2 cores, **shared with other jobs while it ran**, so single figures",
        "are noisy by tens of percent; the exponents and the ratios between interleaved runs are the",
        f"figures to trust. Frames are 1920x1080, method `{BASELINE}` (it reads the tangent buffer: the widest",
        "vertex layout), the committed bump map, trilinear filtering.",
        "",
        "The exponent b is the least-squares slope of log(time) over log(triangles) (or texels): 1 is",
        "linear, 0 is a fixed cost. A stage near 0 at the small sizes rises to its true slope only",
        "once its fixed cost (imports, shader compiles) stops dominating, so the fit over all sizes",
        "understates it; compare the 1M and 4M rows. 'peak MB' is tracemalloc's traced peak from the",
        "start of the load to the end of the upload (NumPy's allocations included); 'mesh MB' is the",
        "Mesh's own arrays (float64 positions, normals, uvs, tangents; int64 indices); max RSS (VmHWM) is the",
        "whole child process (Python, NumPy, Mesa and the 1080p frames included).",
        "",
    ]
    if "goals" in data:
        lines += ["## Whole-process timings beside the baseline", "", *goals_section(data)]
        lines += ["Medians of interleaved runs (baseline, then this checkout, in turn).", ""]
        lines += ["## Goals", "", *goals_verdicts(data)]
    if "meshes" in data:
        m = data.get("machine", {})
        lines += [f"## Meshes (Python {m.get('python')}, NumPy {m.get('numpy')}, {m.get('cpus')} CPUs)", ""]
        lines += mesh_section(data["meshes"])
    if "maps" in data:
        lines += ["## Normal maps (read + decode to float32 unit normals, upload, mipmaps)", ""]
        lines += map_section(data["maps"])
    if data.get("obj") or data.get("png"):
        lines += ["## Readers and decoders compared", ""] + compare_section(data)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines).rstrip() + "\n")
