"""The report's conclusions: sentences chosen by the numbers of one run, so that a rerun on
another machine writes conclusions true of that machine."""

from __future__ import annotations

from polarbump_gl.lab.speed_error.sections import LUT, median_ms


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


def _op_counts(ops: dict) -> str | None:
    """1. eq. 5 against the TBN matrix in ALU ops over `fetch`, as Mesa compiles them."""
    fetch = ops.get("fetch")
    if ops.get("tbn") and ops.get("polar") and fetch:
        dt = ops["tbn"]["alu"] - fetch["alu"]
        dp = ops["polar"]["alu"] - fetch["alu"]
        verdict = "does not hold once the angles are counted" if dp > dt else "holds, even with the angles counted"
        return (
            f'1. **"Fewer operations than the TBN matrix" {verdict}.** '
            f"Taking L and H into tangent space costs `tbn` {dt} ALU ops over `fetch` (frame build with "
            f"Gram-Schmidt and the fallback, two 3x3 products, two normalizations) and `polar` {dp}. "
            f"The paper counts only eq. 5 itself (6 multiplications, 3 additions and 6 look-ups per vector), "
            f"but the angles it needs are {ops['polar']['asin']} asin and {ops['polar']['atan']} atan2 per "
            f"fragment (N, L and H), each a polynomial expansion of tens of ops in Mesa, and its 6 "
            f'"look-ups" are {ops["polar"]["fsin_fcos"]} sin/cos per fragment when done natively.'
        )
    return None


def _op_prices(result: dict, res_all: dict, costs: dict) -> str | None:
    """2. what one op costs here, and what eq. 5 saves against what it adds."""
    lat = result.get("opcost_latency") or {}
    if costs:
        rng = (lambda k: f"{costs[k]:.2f}–{lat[k]:.2f}") if lat else (lambda k: f"{costs[k]:.2f}")
        res0 = next(iter(res_all.values()))["results"]
        nm = ""
        if all(k in res0 for k in ("flat", "fetch", "tbn")):
            nm = _map_read_vs_transform(res_all)
        return (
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
    return None


def _sine_tables(res_all: dict, ops: dict, costs: dict) -> str | None:
    """3. sine tables against native sin/cos."""
    lut_lin = [n for n in res_all[next(iter(res_all))]["results"] if n.startswith(LUT) and n.endswith("linear")]
    if lut_lin and costs and ops.get("polar"):
        sname = next(iter(res_all))
        res = res_all[sname]["results"]
        faster = [n for n in res if n.startswith(LUT) and median_ms(res[n]) < median_ms(res["polar"])]
        return (
            f"3. **Sine tables.** Replacing {ops['polar']['fsin_fcos']} sin/cos by "
            f"{ops[lut_lin[0]]['tex'] - 1} RG look-ups trades {ops['polar']['fsin_fcos']} x "
            f"{(costs['fsin'] + costs['fcos']) / 2:.2f} ns for {ops[lut_lin[0]]['tex'] - 1} x "
            f"{costs['tex-linear']:.2f} ns (linear) or x {costs['tex-nearest']:.2f} ns (nearest). On `{sname}` "
            + (f"{', '.join(faster)} beat native `polar`" if faster else "no table variant beats native `polar`")
            + "; none removes the asin/atan2 work, which the paper does not tabulate. Their accuracy: nearest "
            "tables cost up to the angle in the tables' L'' column (≈ 3°, 0.8°, 0.2° for 256, 1024, 4096), "
            "linear ones are indistinguishable from native trig at 8 bits, as docs/method.md records."
        )
    return None


def _accuracy(res_all: dict, methods: dict) -> str | None:
    """4. the method error of `polar` (and `polar-twist`) against reference `tbn`."""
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
        return txt
    return None


def _faster_polar(res_all: dict, methods: dict, ops: dict, a: dict) -> str | None:
    """5. a polar variant faster than `tbn` within one level, or none."""
    fp = a["faster_polar_within_level"]
    found = {sn: v for sn, v in fp.items() if v}
    if found:

        def desc(sn, n):
            r = res_all[sn]["results"][n]
            t = r["time"]
            return (
                f"`{n}` ({median_ms(r):.2f} ms vs tbn {median_ms(res_all[sn]['results']['tbn']):.2f} ms; paired "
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
        return txt
    else:
        return (
            "5. **No polar variant is both faster than `tbn` and within 1/255 (method p99 under one level) "
            "on any scene here.** The op counts say why: see points 1 and 2."
        )
    return None


def _tbn_deriv(res_all: dict, methods: dict) -> str | None:
    """6. `tbn-deriv` against its mirror and against `tbn`."""
    if "tbn-deriv" in methods:
        d = {sn: s["results"]["tbn-deriv"] for sn, s in res_all.items()}
        return (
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
    return None


def _polar_vertex(res_all: dict, methods: dict, ops: dict) -> str | None:
    """7. `polar-vertex`: the angles per vertex."""
    if "polar-vertex" in methods:
        v = {sn: s["results"]["polar-vertex"] for sn, s in res_all.items()}
        return (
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
    return None


def conclusions(result: dict) -> str:
    res_all, methods, a = result["scenes"], result["methods"], result["analysis"]
    costs = result.get("opcost") or {}
    ops = {n: (m["ops"] or {}).get("fragment") for n, m in methods.items()}
    points = [
        _op_counts(ops),
        _op_prices(result, res_all, costs),
        _sine_tables(res_all, ops, costs),
        _accuracy(res_all, methods),
        _faster_polar(res_all, methods, ops, a),
        _tbn_deriv(res_all, methods),
        _polar_vertex(res_all, methods, ops),
    ]
    return "\n\n".join(p for p in points if p is not None)
