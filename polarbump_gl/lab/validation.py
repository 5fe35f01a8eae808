"""The normal-tangent validation: does a normal-mapped quad shade like the real hemisphere?

    python render.py validate [--size 640x170] [--method all] [--images DIR]

Renders the validation scene (primitives.validation_scene: quads with a hemisphere normal map in
turned and mirrored UV islands, each beside a real dome) with the GL renderer, filter
bilinear, and compares every pixel in the bump's interior (r < INTERIOR * radius) with the
analytic hemisphere shading at that point: Blinn-Phong with the exact normal
(x, y, sqrt(R^2 - r^2)) / R, the scene's light and the pixel's own view vector. The domes are
measured the same way, so their figure shows that the analytic shading is the real
geometry's. Prints a Markdown table for every method in METHODS.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from polarbump_gl.builtin import primitives
from polarbump_gl.errors import InputError
from polarbump_gl.formats.output.frame import save_png, to_srgb8
from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.methods.shared_kernels import halfway
from polarbump_gl.reference import shading
from polarbump_gl.reference.frame import visible_surface
from polarbump_gl.vectors import normalize

INTERIOR = 0.8  # of the bump radius: the rim, where the quad's flat gate and the dome's differ, is left out
# Pass mark, linear intensity (I_l = 1). What tbn leaves is bilinear interpolation of the float32
# map (h^2/8 |n''| <= 2e-4 at r = 0.8 R for 128 texels), times the specular slope
# k_s * n <= 14, plus float32 shading: about 3e-3. 0.01 is ~2.5 8-bit steps at mid-grey and
# an order of magnitude below what a frame twisted by 90 degrees gives (> 0.1).
TOLERANCE = 0.01


@dataclass
class Figures:
    method: str
    variant: str
    quad_max: float  # max |quad - analytic| over the bump interior, linear
    quad_mean: float
    dome_max: float  # the same for the real dome geometry beside it
    dome_mean: float
    pixels: int  # interior quad pixels measured

    @property
    def passed(self) -> bool:
        return self.quad_max <= TOLERANCE


def analytic_shading(scene, position: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Blinn-Phong as blinn_phong_pars.glsl computes it, with the exact normal in world space."""
    mat, light = scene.materials[1], scene.light  # the plain material: same constants as the quads'
    l = np.broadcast_to(light.direction, normal.shape)
    h = halfway(l, normalize(scene.camera.eye - position))
    base = np.broadcast_to(np.asarray(mat.base_color, dtype=np.float64), normal.shape)
    return shading.blinn_phong(normal, l, h, base, mat.kd, mat.ks, mat.shininess, light.intensity, light.ambient)


def measure(renderer, methods=None, size=(640, 170), interior: float = INTERIOR) -> list[Figures]:

    scene, layout = primitives.validation_scene()
    surf = visible_surface(renderer, scene, size)
    cell = layout.face_cell[surf.triangle]
    kind = layout.face_kind[surf.triangle]
    centre = np.where((kind == 0)[:, None], layout.quad_centres[cell], layout.dome_centres[cell])
    local = surf.position - centre
    r = np.linalg.norm(local[:, :2], axis=1)
    big_r = primitives.VALIDATION_RADIUS
    inside = r < interior * big_r
    exact = np.column_stack([local[:, :2], np.sqrt(np.clip(big_r**2 - r**2, 0.0, None))]) / big_r
    expected = analytic_shading(scene, surf.position, exact)
    out = []
    for m in methods or list(METHODS.values()):
        frame = renderer.render(scene, m, size, filter="bilinear")
        if not (frame.mask == surf.mask).all():
            raise RuntimeError("the frame and the visibility buffer cover different pixels")
        err = np.abs(frame.color[surf.mask].astype(np.float64) - expected).max(axis=1)
        for k, variant in enumerate(layout.variants):
            q = inside & (cell == k) & (kind == 0)
            d = inside & (cell == k) & (kind == 1)
            if not (q.any() and d.any()):
                raise InputError(
                    "--size",
                    f"{size[0]}x{size[1]} leaves no interior pixel on the {variant} quad or dome; use a larger size",
                )
            out.append(
                Figures(
                    m.name,
                    variant,
                    float(err[q].max()),
                    float(err[q].mean()),
                    float(err[d].max()),
                    float(err[d].mean()),
                    int(q.sum()),
                )
            )
    return out


def table(figures: list[Figures]) -> str:
    variants = list(dict.fromkeys(f.variant for f in figures))
    lines = [
        "| method | " + " | ".join(variants) + " | passes | dome |",
        "| --- | " + " | ".join("---" for _ in variants) + " | --- | --- |",
    ]
    for name in dict.fromkeys(f.method for f in figures):
        row = [f for f in figures if f.method == name]
        cells = [f"{f.quad_max:.4f}{'' if f.passed else ' ✗'}" for f in row]
        lines.append(
            f"| {name} | " + " | ".join(cells) + f" | {sum(f.passed for f in row)}/{len(row)} "
            f"| {max(f.dome_max for f in row):.4f} |"
        )
    lines.append("")
    lines.append(
        f"Max |quad - analytic hemisphere| over the bump interior (r < {INTERIOR} R), linear "
        f"intensity; ✗: above the pass mark {TOLERANCE}. dome: the same figure for the real "
        "hemisphere geometry drawn with the same method (flat normal map): the method's own "
        "error where no tangent frame is involved."
    )
    return "\n".join(lines)


def write_images(renderer: Renderer, methods, size: tuple[int, int], folder: Path) -> list[Path]:
    """folder/validation_METHOD.png for each method: the pictures docs/conventions.md shows."""
    scene, _ = primitives.validation_scene()
    written = []
    for m in methods:
        f = renderer.render(scene, m, size)
        written.append(save_png(folder / f"validation_{m.name}.png", to_srgb8(f.color, f.mask)))
    return written
