"""The options every command shares: argument types, the scene options, the render command's parser.

A leaf of tools/: every command imports it, it imports no command.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from polarbump_gl.builtin.scenes import BUILTIN
from polarbump_gl.gl.context import BACKENDS
from polarbump_gl.gl.renderer import FILTERS, MAX_SIZE
from polarbump_gl.methods.registry import METHODS

PROG = "render.py"
RENDER_DOC = """render.py: render normal-mapped meshes headlessly with the polar or the TBN method.

    python render.py                         # default scene, both methods, into out/
    python render.py --mesh m.obj --method polar -o m.png
    python render.py SUBCOMMAND --help       # compare, and the others listed below
"""


class Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (and still exit code 2)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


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
    src.add_argument(
        "--mesh",
        type=Path,
        help="GLB/glTF, OBJ (MTL norm, map_Bump, map_Kd) or PLY file (default: the built-in default scene)",
    )
    src.add_argument("--scene", choices=list(BUILTIN), help="a built-in scene instead of --mesh")
    g.add_argument("--normal-map", type=Path, help="tangent-space normal map; overrides the material's")
    g.add_argument("--normal-scale", type=finite, default=1.0, help="scale of the map's xy (default 1)")
    g.add_argument(
        "--normal-y",
        choices=("up", "down"),
        default="up",
        help="green channel: up = OpenGL/glTF (default), down = DirectX",
    )
    g.add_argument(
        "--height-map",
        type=Path,
        help="greyscale height (bump) map, converted to a tangent-space normal map; overrides the material's",
    )
    g.add_argument(
        "--bump-strength",
        type=finite,
        metavar="S",
        help="height-map slope: a 0 -> 1 step between "
        "neighbouring texels is S texels tall (default 10; MTL -bm multiplies it)",
    )
    c = p.add_argument_group("camera and light")
    c.add_argument(
        "--size", type=size, default=size(default_size), metavar="WxH", help=f"frame size (default {default_size})"
    )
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
    r.add_argument(
        "--egl-device",
        type=int,
        metavar="N",
        help="EGL device index (default: $POLARBUMP_EGL_DEVICE, else the first hardware device; -v names it)",
    )
    r.add_argument("--filter", choices=list(FILTERS), default="trilinear", help="normal-map filtering")
    r.add_argument(
        "-v", "--verbose", action="store_true", help="print the GL renderer, driver, GL version and EGL device"
    )


def build_render_parser(subcommands: dict[str, str] | None = None) -> argparse.ArgumentParser:
    """The render command's parser; `subcommands` (name -> description) are listed in its epilog."""
    epilog = "methods:\n" + "\n".join(f"  {m.name:<12} {m.summary}" for m in METHODS.values())
    if subcommands:
        epilog += "\n\nsubcommands (run `render.py NAME --help`):\n"
        epilog += "\n".join(f"  {name:<12} {desc}" for name, desc in subcommands.items())
    p = Parser(prog=PROG, description=RENDER_DOC, epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--method", default="tbn,polar", help="a method, a comma list, or `all` (default tbn,polar)")
    add_scene_args(p)
    o = p.add_argument_group("output")
    o.add_argument(
        "-o",
        "--output",
        type=Path,
        help="PNG path; with several methods _METHOD is added (default out/SCENE_METHOD.png)",
    )
    o.add_argument(
        "--save-float", type=Path, metavar="FILE.npy", help="also save the linear float32 HxWx3 frame (background NaN)"
    )
    o.add_argument(
        "--background",
        type=rgb01,
        default=np.array([0.12, 0.12, 0.14]),
        metavar="R,G,B",
        help="background colour, sRGB 0..1 (default 0.12,0.12,0.14)",
    )
    o.add_argument(
        "--turntable",
        type=int,
        metavar="N",
        help="N frames around the target (camera turned about --up), named ..._000.png onwards, with a progress bar",
    )
    return p
