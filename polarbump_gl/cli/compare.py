"""render.py compare: GL frames against the float64 NumPy reference.

Two kinds of error, reported separately for each method X:
  implementation  GL X against reference X: float32, interpolation and sampling;
  method          GL X against reference tbn: what X's tangent frame costs for a normal map
                  authored in UV tangent space (the ground truth).
Both sides sample the normal map with GL_LINEAR on level 0 (the reference emulates it
exactly), so mipmap selection is not part of either figure; --filter nearest or trilinear
renders the GL side so, against the same bilinear reference, and the figures then include
the difference between the filters. Errors are linear intensities
clipped to the displayable [0, 1]; "levels" are the same numbers times 255. Silhouette pixels (covered, with an uncovered
neighbour) are reported on their own.
"""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.cli.options import add_scene_args
from polarbump_gl.cli.outputs import guard_inputs, output_folder
from polarbump_gl.cli.scene_args import make_renderer, scene_from_args
from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import save_json
from polarbump_gl.formats.output.frame import save_png
from polarbump_gl.formats.output.heatmap import heatmap
from polarbump_gl.gl.renderer import Frame
from polarbump_gl.methods.registry import parse_methods
from polarbump_gl.metrics import TOLERANCE, compare_scene, pixel_error
from polarbump_gl.reference import frame as reference


def write_heatmap(path: Path, gl: Frame, ref: Frame, title: str) -> Path:
    err = pixel_error(gl, ref) * 255
    vmax = max(float(err.max()), 1.0)
    return save_png(path, heatmap(err, gl.mask, vmax, title, "levels"))


# -- CLI ---------------------------------------------------------------------------------
def add_arguments(p) -> None:
    p.add_argument("--method", default="tbn,polar", help="methods to compare (comma list or `all`)")
    add_scene_args(p, default_size="512x512", default_filter="bilinear")  # what the reference emulates exactly
    p.add_argument(
        "-o",
        "--output",
        type=Path,
        default=Path("out/compare"),
        help="folder for heatmaps and compare.json (default %(default)s)",
    )


def _row(name: str, kind: str, st: dict) -> str:
    a = st["all"]
    ang = st.get("light_t_max_angle_deg")
    return (
        f"{name:<14} {kind:<15} {a['max']:10.3e} {a['max_levels']:8.3f} {a['mean_levels']:8.4f} "
        f"{a['p99_9_levels']:8.3f} {a['psnr_db']:8.2f} {a['over_tolerance']:8d}   "
        f"{'-' if ang is None else f'{ang:.4f}'}"
    )


def run(args) -> int:
    methods = parse_methods(args.method)
    scene = scene_from_args(args)
    output_folder(args.output, create=False)
    guard_inputs([args.output / "compare.json"], [args.mesh, args.normal_map])
    renderer = make_renderer(args)
    if not reference.visibility_buffer(renderer, scene, args.size)[0].any():
        raise InputError(
            "camera",
            f"no pixel of {scene.name} is in view, so there is nothing to compare (check --eye, --target, --fov)",
        )
    results, frames = compare_scene(renderer, scene, methods, args.size, args.filter)
    against = "" if args.filter == "bilinear" else " against the bilinear reference"
    print(
        f"scene {scene.name}, {args.size[0]}x{args.size[1]}, GL filter {args.filter}{against}; errors over "
        f"{next(iter(results.values()))['implementation']['covered_pixels']} covered pixels, "
        f"levels = linear x 255, tolerance {TOLERANCE * 255:.0f} levels"
    )
    print(
        f"{'method':<14} {'error':<15} {'max lin':>10} {'max lv':>8} {'mean lv':>8} {'p99.9 lv':>8} "
        f"{'PSNR dB':>8} {'>tol px':>8}   max L'' angle deg"
    )
    for name, r in results.items():
        for kind in ("implementation", "method"):
            print(_row(name, kind, r[kind]))
    output_folder(args.output)
    for (name, kind), (gl, ref) in frames.items():
        against = name if kind == "implementation" else "tbn"
        path = write_heatmap(
            args.output / f"{scene.name}_{name}_{kind}.png", gl, ref, f"{kind}: GL {name} - reference {against}"
        )
        results[name][f"{kind}_heatmap"] = str(path)
    out = {
        "scene": scene.name,
        "size": list(args.size),
        "filter": args.filter,
        "reference_filter": "bilinear",
        "levels": "linear x 255",
        "tolerance_levels": TOLERANCE * 255,
        "methods": results,
    }
    save_json(args.output / "compare.json", out)
    print(f"heatmaps and compare.json -> {args.output}/")
    return 0
