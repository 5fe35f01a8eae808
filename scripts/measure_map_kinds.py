"""How often the map-kind warnings (polarbump_gl/formats/maps/kind.py) are wrong, and how often right.

python scripts/measure_map_kinds.py [--normal FILE ...] [--height FILE ...] [--photo FILE ...]

False positives: a real normal map given as --normal-map, or a real (grey) height map given as
--height-map, that gets a warning. Detections: a photograph given as --normal-map, or a colour
normal map given as --height-map, that gets one. The generated set (`generated()`: the project's
own maps, built-in and committed, and photo-like images) is what tests/test_map_kind.py holds to;
files on the command line (third-party maps, real photographs) are added to it. A file is
decoded as the renderer decodes it (textures.load_image).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from polarbump_gl.builtin.primitives import ASSETS_DIR, bump_normals, hemisphere_normals
from polarbump_gl.formats.maps.decode import load_image
from polarbump_gl.formats.maps.height import height_to_normal
from polarbump_gl.formats.maps.kind import height_map_doubt, normal_map_doubt

KINDS = ("normal", "height", "photo")


def _encode(n: np.ndarray, bits: int = 8) -> np.ndarray:
    """Unit normals as the texels a PNG of `bits` gives back, in [0, 1]."""
    top = 2**bits - 1
    return np.rint((n + 1.0) * 0.5 * top) / top


def _fractal(rng, size: int, channels: int, slope: float) -> np.ndarray:
    """Noise with a 1/f^slope spectrum (natural images have slope about 1 to 1.5), in [0, 1]."""
    f = np.fft.fftfreq(size)
    r = np.hypot(*np.meshgrid(f, f))
    r[0, 0] = 1.0
    out = []
    for _ in range(channels):
        spec = (rng.normal(size=(size, size)) + 1j * rng.normal(size=(size, size))) / r**slope
        spec[0, 0] = 0.0
        a = np.real(np.fft.ifft2(spec))
        out.append((a - a.min()) / (np.ptp(a) or 1.0))
    return np.stack(out, axis=-1)


def photo_like(rng, size: int) -> np.ndarray:
    """A photo-like colour image: correlated fractal channels around a random mean colour."""
    grey = _fractal(rng, size, 1, 1.2)
    tint = _fractal(rng, size, 3, 1.4)
    mean = rng.uniform(0.15, 0.85, 3)
    img = mean + 0.6 * (grey - 0.5) + 0.35 * (tint - 0.5)
    return np.clip(img, 0.0, 1.0)


def generated(seed: int = 0) -> dict[str, dict[str, np.ndarray]]:
    """{kind: {name: texels (H, W, C) in [0, 1]}}: the project's maps and photo-like images."""
    rng = np.random.default_rng(seed)
    normal = {"assets/bumps_normal.png": load_image(ASSETS_DIR / "bumps_normal.png")}
    for size, bumps in ((64, 1), (256, 4), (256, 8)):
        normal[f"bump_normals({size}, {bumps})"] = _encode(bump_normals(size, bumps))
    normal["hemisphere_normals(128)"] = _encode(hemisphere_normals(128))
    normal["flat (128, 128, 255)"] = _encode(np.tile([0.0, 0.0, 1.0], (32, 32, 1)))
    height = {"assets/bumps_height.png": load_image(ASSETS_DIR / "bumps_height.png")}
    for i in range(4):
        h = _fractal(rng, 256, 1, 1.0 + 0.3 * i)[..., 0]
        height[f"fractal height {i} (grey)"] = h[..., None]
        height[f"fractal height {i} (as RGB)"] = np.repeat(np.rint(h * 255)[..., None] / 255, 3, axis=2)
        for strength in (1.0, 10.0, 50.0):
            n = height_to_normal(h, strength)
            normal[f"heightmap bake {i}, strength {strength:g}"] = _encode(n)
            normal[f"heightmap bake {i}, strength {strength:g}, 16-bit, green down"] = _encode(
                n * np.array([1.0, -1.0, 1.0]), 16
            )
    height["ramp"] = np.tile(np.linspace(0.0, 1.0, 128), (128, 1))[..., None]
    photo = {f"photo-like {i}": photo_like(rng, 256) for i in range(24)}
    for i, img in enumerate(list(photo.values())[:4]):
        height[f"photo-like {i} in grey"] = img.mean(axis=2, keepdims=True)
    return {"normal": normal, "height": height, "photo": photo}


def verdicts(maps: dict[str, dict[str, np.ndarray]]) -> dict[str, dict[str, tuple[bool, bool]]]:
    """{kind: {name: (warned as --normal-map, warned as --height-map)}}."""
    return {
        kind: {name: (normal_map_doubt(t) is not None, height_map_doubt(t) is not None) for name, t in group.items()}
        for kind, group in maps.items()
    }


def rates(v: dict[str, dict[str, tuple[bool, bool]]]) -> dict[str, tuple[int, int]]:
    """(warned, of how many) for each of the four questions."""

    def count(kind, slot):
        got = [w[slot] for w in v.get(kind, {}).values()]
        return sum(got), len(got)

    return {
        "normal map as --normal-map (false positive)": count("normal", 0),
        "grey height map as --height-map (false positive)": count("height", 1),
        "photograph as --normal-map (detected)": count("photo", 0),
        "normal map as --height-map (detected)": count("normal", 1),
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    for kind in KINDS:
        ap.add_argument(f"--{kind}", nargs="*", type=Path, default=[], metavar="FILE", help=f"more {kind} maps")
    args = ap.parse_args(argv)
    maps = generated()
    for kind in KINDS:
        for path in getattr(args, kind):
            maps[kind][str(path)] = load_image(path)
    v = verdicts(maps)
    for kind, group in v.items():
        for name, (as_normal, as_height) in group.items():
            print(f"{kind:<7} {name:<58} warned as normal map: {as_normal!s:<5}  as height map: {as_height}")
    for question, (warned, total) in rates(v).items():
        print(f"{question:<50} {warned}/{total}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
