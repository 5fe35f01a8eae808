"""The float64 NumPy reference: the same frame as the GL path, shaded in double precision.

Design (b), a visibility buffer. GL draws each triangle's id and its perspective-correct
barycentrics (float32) into a float target; everything after that is float64 NumPy:
attribute interpolation, tangent frames, normal-map sampling and shading (reference/shading.py and
the methods' own kernels, which mirror the GLSL function by function). Chosen over an own rasteriser because it
covers exactly the pixels the GL pass covers (same rasteriser, same fill rule, same
gl_Position), so frame comparisons measure shading and never coverage, and because a
NumPy rasteriser with a depth test is slow at 1920x1080. The price: the reference trusts
GL's coverage and depth test, which tests/test_reference.py checks on its own.

Normal-map sampling is emulated exactly for GL_LINEAR on level 0 with GL_REPEAT, so
comparisons render the GL side with filter="bilinear".
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import moderngl
import numpy as np

from polarbump_gl.formats.maps.decode import base_color_linear
from polarbump_gl.gl.renderer import Frame, Renderer, bind_texture, check_size, read_attachment, set_uniforms
from polarbump_gl.gl.variant import alpha_defines, material_runs, material_uniforms, vertex_light_dir
from polarbump_gl.methods.attributes import ATTRIBUTES
from polarbump_gl.methods.record import Method
from polarbump_gl.methods.registry import get_method
from polarbump_gl.methods.shared_kernels import front_facing, halfway
from polarbump_gl.reference import kernels, lights, shading
from polarbump_gl.scene.scene import Scene
from polarbump_gl.shading.registry import get_model
from polarbump_gl.vectors import dot, normalize


@dataclass
class Surface:
    """Per-pixel interpolated inputs of fragment(), for covered pixels in row-major order."""

    mask: np.ndarray  # (H, W) bool
    triangle: np.ndarray  # (P,) int64 triangle index
    bary: np.ndarray  # (P, 3) float64 barycentrics
    position: np.ndarray  # (P, 3) world position
    normal: np.ndarray  # (P, 3) normalised interpolated normal (H, W, 3 via .image())
    uv: np.ndarray  # (P, 2)
    attributes: dict  # name -> (P, k) interpolated extra attribute (attributes.py)
    base_uvs: np.ndarray | None = None  # (P, 2) Mesh.base_uvs interpolated, where the mesh has them

    @property
    def base_uv(self) -> np.ndarray:
        """scene.frag's base_uv: the base colour's coordinates."""
        return self.uv if self.base_uvs is None else self.base_uvs

    def image(self, values: np.ndarray, fill=np.nan) -> np.ndarray:
        """Scatter per-pixel rows back into an (H, W, C) image."""
        out = np.full(self.mask.shape + values.shape[1:], fill, dtype=np.float64)
        out[self.mask] = values
        return out


def visibility_buffer(renderer: Renderer, scene: Scene, size) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(mask (H, W), triangle id (H, W) int64, barycentrics (H, W, 3) float64), row 0 = top.
    A material with glTF alphaMode MASK is drawn with the frame's own alpha test
    (chunks/alpha_mask.glsl), so its discarded pixels show what lies behind, as they do
    in the frame."""
    size = check_size(size)
    mesh = scene.mesh
    if len(mesh.indices) >= 2**24:
        raise ValueError("the visibility buffer stores ids as float32: at most 2^24 triangles")
    ctx = renderer.ctx
    view_proj = scene.camera.view_projection(size[0] / size[1], mesh.bounds)
    runs = material_runs(scene)
    if not any(alpha_defines(mat) for mat, _, _ in runs):
        runs = [(scene.material, 0, len(mesh.indices))]  # nothing masked: one draw
    draws = []  # programs, buffers and textures made first: making them may rebind the framebuffer
    for mat, first, count in runs:
        defines = alpha_defines(mat)
        prog = renderer.program(defines, "visibility.vert", "visibility.frag")

        def make(prog=prog, masked="ALPHA_MAP" in defines):
            corners = mesh.positions[mesh.indices].reshape(-1, 3).astype(np.float32)
            if masked:  # each corner's uv beside its position, for the alpha map
                uv = mesh.uvs if mesh.base_uvs is None else mesh.base_uvs  # the base colour's
                corners = np.column_stack([corners, uv[mesh.indices].reshape(-1, 2).astype(np.float32)])
            vbo = ctx.buffer(np.ascontiguousarray(corners).tobytes())
            names = ("in_position", "in_uv") if masked else ("in_position",)
            return ctx.vertex_array(prog, [(vbo, "3f 2f" if masked else "3f", *names)]), vbo  # both released

        vao, _ = renderer.cached(mesh, ("visibility", id(prog)), make)
        values = {"u_view_proj": view_proj, "u_first_triangle": first, **material_uniforms(mat, "bilinear")}
        tex = renderer.texture(values["u_alpha_map"].array) if "u_alpha_map" in values else None  # bound below
        draws.append((prog, vao, values, tex, first, count))
    fbo = renderer.target(size, 1)
    fbo.use()
    fbo.clear(-1.0, 0.0, 0.0, 0.0, depth=1.0)
    ctx.enable(moderngl.DEPTH_TEST)
    ctx.disable(moderngl.CULL_FACE)
    for prog, vao, values, tex, first, count in draws:
        if tex is not None:
            bind_texture(tex, values["u_alpha_map"], 0)
            values["u_alpha_map"] = 0
        set_uniforms(prog, values)
        vao.render(moderngl.TRIANGLES, vertices=3 * count, first=3 * first)
    px = read_attachment(fbo, 0).astype(np.float64)
    mask = px[:, :, 0] >= 0.0
    tri = np.where(mask, px[:, :, 0], 0).astype(np.int64)
    bary = px[:, :, 1:4]
    bary = bary / np.where(mask, bary.sum(axis=2), 1.0)[..., None]  # float32 sums to 1 +- 1e-7
    return mask, tri, bary


def visible_surface(renderer: Renderer, scene: Scene, size, attribute_names: tuple[str, ...] = ()) -> Surface:
    mask, tri_img, bary_img = visibility_buffer(renderer, scene, size)
    mesh = scene.mesh
    tri, bary = tri_img[mask], bary_img[mask]
    corners = mesh.indices[tri]  # (P, 3) vertex ids

    def interp(attr):
        return np.einsum("pk,pkc->pc", bary, attr[corners])

    extra = {name: interp(ATTRIBUTES[name].compute(mesh)) for name in attribute_names}
    base = None if mesh.base_uvs is None else interp(mesh.base_uvs)
    return Surface(
        mask, tri, bary, interp(mesh.positions), normalize(interp(mesh.normals)), interp(mesh.uvs), extra, base
    )


def fragment(method: Method, scene: Scene, s: Surface) -> tuple[np.ndarray, np.ndarray]:
    """scene.frag's main(), for all covered pixels at once: (color (P, 3), the first light's L'' (P, 3))."""
    mat = scene.material
    model = get_model(scene.shading).kernels
    vertex_light_dir(method, scene)  # a vertex-lit method under other lights: refused, as the renderer does
    n = s.normal
    v = normalize(scene.camera.eye - s.position)
    ts = kernels.tangent_space(method, s, scene)
    if method.uses_normal_map and mat.normal_map is not None:
        n_map = shading.sample_normal(mat.normal_map, s.uv, mat.normal_wrap)
    else:
        n_map = np.broadcast_to([0.0, 0.0, 1.0], n.shape)
    linear = base_color_linear(mat)
    if linear is not None:
        base = shading.texture_bilinear(linear, s.base_uv, mat.base_wrap)
    else:
        base = np.broadcast_to(np.asarray(mat.base_color, dtype=np.float64), n.shape)
    m = model.shading_inputs(mat, s.uv, s.base_uv, base, shading.texture_bilinear)
    n_world = kernels.normal_to_world(method, ts, n_map) if method.shades_in_world else None
    color = model.ambient_term(m, scene.light.ambient)
    l_first = None
    for light in scene.punctual_lights():
        l, radiance = lights.light_at(light, s.position)
        h = halfway(l, v)
        if n_world is not None:  # SHADE_IN_WORLD: the map's normal out, tbn's gate as N.L > 0
            lit = dot(n, l) > 0.0
            direct = model.direct_term(n_world, l, h, v, m, radiance)
            l_t = kernels.to_tangent(method, ts, l) if l_first is None else l_first
        else:
            l_t, h_t = kernels.light_to_tangent(method, ts, l, h)
            lit = l_t[..., 2] > 0.0
            direct = model.direct_term(n_map, l_t, h_t, lights.view_in_tangent(l_t, h_t), m, radiance)
        color = color + np.where(lit[..., None], direct, 0.0)
        l_first = l_t if l_first is None else l_first
    assert l_first is not None  # punctual_lights() is never empty
    return model.finish_shading(m, color), l_first


def render(renderer: Renderer, scene: Scene, method: Method | str = "tbn", size=(800, 600)) -> Frame:
    """The reference frame: color and light_t are float64, background pixels zero."""
    method = get_method(method) if isinstance(method, str) else method
    scene = scene.for_method(method.reads_tangents)  # as the renderer draws it
    start = time.perf_counter()
    s = visible_surface(renderer, scene, size, method.attributes)
    color, l_t = shade(method, scene, s)
    seconds = time.perf_counter() - start
    return Frame(s.image(color, 0.0), s.mask, s.image(l_t, 0.0), seconds)


def shade(method: Method, scene: Scene, s: Surface) -> tuple[np.ndarray, np.ndarray]:
    """fragment() with each pixel's own material (mesh.face_materials), as the renderer's
    per-material draws do, and DOUBLE_SIDED's flip on back faces."""
    mats, fm = scene.materials, scene.mesh.face_materials
    if (fm is None or len(mats) == 1) and not scene.material.double_sided:
        return fragment(method, scene, s)
    ids = fm[s.triangle] if fm is not None and len(mats) > 1 else np.zeros(len(s.triangle), np.int64)
    color, l_t = np.zeros((len(ids), 3)), np.zeros((len(ids), 3))
    for k, mat in enumerate(mats):
        sel = ids == k
        if not sel.any():
            continue
        sub_mask = np.zeros_like(s.mask)
        sub_mask[s.mask] = sel  # rows stay in row-major order, so Surface.image() still works
        sub = replace(
            s,
            mask=sub_mask,
            triangle=s.triangle[sel],
            bary=s.bary[sel],
            position=s.position[sel],
            normal=s.normal[sel],
            uv=s.uv[sel],
            attributes={k2: v[sel] for k2, v in s.attributes.items()},
            base_uvs=None if s.base_uvs is None else s.base_uvs[sel],
        )
        if mat.double_sided:
            sub = flip_back_faces(scene, sub)
        color[sel], l_t[sel] = fragment(method, scene.with_(material=mat), sub)
    return color, l_t


def flip_back_faces(scene: Scene, s: Surface) -> Surface:
    """scene.frag's DOUBLE_SIDED: N and the whole vec4 tangent negated where the pixel's
    triangle faces away from the eye. gl_FrontFacing is the sign of the triangle's winding
    in window space (CCW = front), which for a triangle in front of a perspective camera is
    the sign of dot(cross(p1 - p0, p2 - p0), eye - p)."""
    sign = np.where(front_facing(s, scene), 1.0, -1.0)[:, None]
    attrs = dict(s.attributes)
    if "tangent" in attrs:
        attrs["tangent"] = attrs["tangent"] * sign
    return replace(s, normal=s.normal * sign, attributes=attrs)
