"""The report's sections that describe the run: the machine, the profile of the slowest
variant against the op-cost model, the peer, and what a GPU run would have to confirm."""

from __future__ import annotations

import numpy as np

from polarbump_gl.lab.speed_error import gpu_tables, tables

LUT = ("polar-lut256", "polar-lut1024", "polar-lut4096")


def median_ms(r) -> float:
    return r["time"]["median_ms"]


def fmt(x, d=2) -> str:
    return tables._f(x, d)


def machine_line(result: dict) -> str:
    m = result["meta"]["machine"]
    if m.get("gl_software") is False:  # a GPU driver: no llvmpipe threads to speak of
        return gpu_tables.machine_line(result)
    threads = (
        f"LP_NUM_THREADS={m['lp_num_threads']}"
        if m["lp_num_threads"] is not None
        else f"LP_NUM_THREADS unset, so llvmpipe runs {m['threads']} threads (one per core)"
    )
    return (
        f"**Machine:** {m['cpu']}, {m['cores']} cores; GL renderer `{m['gl_renderer']}`, "
        f"GL `{m['gl_version']}`; {threads}. Python {m['python']}, NumPy {m['numpy']}, "
        f"moderngl {m['moderngl']}; {m['platform']}."
    )


def peer_section(result: dict) -> str:
    meta = result["meta"]
    rows = [s for s in result["scenes"].values() if s.get("peer")]
    if not rows:
        return (
            "pyrender was not timed: "
            + str(meta.get("peer_unavailable"))
            + '. Install it with `pip install -e ".[peers]"` and rerun the full bench.'
        )
    out = [
        f"Peer: {meta['peer']}, over EGL on the same llvmpipe, in the same run, its frames interleaved "
        "with ours (a child process with its own GL context, fed the same arrays).",
        "",
        "| scene | our tbn, ms | our best polar variant, ms | pyrender, ms | tbn / pyrender | "
        "best polar / pyrender | pyrender `render()` with read-back, ms |",
        "| --- | ---: | --- | ---: | ---: | ---: | ---: |",
    ]
    for sname, s in result["scenes"].items():
        if not s.get("peer"):
            continue
        res, p = s["results"], s["peer"]
        polar = [n for n in res if n.startswith("polar")]
        best = min(polar, key=lambda n: median_ms(res[n])) if polar else None
        out.append(
            f"| {sname} | {fmt(median_ms(res['tbn']))} | {best} {fmt(median_ms(res[best])) if best else ''} | "
            f"{fmt(p['median_ms'])} | **{fmt(median_ms(res['tbn']) / p['median_ms'])}** | "
            f"{fmt(median_ms(res[best]) / p['median_ms']) if best else '–'} | {fmt(p['render_call_ms'])} |"
        )
    worst = max(median_ms(s["results"]["tbn"]) / s["peer"]["median_ms"] for s in rows)
    verdict = (
        "Our `tbn` frame is faster than pyrender's on every scene (ratio below 1), so the performance bar holds."
        if worst < 1
        else "Our `tbn` frame is **not** faster than pyrender's on every scene: the performance bar fails "
        f"(worst ratio {worst:.2f})."
    )
    out += [
        "",
        verdict,
        "",
        "What is comparable: the same triangles, vertex normals, UVs and normal map (pyrender gets the "
        "8-bit map as committed), the same camera, light direction and frame size, the same GL "
        "implementation and threads, timed the same way (wall clock around the draw and a finish, no "
        "read-back). What is not: pyrender ignores supplied tangents and always builds its frame from "
        "dFdx/dFdy (as our `tbn-deriv` does), shades metallic-roughness PBR rather than Blinn-Phong, "
        "renders into a 4x multisampled RGBA8 target that it resolves (ours: one sample, RGBA32F), and "
        "culls back faces (ours does not). Its images are therefore not compared against the reference; "
        "its frame time includes the resolve blit. The picture below (ours `tbn` left, pyrender right) "
        "shows that it draws the same bumps from the same light.",
        "",
        "![ours tbn | pyrender](img/bench_peer.png)",
    ]
    return "\n".join(out)


def _op_rows(result: dict, slow: str, parts: dict, lat: dict, total: float, lat_total: float | None) -> list[str]:
    """The slowest variant's op kinds: count, and ns per pixel at throughput and latency prices."""
    lines = []
    f = result["methods"][slow]["ops"]["fragment"]
    counts = {
        "fmul": f["fmul"],
        "fadd/ffma": f["fadd"] + f["ffma"],
        "fsin/fcos": f["fsin_fcos"],
        "frsq/fsqrt": f["frsq_fsqrt"],
        "fdiv/frcp": f["fdiv_frcp"],
        "tex": f["tex"],
        "fddx/fddy": f["fddx_fddy"],
        "other": f["other"],
    }
    for k, v in sorted(parts.items(), key=lambda kv: -kv[1]):
        lv = lat.get(k)
        lines.append(
            f"| {k} | {counts[k]} | {v:.2f} | {100 * v / total if total else 0:.0f}% | "
            f"{fmt(lv)} | {(f'{100 * lv / lat_total:.0f}%') if lat_total else '–'} |"
        )
    return lines


def _dominant(result: dict, slow: str, parts: dict, lat: dict, total: float, lat_total: float | None) -> list[str]:
    """What dominates the slowest variant's modelled cost."""
    f = result["methods"][slow]["ops"]["fragment"]
    lines: list[str] = []
    top = max(parts, key=parts.get)
    top_lat = max(lat, key=lat.get) if lat else top
    lines += [
        "",
        f"By this model `{slow}`'s fragment work is {total:.1f} to {fmt(lat_total, 1)} ns per pixel, "
        f"dominated by **{top}** ({100 * parts[top] / total:.0f}% at throughput"
        + (f", {top_lat} {100 * lat[top_lat] / lat_total:.0f}% at latency)" if lat else ")")
        + (
            f"; its {f['atan']} atan2 and {f['asin']} asin expansions are inside the fmul/fadd/fdiv/other rows"
            if f["atan"] or f["asin"]
            else ""
        )
        + "."
        + _table_vs_trig(result),
    ]
    return lines


def _model_rows(result: dict) -> list[str]:
    """Model against measurement, every variant: the cost over `fetch` per covered pixel."""
    a = result["analysis"]
    lines = [
        "",
        "Model against measurement, every variant: the extra cost over `fetch` per covered pixel "
        "(ns), priced from the op counts (throughput – latency) and as measured (frame-time difference / "
        "covered pixels, from the medians). The measurement also holds what op counts miss (register "
        "spills in long shaders, varyings, vertex work, the 2x2 quads at triangle edges, the branch both "
        "sides of which llvmpipe runs under a mask); the small-coverage scenes are noisy.",
        "",
        "| variant | model | " + " | ".join(f"measured, {sn}" for sn in result["scenes"]) + " |",
        "| --- | ---: | " + "---: | " * len(result["scenes"]),
    ]
    for n, mod in a["model"].items():
        meas = mod["measured_vs_fetch_ns_px"]
        lat_v = mod.get("latency_vs_fetch_ns_px")
        lines.append(
            f"| {n} | {mod['vs_fetch_ns_px']:.1f} – {fmt(lat_v, 1)} | "
            + " | ".join(fmt(meas.get(sn), 1) for sn in result["scenes"])
            + " |"
        )
    return lines


def _model_reading(a: dict) -> list[str]:
    """How far the op-count model is to be trusted, from this run."""
    lines: list[str] = []
    ratios = sorted(
        m["measured_vs_fetch_ns_px"][sn] / m["latency_vs_fetch_ns_px"]
        for m in a["model"].values()
        if m.get("latency_vs_fetch_ns_px") and m["latency_vs_fetch_ns_px"] > 1.0
        for sn in m["measured_vs_fetch_ns_px"]
    )
    if ratios:
        med = ratios[len(ratios) // 2]
        rho = _rank_correlation(a["model"])
        ranking = (
            "explains the ranking" if rho is not None and rho >= 0.7 else "does not reliably reproduce even the ranking"
        )
        lines += [
            "",
            f"Read honestly, the model {ranking} (Spearman rank correlation of model and measured "
            f"cost over the variants, averaged over scenes: {fmt(rho, 2)}) and not the size: measured "
            f"differences are a median {med:.1f}x the latency-priced model (range {ratios[0]:.1f}x to {ratios[-1]:.1f}x over "
            "variants and scenes). Ops priced one kind at a time in a short probe shader are cheaper than "
            "the same ops inside a long shader, where llvmpipe's generated code runs out of the 16 AVX "
            "registers and spills, evaluates both sides of the lighting branch under a mask, and shades "
            "whole 2x2 quads along every triangle edge. So the op counts are the deterministic part of the "
            "cost and the frame times the real one; where they disagree, the frame times win.",
        ]
    return lines


def profile_section(result: dict) -> str:
    a = result["analysis"]
    slow = a.get("slowest")
    costs = result.get("opcost")
    if not slow:
        return "No profile: no timings."
    lines = []
    ratios = {sn: s["results"][slow]["time"]["ratio_tbn"] for sn, s in result["scenes"].items()}
    lines.append(
        f"The slowest variant over all scenes is **`{slow}`** (× tbn: "
        + ", ".join(f"{sn} {r:.2f}" for sn, r in ratios.items())
        + ")."
    )
    model = a.get("model", {}).get(slow)
    if not (costs and model):
        return "\n".join(lines + ["", "No op counts or op costs were measured, so its cost is not broken down."])
    parts = model["parts_ns_px"]
    lat = model.get("latency_parts_ns_px") or {}
    total, lat_total = model["total_ns_px"], sum(lat.values()) if lat else None
    lines += [
        "",
        "llvmpipe JIT-compiles shaders to anonymous machine code, so a sampling profiler sees one "
        "unnamed symbol; the profile is instead its NIR op counts priced at this machine's measured "
        "per-op costs (table above), once at the throughput price and once at the latency price, and "
        "checked against the measured frame times:",
        "",
        "| op kind | count | ns per pixel, throughput | share | ns per pixel, latency | share |",
        "| --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    lines += _op_rows(result, slow, parts, lat, total, lat_total)
    lines += _dominant(result, slow, parts, lat, total, lat_total)
    lines += _model_rows(result)
    lines += _model_reading(a)
    return "\n".join(lines)


def _table_vs_trig(result: dict) -> str:
    """Whether a table look-up is dearer than the sin/cos it replaces, from the measured op costs."""
    c = result.get("opcost") or {}
    if not all(k in c for k in ("tex-nearest", "tex-linear", "fsin", "fcos")):
        return ""
    trig = (c["fsin"] + c["fcos"]) / 2
    cheaper = [k.split("-")[1] for k in ("tex-nearest", "tex-linear") if c[k] < trig]
    said = (
        "Both nearest and linear table look-ups cost more than the native sin and cos they replace"
        if not cheaper
        else f"A {' and a '.join(cheaper)} table look-up costs less than native sin/cos"
    )
    return (
        f" {said} ({c['tex-nearest']:.2f} and {c['tex-linear']:.2f} ns against {trig:.2f} ns at throughput): "
        "on llvmpipe a fetch is per-lane address arithmetic, a gather of texels and (linear) a lerp, where "
        "sin is a short polynomial in registers."
    )


def _rank_correlation(model: dict) -> float | None:
    """Spearman's rho between modelled and measured cost over the variants, averaged over scenes."""
    scenes = sorted({sn for m in model.values() for sn in m["measured_vs_fetch_ns_px"]})
    rhos = []
    for sn in scenes:
        pairs = [
            (m["vs_fetch_ns_px"], m["measured_vs_fetch_ns_px"][sn])
            for m in model.values()
            if m["measured_vs_fetch_ns_px"].get(sn) is not None
        ]
        if len(pairs) < 3:
            continue
        ranks = [np.argsort(np.argsort(col)) for col in zip(*pairs)]
        rhos.append(float(np.corrcoef(ranks[0], ranks[1])[0, 1]))
    return float(np.mean(rhos)) if rhos else None


GPU_SECTION = """A GPU run (`python render.py bench --docs` on a machine whose GL is a GPU driver) would have to
confirm or overturn the op-cost argument, because there the prices differ:
- sin, cos, rsqrt and exp2/log2 run on special-function units at a fixed fraction of the fma rate, so
  the 10 sin/cos of `polar` cost a few fmas each, not tens; atan2 and asin are still polynomial
  expansions (they are not SFU ops), so the angle computation the paper leaves out still counts;
- texture look-ups go through fixed-function samplers with their own caches and latency hidden by
  other warps; a small table is nearly free in throughput, unlike llvmpipe's per-lane gather;
- GL_LINEAR on most GPUs interpolates with 8-bit sub-texel weights, so `polar-lut*-linear`'s error
  there is larger than this float emulation (the reference mirror assumes exact weights);
- at 1920x1080 a GPU may be limited by bandwidth or by the vertex stage on the dense mesh, where
  `polar-vertex`'s per-vertex trig and `tbn`'s 16 extra bytes per vertex show;
- GL timer queries measure GPU time there (on llvmpipe they do not), and op counts need the
  vendor's own tools (Mesa's NIR dump exists only for Mesa drivers: radeonsi, iris, nouveau).
The errors do not depend on the machine beyond float32 trig precision; the bench recomputes them anyway."""
