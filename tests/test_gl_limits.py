"""The GL context's own limits, asked before the render target or a texture is allocated
(gl/limits.py): a size or map over them is one line naming the limit and the context's value."""

import dataclasses

import numpy as np
import pytest

from polarbump_gl.builtin.scenes import builtin_scene as build_scene
from polarbump_gl.errors import InputError
from tests.cli_run import run_cli

pytestmark = pytest.mark.gl


def test_a_size_within_the_documented_limit_but_over_llvmpipes_bytes(renderer, capsys, tmp_path):
    """Issue 20, kind 2: --size 16384x8192 (a 2 GiB float RGBA target) was an INCOMPLETE_ATTACHMENT
    traceback on llvmpipe, whose GL_MAX_* limits are all 16384: GL's proxy query answers for it."""
    if "llvmpipe" not in renderer.limits().renderer:
        pytest.skip("the byte limit is llvmpipe's; a GPU may hold this target")
    code, _, err = run_cli(capsys, "--size", "16384x8192", "-o", tmp_path / "big.png")
    assert code == 2 and "\n" not in err.strip()
    assert err.strip() == (
        f"render.py: error: frame size 16384x8192: this GL context ({renderer.limits().renderer}) cannot hold its "
        "float RGBA target (2.0 GiB): its GL_PROXY_TEXTURE_2D query answers 0 (GL_MAX_TEXTURE_SIZE 16384); "
        "use a smaller size"
    )
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "field, value, size, problem",
    [
        ("viewport", (64, 32), (65, 32), "over this GL context's GL_MAX_VIEWPORT_DIMS (64x32, "),
        ("viewport", (64, 32), (64, 33), "over this GL context's GL_MAX_VIEWPORT_DIMS (64x32, "),
        ("renderbuffer", 48, (49, 16), "over this GL context's GL_MAX_RENDERBUFFER_SIZE (48, "),
        ("texture", 40, (16, 41), "over this GL context's GL_MAX_TEXTURE_SIZE (40, "),
    ],
)
def test_a_frame_over_a_reported_limit_is_refused_before_allocating(renderer, monkeypatch, field, value, size, problem):
    limits = renderer.limits()
    monkeypatch.setattr(limits, field, value)  # as a context with smaller limits would report
    with pytest.raises(InputError) as err:
        renderer.render(build_scene("plane"), "tbn", size)
    assert str(err.value).startswith(f"frame size {size[0]}x{size[1]}: {problem}")
    assert renderer.render(build_scene("plane"), "tbn", (16, 16)).mask.any()  # within them: renders


def test_a_map_over_the_texture_limit_is_refused_before_its_upload(renderer, monkeypatch):
    monkeypatch.setattr(renderer.limits(), "texture", 32)
    scene = build_scene("plane")
    big = np.full((24, 40, 3), (0.5, 0.5, 1.0), np.float32)  # 40 texels wide: over 32
    scene = scene.with_(material=dataclasses.replace(scene.material, normal_map=big))
    with pytest.raises(InputError, match=r"^a 40x24 map: 40x24 is over this GL context's GL_MAX_TEXTURE_SIZE \(32\)$"):
        renderer.render(scene, "tbn", (16, 16))


def test_validate_at_a_size_too_small_for_its_quads_is_one_line(capsys):
    """Found by the fuzz of output folders: a zero-size reduction traceback."""
    code, _, err = run_cli(capsys, "validate", "--method", "tbn", "--size", "32x24")
    assert code == 2 and err.strip() == (
        "render.py validate: error: --size: 32x24 leaves no interior pixel on the rot0 quad or dome; use a larger size"
    )
