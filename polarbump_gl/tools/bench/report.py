"""docs/benchmark.md from one bench result: machine line, tables, plot, conclusions.

Every number in the report comes from the result; the sentences that interpret them are
chosen by the numbers (which variant is faster, whether an error is under one level), so a
rerun on another machine writes a report that is true of that machine.
"""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import numpy as np

from polarbump_gl.tools.bench import frontier
from polarbump_gl.tools.bench import tables as bench

LUT = ("polar-lut256", "polar-lut1024", "polar-lut4096")


def _ms(r) -> float:
    return r["time"]["median_ms"]


def _fmt(x, d=2) -> str:
    return bench._f(x, d)


def machine_line(result: dict) -> str:
    m = result["meta"]["machine"]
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
        best = min(polar, key=lambda n: _ms(res[n])) if polar else None
        out.append(
            f"| {sname} | {_fmt(_ms(res['tbn']))} | {best} {_fmt(_ms(res[best])) if best else ''} | "
            f"{_fmt(p['median_ms'])} | **{_fmt(_ms(res['tbn']) / p['median_ms'])}** | "
            f"{_fmt(_ms(res[best]) / p['median_ms']) if best else '–'} | {_fmt(p['render_call_ms'])} |"
        )
    worst = max(_ms(s["results"]["tbn"]) / s["peer"]["median_ms"] for s in rows)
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
            f"{_fmt(lv)} | {(f'{100 * lv / lat_total:.0f}%') if lat_total else '–'} |"
        )
    top = max(parts, key=parts.get)
    top_lat = max(lat, key=lat.get) if lat else top
    lines += [
        "",
        f"By this model `{slow}`'s fragment work is {total:.1f} to {_fmt(lat_total, 1)} ns per pixel, "
        f"dominated by **{top}** ({100 * parts[top] / total:.0f}% at throughput"
        + (f", {top_lat} {100 * lat[top_lat] / lat_total:.0f}% at latency)" if lat else ")")
        + (
            f"; its {f['atan']} atan2 and {f['asin']} asin expansions are inside the fmul/fadd/fdiv/other rows"
            if f["atan"] or f["asin"]
            else ""
        )
        + "."
        + _table_vs_trig(result),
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
            f"| {n} | {mod['vs_fetch_ns_px']:.1f} – {_fmt(lat_v, 1)} | "
            + " | ".join(_fmt(meas.get(sn), 1) for sn in result["scenes"])
            + " |"
        )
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
            f"cost over the variants, averaged over scenes: {_fmt(rho, 2)}) and not the size: measured "
            f"differences are a median {med:.1f}x the latency-priced model (range {ratios[0]:.1f}x to {ratios[-1]:.1f}x over "
            "variants and scenes). Ops priced one kind at a time in a short probe shader are cheaper than "
            "the same ops inside a long shader, where llvmpipe's generated code runs out of the 16 AVX "
            "registers and spills, evaluates both sides of the lighting branch under a mask, and shades "
            "whole 2x2 quads along every triangle edge. So the op counts are the deterministic part of the "
            "cost and the frame times the real one; where they disagree, the frame times win.",
        ]
    return "\n".join(lines)


def _per_pixel_ns(scene: dict, a: str, b: str) -> float:
    """Frame-time difference of variants a and b per covered pixel, ns (medians, same run)."""
    r = scene["results"]
    return (r[a]["time"]["median_ms"] - r[b]["time"]["median_ms"]) * 1e6 / scene["covered_pixels"]


def _map_read_vs_transform(res_all: dict) -> str:
    """The normal-map read (fetch - flat) against the TBN transform (tbn - fetch), as measured."""
    read = [_per_pixel_ns(s, "fetch", "flat") for s in res_all.values()]
    transform = [_per_pixel_ns(s, "tbn", "fetch") for s in res_all.values()]
    more = sum(r > t for r, t in zip(read, transform))
    verdict = (
        "more than the whole TBN transform on every scene"
        if more == len(read)
        else "less than the whole TBN transform on every scene"
        if more == 0
        else f"more than the whole TBN transform on {more} of {len(read)} scenes"
    )
    return (
        f" The normal-map read itself (`fetch` minus `flat`, one trilinear RGB32F fetch) costs "
        f"{', '.join(f'{x:.0f}' for x in read)} ns per covered pixel on the {len(read)} scenes, against "
        f"{', '.join(f'{x:.0f}' for x in transform)} for the TBN transform (`tbn` minus `fetch`): {verdict}."
    )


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


def _saving_vs_additions(c: dict) -> str:
    """The normalization eq. 5 saves (frsq + 3 fmul) against each op it adds, as measured."""
    saved = c["frsq"] + 3 * c["fmul"]
    added = {
        "sin/cos": (c["fsin"] + c["fcos"]) / 2,
        "atan2": c["atan2"],
        "asin": c["asin"],
        "a nearest look-up": c["tex-nearest"],
        "a linear look-up": c["tex-linear"],
    }
    dearer = [k for k, v in added.items() if v > saved]
    cheaper = [k for k in added if k not in dearer]

    def listed(names):
        return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]

    if not dearer:
        return (
            f"So the normalization the paper saves (frsq + 3 fmul, {saved:.2f} ns) costs more than any op eq. 5 adds."
        )
    return (
        f"So the normalization the paper saves (frsq + 3 fmul, {saved:.2f} ns) is cheaper than each of "
        f"{listed(dearer)}, which eq. 5 adds" + (f" (only {listed(cheaper)} costs less)" if cheaper else "") + "."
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


def conclusions(result: dict) -> str:
    res_all, methods, a = result["scenes"], result["methods"], result["analysis"]
    costs = result.get("opcost") or {}
    out = []
    ops = {n: (m["ops"] or {}).get("fragment") for n, m in methods.items()}
    fetch = ops.get("fetch")
    # 1. op counts
    if ops.get("tbn") and ops.get("polar") and fetch:
        dt = ops["tbn"]["alu"] - fetch["alu"]
        dp = ops["polar"]["alu"] - fetch["alu"]
        verdict = "does not hold once the angles are counted" if dp > dt else "holds, even with the angles counted"
        out.append(
            f'1. **"Fewer operations than the TBN matrix" {verdict}.** '
            f"Taking L and H into tangent space costs `tbn` {dt} ALU ops over `fetch` (frame build with "
            f"Gram-Schmidt and the fallback, two 3x3 products, two normalizations) and `polar` {dp}. "
            f"The paper counts only eq. 5 itself (6 multiplications, 3 additions and 6 look-ups per vector), "
            f"but the angles it needs are {ops['polar']['asin']} asin and {ops['polar']['atan']} atan2 per "
            f"fragment (N, L and H), each a polynomial expansion of tens of ops in Mesa, and its 6 "
            f'"look-ups" are {ops["polar"]["fsin_fcos"]} sin/cos per fragment when done natively.'
        )
    lat = result.get("opcost_latency") or {}
    if costs:
        rng = (lambda k: f"{costs[k]:.2f}–{lat[k]:.2f}") if lat else (lambda k: f"{costs[k]:.2f}")
        res0 = next(iter(res_all.values()))["results"]
        nm = ""
        if all(k in res0 for k in ("flat", "fetch", "tbn")):
            nm = _map_read_vs_transform(res_all)
        out.append(
            "2. **On llvmpipe the ops are not equally priced.** Measured here, ns per op per pixel "
            "(throughput–latency): fmul "
            + rng("fmul")
            + ", fadd "
            + rng("fadd")
            + ", frsq "
            + rng("frsq")
            + ", sin "
            + rng("fsin")
            + ", cos "
            + rng("fcos")
            + ", atan2 "
            + rng("atan2")
            + ", asin "
            + rng("asin")
            + ", a table look-up "
            + rng("tex-nearest")
            + " (nearest) or "
            + rng("tex-linear")
            + " (linear). "
            "llvmpipe runs 8 fragments per AVX2 instruction; fmul and fadd are single instructions that "
            "mostly hide under the fixed per-pixel work, while sin, cos and atan2 are range reduction plus a "
            "polynomial, and a texture fetch is per-lane address arithmetic, a gather and (linear) a lerp. "
            + _saving_vs_additions(costs)
            + nm
        )
    # 3. tables
    lut_lin = [n for n in res_all[next(iter(res_all))]["results"] if n.startswith(LUT) and n.endswith("linear")]
    if lut_lin and costs and ops.get("polar"):
        sname = next(iter(res_all))
        res = res_all[sname]["results"]
        faster = [n for n in res if n.startswith(LUT) and _ms(res[n]) < _ms(res["polar"])]
        out.append(
            f"3. **Sine tables.** Replacing {ops['polar']['fsin_fcos']} sin/cos by "
            f"{ops[lut_lin[0]]['tex'] - 1} RG look-ups trades {ops['polar']['fsin_fcos']} x "
            f"{(costs['fsin'] + costs['fcos']) / 2:.2f} ns for {ops[lut_lin[0]]['tex'] - 1} x "
            f"{costs['tex-linear']:.2f} ns (linear) or x {costs['tex-nearest']:.2f} ns (nearest). On `{sname}` "
            + (f"{', '.join(faster)} beat native `polar`" if faster else "no table variant beats native `polar`")
            + "; none removes the asin/atan2 work, which the paper does not tabulate. Their accuracy: nearest "
            "tables cost up to the angle in the tables' L'' column (≈ 3°, 0.8°, 0.2° for 256, 1024, 4096), "
            "linear ones are indistinguishable from native trig at 8 bits, as docs/method.md records."
        )
    # 4. accuracy
    dense = res_all.get("dense")
    worst = {sn: s["results"]["polar"]["method"]["p99"] for sn, s in res_all.items() if "polar" in s["results"]}
    if worst:
        txt = (
            '4. **"Accuracy is not reduced" holds only where the UV frame is the latitude/longitude frame.** '
            "Method error p99 of `polar` against reference `tbn`: "
            + ", ".join(f"{sn} {v:.2f} levels" for sn, v in worst.items())
            + ". "
        )
        if dense:
            txt += (
                "On `dense`, a UV sphere around +Y, the frames agree and what is left is float32 trig and "
                "interpolation; on the rotated sphere and the torus the frame is twisted about N against the "
                "UV frame and the bumps are lit from the wrong side (docs/method.md). "
            )
        if "polar-twist" in methods:
            tw = {sn: s["results"]["polar-twist"]["method"]["p99"] for sn, s in res_all.items()}
            txt += (
                "The third rotation of `polar-twist` removes that: its p99 is "
                + ", ".join(f"{sn} {v:.2f}" for sn, v in tw.items())
                + " levels. "
            )
        out.append(txt)
    # 5. faster polar within one level
    fp = a["faster_polar_within_level"]
    found = {sn: v for sn, v in fp.items() if v}
    if found:

        def desc(sn, n):
            r = res_all[sn]["results"][n]
            t = r["time"]
            return (
                f"`{n}` ({_ms(r):.2f} ms vs tbn {_ms(res_all[sn]['results']['tbn']):.2f} ms; paired "
                f"ratio {t.get('paired_ratio_tbn', float('nan')):.2f}, faster in "
                f"{t.get('rounds_faster_than_tbn', '?')} of {t['frames']} rounds; method p99 "
                f"{r['method']['p99']:.2f}, max {r['method']['max']:.2f} levels, "
                f"{r['method'].get('over1_pct', float('nan')):.3f}% of pixels over one level)"
            )

        txt = (
            "5. **A polar variant faster than `tbn` within 1/255 of the reference (method p99 under one "
            "level) exists:** "
            + "; ".join(f"on `{sn}`: " + ", ".join(desc(sn, n) for n in v) for sn, v in found.items())
            + "."
        )
        missing = [sn for sn in res_all if sn not in found]
        if missing:
            txt += " None is on " + ", ".join(f"`{sn}`" for sn in missing) + "."
        for _sn, v in found.items():
            for n in v:
                o = ops.get(n)
                if o and ops.get("tbn"):
                    txt += (
                        f" `{n}`'s fragment shader has {o['alu']} ALU ops and {o['fsin_fcos']} sin/cos against "
                        f"tbn's {ops['tbn']['alu']}."
                    )
                break
            break
        if "polar-stable" in found.get("dense", []):
            txt += (
                " `polar-stable` is the paper's two rotations with their sines and cosines taken "
                "straight from the components (cos alpha = hypot(x, z), sin beta = x / cos alpha, ...): no "
                "asin, atan2, sin or cos at all, which is what makes it cheaper than the TBN matrix here. Its "
                "error is within one level only where the UV frame is the latitude/longitude frame (`dense`); "
                "on the twisted scenes it inherits the paper's frame error."
            )
            if "polar-twist" in methods:
                tw = [s["results"]["polar-twist"]["time"]["ratio_tbn"] for s in res_all.values()]
                txt += (
                    " `polar-twist`, which fixes the frame, costs × tbn "
                    + ", ".join(f"{x:.2f}" for x in tw)
                    + (": slower than `tbn` everywhere." if min(tw) > 1 else ".")
                )
        out.append(txt)
    else:
        out.append(
            "5. **No polar variant is both faster than `tbn` and within 1/255 (method p99 under one level) "
            "on any scene here.** The op counts say why: see points 1 and 2."
        )
    # 6. tbn-deriv, polar-vertex
    if "tbn-deriv" in methods:
        d = {sn: s["results"]["tbn-deriv"] for sn, s in res_all.items()}
        out.append(
            "6. **`tbn-deriv`** (no tangent attribute, 32 instead of 48 bytes per vertex) matches its own "
            "per-triangle float64 mirror (implementation p99 "
            + ", ".join(f"{r['impl']['p99']:.2f}" for r in d.values())
            + " levels): within a triangle p and uv "
            "are affine in each other, so the 2x2-quad differences give the exact per-triangle gradients, "
            "helper pixels included; derivatives do not mix triangles. Its method error against `tbn` (p99 "
            + ", ".join(f"{r['method']['p99']:.2f}" for r in d.values())
            + ") is the faceting of a per-face frame "
            "against smoothly interpolated vertex tangents, largest where neighbouring faces disagree most "
            "(poles, the torus' inner ring). It costs × tbn "
            + ", ".join(f"{sn} {r['time']['ratio_tbn']:.2f}" for sn, r in d.items())
            + "."
        )
    if "polar-vertex" in methods:
        v = {sn: s["results"]["polar-vertex"] for sn, s in res_all.items()}
        out.append(
            "7. **`polar-vertex`** moves the 3 asin and 3 atan2 to the vertex shader (its fragment shader keeps "
            f"{ops['polar-vertex']['fsin_fcos'] if ops.get('polar-vertex') else '?'} sin/cos and eq. 5). × tbn: "
            + ", ".join(f"{sn} {r['time']['ratio_tbn']:.2f}" for sn, r in v.items())
            + "; method error p99 "
            + ", ".join(f"{sn} {r['method']['p99']:.2f}" for sn, r in v.items())
            + ", max "
            + ", ".join(f"{sn} {r['method']['max']:.1f}" for sn, r in v.items())
            + " levels. Interpolated angles "
            "are not the angles of the interpolated vectors, and a triangle that straddles beta = ±pi "
            "interpolates across the 2pi jump: the max shows it where such triangles are visible."
        )
    return "\n\n".join(out)


GPU_SECTION = """A GPU run (`python -m polarbump_gl.tools.bench --docs` on a machine whose GL is a GPU driver) would have to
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


def write(result: dict, doc: Path, img_dir: Path, out_dir: Path | None = None) -> list[Path]:
    """Write doc and its pictures (from out_dir, where bench.write_outputs put them)."""
    img_dir.mkdir(parents=True, exist_ok=True)
    written = []
    src_dir = out_dir
    scatter = img_dir / "bench_scatter.png"
    if not bench.plot(result, scatter):
        scatter = None
    else:
        written.append(scatter)
    if src_dir is not None and (src_dir / "bench_peer.png").is_file():
        shutil.copyfile(src_dir / "bench_peer.png", img_dir / "bench_peer.png")
        written.append(img_dir / "bench_peer.png")
    cfg, meta = result["meta"]["config"], result["meta"]
    w, h = cfg["size"]
    parts = [
        "# Benchmark: speed against error",
        "",
        f"Generated by `python -m polarbump_gl.tools.bench --docs` ({'quick' if cfg['quick'] else 'full'} run, "
        f"{time.strftime('%Y-%m-%d')}, {meta['wall_s']:.0f} s). Rerun it to regenerate this page; "
        "the raw figures are in `out/bench/bench.json` and `bench.csv`.",
        "",
        machine_line(result),
        "",
        "## What is measured",
        "",
        f"- **Frame time**: {w}x{h}, the median of {cfg['frames']} frames after {cfg['warmup']} warm-up rounds, wall "
        "clock around `renderer.draw(...); ctx.finish()` (GL timer queries do not see llvmpipe's fragment work). "
        "The variants are interleaved round-robin with a rotating start, so a burst of load elsewhere on the "
        f"machine lands on all of them. Normal maps sampled `{cfg['filter']}`. Mpix/s counts covered pixels. "
        "× tbn and × fetch are ratios of medians from the same run.",
        "- **Errors** against the float64 NumPy reference (visibility buffer, `reference.py`), each variant first: "
        "*implementation* error is GL X against reference X (is the GLSL what it says?), *method* error is GL X "
        "against reference `tbn` (what does the method cost against the classic one?). Levels are linear "
        "intensity (clipped to the displayable [0, 1]) x 255, the worst channel per pixel, as `render.py "
        "compare` and the regression tests count them, so 1.0 = 1/255; max, p99 and mean over covered "
        "pixels. L'' max ° is the largest angle between the GL and reference light vectors in tangent space. "
        "Error frames use bilinear filtering, which the reference emulates exactly. *verified* = implementation "
        "p99 under one level. A max much larger than p99 comes from a few pixels where a hard threshold flips "
        "(the horizon test L''.z > 0, a nearest table entry, the sign of atan2's argument).",
        "- **Floors**: `flat` (no normal map) and `fetch` (the map's normal used untransformed) are cost floors, "
        "not methods: their method error is large by construction, and says how much of the picture the bumps "
        "and the transform are.",
        "- **Op counts** from Mesa's final NIR (`MESA_SHADER_CACHE_DISABLE=true MESA_GLSL=dump`), per-op costs from "
        "full-screen probes (`polarbump_gl/opcost.py`), bytes per vertex from the method's vertex layout.",
        "",
        "## Results",
        "",
        bench.markdown_tables(result),
        "",
        "## Plot",
        "",
        (
            "![frame time against method error](img/bench_scatter.png)"
            if scatter
            else 'No plot: matplotlib is not installed (`pip install -e ".[plot]"`).'
        ),
        "",
        "## The paper's operation counts against Mesa's",
        "",
        "The paper counts, per vector, 6 multiplications, 3 additions and 6 table look-ups for eq. 5 against 9 "
        "multiplications, 6 additions and a normalization for eq. 1. Below, for L and H together, the same "
        "counts as Mesa compiles them: each variant's fragment shader minus `fetch`'s (same lighting, no "
        "transform), so the frame construction is included.",
        "",
        bench.paper_table(result),
        "",
        "## What one op costs here",
        "",
        bench.opcost_table(result.get("opcost"), result.get("opcost_latency")),
        "",
        "## Profile of the slowest variant",
        "",
        profile_section(result),
        "",
        "## The peer: pyrender",
        "",
        peer_section(result),
        "",
        "## The frontier: the baselines users run, and a polar method against them",
        "",
        frontier.section(result),
        "",
        "## Conclusions",
        "",
        conclusions(result),
        "",
        "## What a GPU run would need to confirm",
        "",
        GPU_SECTION,
        "",
    ]
    doc.parent.mkdir(parents=True, exist_ok=True)
    doc.write_text("\n".join(parts))
    written.insert(0, doc)
    return written
