"""The corpus's second label audit (polarbump_gl/lab/occlusion_audit.py): a normal map against the
occlusion shipped beside it, on a height field whose map and occlusion are made here."""

from __future__ import annotations

import numpy as np

from polarbump_gl.lab.occlusion_audit import against_occlusion, verdict
from tests.test_height_audit import _baked, _height


def _occlusion(h: np.ndarray) -> np.ndarray:
    """Dark where the height's Laplacian is positive (a cavity), light on ridges: an occlusion's
    sign, which is all the audit reads."""
    lap = sum(np.roll(h, k, a) for k in (-1, 1) for a in (0, 1)) - 4 * h
    return 0.5 - 0.4 * lap / np.abs(lap).max()


def test_a_map_against_its_occlusion():
    h = _height()
    ao = _occlusion(h)
    _, r_x, r_y = against_occlusion(_baked(h, True), ao)
    # the occlusion is a linear function of the Laplacian, and on this height (two products of
    # sinusoids) each term is nearly proportional to it: r -0.9995 and -0.9993 measured
    assert r_x < -0.99 and r_y < -0.99
    assert verdict(r_x, r_y, "opengl") == "agrees" and verdict(r_x, r_y, "directx") == "contradicts"
    _, r_x, r_y = against_occlusion(_baked(h, False), ao)
    assert r_y > 0.99 and verdict(r_x, r_y, "directx") == "agrees"
    other = _occlusion(np.roll(h.T, 37, axis=0))  # another asset's occlusion: the control fails
    assert verdict(*against_occlusion(_baked(h, True), other)[1:], "opengl") == "silent"
    j, i = np.mgrid[0:128, 0:128] * (2 * np.pi / 128)
    grooves = np.sin(6 * i)  # detail along v only: green's term is zero, nothing to read
    assert verdict(*against_occlusion(_baked(grooves, True), _occlusion(grooves))[1:], "opengl") == "silent"
    flat = np.full_like(h, 0.5)
    assert verdict(*against_occlusion(_baked(h, True), flat)[1:], "opengl") == "silent"
