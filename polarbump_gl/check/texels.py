"""Texel health of a normal map: lengths far from 1, z < 0, sRGB where linear is meant (PNG
sRGB, gAMA, iCCP chunks; texels that only decode to unit length through the sRGB curve),
8-bit banding in smooth regions, and two-channel XY (BC5-style) maps whose Z must be rebuilt."""

from __future__ import annotations

import numpy as np

from polarbump_gl.check.report import Finding
from polarbump_gl.formats.srgb import srgb_to_linear

# 8-bit quantisation moves |2t - 1| by at most sqrt(3)/255 = 0.007; 0.1 allows sloppy encoders
# and mip-filtered maps, as formats/materials.looks_like_normal_map does.
LENGTH_TOLERANCE = 0.1
# More than 5 % of the texels off unit length: a map that was not normalised (Poly Haven's scans: half
# their texels, median length 0.90). A note, as glTF's formula and every engine we know renormalise
# after sampling; only shading that reads the length (Toksvig-style gloss, no renormalisation) differs.
LENGTH_SHARE_NOTE = 0.05
# A tangent-space normal never points into the surface. Bakes of correct Poly Haven models have up to
# 0.34 % of their islands' texels so (rays that missed in a crevice): a note; 1 % is a cage that
# misses the high-poly surface, specks an engine shows black.
NEGATIVE_Z_NOTE = 0.001
NEGATIVE_Z_WARN = 0.01
# Texels that are gamma-encoded decode to unit length only through the sRGB curve: flat (0.5, 0.5, 1)
# stored as sRGB reads (0.47, 0.47, 1.0), length 1.20.
SRGB_MEDIAN_OFF = 0.06
BANDING_RUN = 6  # texels of one level in a row, inside a smooth ramp: a visible step
BANDING_SHARE = 0.1  # of the texels on such staircases


def _lengths(t: np.ndarray) -> np.ndarray:
    return np.linalg.norm(2.0 * t[..., :3] - 1.0, axis=-1)


def _from_levels(levels: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(length, length after an sRGB decode, z < 0) of uint8 texels (..., 3), through tables of the
    256 levels: the same doubles as _lengths of levels / 255, without the float64 copies of an 8K
    map (1.6 GB each) that the texels, their decode and their vectors took."""
    v = np.arange(256) / 255.0
    sq, sq_srgb = (2.0 * v - 1.0) ** 2, (2.0 * srgb_to_linear(v) - 1.0) ** 2
    r, g, b = levels[..., 0], levels[..., 1], levels[..., 2]
    negative = v < 0.5 - 0.5 / 255
    return np.sqrt(sq[r] + sq[g] + sq[b]), np.sqrt(sq_srgb[r] + sq_srgb[g] + sq_srgb[b]), negative[b]


def srgb_metadata(info: dict) -> str | None:
    """What a map's metadata says about its colour space, when it says sRGB, a gamma or a profile
    (PNG sRGB, gAMA and iCCP chunks; a JPEG's APP2 ICC profile, as Photoshop and Substance write)."""
    if "srgb" in info:
        return "an sRGB chunk"
    gamma = info.get("gamma")
    if gamma is not None and abs(float(gamma) - 1.0) > 0.01:
        return f"a gAMA chunk of {float(gamma):.5f}"
    if info.get("icc_profile"):
        return "an ICC colour profile"
    return None


def banding(t8: np.ndarray) -> tuple[float, float]:
    """(share of texels on 8-bit staircases, their mean step width) of uint8 texels, along rows
    of the red and green channels: a staircase is a run of one level between two steps of one
    level in the same direction, i.e. a smooth ramp that 8 bits hold as terraces."""
    widths, covered = [], 0
    for c in range(min(2, t8.shape[2])):
        d = np.diff(t8[..., c].astype(np.int16), axis=1)
        r, i = np.nonzero(d)
        if len(i) < 2:
            continue
        same_row = r[1:] == r[:-1]
        step = np.abs(d[r, i]) == 1
        stair = same_row & step[1:] & step[:-1] & (d[r[1:], i[1:]] == d[r[:-1], i[:-1]])
        w = (i[1:] - i[:-1])[stair]
        widths.append(w)
        covered += int(w.sum())
    if not widths or not sum(len(w) for w in widths):
        return 0.0, 0.0
    w = np.concatenate(widths)
    return covered / (2.0 * t8.shape[0] * t8.shape[1]), float(w.mean())


def _xy_map(t: np.ndarray, blue, material: str, label: str) -> tuple[dict, list]:
    """A two-channel XY map (BC5 style): no blue, or a constant one."""
    c = t.shape[2]
    xy = 2.0 * t[..., :2] - 1.0
    fit = float(np.mean(np.sum(xy * xy, axis=-1) <= 1.0 + LENGTH_TOLERANCE))
    figures = {"channels": c, "blue_constant": None if blue is None else round(float(blue.mean()), 4)}
    finding = Finding(
        "texels",
        "error",
        material,
        f"{label} is a two-channel XY map (BC5 style): Z is not stored",
        {**figures, "xy_inside_unit_disc": round(fit, 4)},
        "rebuild Z = sqrt(1 - x^2 - y^2) and save RGB (in the baking tool: export a three-channel "
        "tangent-space normal map)",
    )
    return figures, [finding]


def check_texels(
    t: np.ndarray, t8: np.ndarray | None, info: dict, material: str, label: str, read: np.ndarray | None = None
) -> tuple[dict, list]:
    """(figures, findings) for texels t (H, W, C) in [0, 1]; t8 the uint8 texels of an 8-bit map;
    read (H, W) bool: the texels the mesh's UV triangles cover (all when None), over which the
    lengths and z < 0 are counted (padding and unused atlas space are no surface's normals)."""
    out: list[Finding] = []
    c = t.shape[2]
    blue = t[..., 2] if c >= 3 else None
    if c < 3 or (blue is not None and float(np.ptp(blue)) < 1.5 / 255 and float(blue.mean()) < 0.9):
        return _xy_map(t, blue, material, label)
    whole = read is None or not read.any()
    if t8 is not None and t8.shape[:2] == t.shape[:2] and t8.shape[2] >= 3:
        length, srgb_len, negative = _from_levels(t8[..., :3] if whole else t8[..., :3][read])
    else:  # 16-bit and float maps
        texels = t[..., :3] if whole else t[..., :3][read]
        length, srgb_len = _lengths(texels), _lengths(srgb_to_linear(texels))
        negative = texels[..., 2] < 0.5 - 0.5 / 255
    off = float(np.mean(np.abs(length - 1.0) > LENGTH_TOLERANCE))
    neg = float(np.mean(negative))
    med, med_lin = float(np.median(np.abs(length - 1.0))), float(np.median(np.abs(srgb_len - 1.0)))
    meta = srgb_metadata(info)
    figures = {
        "share_length_off": round(off, 5),
        "share_negative_z": round(neg, 5),
        "median_length_off": round(med, 5),
        "median_length_off_if_srgb_decoded": round(med_lin, 5),
        "srgb_metadata": meta,
    }
    if med > SRGB_MEDIAN_OFF and med_lin < med / 3:
        out.append(
            Finding(
                "texels",
                "error",
                material,
                f"{label}'s texels are sRGB-encoded: their median length is {1 + med:.3f}, {1 + med_lin:.3f} "
                "after the sRGB decode",
                {"median_length_off": round(med, 4), "median_length_off_if_srgb_decoded": round(med_lin, 4)},
                "re-save the map with linear values (in the baking tool: colour space Non-Color/Raw, no gamma)",
            )
        )
    elif off > LENGTH_SHARE_NOTE:
        out.append(
            Finding(
                "texels",
                "info",
                material,
                f"{100 * off:.1f} % of {label}'s texels are more than {LENGTH_TOLERANCE} from unit length "
                "(engines that renormalise after sampling, as glTF's formula does, draw it alike)",
                {"share_length_off": round(off, 4), "median_length_off": round(med, 4)},
                "renormalise the map's texels where the length is read (Toksvig-style gloss, shaders that "
                "do not renormalise)",
            )
        )
    if meta is not None:
        out.append(
            Finding(
                "texels",
                "warning",
                material,
                f"{label} carries {meta}: a loader that honours it (a browser's default image decode) "
                "converts the normals through its curve",
                {"srgb_metadata": meta},
                "save the map without sRGB/gAMA chunks or an ICC profile (colour space Non-Color/Raw in the baking "
                "tool; in an image editor, export without the colour profile)",
            )
        )
    if neg > NEGATIVE_Z_NOTE:
        out.append(
            Finding(
                "texels",
                "warning" if neg > NEGATIVE_Z_WARN else "info",
                material,
                f"{100 * neg:.2f} % of {label}'s texels point into the surface (z < 0)",
                {"share_negative_z": round(neg, 5)},
                "rebake with the cage/ray distance covering the high-poly surface; z < 0 is no tangent-space normal",
            )
        )
    if t8 is not None:
        smooth, run = banding(t8)
        figures.update({"share_smooth": round(smooth, 4), "banding_run": round(run, 2)})
        if run >= BANDING_RUN and smooth >= BANDING_SHARE:
            out.append(
                Finding(
                    "texels",
                    "info",
                    material,
                    f"8-bit banding: {100 * smooth:.0f} % of {label} lies on 8-bit terraces {run:.1f} texels wide",
                    {"share_smooth": round(smooth, 4), "banding_run": round(run, 2)},
                    "bake to a 16-bit PNG (or add dither) where the surface curves gently",
                )
            )
    return figures, out
