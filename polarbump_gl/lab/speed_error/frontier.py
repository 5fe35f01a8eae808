"""The report's frontier section: per scene the fastest method within one level of `tbn`, and
the world-space baselines against the polar method built to beat them, read off a bench result.

Every sentence is computed from the figures in the result; nothing here is a constant claim.
"""

from __future__ import annotations

from polarbump_gl.lab.speed_error import opcost
from polarbump_gl.lab.speed_error.run import LEVEL

BASELINES = ("tbn", "tbn-world", "tbn-vertex")
WORLD_POLAR = ("polar-world", "polar-world-lean")


def _ms(r: dict) -> float:
    return r["time"]["median_ms"]


def fastest_within_level(result: dict) -> dict[str, str]:
    """{scene: method}: the lowest median frame time among methods with method p99 <= 1 level.
    Floors (flat, fetch) are wrong by construction and never qualify by their error."""
    out = {}
    for sname, s in result["scenes"].items():
        ok = {n: r for n, r in s["results"].items() if r["method"]["p99"] <= LEVEL}
        if ok:
            out[sname] = min(ok, key=lambda n: _ms(ok[n]))
    return out


def _ops(result: dict, name: str, stage: str = "fragment") -> dict | None:
    return ((result["methods"].get(name) or {}).get("ops") or {}).get(stage)


def _model_ns(result: dict, name: str) -> float | None:
    costs, f = result.get("opcost"), _ops(result, name)
    return sum(opcost.model(f, costs).values()) if costs and f else None


def _table(result: dict, have: list[str]) -> str:
    """The frontier table: per scene the fastest variant within a level, times and p99s."""
    res_all, methods = result["scenes"], result["methods"]
    best = fastest_within_level(result)
    lines = [
        "| scene | fastest within 1 level of tbn | "
        + " | ".join(f"{n} ms (× tbn)" for n in have)
        + " | "
        + " | ".join(f"{n} p99" for n in have)
        + " |",
        "| --- | --- | " + " | ".join("---:" for _ in have) + " | " + " | ".join("---:" for _ in have) + " |",
    ]
    for sname, s in res_all.items():
        r = s["results"]
        lines.append(
            f"| {sname} | `{best.get(sname, '–')}` | "
            + " | ".join(f"{_ms(r[n]):.2f} ({r[n]['time']['ratio_tbn']:.2f})" for n in have)
            + " | "
            + " | ".join(f"{r[n]['method']['p99']:.2f}" for n in have)
            + " |"
        )
    lines.append("")
    lines.append(
        "Bytes per vertex: "
        + ", ".join(f"`{n}` {methods[n]['bytes_per_vertex']}" for n in have)
        + ". Method error p99 in 8-bit levels against reference `tbn`; medians from the same interleaved run."
    )
    return "\n".join(lines)


def _verdict(result: dict, pw: str) -> str:
    """Whether world-space polar variant `pw` is within a level and faster than `tbn-world`."""
    res_all, methods = result["scenes"], result["methods"]
    ratios = {sn: _ms(s["results"][pw]) / _ms(s["results"]["tbn-world"]) for sn, s in res_all.items()}
    within = all(s["results"][pw]["method"]["p99"] <= LEVEL for s in res_all.values())
    wins = [sn for sn, x in ratios.items() if x < 1.0]
    verdict = (
        f"`{pw}` is within one level of `tbn` on every scene here and faster than `tbn-world` on all of them"
        if within and len(wins) == len(ratios)
        else f"`{pw}` is {'within' if within else 'not within'} one level of `tbn` on every scene here, and "
        f"faster than `tbn-world` on {len(wins)} of {len(ratios)} scenes"
    )
    sentence = (
        f"{verdict} (median ratio to `tbn-world`: "
        + ", ".join(f"{sn} {x:.2f}" for sn, x in ratios.items())
        + f"), with {methods[pw]['bytes_per_vertex']} bytes per vertex against "
        f"{methods['tbn-world']['bytes_per_vertex']}."
    )
    return sentence


def _nir_clause(result: dict, pw: str) -> str:
    """Mesa's op counts of `pw` against `tbn-world`, fragment and vertex shader."""
    sentence = ""
    fp, ft = _ops(result, pw), _ops(result, "tbn-world")
    vp, vt = _ops(result, pw, "vertex"), _ops(result, "tbn-world", "vertex")
    if fp and ft:
        sentence += (
            f" Mesa's NIR: its fragment shader has {fp['alu']} ALU ops, {fp['frsq_fsqrt']} rsq/sqrt and "
            f"{fp['fsin_fcos']} sin/cos ({fp['asin']} asin, {fp['atan']} atan2) against `tbn-world`'s "
            f"{ft['alu']}, {ft['frsq_fsqrt']} and {ft['fsin_fcos']}"
        )
        if vp and vt:
            sentence += (
                f"; its vertex shader {vp['alu']} ALU ops, {vp['frsq_fsqrt']} rsq and {vp['fsin_fcos']} sin/cos "
                f"against {vt['alu']}, {vt['frsq_fsqrt']} and {vt['fsin_fcos']} (decoding the stored twist and "
                "deriving the second chart's)"
            )
        sentence += "."
    return sentence


def _priced_clause(result: dict, pw: str) -> str:
    """The op counts priced at this machine's per-op costs, against the measured difference."""
    res_all = result["scenes"]
    sentence = ""
    mp, mt = _model_ns(result, pw), _model_ns(result, "tbn-world")
    if mp is not None and mt is not None:
        measured = {
            sn: (_ms(s["results"][pw]) - _ms(s["results"]["tbn-world"])) * 1e6 / s["covered_pixels"]
            for sn, s in res_all.items()
            if s.get("covered_pixels")
        }
        spread = {
            sn: 100.0
            * (s["results"]["tbn-world"]["time"]["max_ms"] - s["results"]["tbn-world"]["time"]["min_ms"])
            / _ms(s["results"]["tbn-world"])
            for sn, s in res_all.items()
        }
        frame_ns = {sn: _ms(s["results"]["tbn-world"]) * 1e6 / s["covered_pixels"] for sn, s in res_all.items()}
        sentence += (
            f" Priced at this machine's per-op costs (throughput) the fragment difference is {mp - mt:+.2f} ns "
            "per pixel, "
            + ", ".join(f"{sn} {100.0 * (mp - mt) / frame_ns[sn]:+.2f}%" for sn in frame_ns)
            + " of `tbn-world`'s frame time per covered pixel; measured: "
            + ", ".join(f"{sn} {x:+.1f} ns" for sn, x in measured.items())
            + " per covered pixel, while `tbn-world`'s own frames spread by "
            + ", ".join(f"{sn} {x:.0f}%" for sn, x in spread.items())
            + " (max - min over the median) in this run."
        )
    return sentence


def _gpu_clause(result: dict, pw: str) -> str:
    """What the op counts predict for a GPU."""
    methods = result["methods"]
    fp, ft = _ops(result, pw), _ops(result, "tbn-world")
    vp, vt = _ops(result, pw, "vertex"), _ops(result, "tbn-world", "vertex")
    sentence = ""
    if fp and ft and vp and vt:
        sentence += (
            f" What the counts predict for a GPU, where rsq runs on the special-function units and ALU ops "
            f"issue at the fma rate: per fragment {ft['alu'] - fp['alu']} ALU ops and "
            f"{ft['frsq_fsqrt'] - fp['frsq_fsqrt']} rsq fewer for `{pw}` "
            f"({100.0 * (ft['alu'] - fp['alu']) / ft['alu']:.0f}% of `tbn-world`'s fragment ALU), against "
            f"{vp['alu'] - vt['alu']} ALU ops and {vp['frsq_fsqrt'] - vt['frsq_fsqrt']} rsq more per vertex, "
            "which a GPU spreads over far fewer vertices than pixels, and "
            f"{methods['tbn-world']['bytes_per_vertex'] - methods[pw]['bytes_per_vertex']} bytes less to fetch "
            "per vertex: a small win where the fragment ALU is the bottleneck, none where the normal-map "
            "fetch or bandwidth is."
        )
    return sentence


def _tbn_vertex_note(res_all: dict) -> str:
    """`tbn-vertex`'s method error, and why it is on the frontier by its p99."""
    tv = {sn: s["results"]["tbn-vertex"] for sn, s in res_all.items()}
    return (
        "`tbn-vertex` moves the frame and both products to the vertex shader; its method error p99 "
        + ", ".join(f"{sn} {r['method']['p99']:.2f}" for sn, r in tv.items())
        + ", max "
        + ", ".join(f"{sn} {r['method']['max']:.1f}" for sn, r in tv.items())
        + " levels ("
        + ", ".join(f"{sn} {r['method'].get('over1_pct', float('nan')):.3f}%" for sn, r in tv.items())
        + " of pixels over one level, so it is on this frontier by its p99, not its worst pixels): "
        "H is interpolated linearly between the vertices' own halfway vectors, which lags the "
        "pixel's where the view direction turns fast across a triangle (long triangles, the near side)."
    )


def section(result: dict) -> str:
    res_all, methods = result["scenes"], result["methods"]
    have = [n for n in BASELINES + WORLD_POLAR if n in methods]
    if "tbn-world" not in have:
        return "This run has no `tbn-world`; run the bench with it to fill this section."
    text = [_table(result, have)]
    for pw in (n for n in WORLD_POLAR if n in methods):
        text.append(
            _verdict(result, pw) + _nir_clause(result, pw) + _priced_clause(result, pw) + _gpu_clause(result, pw)
        )
    if "tbn-vertex" in methods:
        text.append(_tbn_vertex_note(res_all))
    return "\n\n".join(text)
