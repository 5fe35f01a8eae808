"""The hard cases of the paper's formulas: the measurements behind tests/test_hard_cases.py and
the table in docs/hard_cases.md (command line: cli.py).

Two instruments. `probe` runs a GLSL expression over rows of float32 inputs, one fragment
per row, with the same chunks scene.frag includes: the exact inputs a case needs (N exactly
+Y, L = -V) reach the GL code as they are. The scenes here are rendered with the real
renderer and compared with the float64 reference (filter "bilinear", as compare.py does).
"Levels" are linear intensity x 255.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import moderngl
import numpy as np

from polarbump_gl.builtin import primitives as assets
from polarbump_gl.builtin.scenes import BUILTIN, builtin_scene, bump_map
from polarbump_gl.errors import InputError
from polarbump_gl.formats.loader import scene_from_file
from polarbump_gl.formats.png16 import write_png16 as png16_write
from polarbump_gl.formats.textures import decode_normal_map, load_image
from polarbump_gl.geometry.polar_frame import polar_axis, twist_in_chart, vertex_twist
from polarbump_gl.geometry.tangents import compute_tangents, uv_orientation
from polarbump_gl.gl import shaders
from polarbump_gl.gl.renderer import Frame, Renderer, set_uniforms
from polarbump_gl.methods.registry import METHODS, get_method
from polarbump_gl.metrics import error_stats, pixel_error
from polarbump_gl.reference import frame as reference
from polarbump_gl.reference import kernels, shading
from polarbump_gl.resources import CHECKOUT_DIR
from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.light import Light
from polarbump_gl.scene.material import Material
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.scene import Scene

SIZE = (160, 120)
POLAR_FAMILY = ("polar", "polar-stable", "polar-safe", "polar-twist")
ALL_METHODS = ("tbn",) + POLAR_FAMILY


# -- the GL probe ---------------------------------------------------------------------------
_PROBE_VERT = """#version 330 core
void main() {  // one triangle covering the viewport
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
"""
_PROBE_CHUNKS = (
    '#include "chunks/normal_map_pars.glsl"\n#include "chunks/blinn_phong_pars.glsl"\n'
    '#include "chunks/tangent_space_pars.glsl"\n'
)


def probe(
    renderer: Renderer, method: str, expr: str, inputs: list, uniforms: dict | None = None, helper: str = ""
) -> np.ndarray:
    """(P, 4) float32: `expr` (a vec4 GLSL expression over in0, in1, ... (vec4 each)) for
    every row of `inputs` (arrays of P rows, up to 4 columns), compiled with `method`'s
    defines after the chunks scene.frag includes, and `helper` (GLSL functions) after them.
    `uniforms`: values for the chunks' uniforms (u_polar_rotation, ...)."""
    m = get_method(method)
    ctx = renderer.ctx
    n = len(inputs[0])
    w = min(n, 4096)
    h = -(-n // w)
    text = "#version 330 core\n" + "".join(f"#define {d}\n" for d in m.defines)
    text += shaders._INCLUDE.sub(lambda mt: shaders._expand(mt.group(1), ()), _PROBE_CHUNKS) + helper + "\n"
    text += "".join(f"uniform sampler2D u_in{k};\n" for k in range(len(inputs)))
    text += "out vec4 f_out;\nvoid main() {\n    ivec2 p = ivec2(gl_FragCoord.xy);\n"
    text += "".join(f"    vec4 in{k} = texelFetch(u_in{k}, p, 0);\n" for k in range(len(inputs)))
    text += f"    f_out = {expr};\n}}\n"
    prog = ctx.program(vertex_shader=_PROBE_VERT, fragment_shader=text)
    textures = []
    try:
        for k, a in enumerate(inputs):
            a = np.asarray(a, dtype=np.float32).reshape(n, -1)
            rows = np.zeros((w * h, 4), np.float32)
            rows[:n, : a.shape[1]] = a
            tex = ctx.texture((w, h), 4, rows.tobytes(), dtype="f4")
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            tex.use(k)
            textures.append(tex)
        values = {f"u_in{k}": k for k in range(len(inputs))}
        values.update(uniforms or {})
        set_uniforms(prog, values)
        target = ctx.texture((w, h), 4, dtype="f4")
        fbo = ctx.framebuffer(color_attachments=[target])
        fbo.use()
        fbo.clear()
        vao = ctx.vertex_array(prog, [])
        vao.render(moderngl.TRIANGLES, vertices=3)
        out = np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32).reshape(-1, 4)[:n].copy()
        vao.release()
        fbo.release()
        target.release()
    finally:
        for tex in textures:
            tex.release()
        prog.release()
    return out


def probe_to_tangent(renderer, method: str, n, v, mesh: Mesh | None = None, tangent=None) -> np.ndarray:
    """(P, 3) float32 to_tangent(tangent_space(n, ...), v) in GLSL. polar-safe/-twist use the
    axes of `mesh`; tbn takes `tangent` (P, 4); polar-twist takes the twist of `tangent`."""
    uniforms = {}
    if mesh is not None and method in ("polar-safe", "polar-twist"):
        ax = polar_axis(mesh)
        uniforms = {"u_polar_rotation": ax.rotation, "u_polar_rotation2": ax.rotation2}
    if method == "tbn":
        return probe(
            renderer, method, "vec4(to_tangent(tangent_space(in0.xyz, in2), in1.xyz), 0.0)", [n, v, tangent], uniforms
        )[:, :3]
    if method == "polar-twist":
        ax = polar_axis(mesh)
        tw = np.hstack(
            [
                twist_in_chart(np.asarray(n, float), tangent, ax.rotation),
                twist_in_chart(np.asarray(n, float), tangent, ax.rotation2),
            ]
        )
        return probe(
            renderer,
            method,
            "vec4(to_tangent(tangent_space(in0.xyz, in2, in1.w), in1.xyz), 0.0)",
            [n, np.column_stack([v, tangent[:, 3]]), tw],
            uniforms,
        )[:, :3]
    return probe(renderer, method, "vec4(to_tangent(tangent_space(in0.xyz), in1.xyz), 0.0)", [n, v], uniforms)[:, :3]


# -- helpers --------------------------------------------------------------------------------
def unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def rotation_matrix(n):
    """(P, 3, 3) R = Rx(alpha_N) Ry(beta_N) in float64 from a unit N: R N = +Z (docs/method.md)."""
    a = np.arcsin(np.clip(n[:, 1], -1, 1))
    b = np.arctan2(n[:, 0], n[:, 2])
    ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
    z, o = np.zeros_like(a), np.ones_like(a)
    ry = np.stack([np.stack([cb, z, -sb], -1), np.stack([z, o, z], -1), np.stack([sb, z, cb], -1)], -2)
    rx = np.stack([np.stack([o, z, z], -1), np.stack([z, ca, -sa], -1), np.stack([z, sa, ca], -1)], -2)
    return rx @ ry


def exact_polar(n, v):
    """float64 v'' = R v of the paper's rotation, from the float32 inputs as given."""
    n64 = unit(np.asarray(n, np.float32).astype(np.float64))
    return np.einsum("pij,pj->pi", rotation_matrix(n64), np.asarray(v, np.float32).astype(np.float64))


def levels(x) -> float:
    return float(x) * 255.0


def stats_levels(gl: Frame, ref: Frame) -> dict:
    a = error_stats(gl, ref)["all"]
    return {"max": round(a["max_levels"], 3), "p99_9": round(a["p99_9_levels"], 3), "mean": round(a["mean_levels"], 4)}


def frame_rows(method: str, scene: Scene, s: reference.Surface) -> np.ndarray:
    """(P, 3, 3) the method's tangent frame per pixel, rows T, B, N in world space (float64
    reference): to_tangent is linear, so to_tangent(e_j) is column j of [T; B; N]."""
    ts = kernels.tangent_space(method, s, scene)
    cols = [kernels.to_tangent(method, ts, np.broadcast_to(e, s.normal.shape)) for e in np.eye(3)]
    return np.stack(cols, axis=-1)


def frame_jump_deg(s: reference.Surface, rows: np.ndarray, same_surface_deg: float = 5.0) -> float:
    """Largest angle between the frame T of horizontally or vertically adjacent pixels whose
    normals differ by less than `same_surface_deg` (so a silhouette is not counted): a
    continuous frame moves by about the surface's own turn per pixel, a singular one by up
    to 180 degrees."""
    t = s.image(rows[:, 0, :], np.nan)
    n = s.image(s.normal, np.nan)
    worst = 0.0
    for a, b, na, nb in ((t[:, 1:], t[:, :-1], n[:, 1:], n[:, :-1]), (t[1:], t[:-1], n[1:], n[:-1])):
        ok = np.isfinite(a[..., 0]) & np.isfinite(b[..., 0])
        ok &= np.sum(np.where(ok[..., None], na * nb, 0), -1) > np.cos(np.radians(same_surface_deg))
        cos = np.clip(np.sum(a[ok] * b[ok], -1), -1, 1)
        if cos.size:
            worst = max(worst, float(np.degrees(np.arccos(cos.min()))))
    return worst


def twist_deg(rows: np.ndarray, rows_ref: np.ndarray) -> np.ndarray:
    """(P,) signed angle about N from the reference frame's T to this frame's T."""
    t, t_ref, b_ref = rows[:, 0], rows_ref[:, 0], rows_ref[:, 1]
    return np.degrees(np.arctan2(np.sum(t * b_ref, -1), np.sum(t * t_ref, -1)))


def measure_scene(renderer, scene: Scene, methods=ALL_METHODS, size=SIZE) -> dict:
    """{method: {"implementation": levels, "method": levels vs reference tbn, "finite": bool}}."""
    ref_tbn = reference.render(renderer, scene, "tbn", size)
    out = {}
    for m in methods:
        gl = renderer.render(scene, m, size, "bilinear")
        ref = ref_tbn if m == "tbn" else reference.render(renderer, scene, m, size)
        out[m] = {
            "implementation": stats_levels(gl, ref),
            "method": stats_levels(gl, ref_tbn),
            "finite": bool(np.isfinite(gl.color).all()),
        }
    return out


def _scene(mesh: Mesh, eye, light, up=(0.0, 1.0, 0.0), name="scene", material=None) -> Scene:
    return Scene(
        mesh,
        material or Material(normal_map=bump_map()),
        Light(np.array(light, float)),
        Camera(np.array(eye, float), np.zeros(3), np.array(up, float), 36.0),
        name,
    )


def pole_top_scene() -> Scene:
    """The paper's pole faces the camera: a UV sphere around Z (the sphere-pole mesh, whose UV
    frame is smooth at +Y) seen from +Y, so N = +Y lies at the centre of the frame."""
    mesh = assets.uv_sphere(1.0, 128, 64, uv_repeat=(8.0, 4.0), name="sphere").transformed(
        assets.rotation((1.0, 0.0, 0.0), 90.0)
    )
    return _scene(mesh, (0.0, 4.2, 0.0), (0.35, 1.0, 0.45), up=(0.0, 0.0, -1.0), name="pole-top")


def seam_scene() -> Scene:
    """A UV sphere around +Y seen from -Z: its duplicated-vertex UV seam (u = 0 | 1) and the
    polar angle's jump (beta = +-pi) both run down the middle of the frame."""
    mesh = assets.uv_sphere(1.0, 128, 64, uv_repeat=(8.0, 4.0), name="sphere")
    return _scene(mesh, (0.0, 0.0, -4.2), (-0.35, 0.45, -1.0), name="seam")


def pole_plane(tilt: float, sign: float = 1.0, n: int = 8) -> Scene:
    """A plane facing sign * Y whose vertex normals lean `tilt` (radians) off the axis, each
    vertex towards its own azimuth (golden-angle steps), so the interpolated normal's tiny
    x/z part points every way. UV frame: T = +X; the camera looks down the normal."""
    quad = assets.plane(2.0, n, uv_repeat=(2.0, 2.0), name="pole-plane").transformed(
        assets.rotation((1.0, 0.0, 0.0), -90.0 * sign)
    )
    k = np.arange(len(quad.positions))
    phi = k * np.pi * (3.0 - np.sqrt(5.0))
    nrm = np.column_stack(
        [np.sin(tilt) * np.cos(phi), sign * np.cos(tilt) * np.ones_like(phi), np.sin(tilt) * np.sin(phi)]
    )
    mesh = Mesh(quad.positions, nrm, quad.uvs, quad.indices, None, "pole-plane")
    return _scene(
        mesh,
        (0.4, 3.0 * sign, 0.3),
        (0.35, 0.45 * sign, 1.0),
        up=(0.0, 0.0, -1.0),
        name=f"pole-plane {'+' if sign > 0 else '-'}Y tilt {tilt:g}",
    )


# -- the cases --------------------------------------------------------------------------------
def case1_pole(renderer) -> dict:
    """N at, and within 1e-3 / 1e-6 of, +-Y; and a sphere whose (paper's) pole faces the camera."""
    out = {"probe": {}, "plane": {}, "pole_top": {}, "sphere_pole": {}}
    rng = np.random.default_rng(1)
    phi = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    lights = unit(rng.normal(size=(64, 3)))
    for sign in (1.0, -1.0):
        for tilt in (0.0, 1e-3, 1e-6):
            n = unit(np.column_stack([tilt * np.cos(phi), sign * np.ones_like(phi), tilt * np.sin(phi)])).astype(
                np.float32
            )
            if tilt == 0.0:
                n = np.tile(np.float32([0.0, sign, 0.0]), (64, 1))
            key = f"{'+' if sign > 0 else '-'}Y tilt {tilt:g}"
            res = {}
            for m in ("polar", "polar-stable"):
                got = probe_to_tangent(renderer, m, n, lights)
                tx = probe_to_tangent(renderer, m, n, np.tile(np.float32([1, 0, 0]), (64, 1)))
                tz = probe_to_tangent(renderer, m, n, np.tile(np.float32([0, 0, 1]), (64, 1)))
                # T in world = row 0 of [T; B; N] = (x'' of e_x, x'' of e_y, x'' of e_z); on the
                # XZ plane its azimuth is atan2(-T.z, T.x); how far it turns over the 64 azimuths
                # of the tiny tilt is the frame's twist at the pole
                az = np.degrees(np.arctan2(-tz[:, 0], tx[:, 0]))
                spread = float(np.ptp(np.degrees(np.unwrap(np.radians(az)))))
                res[m] = {
                    "finite": bool(np.isfinite(got).all()),
                    "T_turn_deg": round(spread, 2),
                    "N_to_z_err": float(np.abs(got[:, 2] - np.sum(n.astype(np.float64) * lights, 1)).max()),
                }
            out["probe"][key] = res
    for tilt in (0.0, 1e-3, 1e-6):
        sc = pole_plane(tilt)
        st = measure_scene(renderer, sc, ALL_METHODS)
        s = reference.visible_surface(renderer, sc, SIZE, ("tangent", "twist", "handedness"))
        rows_tbn = frame_rows("tbn", sc, s)
        entry = {}
        for m in ALL_METHODS:
            tw = twist_deg(frame_rows(m, sc, s), rows_tbn)
            entry[m] = {
                "finite": st[m]["finite"],
                "method_max": st[m]["method"]["max"],
                "twist_span_deg": round(float(np.ptp(tw)), 2),
                "impl_max": st[m]["implementation"]["max"],
            }
        out["plane"][f"tilt {tilt:g}"] = entry
    for key, sc in (("pole_top", pole_top_scene()), ("sphere_pole", builtin_scene("sphere-pole"))):
        st = measure_scene(renderer, sc, ALL_METHODS)
        s = reference.visible_surface(renderer, sc, SIZE, ("tangent", "twist", "handedness"))
        rows_tbn = frame_rows("tbn", sc, s)
        for m in ALL_METHODS:
            rows = frame_rows(m, sc, s)
            tw = np.abs(twist_deg(rows, rows_tbn))
            out[key][m] = {
                "finite": st[m]["finite"],
                "frame_jump_deg": round(frame_jump_deg(s, rows), 2),
                "twist_max_deg": round(float(tw.max()), 2),
                "twist_mean_deg": round(float(tw.mean()), 2),
                "method": st[m]["method"],
                "implementation": st[m]["implementation"],
            }
    ax = polar_axis(pole_top_scene().mesh)
    out["pole_top_axis"] = {"axis": [round(float(x), 4) for x in ax.axis], "min_angle_deg": round(ax.min_angle_deg, 3)}
    return out


def case2_quadrants(renderer) -> dict:
    """atan2 quadrants, z = 0 and z < 0 for N and L, against the rotation matrix; atan(x/z)."""
    rng = np.random.default_rng(2)
    base = unit(rng.normal(size=(4000, 3)))
    special = unit(
        np.array(
            [
                [1, 0.3, 0],
                [-1, 0.3, 0],
                [1, 0.2, -1e-7],
                [0.5, 0.5, -0.7],
                [-0.5, -0.5, -0.7],
                [0.3, 0.8, -0.0],
                [-0.6, 0.1, 0.0],
            ],
            float,
        )
    )
    n = np.vstack([base, special, base[:7]]).astype(np.float32)
    v = np.vstack([base[::-1], base[:7], special]).astype(np.float32)
    want = exact_polar(n, v)
    out = {
        "z_negative_N": int(np.sum(n[:, 2] < 0)),
        "z_zero_N": int(np.sum(n[:, 2] == 0)),
        "z_negative_L": int(np.sum(v[:, 2] < 0)),
        "z_zero_L": int(np.sum(v[:, 2] == 0)),
    }
    for m in ("polar", "polar-stable"):
        out[m] = {"gl_max_err": float(np.abs(probe_to_tangent(renderer, m, n, v) - want).max())}
    n64, v64 = unit(n.astype(np.float64)), unit(v.astype(np.float64))
    want = np.einsum("pij,pj->pi", rotation_matrix(n64), v64)  # float64 throughout from here
    out["numpy_atan2_max_err"] = float(np.abs(shading.polar_to_tangent(v64, shading.polar_angles(n64)) - want).max())
    with np.errstate(divide="ignore", invalid="ignore"):

        def naive_angles(x):  # the paper as printed: beta = atan(x / z)
            return np.stack([np.arcsin(np.clip(x[:, 1], -1, 1)), np.arctan(x[:, 0] / x[:, 2])], -1)

        an, av = naive_angles(n64), naive_angles(v64)
        d = av[:, 1] - an[:, 1]
        ca, sa, can, san = np.cos(av[:, 0]), np.sin(av[:, 0]), np.cos(an[:, 0]), np.sin(an[:, 0])
        naive = np.stack([ca * np.sin(d), sa * can - np.cos(d) * ca * san, sa * san + np.cos(d) * ca * can], -1)
        err = np.abs(naive - want).max(axis=1)
        nan_at_origin = bool(np.isnan(np.arctan(np.float64(0.0) / np.float64(0.0))))
    # atan(x/z) is off by pi for z < 0; eq. 5 sees only d = beta_L - beta_N, so the result is
    # wrong exactly when one of N, L has z < 0 and the other not
    wrong = err > 1e-6
    nonzero = (n64[:, 2] != 0) & (v64[:, 2] != 0)
    differ = nonzero & (np.sign(n64[:, 2]) != np.sign(v64[:, 2]))
    agree = nonzero & ~differ
    out["naive_atan"] = {
        "wrong_fraction": round(float(np.mean(wrong)), 4),
        "max_err": float(np.nanmax(err)),
        "wrong_when_z_signs_differ": round(float(np.mean(wrong[differ])), 4),
        "wrong_when_z_signs_agree": round(float(np.mean(wrong[agree])), 4),
        "nan_for_x_eq_z_eq_0": nan_at_origin,
    }
    return out


def case3_wrap(renderer) -> dict:
    """beta_L - beta_N crossing +-pi: sin/cos of the wrapped difference equal the unwrapped."""
    rng = np.random.default_rng(3)
    k = 2000
    alpha_n, alpha_l = rng.uniform(-1.2, 1.2, k), rng.uniform(-1.2, 1.2, k)
    off_n, off_l = rng.uniform(0.0, 0.3, k), rng.uniform(0.0, 0.3, k)

    def vec(a, b):
        return np.column_stack([np.cos(a) * np.sin(b), np.sin(a), np.cos(a) * np.cos(b)])

    # crossing: beta_N just below +pi, beta_L just above -pi, so d = beta_L - beta_N ~ -2 pi;
    # control: the same pair turned by pi about Y, so d is small and nothing wraps
    sets = {
        "crossing": (vec(alpha_n, np.pi - off_n), vec(alpha_l, -np.pi + off_l)),
        "control": (vec(alpha_n, -off_n), vec(alpha_l, off_l)),
    }
    out = {}
    for label, (n, v) in sets.items():
        n32, v32 = n.astype(np.float32), v.astype(np.float32)
        want = exact_polar(n32, v32)
        out[label] = {
            m: float(np.abs(probe_to_tangent(renderer, m, n32, v32) - want).max()) for m in ("polar", "polar-stable")
        }
    n, v = sets["crossing"]
    an, av = shading.polar_angles(n), shading.polar_angles(v)
    d = av[:, 1] - an[:, 1]
    out["d_range"] = [round(float(d.min()), 3), round(float(d.max()), 3)]
    unwrapped = av.copy()
    unwrapped[:, 1] = av[:, 1] + 2 * np.pi  # beta_L taken on the other branch: d in (-0.6, 0)
    out["numpy_wrapped_vs_unwrapped"] = float(
        np.abs(shading.polar_to_tangent(v, an) - shading.polar_angles_to_tangent(unwrapped, an)).max()
    )
    return out


def case4_near_y(renderer) -> dict:
    """L (or H: the same to_tangent call) within 1e-3 .. 1e-5 of +-Y, in float32."""
    rng = np.random.default_rng(4)
    k = 1024
    n = unit(rng.normal(size=(k, 3))).astype(np.float32)
    phi = rng.uniform(0, 2 * np.pi, k)
    out = {}
    for eps in (1e-3, 1e-4, 1e-5):
        for sign in (1.0, -1.0):
            v = unit(np.column_stack([eps * np.cos(phi), sign * np.ones(k), eps * np.sin(phi)])).astype(np.float32)
            want = exact_polar(n, v)
            row = {}
            for m in ("polar", "polar-stable"):
                err = np.abs(probe_to_tangent(renderer, m, n, v) - want).max(axis=1)
                # err / eps: the share of L's horizontal part (length eps) that is lost
                row[m] = {"max_err": float(err.max()), "err_over_eps": round(float(err.max() / eps), 4)}
            out[f"{'+' if sign > 0 else '-'}Y eps {eps:g}"] = row
    # the example in docs/method.md: L = normalize(1e-4, 1, 0), N = +Z: L''.x should be 1e-4 (R = I)
    n1, l1 = np.float32([[0.0, 0.0, 1.0]]), unit(np.array([[1e-4, 1.0, 0.0]])).astype(np.float32)
    out["example_L''"] = {
        m: [float(x) for x in probe_to_tangent(renderer, m, n1, l1)[0]] for m in ("polar", "polar-stable")
    }
    out["example_exact"] = [float(x) for x in exact_polar(n1, l1)[0]]
    # the whole frame: light within 1e-4 of +Y on the sphere, GL against the float64 reference
    sc = builtin_scene("sphere-equator")
    sc = sc.with_(light=Light(np.array([1e-4, 1.0, 0.0])))
    out["render_light_1e-4_from_Y"] = {}
    for m in ("polar", "polar-stable"):
        gl = renderer.render(sc, m, SIZE, "bilinear", write_light_t=True)
        ref = reference.render(renderer, sc, m, SIZE)
        st = error_stats(gl, ref)
        out["render_light_1e-4_from_Y"][m] = {
            "max_levels": round(st["all"]["max_levels"], 3),
            "L''_max_angle_deg": round(st["light_t_max_angle_deg"], 5),
        }
    # and the same comparison over the built-in scenes (their light is far from +-Y)
    asin = probe(
        renderer, "polar", "vec4(asin(in0.x), 0.0, 0.0, 0.0)", [np.linspace(-1, 1, 200001, dtype=np.float32)[:, None]]
    )[:, 0]
    out["gl_asin_max_abs_err_rad"] = float(
        np.abs(asin - np.arcsin(np.linspace(-1, 1, 200001, dtype=np.float32).astype(np.float64))).max()
    )
    return out


def case5_horizon(renderer) -> dict:
    """L.N = 0 and L below the horizon: no direct light; no sparkles at the terminator."""
    out = {"plane": {}, "terminator": {}}
    base = np.array(Material().base_color)
    plane = builtin_scene("plane")
    for label, l in (("L.N = 0", (0.6, 0.8, 0.0)), ("L.N = 0 along x", (1.0, 0.0, 0.0)), ("L below", (0.3, 0.2, -0.5))):
        sc = plane.with_(light=Light(np.array(l)))
        row = {}
        for m in ALL_METHODS:
            f = renderer.render(sc, m, SIZE, "bilinear")
            ambient_only = sc.light.ambient * base
            row[m] = float(np.abs(f.color[f.mask] - ambient_only).max())
        out["plane"][label] = row
    sc = builtin_scene("sphere-equator").with_(light=Light(np.array([1.0, 0.0, 0.0])))
    s = reference.visible_surface(renderer, sc, SIZE, ("tangent", "twist", "handedness"))
    n_dot_l = shading.dot(s.normal, sc.light.direction)
    ambient_only = sc.light.ambient * base
    for m in ALL_METHODS:
        gl = renderer.render(sc, m, SIZE, "bilinear")
        ref = reference.render(renderer, sc, m, SIZE)
        lit_gl = np.abs(gl.color[gl.mask] - ambient_only).max(axis=1) > 1e-6
        lit_ref = np.abs(ref.color[ref.mask] - ambient_only).max(axis=1) > 1e-6
        out["terminator"][m] = {
            "lit_beyond_horizon": int(np.sum(lit_gl & (n_dot_l < 0))),  # sparkles: must be 0
            "gate_disagreements": int(np.sum(lit_gl != lit_ref)),
            "impl_max_levels": round(error_stats(gl, ref)["all"]["max_levels"], 3),
        }
    # what the gate prevents: bumps beyond the terminator that face the light
    ts = kernels.tangent_space("tbn", s, sc)
    l_t = kernels.to_tangent("tbn", ts, np.broadcast_to(sc.light.direction, s.normal.shape))
    n_map = shading.sample_normal(sc.material.normal_map, s.uv)
    ungated = np.maximum(shading.dot(n_map, l_t), 0.0) * sc.material.kd * base.max()
    beyond = n_dot_l < 0
    out["without_gate"] = {
        "pixels_lit_beyond_horizon": int(np.sum(beyond & (ungated > 1 / 255))),
        "max_levels": round(levels(ungated[beyond].max()), 2),
        "pixels_beyond_horizon": int(beyond.sum()),
    }
    return out


def case6_degenerate_h(renderer) -> dict:
    """L = -V: H = normalize(L + V) is undefined; no NaN and no specular."""
    rng = np.random.default_rng(6)
    k = 256
    n = unit(rng.normal(size=(k, 3)))
    l = unit(n + 0.6 * rng.normal(size=(k, 3)))
    l = np.where(np.sum(n * l, 1, keepdims=True) > 0, l, -l)  # lit side: the gate is open
    nm = unit(np.column_stack([rng.normal(0, 0.5, (k, 2)), np.ones(k)]))  # bumped map normals
    tangent = np.column_stack([unit(np.cross(n, [0.3, 1.0, 0.2])), np.ones(k)])
    ax = polar_axis(assets.uv_sphere(1.0, 16, 8))  # any mesh: polar-safe and -twist need axes
    twists = np.hstack([twist_in_chart(n, tangent, ax.rotation), twist_in_chart(n, tangent, ax.rotation2)])
    spaces = {
        "tbn": ("tangent_space(in0.xyz, in2)", tangent),
        "polar-twist": ("tangent_space(in0.xyz, in2, 1.0)", twists),
    }
    out = {"probe": {}}
    for m in ALL_METHODS:
        space, third = spaces.get(m, ("tangent_space(in0.xyz)", l))
        helper = (
            f"vec4 degenerate_h(vec4 in0, vec4 in1, vec4 in2, vec4 in3) {{\n"
            f"    vec3 l = in1.xyz, h = halfway(l, -l), l_t, h_t;  // V = -L\n"
            f"    light_to_tangent({space}, l, h, l_t, h_t);  // what scene.frag calls\n"
            f"    return vec4(length(h_t), pow(max(dot(in3.xyz, h_t), 0.0), 40.0), 0.0, 0.0);\n}}"
        )
        res = probe(
            renderer,
            m,
            "degenerate_h(in0, in1, in2, in3)",
            [n, l, third, nm],
            {"u_polar_rotation": ax.rotation, "u_polar_rotation2": ax.rotation2},
            helper,
        )
        out["probe"][m] = {
            "finite": bool(np.isfinite(res).all()),
            "max_len_h''": float(np.nanmax(res[:, 0])),
            "max_specular": float(np.nanmax(res[:, 1])),
        }
    # a frame: the plane seen from behind, the light straight through it along the centre ray
    quad = assets.plane(2.0, 8, uv_repeat=(2.0, 2.0))
    eye = np.array([0.0, 0.0, -3.2])
    sc = _scene(quad, eye, -eye, name="L = -V")  # L = -V at the centre pixel; its back is lit
    size = (161, 121)  # odd: a pixel centre on the centre ray
    out["frame"] = {}
    for m in ALL_METHODS:
        gl = renderer.render(sc, m, size, "bilinear")
        ref = reference.render(renderer, sc, m, size)
        c = (size[1] // 2, size[0] // 2)
        out["frame"][m] = {
            "finite": bool(np.isfinite(gl.color).all()),
            "centre_gl_minus_ref_levels": round(levels(np.abs(gl.color[c] - ref.color[c]).max()), 3),
        }
    return out


def case7_unit_normals(renderer) -> dict:
    """Interpolated normals on a coarse mesh are shorter than 1: must N be normalised first?"""
    mesh = assets.uv_sphere(1.0, 12, 6, uv_repeat=(2.0, 1.0), name="coarse sphere")
    sc = _scene(mesh, (0.0, 0.4, 4.2), (0.35, 0.45, 1.0), name="coarse sphere")
    s = reference.visible_surface(renderer, sc, SIZE, ("tangent", "twist", "handedness"))
    corners = mesh.indices[s.triangle]
    raw = np.einsum("pk,pkc->pc", s.bary, mesh.normals[corners])
    length = np.linalg.norm(raw, axis=1)
    out = {"min_length": round(float(length.min()), 4), "methods": {}}
    for m in ALL_METHODS:
        method = get_method(m)
        good, lt_good = reference.fragment(method, sc, s)
        bad, lt_bad = reference.fragment(method, sc, _replace_normal(s, raw))
        gl = renderer.render(sc, m, SIZE, "bilinear")
        ok = np.isfinite(bad).all(axis=1)
        cos = np.clip(np.sum(unit(lt_good[ok]) * unit(lt_bad[ok]), 1), -1, 1)
        out["methods"][m] = {
            "unnormalised_max_levels": round(levels(np.abs(bad[ok] - good[ok]).max()), 3),
            "unnormalised_L''_max_angle_deg": round(float(np.degrees(np.arccos(cos)).max()), 3),
            "unnormalised_nan_pixels": int((~ok).sum()),
            "gl_impl_max_levels": round(levels(np.abs(gl.color[s.mask] - good).max()), 3),
        }
    return out


def _replace_normal(s: reference.Surface, normal) -> reference.Surface:
    from dataclasses import replace

    return replace(s, normal=normal)


def case8_degenerate_uvs(renderer) -> dict:
    """Zero-area and collinear UV triangles, mirrored UVs, a seam: tbn's tangents stay a frame."""
    quad = assets.plane(2.0, 4, uv_repeat=(2.0, 2.0))
    zero = quad.uvs.copy()
    zero[quad.indices[5]] = zero[quad.indices[5][0]]  # one triangle's three corners share a UV
    meshes = {
        "zero-area UV triangle": Mesh(quad.positions, quad.normals, zero, quad.indices),
        "all UVs collinear": Mesh(
            quad.positions, quad.normals, np.column_stack([quad.uvs[:, 0], quad.uvs[:, 0]]), quad.indices
        ),
        "all UVs equal": Mesh(quad.positions, quad.normals, np.zeros_like(quad.uvs), quad.indices),
        "mirrored islands": builtin_scene("mirrored").mesh,
        "UV sphere seam + poles": assets.uv_sphere(1.0, 32, 16, uv_repeat=(2.0, 1.0)),
    }
    out = {}
    for label, mesh in meshes.items():
        t = compute_tangents(mesh)
        sc = _scene(mesh, (0.3, 0.4, 3.4), (0.35, 0.45, 1.0), name=label)
        gl = renderer.render(sc, "tbn", SIZE, "bilinear")
        ref = reference.render(renderer, sc, "tbn", SIZE)
        out[label] = {
            "finite": bool(np.isfinite(t).all()),
            "max_len_err": float(np.abs(np.linalg.norm(t[:, :3], axis=1) - 1).max()),
            "max_T.N": float(np.abs(np.sum(t[:, :3] * mesh.normals, 1)).max()),
            "w_values": sorted({float(x) for x in t[:, 3]}),
            "gl_finite": bool(np.isfinite(gl.color).all()),
            "impl_max_levels": stats_levels(gl, ref)["max"],
        }
    # the mirror seam: the two islands share position, normal and UV there; the weld key's
    # UV orientation keeps them apart, so each island keeps its own handedness
    mesh = meshes["mirrored islands"]
    t = compute_tangents(mesh)
    sc = builtin_scene("mirrored")
    ref_tbn = reference.render(renderer, sc, "tbn", SIZE)
    twist = renderer.render(sc, "polar-twist", SIZE, "bilinear")
    out["mirror seam weld"] = {
        "vertices_with_other_islands_w": int(np.sum(t[:, 3] != uv_orientation(mesh))),
        "polar_twist_vs_tbn_split_weld_max_levels": stats_levels(twist, ref_tbn)["max"],
    }
    return out


def case9_texels(renderer) -> dict:
    """Near-zero texels, exactly (0.5, 0.5, 1), 16-bit maps, and 8-bit quantisation."""
    out = {"decode": {}}
    texels = {
        "(0.5, 0.5, 0.5) exactly": [0.5, 0.5, 0.5],
        "8-bit (128, 128, 128)": [128 / 255] * 3,
        "16-bit (32768,)*3": [32768 / 65535] * 3,
        "(0.5, 0.5, 1.0) exactly": [0.5, 0.5, 1.0],
        "8-bit (128, 128, 255)": [128 / 255, 128 / 255, 1.0],
        "8-bit (127, 127, 255)": [127 / 255, 127 / 255, 1.0],
        "16-bit (32768, 32768, 65535)": [32768 / 65535, 32768 / 65535, 1.0],
    }
    for label, t in texels.items():
        n = decode_normal_map(np.array([[t]], float), label)[0, 0].astype(np.float64)
        out["decode"][label] = {
            "normal": [round(float(x), 5) for x in n],
            "tilt_deg": round(float(np.degrees(np.arccos(np.clip(n[2], -1, 1)))), 4),
        }
    # a bilinear texel average that cancels: sample_normal falls back to +Z (GL and reference)
    cancel = np.array([[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]], np.float32)
    out["cancelling_average"] = [float(x) for x in shading.sample_normal(cancel, np.array([[0.5, 0.5]]))[0]]
    # quantisation: the committed bump map's float normals through 8 and 16 bits
    exact = assets.bump_normals(256, 4)
    with tempfile.TemporaryDirectory() as tmp:
        p8, p16 = Path(tmp) / "n8.png", Path(tmp) / "n16.png"
        assets.encode_normals_8bit(exact).save(p8)
        png16_write(p16, np.clip(np.rint((exact + 1) * 0.5 * 65535), 0, 65535).astype(np.uint16))
        maps = {
            "8-bit": decode_normal_map(load_image(p8), p8),
            "16-bit": decode_normal_map(load_image(p16), p16),
            "float": exact.astype(np.float32),
        }
    out["quantisation"] = {}
    sc = builtin_scene("torus")
    base = renderer.render(sc.with_(material=Material(normal_map=maps["float"])), "tbn", SIZE, "bilinear")
    for label in ("8-bit", "16-bit"):
        ang = np.degrees(np.arccos(np.clip(np.sum(maps[label].astype(np.float64) * exact, -1), -1, 1)))
        f = renderer.render(sc.with_(material=Material(normal_map=maps[label])), "tbn", SIZE, "bilinear")
        e = pixel_error(f, base)[f.mask] * 255
        out["quantisation"][label] = {
            "max_angle_deg": round(float(ang.max()), 4),
            "mean_angle_deg": round(float(ang.mean()), 4),
            "lighting_max_levels": round(float(e.max()), 3),
            "lighting_p99_9_levels": round(float(np.quantile(e, 0.999)), 3),
        }
    # a "flat" 8-bit map is not flat: the plane lit at a low angle, against no map at all
    plane = builtin_scene("plane").with_(light=Light(np.array([1.0, 0.0, 0.25])))
    none = renderer.render(plane.with_(material=Material()), "tbn", SIZE, "bilinear")
    for label in ("8-bit (128, 128, 255)", "16-bit (32768, 32768, 65535)"):
        flat = decode_normal_map(np.tile(np.array(texels[label], float), (4, 4, 1)), label)
        f = renderer.render(plane.with_(material=Material(normal_map=flat)), "tbn", SIZE, "bilinear")
        out["decode"][label]["lighting_vs_no_map_max_levels"] = round(levels(pixel_error(f, none).max()), 3)
    return out


def case10_scales(renderer) -> dict:
    """The torus at 1e-4 and 1e4 units, camera scaled with it, against unit scale."""
    sc = builtin_scene("torus")
    out = {}
    unit_frames = {m: renderer.render(sc, m, SIZE, "bilinear") for m in ALL_METHODS}
    for k in (1e-4, 1e4):
        scaled = sc.with_(
            mesh=sc.mesh.transformed(np.diag([k, k, k, 1.0])),
            camera=Camera(sc.camera.eye * k, sc.camera.target * k, sc.camera.up, sc.camera.fov_y),
        )
        row = {}
        for m in ALL_METHODS:
            f = renderer.render(scaled, m, SIZE, "bilinear")
            same = f.mask == unit_frames[m].mask
            row[m] = {
                "max_levels": round(levels(pixel_error(f, unit_frames[m]).max()), 4),
                "coverage_differs_px": int((~same).sum()),
                "finite": bool(np.isfinite(f.color).all()),
            }
        out[f"scale {k:g}"] = row
    return out


def _glb(positions, normals, uvs, indices) -> bytes:
    """A minimal GLB (one primitive) from float32 arrays, for the adversarial-input case."""
    import struct

    chunks = [np.asarray(a, np.float32).tobytes() for a in (positions, normals, uvs)]
    chunks.append(np.asarray(indices, np.uint32).tobytes())
    offsets = np.cumsum([0] + [len(c) for c in chunks[:-1]]).tolist()
    n = len(positions)
    kinds = [("VEC3", 5126, n), ("VEC3", 5126, n), ("VEC2", 5126, n), ("SCALAR", 5125, int(np.size(indices)))]
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3}]}],
        "buffers": [{"byteLength": sum(len(c) for c in chunks)}],
        "bufferViews": [{"buffer": 0, "byteOffset": o, "byteLength": len(c)} for o, c in zip(offsets, chunks)],
        "accessors": [
            {"bufferView": i, "componentType": ct, "count": cnt, "type": t} for i, (t, ct, cnt) in enumerate(kinds)
        ],
    }
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    binary = b"".join(chunks)
    binary += b"\0" * (-len(binary) % 4)
    body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


_OBJ = "v 0 0 0\nv {x} 0 0\nv 0 1 0\nvt 0 0\nvt {u} 0\nvt 0 1\nvn 0 {ny} 1\nvn 0 0 1\nvn 0 0 1\nf 1/1/1 2/2/2 {k}/{k}/{k}\n"
_PLY = (
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "property float nx\nproperty float ny\nproperty float nz\nproperty float s\nproperty float t\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0 0 0 1 0 0\n{x} 0 0 0 {ny} 1 {u} 0\n0 1 0 0 0 1 0 1\n3 0 1 {k}\n"
)


def adversarial_files(folder: Path) -> dict[str, Path]:
    """name -> a small mesh file with one bad value (and one good file per format)."""
    folder = Path(folder)
    files = {}
    good = {"x": 1, "u": 1, "ny": 0}
    variants = {
        "good": {},
        "NaN position": {"x": "nan"},
        "Inf position": {"x": "inf"},
        "NaN normal": {"ny": "nan"},
        "Inf normal": {"ny": "-inf"},
        "NaN UV": {"u": "nan"},
        "Inf UV": {"u": "inf"},
        "index past the end": {"k": 9},
        "negative index": {"k": -9},
    }
    for label, change in variants.items():
        vals = {**good, "k": 3, **change}
        files[f"OBJ {label}"] = folder / f"{label.replace(' ', '_')}.obj"
        files[f"OBJ {label}"].write_text(_OBJ.format(**vals))
        ply = dict(vals, k={3: 2, 9: 7, -9: -1}[vals["k"]])  # PLY is 0-based and has no relative indices
        files[f"PLY {label}"] = folder / f"{label.replace(' ', '_')}.ply"
        files[f"PLY {label}"].write_text(_PLY.format(**ply))
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float)
    nrm, uv = np.tile([0.0, 0.0, 1.0], (3, 1)), np.array([[0, 0], [1, 0], [0, 1]], float)
    for label, (p, n, t, i) in {
        "good": (pos, nrm, uv, [0, 1, 2]),
        "NaN position": (np.where([[0], [1], [0]], np.nan, pos), nrm, uv, [0, 1, 2]),
        "Inf normal": (pos, np.where([[0], [1], [0]], np.inf, nrm), uv, [0, 1, 2]),
        "NaN UV": (pos, nrm, np.where([[0], [1], [0]], np.nan, uv), [0, 1, 2]),
        "index past the end": (pos, nrm, uv, [0, 1, 7]),
    }.items():
        files[f"GLB {label}"] = folder / f"{label.replace(' ', '_')}.glb"
        files[f"GLB {label}"].write_bytes(_glb(p, n, t, i))
    return files


def case11_adversarial(renderer=None, cli: bool = True) -> dict:
    """NaN / Inf in positions, normals, UVs and out-of-range indices: rejected on load."""
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        files = adversarial_files(Path(tmp))
        for label, path in files.items():
            try:
                scene_from_file(path)
                out[label] = "loaded"
            except InputError as err:
                out[label] = err.problem
        if cli:  # the user's view: one line on stderr, exit status 2, no traceback
            root = CHECKOUT_DIR
            res = subprocess.run(
                [
                    sys.executable,
                    str(root / "render.py"),
                    "--mesh",
                    str(files["OBJ NaN UV"]),
                    "-o",
                    str(Path(tmp) / "x.png"),
                ],
                capture_output=True,
                text=True,
                cwd=root,
            )
            out["cli"] = {"returncode": res.returncode, "stderr": res.stderr.strip()}
    return out


# -- beyond the paper: the seam, the twist's wrap, and the per-scene figures ---------------------
def seam(renderer) -> dict:
    """The UV seam (duplicated vertices, u = 0 | 1) and beta = +-pi face the camera."""
    sc = seam_scene()
    methods = ALL_METHODS + (("polar-vertex",) if _has("polar-vertex") else ())
    st = measure_scene(renderer, sc, methods)
    s = reference.visible_surface(renderer, sc, SIZE, ("tangent", "twist", "handedness"))
    beta = np.arctan2(s.normal[:, 0], s.normal[:, 2])
    near_seam = np.abs(np.abs(beta) - np.pi) < np.radians(6.0)  # within ~2 cells of the seam
    out = {"seam_pixels": int(near_seam.sum())}
    ref_tbn = reference.render(renderer, sc, "tbn", SIZE)
    for m in methods:
        gl = renderer.render(sc, m, SIZE, "bilinear")
        e = pixel_error(gl, ref_tbn)[s.mask] * 255
        entry = {
            "implementation": st[m]["implementation"],
            "method": st[m]["method"],
            "method_max_at_seam": round(float(e[near_seam].max()), 3),
        }
        if m in ALL_METHODS:
            entry["frame_jump_deg"] = round(frame_jump_deg(s, frame_rows(m, sc, s)), 2)
        out[m] = entry
    return out


def _has(name: str) -> bool:
    return name in METHODS


def twist_wrap(renderer) -> dict:
    """gamma at the corners alternates between pi - e and -pi + e (a UV layout turned half a
    circle against the polar frame): interpolating the angle sweeps through 0, interpolating
    (cos, sin) does not."""
    quad = assets.plane(2.0, 8, uv_repeat=(2.0, 2.0))
    k = np.arange(len(quad.positions))
    delta = np.where(k % 2 == 0, 0.03, -0.03)  # corners at pi +- 0.03
    tangent = np.column_stack([np.cos(np.pi + delta), np.sin(np.pi + delta), np.zeros(len(k)), np.ones(len(k))])
    mesh = Mesh(quad.positions, quad.normals, quad.uvs, quad.indices, tangent, "twist-wrap")
    sc = _scene(mesh, (0.5, -0.4, 3.2), (0.35, 0.45, 1.0), name="twist-wrap")
    tw = vertex_twist(mesh)
    gamma = np.degrees(np.arctan2(tw[:, 1], tw[:, 0]))
    ref_tbn = reference.render(renderer, sc, "tbn", SIZE)
    gl = renderer.render(sc, "polar-twist", SIZE, "bilinear")
    # the same frame with gamma interpolated as an angle (what a float twist attribute would do)
    s = reference.visible_surface(renderer, sc, SIZE, ("tangent", "twist", "handedness"))
    g = np.arctan2(tw[:, 1], tw[:, 0])
    g_pix = np.einsum("pk,pk->p", s.bary, g[mesh.indices[s.triangle]])
    as_angle = dict(s.attributes)
    as_angle["twist"] = np.column_stack([np.cos(g_pix), np.sin(g_pix), np.cos(g_pix), np.sin(g_pix)])
    from dataclasses import replace

    color, _ = reference.fragment(get_method("polar-twist"), sc, replace(s, attributes=as_angle))
    angle_frame = Frame(s.image(color, 0.0), s.mask, None, 0.0)
    return {
        "corner_gamma_deg": [round(float(gamma.min()), 2), round(float(gamma.max()), 2)],
        "vector_interpolation_vs_tbn": stats_levels(gl, ref_tbn),
        "angle_interpolation_vs_tbn": stats_levels(angle_frame, ref_tbn),
    }


def axis_report(scene: Scene, renderer=None, size=SIZE) -> dict:
    """Where polar-safe's singular points land: the axis, and visible pixels near +-A."""
    ax = polar_axis(scene.mesh)
    out = {
        "axis": [round(float(x), 4) for x in ax.axis],
        "min_angle_to_vertex_normal_deg": round(ax.min_angle_deg, 3),
        "axis2": [round(float(x), 4) for x in ax.axis2],
    }
    if renderer is not None:
        s = reference.visible_surface(renderer, scene, size)
        ang = np.degrees(np.arccos(np.clip(np.abs(s.normal @ ax.axis), 0, 1)))
        out["visible_pixels_within_2deg_of_axis"] = int(np.sum(ang < 2.0))
        out["closest_visible_normal_deg"] = round(float(ang.min()), 2)
    return out


def method_table(renderer, methods=("polar-stable", "polar-safe", "polar-twist"), scene_names=None) -> dict:
    """{scene: {method: {implementation, method}}} at 160x120, GL bilinear: the figures the
    regression bounds (tests/goldens/method_bounds.json) are set from."""
    out = {}
    for name in scene_names or list(BUILTIN):
        sc = builtin_scene(name)
        out[name] = measure_scene(renderer, sc, methods)
        out[name]["axis"] = axis_report(sc, renderer)
    return out


CASES = {
    "1": case1_pole,
    "2": case2_quadrants,
    "3": case3_wrap,
    "4": case4_near_y,
    "5": case5_horizon,
    "6": case6_degenerate_h,
    "7": case7_unit_normals,
    "8": case8_degenerate_uvs,
    "9": case9_texels,
    "10": case10_scales,
    "11": case11_adversarial,
    "seam": seam,
    "twist-wrap": twist_wrap,
    "methods": method_table,
}


def run_cases(renderer, names) -> dict:
    return {name: CASES[name](renderer) for name in names}
