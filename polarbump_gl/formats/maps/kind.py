"""Does a map look like what it is passed as? A tangent-space normal map's texels decode to unit
vectors with z > 0; a height map is grey. A map that fails its test gets a warning (not an
error: the user may mean it), so a photograph given as --normal-map, or a colour normal map
given as --height-map, does not render silently as nonsense.

The thresholds and their measured false-positive rates (project maps, third-party maps,
photographs) are in docs/conventions.md, "Maps that do not look like what they are passed as";
`python scripts/measure_map_kinds.py` remeasures them.
"""

from __future__ import annotations

import numpy as np

SAMPLE = 1 << 16  # texels looked at: a strided subset, so an 8192^2 map costs what a 256^2 one does
# |2t - 1| of a real normal texel is 1 within 8-bit quantisation (0.007); 0.15 admits lossy
# (JPEG, BC5) and 8-bit-renormalised encoders.
UNIT_TOLERANCE = 0.15
NORMAL_SHARE = 0.9  # a normal map has at least this share of unit, outward texels (measured: 0.996 or more)
CHROMA = 8 / 255  # max - min of R, G, B above this is colour (JPEG noise on grey stays below)
COLOUR_SHARE = 0.05  # a height map has at most this share of colour texels


def _sample(texels: np.ndarray) -> np.ndarray:
    h, w = texels.shape[:2]
    step = max(1, int(np.ceil(np.sqrt(h * w / SAMPLE))))
    t = np.asarray(texels[::step, ::step], dtype=np.float64)
    return t / 255.0 if texels.dtype == np.uint8 else t  # 8-bit texels as stored, before decoding


def normal_share(texels: np.ndarray) -> float:
    """The share of texels that decode to unit vectors pointing out of the surface (z > 0)."""
    t = _sample(texels)
    if t.shape[2] < 3:
        return 0.0
    n = 2.0 * t[..., :3] - 1.0
    length = np.sqrt((n * n).sum(axis=2))
    return float(np.mean((np.abs(length - 1.0) < UNIT_TOLERANCE) & (n[..., 2] > 0.0)))


def colour_share(texels: np.ndarray) -> float:
    """The share of texels whose R, G and B differ by more than CHROMA (0 for a grey image)."""
    t = _sample(texels)
    if t.shape[2] < 3:
        return 0.0
    rgb = t[..., :3]
    return float(np.mean(rgb.max(axis=2) - rgb.min(axis=2) > CHROMA))


def looks_like_normal_map(texels: np.ndarray) -> bool:
    """The one "is this a normal map?": an MTL bump map is used as one when this holds, and a map
    given as --normal-map gets a warning when it does not."""
    return normal_share(texels) >= NORMAL_SHARE


def looks_like_height_map(texels: np.ndarray) -> bool:
    """The one "is this a height map?" (grey): at most COLOUR_SHARE of its texels coloured."""
    return colour_share(texels) <= COLOUR_SHARE


def normal_map_doubt(texels: np.ndarray) -> str | None:
    """Why an image given as a normal map does not look like one, or None when it does."""
    share = normal_share(texels)
    if share >= NORMAL_SHARE:
        return None
    return (
        f"only {share:.0%} of its texels decode to unit vectors pointing out of the surface (a tangent-space "
        "normal map has nearly all); is it a photograph or a height map? (a height map: --height-map)"
    )


def height_map_doubt(texels: np.ndarray) -> str | None:
    """Why an image given as a height map does not look like one, or None when it does."""
    share = colour_share(texels)
    if share <= COLOUR_SHARE:
        return None
    hint = " It looks like a normal map: pass it as --normal-map." if looks_like_normal_map(texels) else ""
    return f"{share:.0%} of its texels are coloured, where a height map is grey; using the mean of R, G, B.{hint}"
