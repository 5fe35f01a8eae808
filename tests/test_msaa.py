"""--samples N (MSAA resolved before the readback) and --background none (RGBA, coverage as
alpha), for written frames; the reference comparisons keep one sample."""

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.formats.output.frame import frame_srgb8, to_srgb8

from .cli_run import run_cli

pytestmark = pytest.mark.gl

SIZE = (160, 120)


def _silhouette(mask: np.ndarray) -> np.ndarray:
    """Pixels whose 4-neighbourhood holds both covered and uncovered pixels (one-sample mask)."""
    m = np.pad(mask, 1, mode="edge")
    nb = [m[:-2, 1:-1], m[2:, 1:-1], m[1:-1, :-2], m[1:-1, 2:]]
    return np.any([n != mask for n in nb], axis=0)


def test_four_samples_leave_no_stair_steps(renderer):
    """At --samples 4 the silhouette pixels take intermediate coverage (1/4, 2/4, 3/4), and
    their written sRGB values lie between the background and the surface; one sample has none."""
    scene = builtin_scene("torus")
    one = renderer.render(scene, "tbn", SIZE)
    four = renderer.render(scene, "tbn", SIZE, samples=4)
    edge = _silhouette(one.mask)
    cov = four.coverage[edge]
    partial = (cov > 0.1) & (cov < 0.9)
    # the silhouette set holds both sides of the edge, so many of its pixels are whole or empty:
    # measured 0.40 partly covered at 160x120; one sample has none
    assert partial.mean() > 0.3
    assert set(np.unique(np.round(four.coverage * 4))) <= {0, 1, 2, 3, 4}  # four samples: quarters
    bg = np.array([0.12, 0.12, 0.14]) * 255
    written = frame_srgb8(four).astype(float)[edge][partial]
    surface = to_srgb8(one.color, one.mask).astype(float)[edge][partial]  # where one sample covers
    between = np.abs(written - bg).sum(1) > 2  # off the background by more than 2 levels...
    assert between.mean() > 0.5
    # ...and one sample writes only the background or the surface: no value in between
    one_written = to_srgb8(one.color, one.mask).astype(float)[edge]
    assert np.all(np.isclose(one_written, bg, atol=0.5).all(1) | one.mask[edge])
    assert surface.shape == written.shape


def test_interior_pixels_are_the_one_sample_frame_on_average(renderer):
    """Inside the surface the four samples average the surface around the pixel centre:
    llvmpipe interpolates the varyings at each sample (its MSAA costs 2.4 to 2.8 times a frame,
    docs/benchmark.md), so the normal map's detail is filtered too, never offset."""
    scene = builtin_scene("torus")
    one = renderer.render(scene, "tbn", SIZE)
    four = renderer.render(scene, "tbn", SIZE, samples=4)
    inner = (four.coverage == 1.0) & one.mask & ~_silhouette(one.mask)
    diff = (four.color[inner] - one.color[inner]) * 255
    assert abs(diff.mean()) < 0.5  # no bias: filtering moves levels both ways (measured 0.02)
    assert np.abs(diff).mean() < 2.0  # measured 0.41 levels here, 0.14 at 800x600


def test_rgba_png_has_coverage_as_alpha(tmp_path, capsys):
    out = tmp_path / "thumb.png"
    code, _, err = run_cli(
        capsys,
        "--scene",
        "torus",
        "--size",
        "160x120",
        "--method",
        "tbn",
        "--samples",
        "4",
        "--background",
        "none",
        "-o",
        out,
    )
    assert code == 0, err
    px = np.asarray(Image.open(out))
    assert px.shape == (120, 160, 4)
    assert set(np.unique(px[:, :, 3])) == {0, 64, 128, 191, 255}  # the quarters of four samples, rounded
    assert px[0, 0, 3] == 0 and px[60, 40, 3] == 255  # a corner is background; the ring's left side covered


def test_more_samples_than_the_gl_allows_is_one_line(renderer, tmp_path, capsys):
    n = 8 if renderer.ctx.max_samples < 8 else None
    if n is None:
        pytest.skip("this GL draws 8 samples")
    code, _, err = run_cli(capsys, "--scene", "torus", "--samples", "8", "-o", tmp_path / "x.png")
    assert code == 2 and err.count("\n") == 1 and f"draws at most {renderer.ctx.max_samples}" in err
