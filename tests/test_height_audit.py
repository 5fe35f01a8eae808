"""The corpus's label audit (polarbump_gl/lab/height_audit.py): a normal map against the height map
shipped beside it, on a height field whose map is baked here both ways round."""

from __future__ import annotations

import numpy as np

from polarbump_gl.lab.height_audit import against_height, verdict


def _height() -> np.ndarray:
    j, i = np.mgrid[0:128, 0:128] * (2 * np.pi / 128)
    return np.sin(3 * i) * np.cos(2 * j) + 0.5 * np.sin(5 * i + 4 * j)  # tiles, off the axes


def _baked(h: np.ndarray, y_up: bool) -> np.ndarray:
    """Unit normals (-dh/du, -dh/dv, 1) with v up (rows run down), as OpenGL stores them; y negated
    for DirectX."""
    du = (np.roll(h, -1, 1) - np.roll(h, 1, 1)) / 2
    dv = -(np.roll(h, -1, 0) - np.roll(h, 1, 0)) / 2
    n = np.stack([-du, -dv if y_up else dv, np.ones_like(h)], -1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def test_a_map_against_its_height():
    h = _height()
    r_x, r_y = against_height(_baked(h, True), h)
    assert r_x > 0.95 and r_y > 0.95  # the slopes are small (|dh| < 0.2 a texel): normalising barely bends them
    assert verdict(r_x, r_y, "opengl", float(h.std())) == "agrees"
    assert verdict(r_x, r_y, "directx", float(h.std())) == "contradicts"
    r_x, r_y = against_height(_baked(h, False), h)
    assert r_y < -0.95 and verdict(r_x, r_y, "directx", float(h.std())) == "agrees"
    other = np.roll(h.T, 37, axis=0)  # another asset's height: the map follows none of it
    assert verdict(*against_height(_baked(h, True), other), "opengl", float(other.std())) == "unrelated"
    flat = np.full_like(h, 0.5)
    assert verdict(*against_height(_baked(h, True), flat), "opengl", 0.0) == "constant"
