"""Textures as the GPU holds them: sRGB colour maps decoded by the GPU, and mipmap levels built on
the CPU (gl/mipmaps.py) against what glGenerateMipmap builds."""

import moderngl
import numpy as np
import pytest

from polarbump_gl.formats.output.frame import encode_srgb8
from polarbump_gl.formats.srgb import SRGB8_LINEAR, SRGB_DECODE_TOLERANCE
from polarbump_gl.gl import mipmaps
from polarbump_gl.gl.renderer import upload_texture

pytestmark = pytest.mark.gl

_FETCH = """#version 330
uniform sampler2D t;
uniform int level;
out vec4 o;
void main() { o = vec4(texelFetch(t, ivec2(gl_FragCoord.xy), level).rgb, 1.0); }"""
_QUAD = "#version 330\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); }"


def _fetch(ctx, tex, size, level=0) -> np.ndarray:
    """texelFetch of every texel of `level`, as the shaders see it (decoded, linear), row 0 = top."""
    prog = ctx.program(vertex_shader=_QUAD, fragment_shader=_FETCH)
    vbo = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], np.float32))
    vao = ctx.vertex_array(prog, [(vbo, "2f", "p")])
    fbo = ctx.framebuffer([ctx.texture(size, 4, dtype="f4")])
    try:
        fbo.use()
        tex.use(0)
        prog["t"], prog["level"] = 0, level
        vao.render()
        w, h = size
        return np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32).reshape(h, w, 4)[::-1, :, :3]
    finally:
        for o in (vao, vbo, prog, *fbo.color_attachments, fbo):
            o.release()


def test_gpu_srgb_decode_is_the_formula_within_its_tolerance(ctx):
    levels = np.arange(256, dtype=np.uint8)
    texels = np.repeat(levels[None, :, None], 3, axis=2)
    tex = mipmaps.srgb_texture(ctx, texels)
    try:
        got = _fetch(ctx, tex, (256, 1))[0, :, 0].astype(np.float64)
    finally:
        tex.release()
    err = np.abs(got - SRGB8_LINEAR)
    assert err.max() <= SRGB_DECODE_TOLERANCE  # llvmpipe: 0.0012 at level 218, measured
    assert err[0] == 0.0 and err[255] <= 1e-6  # black and white are exact (float32 of 1.0)
    # and what the GPU decodes writes back as the level it came from: no output level moves
    np.testing.assert_array_equal(encode_srgb8(got.astype(np.float32)), levels)


@pytest.mark.parametrize("shape", [(64, 32, 3), (45, 30, 3), (8, 8, 4)])
def test_cpu_mipmaps_are_glgeneratemipmaps_levels(ctx, shape):
    """Even sides: the 2x2 mean, within a float32 ulp of the blit (1 ulp of 1.0 is 1.2e-7);
    odd sides: the blit's linear sample, within 2e-5 (measured 1.1e-5: the blit's weights are
    rounded), far below an 8-bit level (1/255 = 3.9e-3)."""
    a = np.random.default_rng(7).random(shape, dtype=np.float32)
    tol = 2.4e-7 if shape[0] % 2 == 0 and shape[1] % 2 == 0 else 2e-5
    assert mipmaps._loader(ctx) is not None  # else build_float_mipmaps falls back to glGenerateMipmap
    ours, theirs = upload_texture(ctx, a), upload_texture(ctx, a)
    try:
        mipmaps.build_float_mipmaps(ours, a)
        theirs.build_mipmaps()
        for k, level in enumerate(mipmaps.pyramid(a), start=1):
            h, w = level.shape[:2]
            got = _fetch(ctx, ours, (w, h), k)
            want = _fetch(ctx, theirs, (w, h), k)
            np.testing.assert_allclose(got, level[:, :, :3], rtol=0, atol=1e-7)  # the upload is exact
            np.testing.assert_allclose(got, want, rtol=0, atol=tol)
    finally:
        ours.release()
        theirs.release()


def test_srgb_mipmaps_average_in_linear_light(ctx):
    """A black and white checker's level 1 is linear 0.5 (sRGB level 188), not sRGB 0.5 (128)."""
    checker = (np.indices((4, 4)).sum(axis=0) % 2 * 255).astype(np.uint8)
    texels = np.repeat(checker[:, :, None], 3, axis=2)
    tex = mipmaps.srgb_texture(ctx, texels)
    try:
        mipmaps.build_srgb_mipmaps(tex, texels)
        tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        got = _fetch(ctx, tex, (2, 2), 1)
    finally:
        tex.release()
    # level 1 stores rint(255 * srgb(0.5)) = 188, which decodes to 0.5029 (+- the GPU's decode)
    np.testing.assert_allclose(got, SRGB8_LINEAR[188], rtol=0, atol=SRGB_DECODE_TOLERANCE)


def test_a_large_srgb_map_gets_glgeneratemipmap_within_an_8bit_level(renderer, monkeypatch):
    """build_mipmaps' choice (gl/mipmaps.GPU_MIN_TEXELS, lowered here so a small map takes the
    large maps' path): the blit averages sRGB texels in linear light as the CPU pyramid does, to
    within one 8-bit level of rounding (its rounding differs: measured 1 at 4096^2, docs/jobs.md)."""
    texels = np.random.default_rng(3).integers(0, 256, (64, 64, 3), dtype=np.uint8)
    calls: list[int] = []
    real = moderngl.Texture.build_mipmaps
    monkeypatch.setattr(moderngl.Texture, "build_mipmaps", lambda self, *a: calls.append(1) or real(self, *a))
    monkeypatch.setattr(mipmaps, "GPU_MIN_TEXELS", 64 * 64)
    tex = renderer.texture(texels)  # uploads and builds the levels, as a trilinear draw does
    assert calls == [1]
    cpu = mipmaps.pyramid(texels, mipmaps.SRGB8_TO_LINEAR.__getitem__)
    for k in (1, 2, 3):
        got = np.frombuffer(tex.read(level=k, alignment=1), np.uint8).reshape(64 >> k, 64 >> k, 3)[::-1]
        assert np.abs(got.astype(int) - encode_srgb8(cpu[k - 1]).astype(int)).max() <= 1, k
    monkeypatch.setattr(mipmaps, "GPU_MIN_TEXELS", 1 << 23)
    small = np.ascontiguousarray(texels[:32])
    renderer.texture(small)
    assert calls == [1]  # below the threshold: the CPU pyramid, no glGenerateMipmap
