"""The table of docs/hard_cases.md: for each case what goes wrong in the naive formula, what
polarbump_gl does about it, and a summary of what hard_cases.py measured."""

from __future__ import annotations

import re
from pathlib import Path

from polarbump_gl.errors import InputError
from polarbump_gl.tools.hard_cases.cases import ALL_METHODS


# -- the table: what goes wrong, what we do, what it measures -----------------------------------
def _f(x, digits=2) -> str:
    x = float(x)
    if x == 0:
        return "0"
    if abs(x) < 1e-3 or abs(x) >= 1e4:
        return f"{x:.1e}"
    return f"{x:.{digits}f}".rstrip("0").rstrip(".") if "." in f"{x:.{digits}f}" else f"{x:.{digits}f}"


# result keys that hold a double prime, which an f-string expression cannot spell in Python 3.11
EXAMPLE, ANGLE, H_LEN, UNNORM_ANGLE = (
    "example_L''",
    "L''_max_angle_deg",
    "max_len_h''",
    "unnormalised_L''_max_angle_deg",
)


def _summary_1(r):
    p, pt, sp = r["probe"], r["pole_top"], r["sphere_pole"]
    finite = all(v["finite"] for d in p.values() for v in d.values()) and all(
        v["finite"] for d in r["plane"].values() for v in d.values()
    )
    return (
        f"no NaN/Inf: {'yes' if finite else 'NO'} (N = +-Y exactly, 1e-3, 1e-6; all methods). "
        f"Within 1e-6 of +Y the polar T turns {_f(p['+Y tilt 1e-06']['polar']['T_turn_deg'], 0)} deg over the "
        f"tilt's azimuths (polar-stable {_f(p['+Y tilt 1e-06']['polar-stable']['T_turn_deg'], 0)}). "
        f"N exactly +Y: GL polar vs float64 reference {_f(r['plane']['tilt 0']['polar']['impl_max'])} levels "
        f"(llvmpipe atan(0,0) = 3pi/4, NumPy 0), polar-stable {_f(r['plane']['tilt 0']['polar-stable']['impl_max'])}. "
        f"Pole facing the camera (pole-top): adjacent-pixel frame jump polar {_f(pt['polar']['frame_jump_deg'], 0)} deg, "
        f"polar-safe {_f(pt['polar-safe']['frame_jump_deg'], 1)}, tbn {_f(pt['tbn']['frame_jump_deg'], 1)}; twist vs UV "
        f"frame up to {_f(pt['polar']['twist_max_deg'], 0)} deg, lighting error vs tbn max {_f(pt['polar']['method']['max'], 0)} / "
        f"p99.9 {_f(pt['polar']['method']['p99_9'], 0)} levels (polar-twist {_f(pt['polar-twist']['method']['max'])} / "
        f"{_f(pt['polar-twist']['method']['p99_9'])}). sphere-pole: polar-safe jump {_f(sp['polar-safe']['frame_jump_deg'], 1)} deg "
        f"(tbn {_f(sp['tbn']['frame_jump_deg'], 0)}: the UV pole itself)"
    )


def _summary_2(r):
    n = r["naive_atan"]
    return (
        f"GL vs rotation matrix, all quadrants incl. z = +-0: polar {_f(r['polar']['gl_max_err'])}, "
        f"polar-stable {_f(r['polar-stable']['gl_max_err'])} (max abs in L''); NumPy atan2 "
        f"{_f(r['numpy_atan2_max_err'])}. atan(x/z): wrong for {_f(100 * n['wrong_when_z_signs_differ'], 0)} % of "
        f"pairs whose z signs differ ({_f(100 * n['wrong_when_z_signs_agree'], 0)} % when they agree), error up to "
        f"{_f(n['max_err'])} (L'' reversed); NaN at x = z = 0"
    )


def _summary_3(r):
    return (
        f"d in [{r['d_range'][0]}, {r['d_range'][1]}]: GL max error crossing / control pairs: polar "
        f"{_f(r['crossing']['polar'])} / {_f(r['control']['polar'])}, polar-stable {_f(r['crossing']['polar-stable'])} / "
        f"{_f(r['control']['polar-stable'])}; float64 wrapped vs unwrapped {_f(r['numpy_wrapped_vs_unwrapped'])}"
    )


def _summary_4(r):
    e = r["+Y eps 0.0001"]
    return (
        f"L within 1e-4 of +Y, max abs error of L'': polar {_f(e['polar']['max_err'])} "
        f"({_f(e['polar']['err_over_eps'], 1)} x the 1e-4 horizontal part), polar-stable {_f(e['polar-stable']['max_err'])}; "
        f"docs/method.md's L = (1e-4, 1, 0), N = +Z: L''.x = {_f(r[EXAMPLE]['polar'][0])} (polar) vs "
        f"{_f(r[EXAMPLE]['polar-stable'][0])} (polar-stable, exact {_f(r['example_exact'][0])}); "
        f"llvmpipe asin error up to {_f(r['gl_asin_max_abs_err_rad'])} rad. Frame with that light: L'' angle "
        f"error {_f(r['render_light_1e-4_from_Y']['polar'][ANGLE], 4)} vs "
        f"{_f(r['render_light_1e-4_from_Y']['polar-stable'][ANGLE], 5)} deg, "
        f"{_f(r['render_light_1e-4_from_Y']['polar']['max_levels'], 3)} vs "
        f"{_f(r['render_light_1e-4_from_Y']['polar-stable']['max_levels'], 3)} levels"
    )


def _summary_5(r):
    worst_plane = max(v for d in r["plane"].values() for v in d.values())
    t = r["terminator"]
    return (
        f"plane with L.N = 0 or L below: every pixel ambient only (max deviation {_f(worst_plane)}, all methods). "
        f"Sphere lit from the side: pixels lit beyond the horizon {max(v['lit_beyond_horizon'] for v in t.values())}, "
        f"GL/reference gate disagreements {max(v['gate_disagreements'] for v in t.values())}; without the gate "
        f"{r['without_gate']['pixels_lit_beyond_horizon']} of {r['without_gate']['pixels_beyond_horizon']} pixels beyond "
        f"it would sparkle, up to {_f(r['without_gate']['max_levels'], 0)} levels"
    )


def _summary_6(r):
    p, f = r["probe"], r["frame"]
    return (
        f"probe, L = -V on the lit side: finite for all; specular tbn {_f(p['tbn']['max_specular'])}, polar-stable/-safe/-twist "
        f"{_f(max(p[m]['max_specular'] for m in ('polar-stable', 'polar-safe', 'polar-twist')))}, polar "
        f"{_f(p['polar']['max_specular'])} (its H'' of a zero H has length {_f(p['polar'][H_LEN])}). "
        f"Frame (plane from behind, L = -V at the centre pixel): centre pixel GL vs reference polar "
        f"{_f(f['polar']['centre_gl_minus_ref_levels'], 0)} levels, tbn {_f(f['tbn']['centre_gl_minus_ref_levels'])}, "
        f"polar-stable/-safe/-twist {_f(max(f[m]['centre_gl_minus_ref_levels'] for m in ('polar-stable', 'polar-safe', 'polar-twist')))}"
    )


def _summary_7(r):
    m = r["methods"]
    return (
        f"coarse 12x6 sphere, |N interpolated| >= {r['min_length']}: not normalising moves the frame by up to "
        f"{_f(m['tbn']['unnormalised_max_levels'], 1)} levels (tbn), {_f(m['polar']['unnormalised_max_levels'], 1)} "
        f"(polar, L'' off by {_f(m['polar'][UNNORM_ANGLE], 1)} deg), "
        f"{_f(m['polar-stable']['unnormalised_max_levels'], 0)} (polar-stable: L'' shrinks with |N|, the specular "
        f"power amplifies it). Normalised (what scene.frag does): GL vs reference <= "
        f"{_f(max(v['gl_impl_max_levels'] for v in m.values()), 3)} levels"
    )


def _summary_8(r):
    meshes = [k for k in r if k != "mirror seam weld"]
    ok = all(r[k]["finite"] and r[k]["max_len_err"] < 1e-9 and r[k]["max_T.N"] < 1e-9 for k in meshes)
    w = r["mirror seam weld"]
    return (
        f"{', '.join(meshes)}: finite, unit, orthogonal: {'yes' if ok else 'NO'} (max |len-1| "
        f"{_f(max(r[k]['max_len_err'] for k in meshes))}, max |T.N| {_f(max(r[k]['max_T.N'] for k in meshes))}); "
        f"GL tbn vs reference <= {_f(max(r[k]['impl_max_levels'] for k in meshes), 3)} levels. Mirror seam: "
        f"{w['vertices_with_other_islands_w']} vertices get the other island's w (the weld is split by UV "
        f"orientation); polar-twist vs reference tbn there {_f(w['polar_twist_vs_tbn_split_weld_max_levels'], 3)} levels"
    )


def _summary_9(r):
    d, q = r["decode"], r["quantisation"]
    return (
        f"(0.5, 0.5, 1) exact: tilt 0; 8-bit (128, 128, 255): {_f(d['8-bit (128, 128, 255)']['tilt_deg'], 3)} deg, "
        f"{_f(d['8-bit (128, 128, 255)']['lighting_vs_no_map_max_levels'])} levels on a low-lit plane; 16-bit "
        f"{_f(d['16-bit (32768, 32768, 65535)']['lighting_vs_no_map_max_levels'], 3)} levels. Near-zero: exact 0 -> +Z; "
        f"8-bit (128, 128, 128) and 16-bit 32768 decode to a vector {_f(d['8-bit (128, 128, 128)']['tilt_deg'], 1)} deg "
        f"off +Z; a bilinear average that cancels -> +Z. Quantisation of the bump map: 8-bit max "
        f"{_f(q['8-bit']['max_angle_deg'], 3)} deg -> {_f(q['8-bit']['lighting_max_levels'])} levels max; 16-bit "
        f"{_f(q['16-bit']['max_angle_deg'], 4)} deg -> {_f(q['16-bit']['lighting_max_levels'], 3)} levels"
    )


def _summary_10(r):
    worst = max(v["max_levels"] for d in r.values() for v in d.values())
    cov = max(v["coverage_differs_px"] for d in r.values() for v in d.values())
    return f"torus at 1e-4 and 1e4 against unit scale, all five methods: max {_f(worst, 3)} levels, coverage differs in {cov} pixels"


def _summary_11(r):
    bad = {k: v for k, v in r.items() if k != "cli" and "good" not in k}
    rejected = sum(v != "loaded" for v in bad.values())
    return (
        f'{rejected} of {len(bad)} bad OBJ/PLY/GLB files rejected on load, e.g. "{r["OBJ NaN UV"]}", '
        f'"{r["PLY negative index"]}"; render.py exits {r.get("cli", {}).get("returncode", "-")} with one line'
    )


def _summary_seam(r):
    return (
        f"seam facing the camera ({r['seam_pixels']} pixels within 6 deg of beta = +-pi): method error at the seam "
        f"polar {_f(r['polar']['method_max_at_seam'], 3)}, polar-stable {_f(r['polar-stable']['method_max_at_seam'], 3)}, "
        f"polar-twist {_f(r['polar-twist']['method_max_at_seam'], 3)} levels; implementation error <= "
        f"{_f(max(r[m]['implementation']['max'] for m in ALL_METHODS), 3)}; frame jump polar-twist "
        f"{_f(r['polar-twist']['frame_jump_deg'], 1)} deg (= tbn {_f(r['tbn']['frame_jump_deg'], 1)})"
    )


def _summary_twist(r):
    return (
        f"corner twists {r['corner_gamma_deg'][0]} / {r['corner_gamma_deg'][1]} deg: (cos, sin) interpolation vs tbn max "
        f"{_f(r['vector_interpolation_vs_tbn']['max'], 3)} levels; the angle interpolated instead: max "
        f"{_f(r['angle_interpolation_vs_tbn']['max'], 0)} levels"
    )


ROWS = [
    (
        "1",
        "The pole: N at, and within 1e-3 / 1e-6 of, +-Y",
        "beta_N = atan2(x, z) is undefined at x = z = 0 and arbitrary next to it: the frame's T turns with the "
        "direction of a 1e-6 tilt; atan(0, 0) is undefined in GLSL (llvmpipe returns 3pi/4)",
        "No NaN in any method. polar-stable takes beta = 0 at the pole (defined, same in GL and NumPy). "
        "polar-safe moves the singular axis off every vertex normal; polar-twist also follows the UV frame (two charts)",
        _summary_1,
    ),
    (
        "2",
        "z = 0 and z < 0 for N and L",
        "the printed atan(x / z) loses the back hemisphere (off by pi) and divides by zero",
        "atan2 in GLSL and NumPy; polar-stable needs no angle at all (sin/cos of beta are x, z over their length)",
        _summary_2,
    ),
    (
        "3",
        "beta_L - beta_N crossing +-pi",
        "a difference near -2pi or 2pi could be thought to need unwrapping",
        "none needed: eq. 5 uses only sin(d), cos(d), which are 2pi-periodic; polar-stable forms no difference",
        _summary_3,
    ),
    (
        "4",
        "L or H within 1e-4 of +-Y in float32",
        "asin(y) is ill-conditioned at |y| ~ 1: float32 rounds 1 - 5e-9 to 1 "
        "and cos(asin(y)) loses the whole horizontal part; Mesa's asin is itself a 4e-4 rad approximation",
        "polar-stable (and polar-safe/-twist): cos(alpha) = length(v.xz) and the rotation applied to x, y, z directly; "
        "polar keeps the paper's asin form for comparison",
        _summary_4,
    ),
    (
        "5",
        "Grazing and back-facing light",
        "with a normal map, bumps beyond the geometric horizon face the light "
        "and light up (sparkles along the terminator)",
        "blinn_phong gates direct light on L''.z = N.L > 0 (a comparison, so an undefined H cannot leak)",
        _summary_5,
    ),
    (
        "6",
        "Degenerate H: L = -V",
        "L + V = 0: normalize(0) is undefined (NaN on some drivers); eq. 5 of a zero "
        "vector returns a unit vector (asin(0) = 0, atan(0, 0) arbitrary)",
        "halfway() returns 0 for |L + V|^2 <= 1e-12; "
        "scene.frag asks no method to rotate a zero H (h_t = 0 there), so pow(0, n) = 0 and the reference mirrors it",
        _summary_6,
    ),
    (
        "7",
        "Non-unit interpolated normals",
        "interpolated unit normals are shorter than 1 inside a triangle: asin(y) "
        "and length(xz) are then the angles of a different vector",
        "scene.frag normalises N (one inversesqrt) before any method takes its angles; the reference does the same",
        _summary_7,
    ),
    (
        "8",
        "Degenerate UVs for tbn",
        "zero-area or collinear UV triangles give 0/0 tangents; mirrored islands flip "
        "handedness; a seam's duplicated vertices get one-sided tangents",
        "tangents.py: zero-area UV faces contribute "
        "nothing; no tangent -> T = cross(B, N); neither -> the world axis least aligned with N; w from the bitangent; "
        "seam duplicates welded modulo whole UV tiles, but never across a mirror (the weld key holds the UV orientation)",
        _summary_8,
    ),
    (
        "9",
        "Normal-map texels",
        "8 bits cannot store 0.5, so a 'flat' texel tilts the normal; near-zero texels "
        "decode to a direction picked by rounding noise",
        "decode n = normalize(2t - 1) on the CPU (decoded length < 0.5, no normal, -> +Z), "
        "renormalise after filtering in GLSL (cancelling average -> +Z); 16-bit PNGs read at full depth",
        _summary_9,
    ),
    (
        "10",
        "Extreme scales (1e-4 and 1e4 units)",
        "near/far, tangent thresholds and welding tolerances in absolute units would break at other scales",
        "near/far from the bounds; tangent and weld thresholds relative to "
        "the mesh and UV scale; directions only in the shading",
        _summary_10,
    ),
    (
        "11",
        "Adversarial input",
        "NaN/Inf reach the GPU as black or NaN pixels; bad indices crash or wrap "
        "(trimesh wraps a negative PLY index Python-style)",
        "Mesh validates on construction; loader checks PLY's raw "
        "face indices and words trimesh's IndexError; glTF reader checks its accessors. InputError -> one line, exit 2",
        _summary_11,
    ),
    (
        "seam",
        "Angle interpolation and the 2pi jump at beta = +-pi (seam facing the camera)",
        "angles interpolated across a triangle that straddles beta = +-pi sweep the long way round",
        "no method here interpolates beta: the angles come from the interpolated N per fragment; polar-twist "
        "interpolates its twist as (cos, sin) and renormalises",
        _summary_seam,
    ),
    (
        "twist-wrap",
        "Twist gamma near +-pi at the corners of one triangle",
        "an interpolated angle goes from pi - e through 0 to -pi + e",
        "(cos gamma, sin gamma) interpolated as a 2-vector and renormalised: neighbours stay neighbours",
        _summary_twist,
    ),
]


def markdown_table(results: dict) -> str:
    lines = [
        "| case | what goes wrong in the naive formula | what polarbump_gl does | measured (command) |",
        "| --- | --- | --- | --- |",
    ]
    for key, title, naive, ours, summary in ROWS:
        if key not in results:
            continue
        cmd = f"`python -m polarbump_gl.tools.hard_cases --case {key}`"
        cells = [f"{key}. {title}", naive, ours, summary(results[key])]
        cells = [c.replace("|", "\\|") for c in cells]  # |x| inside a table cell
        lines.append(f"| {' | '.join(cells)} ({cmd}) |")
    return "\n".join(lines)


def methods_markdown(table: dict) -> str:
    lines = [
        "| scene | polar-safe axis A (min angle to a vertex normal) | visible px within 2 deg of +-A | method | "
        "implementation max / p99.9 | method (vs tbn) max / p99.9 |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for scene, row in table.items():
        ax = row["axis"]
        first = True
        for m, v in row.items():
            if m == "axis":
                continue
            head = (
                (
                    f"| {scene} | ({', '.join(f'{x:.3f}' for x in ax['axis'])}) ({ax['min_angle_to_vertex_normal_deg']:.2f} deg) "
                    f"| {ax['visible_pixels_within_2deg_of_axis']} "
                )
                if first
                else "| | | "
            )
            first = False
            i, e = v["implementation"], v["method"]
            lines.append(f"{head}| {m} | {i['max']:.3f} / {i['p99_9']:.3f} | {e['max']:.3f} / {e['p99_9']:.3f} |")
    return "\n".join(lines)


_BEGIN, _END = "<!-- hard_cases table: begin -->", "<!-- hard_cases table: end -->"
_MBEGIN, _MEND = "<!-- hard_cases methods: begin -->", "<!-- hard_cases methods: end -->"


def update_doc(path: Path, results: dict) -> None:
    """Replace the generated tables between their markers in `path`."""
    text = path.read_text()
    for begin, end, body in (
        (_BEGIN, _END, markdown_table(results) if any(k in results for k, *_ in ROWS) else None),
        (_MBEGIN, _MEND, methods_markdown(results["methods"]) if "methods" in results else None),
    ):
        if body is None:
            continue
        pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.S)
        if not pattern.search(text):
            raise InputError(path, f"markers {begin} ... {end} not found")
        block = f"{begin}\n{body}\n{end}"
        text = pattern.sub(lambda _m, block=block: block, text)
    path.write_text(text)
