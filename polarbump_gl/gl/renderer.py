"""Renderer: one offscreen frame of a Scene with a Method, returned as NumPy arrays.

Every face of the project (render.py, the benchmark, the preview, the tests) calls
Renderer.render or Renderer.draw; there is no other copy of the drawing code.
"""

from __future__ import annotations

import time
import weakref
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import moderngl
import numpy as np

from polarbump_gl import budget
from polarbump_gl.errors import InputError
from polarbump_gl.gl import shaders
from polarbump_gl.gl.context import create_context
from polarbump_gl.gl.lights import light_uniforms
from polarbump_gl.gl.limits import Limits
from polarbump_gl.gl.mipmaps import build_mipmaps, srgb_texture
from polarbump_gl.gl.variant import (
    interleaved,
    material_runs,
    material_uniforms,
    method_defines,
    reads_base_uv,
    reads_uv,
    vertex_layout,
    vertex_light_dir,
)
from polarbump_gl.methods.record import Method, TextureInput
from polarbump_gl.methods.registry import get_method
from polarbump_gl.progress import Stage
from polarbump_gl.scene.scene import Scene
from polarbump_gl.shading.registry import get_model

T = TypeVar("T")

FILTERS = {
    "trilinear": (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR),
    "bilinear": (moderngl.LINEAR, moderngl.LINEAR),  # level 0 only: what the reference emulates
    "nearest": (moderngl.NEAREST, moderngl.NEAREST),
}
MAX_SIZE = 16384
MAX_TARGETS = 4  # offscreen targets a Renderer keeps (Renderer.target)
_UPLOAD_TEXELS = 1 << 21  # texels per band of a texture upload
_FLAT_MAP = np.array([[[0.0, 0.0, 1.0]]], dtype=np.float32)


@dataclass
class Frame:
    """color: (H, W, 3) float32 linear, row 0 = top; mask: (H, W) bool, covered pixels;
    light_t: (H, W, 3) float32 L'' per pixel when asked for; seconds: draw + finish."""

    color: np.ndarray
    mask: np.ndarray
    light_t: np.ndarray | None
    seconds: float
    # an MSAA frame's (H, W) float32 fraction of covered samples; its color is then the resolved
    # average over the samples with the background's at 0 (premultiplied by coverage), and mask
    # is coverage > 0. None for a one-sample frame (coverage is the mask).
    coverage: np.ndarray | None = None

    def with_background(self, value: float = np.nan) -> np.ndarray:
        out = self.color.copy()
        out[~self.mask] = value
        return out


def upload_texture(ctx: moderngl.Context, array: np.ndarray) -> moderngl.Texture:
    """(H, W, C) float32, row 0 = top, as a float texture without mipmaps (GL's row 0 is the
    bottom): written in bands, so no flipped copy of the whole map is made."""
    h, w, c = array.shape
    tex = ctx.texture((w, h), c, None, dtype="f4")
    band = max(1, _UPLOAD_TEXELS // w)
    for top in range(0, h, band):
        rows = array[top : top + band]
        tex.write(np.ascontiguousarray(rows[::-1], dtype=np.float32), viewport=(0, h - top - len(rows), w, len(rows)))
    return tex


def bind_texture(tex: moderngl.Texture, value: TextureInput, unit: int) -> None:
    """One texture unit as a draw reads it: the value's filter and wrap modes, set at every
    bind, since one cached map may be read through two samplers."""
    tex.filter = FILTERS[value.filter]
    tex.repeat_x, tex.repeat_y = (mode == "repeat" for mode in value.wrap)
    tex.use(unit)


def check_size(size: Sequence[int]) -> tuple[int, int]:
    w, h = (int(size[0]), int(size[1]))
    if not (0 < w <= MAX_SIZE and 0 < h <= MAX_SIZE):
        raise ValueError(f"frame size {w}x{h} must be between 1 and {MAX_SIZE} per side")
    return w, h


class Renderer:
    def __init__(self, ctx: moderngl.Context | None = None, backend: str = "auto") -> None:
        self.ctx = ctx if ctx is not None else create_context(backend)
        self._programs: dict[tuple[str, str, tuple[str, ...]], moderngl.Program] = {}
        self._resources: dict[tuple[int, object], Any] = {}  # (id(owner), tag) -> GL object(s)
        self._orphans: list[Any] = []  # GL objects whose owner died; released with our context current
        self._targets: dict[tuple[tuple[int, int], int, int], moderngl.Framebuffer] = {}

    def make_current(self) -> None:
        """Send GL calls to this renderer's context. Creating another context in the process
        (a second Renderer, render.py run in-process) makes that one current, and moderngl
        never switches back by itself: our cached objects would then be drawn in a context
        that does not own them (garbage frames). Costs ~0.3 us with EGL."""
        self.ctx.__enter__()  # type: ignore[no-untyped-call]  # moderngl's stub leaves it unannotated

    # -- cached GL objects -------------------------------------------------------------
    def program(self, defines: tuple[str, ...], vert: str = "scene.vert", frag: str = "scene.frag") -> moderngl.Program:
        self.make_current()  # the reference's visibility pass starts here, draw() below
        key = (vert, frag, tuple(sorted(set(defines))))
        if key not in self._programs:
            self._programs[key] = self.ctx.program(
                vertex_shader=shaders.source(vert, key[2]), fragment_shader=shaders.source(frag, key[2])
            )
        return self._programs[key]

    def cached(self, owner: object, tag: object, make: Callable[[], T]) -> T:
        """make() once per live `owner` (a Mesh or an array) and `tag`. When the owner is garbage
        collected its GL objects are queued and released at the next draw, with this context
        current (a finalizer may run while another context is), so a long batch does not
        accumulate buffers and textures for meshes it no longer holds."""
        key = (id(owner), tag)
        if key not in self._resources:
            self._resources[key] = make()
            weakref.finalize(owner, self._orphan, key)  # runs before id(owner) can be reused
        made: T = self._resources[key]
        return made

    def _orphan(self, key: tuple[int, object]) -> None:
        if key in self._resources:
            self._orphans.append(self._resources.pop(key))

    def _release_orphans(self) -> None:
        while self._orphans:
            _release(self._orphans.pop())

    def texture(self, array: np.ndarray, mipmaps: bool = True) -> moderngl.Texture:
        """(H, W, C) float32, row 0 = top of the image (GL's row 0 is v = 0, the bottom), or
        uint8 sRGB-encoded colour, which the GPU decodes. Its mipmaps are built (gl/mipmaps.py: on
        the CPU, or by glGenerateMipmap for a large map) the first time a draw filters with them."""

        def make() -> moderngl.Texture:
            h, w = array.shape[:2]
            self.limits().check_texture(w, h, array.shape[2], f"a {w}x{h} map")  # before allocating
            # the texture and its mipmaps (a third more), in host memory on llvmpipe, and one upload band
            texels = w * h * array.shape[2]
            budget.check(f"uploading a {w}x{h} map with mipmaps", texels * 4 * 4 / 3 + _UPLOAD_TEXELS * 16, "texture")
            with Stage(f"uploading a {array.shape[1]}x{array.shape[0]} map"):
                if array.dtype == np.uint8:
                    tex = srgb_texture(self.ctx, array)
                else:
                    tex = upload_texture(self.ctx, array)
                return tex

        tex = self.cached(array, "texture", make)
        if mipmaps and tex.extra != "mipmaps":
            with Stage(f"mipmaps of a {array.shape[1]}x{array.shape[0]} map"):
                build_mipmaps(tex, array)  # on the CPU, or glGenerateMipmap for a large map
            tex.extra = "mipmaps"
        return tex

    def vertex_array(self, scene: Scene, method: Method, prog: moderngl.Program) -> moderngl.VertexArray:
        mesh = scene.mesh
        fmt, names = vertex_layout(method, scene.material, mesh)
        with_uv, with_base_uv = reads_uv(method, scene.material, mesh), reads_base_uv(scene.material, mesh)

        def make_buffers() -> tuple[moderngl.Buffer, moderngl.Buffer]:
            with Stage(f"vertex buffers for {Path(mesh.name).name}"):
                data = interleaved(mesh, method.attributes, with_uv, with_base_uv)
                return self.ctx.buffer(data), self.ctx.buffer(mesh.indices.astype(np.uint32))

        def make() -> moderngl.VertexArray:
            vbo, ibo = self.cached(mesh, ("buffers", fmt), make_buffers)
            # no skip_errors: a buffer input the program does not read is a layout bug, not noise
            return self.ctx.vertex_array(prog, [(vbo, fmt, *names)], index_buffer=ibo, index_element_size=4)

        return self.cached(mesh, ("vao", id(prog)), make)

    def limits(self) -> Limits:
        """The context's own limits (gl/limits.py), read once."""
        if getattr(self, "_limits", None) is None:
            self._limits = Limits(self.ctx)
        return self._limits

    def target(self, size: tuple[int, int], attachments: int, samples: int = 1) -> moderngl.Framebuffer:
        """The offscreen float RGBA target of `size`, cached: the MAX_TARGETS used last are kept, so a
        long-lived renderer drawing many sizes (a batch worker, the fuzz run) holds a bounded set.
        `samples` > 1: multisampled renderbuffers (MSAA), resolved into the one-sample target of
        the same size by render()."""
        key = (size, attachments, samples)
        if key in self._targets:
            self._targets[key] = self._targets.pop(key)  # the most recently used last
        else:
            while len(self._targets) >= MAX_TARGETS:
                _release(self._targets.pop(next(iter(self._targets))))
            self.limits().check_target(size)  # what the context says it holds, before allocating
            # the frame's whole path, per pixel: float RGBA attachments and depth (host memory on
            # llvmpipe) per sample, the Frame's colour and mask (and L'' with a second attachment), and the
            # largest step after it: the sRGB encode's float32 copy, int32 cells, float32 edges,
            # uint8 levels and bool (42 B; the read-back bytes, 17 B, and the PNG's Pillow image and
            # zlib output, 10 B, are smaller), plus the two frames of 8-bit pixels a PngQueue holds
            frame_bytes = size[0] * size[1] * ((16 * attachments + 4) * samples + 13 + 12 * (attachments - 1) + 42 + 6)
            budget.check(f"a {size[0]}x{size[1]} frame", frame_bytes, f"frame size {size[0]}x{size[1]}")
            if samples == 1:
                colors: list[Any] = [self.ctx.texture(size, 4, dtype="f4") for _ in range(attachments)]
            else:
                colors = [self.ctx.renderbuffer(size, 4, samples=samples, dtype="f4") for _ in range(attachments)]
            depth = self.ctx.depth_renderbuffer(size, samples=samples if samples > 1 else 0)
            self._targets[key] = self.ctx.framebuffer(color_attachments=colors, depth_attachment=depth)
        return self._targets[key]

    def check_samples(self, samples: int) -> int:
        """`samples` if this context draws that many per pixel (1, 2, 4 or 8), else one line."""
        if samples not in SAMPLE_COUNTS:
            raise InputError("--samples", f"{samples}: choose from {', '.join(map(str, SAMPLE_COUNTS))}")
        if samples > self.ctx.max_samples:
            gl = self.ctx.info["GL_RENDERER"]
            raise InputError("--samples", f"{samples}: this OpenGL ({gl}) draws at most {self.ctx.max_samples}")
        return samples

    def release_targets(self, keep_size: tuple[int, int] | None = None) -> None:
        """Release the cached offscreen targets, except those of `keep_size` (a window that
        is resized by hand would otherwise leave one per size behind)."""
        for key in [k for k in self._targets if k[0] != keep_size]:
            _release(self._targets.pop(key))

    def release(self) -> None:
        """Release every GL object this renderer made (the context stays)."""
        self.make_current()
        self._orphans += list(self._resources.values()) + list(self._programs.values()) + list(self._targets.values())
        self._resources.clear()
        self._programs.clear()
        self._targets.clear()
        self._release_orphans()

    # -- drawing ----------------------------------------------------------------------
    def draw(
        self,
        scene: Scene,
        method: Method | str = "tbn",
        size: tuple[int, int] = (800, 600),
        filter: str = "trilinear",
        write_light_t: bool = False,
        samples: int = 1,
    ) -> moderngl.Framebuffer:
        """Draw into an offscreen float32 target (multisampled for `samples` > 1) and return it;
        no readback, no finish."""
        method = get_method(method) if isinstance(method, str) else method
        scene = scene.for_method(method.reads_tangents)  # no tangents built for a method without them
        size = check_size(size)
        self.make_current()
        self._release_orphans()
        fbo = self.target(size, 2 if write_light_t else 1, samples)
        fbo.use()
        fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.ctx.disable(moderngl.CULL_FACE)
        for mat, first, count in material_runs(scene):  # one run unless the mesh has face_materials
            part = scene if mat is scene.material else scene.with_(material=mat)
            self._draw_faces(part, method, size, filter, write_light_t, first, count)
        return fbo

    def _draw_faces(
        self,
        scene: Scene,
        method: Method,
        size: tuple[int, int],
        filter: str,
        write_light_t: bool,
        first: int,
        count: int,
    ) -> None:
        """Faces first .. first + count - 1, all shaded with scene.material."""
        mat = scene.material
        prog = self.program(method_defines(method, mat, write_light_t, scene))
        values: dict[str, object] = {
            "u_view_proj": scene.camera.view_projection(size[0] / size[1], scene.mesh.bounds),
            "u_eye": scene.camera.eye,
            "u_light_dir": vertex_light_dir(method, scene),
            "u_ambient": scene.light.ambient,
            **light_uniforms(scene.punctual_lights()),
            **get_model(scene.shading).uniforms(mat, filter),
            "u_normal_map": TextureInput(
                mat.normal_map if mat.normal_map is not None else _FLAT_MAP, filter, mat.normal_wrap
            ),
        }
        if mat.base_color_map is not None:
            values["u_base_map"] = TextureInput(mat.base_color_map, filter, mat.base_wrap)
        else:
            values["u_base_color"] = mat.base_color
        values.update(material_uniforms(mat, filter))
        if method.uniforms is not None:
            values.update(method.uniforms(scene))
        unit = 0
        for name, v in values.items():
            if isinstance(v, TextureInput) and name in prog:
                bind_texture(self.texture(v.array, mipmaps=v.filter == "trilinear"), v, unit)
                values[name] = unit
                unit += 1
        set_uniforms(prog, values)
        self.vertex_array(scene, method, prog).render(moderngl.TRIANGLES, vertices=3 * count, first=3 * first)

    def render(
        self,
        scene: Scene,
        method: Method | str = "tbn",
        size: tuple[int, int] = (800, 600),
        filter: str = "trilinear",
        write_light_t: bool = False,
        samples: int = 1,
    ) -> Frame:
        """One frame. `samples` > 1 draws it with MSAA, resolved (averaged) before the readback:
        for written frames only; the comparisons against the reference take one sample, for the
        reference shades each pixel's centre."""
        with Stage(f"rendering a {size[0]}x{size[1]} frame", show=False):  # names the stage of a MemoryError
            if samples != 1:
                return self._render_msaa(scene, method, size, filter, self.check_samples(samples), write_light_t)
            start = time.perf_counter()
            fbo = self.draw(scene, method, size, filter, write_light_t)
            self.ctx.finish()
            seconds = time.perf_counter() - start
            rgba = read_attachment(fbo, 0)
            light_t = read_attachment(fbo, 1)[:, :, :3] if write_light_t else None
            return Frame(rgba[:, :, :3].copy(), rgba[:, :, 3] > 0.5, light_t, seconds)

    def draw_resolved(
        self, scene: Scene, method: Method | str, size: tuple[int, int], filter: str, samples: int
    ) -> moderngl.Framebuffer:
        """draw() with `samples` per pixel, resolved (glBlitFramebuffer averages the samples)
        into the one-sample target, whose alpha is then the covered fraction; no finish."""
        if samples == 1:
            return self.draw(scene, method, size, filter)
        ms = self.draw(scene, method, size, filter, samples=self.check_samples(samples))
        resolved = self.target(check_size(size), 1)
        self.ctx.copy_framebuffer(resolved, ms)
        return resolved

    def _render_msaa(
        self, scene: Scene, method: Method | str, size: tuple[int, int], filter: str, samples: int, write_light_t: bool
    ) -> Frame:
        if write_light_t:
            raise ValueError("L'' is written for one-sample frames only (the reference comparisons)")
        start = time.perf_counter()
        resolved = self.draw_resolved(scene, method, size, filter, samples)
        self.ctx.finish()
        seconds = time.perf_counter() - start
        rgba = read_attachment(resolved, 0)
        coverage = np.clip(rgba[:, :, 3], 0.0, 1.0)  # alpha 1 where drawn, 0 cleared: the covered fraction
        return Frame(rgba[:, :, :3].copy(), coverage > 0.0, None, seconds, coverage)


SAMPLE_COUNTS = (1, 2, 4, 8)


def _release(obj: Any) -> None:
    """A GL object, or a tuple of them; a framebuffer takes its attachments along."""
    for o in obj if isinstance(obj, tuple) else (obj,):
        if isinstance(o, moderngl.Framebuffer):
            for a in list(o.color_attachments) + [o.depth_attachment]:
                if a is not None:
                    a.release()
        o.release()


def read_attachment(fbo: moderngl.Framebuffer, index: int) -> np.ndarray:
    w, h = fbo.size
    raw = fbo.read(components=4, dtype="f4", attachment=index)
    return np.flipud(np.frombuffer(raw, dtype=np.float32).reshape(h, w, 4))


def set_uniforms(prog: moderngl.Program, values: dict[str, Any]) -> None:
    """Set every uniform the program uses, and fail loudly on one left unset.

    The compiler drops uniforms a variant does not use, so extra values are skipped;
    a uniform the program has but `values` lacks is a bug in the caller.
    """
    active = {name: u for name in prog if isinstance(u := prog[name], moderngl.Uniform)}
    missing = active.keys() - values.keys()
    if missing:
        raise RuntimeError(f"uniforms not set: {sorted(missing)}")
    for name, u in active.items():
        v = values[name]
        if isinstance(v, np.ndarray):
            data = np.ascontiguousarray(v.T if v.ndim == 2 else v, dtype=np.float32).tobytes()
            # the linker may keep an array only up to its last index read (a light array a kind
            # never reads: chunks/lights.glsl), so write the elements it kept
            u.write(data[: u.array_length * u.dimension * 4])
        else:
            u.value = tuple(float(x) for x in v) if isinstance(v, (tuple, list)) else v
