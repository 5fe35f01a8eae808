"""render.py: render normal-mapped meshes headlessly with the polar or the TBN method.

    python render.py                         # default scene, both methods, into out/
    python render.py --mesh m.obj --method polar -o m.png
    python render.py SUBCOMMAND --help       # compare, and the others listed below
"""
from __future__ import annotations

import argparse
import importlib
import logging
import sys
from pathlib import Path

import numpy as np

from polarbump_gl.scene.camera import Camera
from polarbump_gl.gl.context import BACKENDS, describe
from polarbump_gl.errors import InputError, PolarbumpError
from polarbump_gl.scene.light import Light
from polarbump_gl.methods.registry import METHODS, parse_methods
from polarbump_gl.gl.renderer import FILTERS, MAX_SIZE, Renderer

PROG = "render.py"
log = logging.getLogger("polarbump_gl")
# Subcommands live in their own modules, each with add_arguments(parser) and run(args) -> int.
SUBCOMMANDS = {
    "compare": ("polarbump_gl.tools.compare", "GL frames against the float64 NumPy reference"),
    "preview": ("polarbump_gl.tools.preview", "interactive window: orbit, switch methods, difference view"),
    "batch": ("polarbump_gl.tools.batch", "render many scenes, methods and turntables from one JSON list"),
    "bench": ("polarbump_gl.tools.bench.run", "speed against error: every method timed and checked against the reference"),
}


class Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (and still exit code 2)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


# -- option parsing --------------------------------------------------------------------
def vec3(text: str) -> np.ndarray:
    try:
        v = np.array([float(x) for x in text.split(",")])
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected x,y,z numbers, got {text!r}") from None
    if v.shape != (3,) or not np.isfinite(v).all():
        raise argparse.ArgumentTypeError(f"expected three finite numbers x,y,z, got {text!r}")
    return v


def rgb01(text: str) -> np.ndarray:
    """A colour r,g,b with each channel in 0..1 (sRGB, as the PNG stores it)."""
    v = vec3(text)
    if v.min() < 0 or v.max() > 1:
        raise argparse.ArgumentTypeError(f"each channel must be in 0..1, got {text!r}")
    return v


def size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WxH, e.g. 800x600, got {text!r}") from None
    if not (0 < w <= MAX_SIZE and 0 < h <= MAX_SIZE):
        raise argparse.ArgumentTypeError(f"size {w}x{h}: each side must be 1..{MAX_SIZE}")
    return w, h


def finite(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not np.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return v


def positive(text: str) -> float:
    v = finite(text)
    if not (np.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return v


def non_negative(text: str) -> float:
    v = finite(text)
    if not (np.isfinite(v) and v >= 0):
        raise argparse.ArgumentTypeError(f"expected a number >= 0, got {text!r}")
    return v


def add_scene_args(p: argparse.ArgumentParser, default_size="800x600") -> None:
    """Options shared by every subcommand that renders a scene."""
    g = p.add_argument_group("scene")
    src = g.add_mutually_exclusive_group()
    src.add_argument("--mesh", type=Path, help="GLB/glTF, OBJ (MTL norm, map_Bump, map_Kd) or PLY file "
                     "(default: the built-in default scene)")
    from polarbump_gl.builtin.scenes import BUILTIN
    src.add_argument("--scene", choices=list(BUILTIN), help="a built-in scene instead of --mesh")
    g.add_argument("--normal-map", type=Path, help="tangent-space normal map; overrides the material's")
    g.add_argument("--normal-scale", type=finite, default=1.0, help="scale of the map's xy (default 1)")
    g.add_argument("--normal-y", choices=("up", "down"), default="up",
                   help="green channel: up = OpenGL/glTF (default), down = DirectX")
    g.add_argument("--height-map", type=Path, help="greyscale height (bump) map, converted to a tangent-space "
                   "normal map; overrides the material's")
    g.add_argument("--bump-strength", type=finite, metavar="S", help="height-map slope: a 0 -> 1 step between "
                   "neighbouring texels is S texels tall (default 10; MTL -bm multiplies it)")
    c = p.add_argument_group("camera and light")
    c.add_argument("--size", type=size, default=size(default_size), metavar="WxH",
                   help=f"frame size (default {default_size})")
    c.add_argument("--eye", type=vec3, metavar="X,Y,Z", help="camera position (default: three-quarter view)")
    c.add_argument("--target", type=vec3, metavar="X,Y,Z", help="look-at point (default: bounds centre)")
    c.add_argument("--up", type=vec3, default=np.array([0.0, 1.0, 0.0]), metavar="X,Y,Z", help="(default 0,1,0)")
    c.add_argument("--fov", type=positive, help="vertical field of view in degrees (default 40)")
    c.add_argument("--light-dir", type=vec3, metavar="X,Y,Z", help="direction towards the light")
    c.add_argument("--light-intensity", type=non_negative, help="I_l (default 1)")
    c.add_argument("--ambient", type=non_negative, help="I_a (default 0.08)")
    m = p.add_argument_group("material")
    m.add_argument("--kd", type=non_negative, help="diffuse coefficient k_d")
    m.add_argument("--ks", type=non_negative, help="specular coefficient k_s")
    m.add_argument("--shininess", type=positive, help="Blinn-Phong exponent n")
    r = p.add_argument_group("OpenGL")
    r.add_argument("--backend", choices=BACKENDS, default="auto", help="auto tries EGL, then OSMesa")
    r.add_argument("--filter", choices=list(FILTERS), default="trilinear", help="normal-map filtering")
    r.add_argument("-v", "--verbose", action="store_true", help="print the GL renderer and version")


def scene_from_args(args):
    from polarbump_gl.formats.loader import scene_from_file
    from polarbump_gl.builtin.scenes import DEFAULT_MESH, builtin_scene

    height_map, bump = getattr(args, "height_map", None), getattr(args, "bump_strength", None)
    if args.scene:
        from polarbump_gl.formats.loader import override_normal_map
        scene = builtin_scene(args.scene)
        override = override_normal_map(args.normal_map, args.normal_scale, args.normal_y, height_map, bump)
        if override is not None:
            for mat in scene.materials:
                mat.normal_map = override
    else:
        path = args.mesh or DEFAULT_MESH
        scene = scene_from_file(path, args.normal_map, args.normal_scale, args.normal_y,
                                name=None if args.mesh else "default", height_map=height_map, bump_strength=bump)
    light, cam = scene.light, scene.camera
    for key in ("kd", "ks", "shininess"):
        if getattr(args, key) is not None:
            for mat in scene.materials:
                setattr(mat, key, getattr(args, key))
    try:
        scene.light = Light(args.light_dir if args.light_dir is not None else light.direction,
                            light.intensity if args.light_intensity is None else args.light_intensity,
                            light.ambient if args.ambient is None else args.ambient)
        if any(x is not None for x in (args.eye, args.target, args.fov)):
            fov = args.fov if args.fov is not None else cam.fov_y
            target = args.target if args.target is not None else cam.target
            if args.eye is not None:
                scene.camera = Camera(args.eye, target, args.up, fov)
            else:
                framed = Camera.framing(scene.mesh.positions, fov_y=fov)
                eye = framed.eye - framed.target + target if args.target is not None else framed.eye
                scene.camera = Camera(eye, target, args.up, fov)
        elif not np.allclose(args.up, cam.up):
            scene.camera = Camera(cam.eye, cam.target, args.up, cam.fov_y)
    except ValueError as err:
        raise InputError("camera/light options", str(err)) from None
    return scene


def make_renderer(args) -> Renderer:
    r = Renderer(backend=args.backend)
    if args.verbose:
        print(f"OpenGL {describe(r.ctx)}")
    return r


# -- the render command ----------------------------------------------------------------
def build_render_parser() -> argparse.ArgumentParser:
    epilog = "methods:\n" + "\n".join(f"  {m.name:<12} {m.summary}" for m in METHODS.values())
    epilog += "\n\nsubcommands (run `render.py NAME --help`):\n"
    epilog += "\n".join(f"  {name:<12} {desc}" for name, (_, desc) in SUBCOMMANDS.items())
    p = Parser(prog=PROG, description=__doc__, epilog=epilog,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--method", default="tbn,polar",
                   help="a method, a comma list, or `all` (default tbn,polar)")
    add_scene_args(p)
    o = p.add_argument_group("output")
    o.add_argument("-o", "--output", type=Path, help="PNG path; with several methods _METHOD is added "
                   "(default out/SCENE_METHOD.png)")
    o.add_argument("--save-float", type=Path, metavar="FILE.npy",
                   help="also save the linear float32 HxWx3 frame (background NaN)")
    o.add_argument("--background", type=rgb01, default=np.array([0.12, 0.12, 0.14]),
                   metavar="R,G,B", help="background colour, sRGB 0..1 (default 0.12,0.12,0.14)")
    o.add_argument("--turntable", type=int, metavar="N", help="N frames around the target (camera turned "
                   "about --up), named ..._000.png onwards, with a progress bar")
    return p


def output_path(base: Path | None, scene_name: str, method: str, many: bool, suffix=".png") -> Path:
    if base is None:
        return Path("out") / f"{scene_name}_{method}{suffix}"
    return base.with_name(f"{base.stem}_{method}{base.suffix or suffix}") if many else base


def guard_inputs(outputs: list[Path], inputs: list[Path]) -> None:
    """Never write over a file the user gave as input."""
    ins = {p.resolve() for p in inputs if p is not None and p.exists()}
    for out in outputs:
        if out.resolve() in ins:
            raise InputError(out, "refusing to overwrite an input file")


def run_render(args) -> int:
    from polarbump_gl.formats.image import heatmap, save_frame, save_png, to_srgb8

    methods = parse_methods(args.method)
    scene = scene_from_args(args)
    if args.turntable is not None:
        from polarbump_gl.tools.batch import render_turntable
        return render_turntable(args, scene, methods)
    many = len(methods) > 1
    pngs = [output_path(args.output, scene.name, m.name, many) for m in methods]
    floats = [output_path(args.save_float, scene.name, m.name, many, ".npy") if args.save_float else None
              for m in methods]
    guard_inputs(pngs + [f for f in floats if f], [args.mesh, args.normal_map, args.height_map])
    renderer = make_renderer(args)
    frames = {}
    for m, png, npy in zip(methods, pngs, floats):
        renderer.render(scene, m, args.size, args.filter)  # warm-up: compiles and uploads
        frame = renderer.render(scene, m, args.size, args.filter)
        frames[m.name] = frame
        save_frame(frame, png, npy, args.background)
        print(f"{m.name:<12} {frame.seconds * 1e3:8.2f} ms  {args.size[0]}x{args.size[1]}  -> {png}")
    if not any(f.mask.any() for f in frames.values()):
        log.warning("no pixel of %s is in view: the frames are background only (check --eye, --target, --fov)",
                    scene.name)
    elif many:
        ref_name = methods[0].name
        ref = frames[ref_name]
        for m in methods[1:]:
            f = frames[m.name]
            both = ref.mask & f.mask
            diff = np.abs(to_srgb8(f.color, f.mask).astype(int) - to_srgb8(ref.color, ref.mask).astype(int)).max(axis=2)
            d = diff[both]
            print(f"{m.name} vs {ref_name}: max {d.max()} levels, mean {d.mean():.3f} levels over {both.sum()} "
                  "covered pixels (8-bit sRGB)")
            path = (pngs[0].with_name(pngs[0].name.replace(f"_{ref_name}", "_diff")) if len(methods) == 2
                    else pngs[0].with_name(pngs[0].name.replace(f"_{ref_name}", f"_diff_{m.name}")))
            vmax = max(float(d.max()), 1.0)
            save_png(path, heatmap(np.where(both, diff, 0), both, vmax,
                                   f"|{m.name} - {ref_name}|, 8-bit sRGB levels", "levels"))
            print(f"{'':<12} difference heatmap -> {path}")
    return 0


# -- entry point -----------------------------------------------------------------------
def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    logging.basicConfig(format=f"{PROG}: warning: %(message)s", level=logging.WARNING)
    logging.getLogger("trimesh").setLevel(logging.ERROR)  # its fallbacks log tracebacks as warnings
    try:
        if argv and argv[0] in SUBCOMMANDS:
            module = importlib.import_module(SUBCOMMANDS[argv[0]][0])
            p = Parser(prog=f"{PROG} {argv[0]}", description=module.__doc__,
                                        formatter_class=argparse.RawDescriptionHelpFormatter)
            module.add_arguments(p)
            args = p.parse_args(argv[1:])
            return module.run(args)
        args = build_render_parser().parse_args(argv)
        return run_render(args)
    except PolarbumpError as err:
        print(f"{PROG}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
