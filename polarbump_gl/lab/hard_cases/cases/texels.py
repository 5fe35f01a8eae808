"""Hard case 9: Normal-map texels."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from polarbump_gl.builtin import primitives
from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.formats.maps.decode import decode_normal_map, load_image
from polarbump_gl.formats.maps.png16 import write_png16
from polarbump_gl.lab.hard_cases.case import Case, fmt
from polarbump_gl.lab.hard_cases.measure import SIZE, levels
from polarbump_gl.metrics import pixel_error
from polarbump_gl.reference import shading
from polarbump_gl.scene.light import Light
from polarbump_gl.scene.material import Material


def case9_texels(renderer) -> dict:
    """Near-zero texels, exactly (0.5, 0.5, 1), 16-bit maps, and 8-bit quantisation."""
    out = {"decode": {}}
    texels = {
        "(0.5, 0.5, 0.5) exactly": [0.5, 0.5, 0.5],
        "8-bit (128, 128, 128)": [128 / 255] * 3,
        "16-bit (32768,)*3": [32768 / 65535] * 3,
        "(0.5, 0.5, 1.0) exactly": [0.5, 0.5, 1.0],
        "8-bit (128, 128, 255)": [128 / 255, 128 / 255, 1.0],
        "8-bit (127, 127, 255)": [127 / 255, 127 / 255, 1.0],
        "16-bit (32768, 32768, 65535)": [32768 / 65535, 32768 / 65535, 1.0],
    }
    for label, t in texels.items():
        n = decode_normal_map(np.array([[t]], float), label)[0, 0].astype(np.float64)
        out["decode"][label] = {
            "normal": [round(float(x), 5) for x in n],
            "tilt_deg": round(float(np.degrees(np.arccos(np.clip(n[2], -1, 1)))), 4),
        }
    # a bilinear texel average that cancels: sample_normal falls back to +Z (GL and reference)
    cancel = np.array([[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]], np.float32)
    out["cancelling_average"] = [float(x) for x in shading.sample_normal(cancel, np.array([[0.5, 0.5]]))[0]]
    # quantisation: the committed bump map's float normals through 8 and 16 bits
    exact = primitives.bump_normals(256, 4)
    with tempfile.TemporaryDirectory() as tmp:
        p8, p16 = Path(tmp) / "n8.png", Path(tmp) / "n16.png"
        primitives.encode_normals_8bit(exact).save(p8)
        write_png16(p16, np.clip(np.rint((exact + 1) * 0.5 * 65535), 0, 65535).astype(np.uint16))
        maps = {
            "8-bit": decode_normal_map(load_image(p8), p8),
            "16-bit": decode_normal_map(load_image(p16), p16),
            "float": exact.astype(np.float32),
        }
    out["quantisation"] = {}
    sc = builtin_scene("torus")
    base = renderer.render(sc.with_(material=Material(normal_map=maps["float"])), "tbn", SIZE, "bilinear")
    for label in ("8-bit", "16-bit"):
        ang = np.degrees(np.arccos(np.clip(np.sum(maps[label].astype(np.float64) * exact, -1), -1, 1)))
        f = renderer.render(sc.with_(material=Material(normal_map=maps[label])), "tbn", SIZE, "bilinear")
        e = pixel_error(f, base)[f.mask] * 255
        out["quantisation"][label] = {
            "max_angle_deg": round(float(ang.max()), 4),
            "mean_angle_deg": round(float(ang.mean()), 4),
            "lighting_max_levels": round(float(e.max()), 3),
            "lighting_p99_9_levels": round(float(np.quantile(e, 0.999)), 3),
        }
    # a "flat" 8-bit map is not flat: the plane lit at a low angle, against no map at all
    plane = builtin_scene("plane").with_(light=Light(np.array([1.0, 0.0, 0.25])))
    none = renderer.render(plane.with_(material=Material()), "tbn", SIZE, "bilinear")
    for label in ("8-bit (128, 128, 255)", "16-bit (32768, 32768, 65535)"):
        flat = decode_normal_map(np.tile(np.array(texels[label], float), (4, 4, 1)), label)
        f = renderer.render(plane.with_(material=Material(normal_map=flat)), "tbn", SIZE, "bilinear")
        out["decode"][label]["lighting_vs_no_map_max_levels"] = round(levels(pixel_error(f, none).max()), 3)
    return out


def _summary_9(r):
    d, q = r["decode"], r["quantisation"]
    return (
        f"(0.5, 0.5, 1) exact: tilt 0; 8-bit (128, 128, 255): {fmt(d['8-bit (128, 128, 255)']['tilt_deg'], 3)} deg, "
        f"{fmt(d['8-bit (128, 128, 255)']['lighting_vs_no_map_max_levels'])} levels on a low-lit plane; 16-bit "
        f"{fmt(d['16-bit (32768, 32768, 65535)']['lighting_vs_no_map_max_levels'], 3)} levels. Near-zero: exact 0 -> +Z; "
        f"8-bit (128, 128, 128) and 16-bit 32768 decode to a vector {fmt(d['8-bit (128, 128, 128)']['tilt_deg'], 1)} deg "
        f"off +Z; a bilinear average that cancels -> +Z. Quantisation of the bump map: 8-bit max "
        f"{fmt(q['8-bit']['max_angle_deg'], 3)} deg -> {fmt(q['8-bit']['lighting_max_levels'])} levels max; 16-bit "
        f"{fmt(q['16-bit']['max_angle_deg'], 4)} deg -> {fmt(q['16-bit']['lighting_max_levels'], 3)} levels"
    )


CASE = Case(
    key="9",
    title="Normal-map texels",
    naive=(
        "8 bits cannot store 0.5, so a 'flat' texel tilts the normal; near-zero texels "
        "decode to a direction picked by rounding noise"
    ),
    ours=(
        "decode n = normalize(2t - 1) on the CPU (decoded length < 0.5, no normal, -> +Z), "
        "renormalise after filtering in GLSL (cancelling average -> +Z); 16-bit PNGs read at full depth"
    ),
    measure=case9_texels,
    summary=_summary_9,
)
