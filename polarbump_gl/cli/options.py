"""The options every command shares: argument types, the scene options, the render command's parser.

A leaf of cli/: every command imports it, it imports no command.
"""

from __future__ import annotations

import argparse
import os
import re
from pathlib import Path

import numpy as np

from polarbump_gl.builtin.scenes import BUILTIN
from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import check_name
from polarbump_gl.formats.loader import mesh_formats
from polarbump_gl.formats.obj.mtl import BUMP_KINDS
from polarbump_gl.gl.context import BACKENDS
from polarbump_gl.gl.renderer import FILTERS, MAX_SIZE, SAMPLE_COUNTS
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.scene.light import LIGHT_SYNTAX, MAX_LIGHTS
from polarbump_gl.shading.registry import CHOICES as SHADING_CHOICES

PROG = "render.py"
RENDER_DOC = """render.py: render normal-mapped meshes headlessly with the polar or the TBN method.

    python render.py                         # default scene, both methods, into out/
    python render.py --mesh m.obj --method polar -o m.png
    python render.py SUBCOMMAND --help       # compare, and the others listed below
"""


# A value that starts with '-' is an option to argparse unless it looks like a negative number;
# this also counts comma lists (--eye -2,1,3) and exponents (--normal-scale -1e-3).
_NUMBER = r"-?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
NEGATIVE_VALUE = re.compile(rf"^-(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?:,\s*{_NUMBER})*$")
FLOAT32_MAX = 3.4028234e38  # option values reach the GPU as float32


class Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (and still exit code 2), and a negative number
    or X,Y,Z list (-2,1,3) is a value, not an option."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_VALUE

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def vec3(text: str) -> np.ndarray:
    try:
        v = np.array([float(x) for x in text.split(",")])
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected x,y,z numbers, got {text!r}") from None
    if v.shape != (3,) or not np.isfinite(v).all() or np.abs(v).max() > FLOAT32_MAX:
        raise argparse.ArgumentTypeError(f"expected three finite numbers x,y,z, got {text!r}")
    return v


def rgb01(text: str) -> np.ndarray:
    """A colour r,g,b with each channel in 0..1 (sRGB, as the PNG stores it)."""
    v = vec3(text)
    if v.min() < 0 or v.max() > 1:
        raise argparse.ArgumentTypeError(f"each channel must be in 0..1, got {text!r}")
    return v


# MSAA samples of a written frame by default: chosen from its measured cost (docs/benchmark.md,
# "Anti-aliasing")
DEFAULT_SAMPLES = 1


def background(text: str) -> np.ndarray | None:
    """--background: an sRGB colour r,g,b, or `none` (RGBA PNGs, coverage as alpha)."""
    return None if text.strip().lower() == "none" else rgb01(text)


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
    if not np.isfinite(v) or abs(v) > FLOAT32_MAX:
        raise argparse.ArgumentTypeError(f"expected a finite number (float32: at most {FLOAT32_MAX:.4g}), got {text!r}")
    return v


class FolderPath(type(Path())):
    """An output path written with a trailing slash: a folder, whether it exists yet or not."""


def out_path(text: str) -> Path:
    """An output path: a file name, or a folder (an existing one, `.`, or one ending in /)."""
    if not text:
        raise argparse.ArgumentTypeError("expected a file or folder name, got ''")
    try:
        check_name(text)
    except InputError as err:
        raise argparse.ArgumentTypeError(err.problem) from None
    return FolderPath(text) if text.endswith(("/", os.sep)) else Path(text)


def positive(text: str) -> float:
    v = finite(text)
    if not (np.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return v


def fov(text: str) -> float:
    v = finite(text)
    if not 0.01 <= v <= 179.0:
        raise argparse.ArgumentTypeError(f"expected a field of view from 0.01 to 179 degrees, got {text!r}")
    return v


def non_negative(text: str) -> float:
    v = finite(text)
    if not (np.isfinite(v) and v >= 0):
        raise argparse.ArgumentTypeError(f"expected a number >= 0, got {text!r}")
    return v


def add_scene_args(
    p: argparse.ArgumentParser, default_size="800x600", default_filter="trilinear", own_context=True
) -> None:
    """Options shared by every subcommand that renders a scene; with own_context False (the
    preview, whose window brings its context) no --backend or --egl-device."""
    g = p.add_argument_group("scene")
    src = g.add_mutually_exclusive_group()
    src.add_argument(
        "--mesh",
        type=Path,
        help=f"mesh file: {mesh_formats()}; an OBJ's MTL gives norm, map_Bump, map_Kd "
        "(default: the built-in default scene)",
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
        "--bump-kind",
        choices=BUMP_KINDS,
        help="what an MTL map_Bump/bump image holds: a height map, a normal map, or auto "
        "(the default: grey is height, a clear normal map is one, anything else height, with a warning)",
    )
    g.add_argument(
        "--smooth-normals",
        action="store_true",
        help="an OBJ without vn: smooth every face by position (default: by its `s` smoothing groups; "
        "faces in none are flat, as OBJ defines)",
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
    c.add_argument("--fov", type=fov, help="vertical field of view in degrees (default 40)")
    c.add_argument(
        "--light-dir",
        type=vec3,
        metavar="X,Y,Z",
        help="direction towards the light: one directional light (replaces a file's lights and --light)",
    )
    c.add_argument(
        "--light",
        action="append",
        metavar="SPEC",
        help=f"a punctual light, repeatable, at most {MAX_LIGHTS} (replaces a file's KHR_lights_punctual): "
        + LIGHT_SYNTAX.replace("%", "%%"),
    )
    c.add_argument(
        "--shading",
        choices=SHADING_CHOICES,
        default="auto",
        help="shading model: blinn-phong (the paper's), pbr (glTF 2.0 metallic-roughness), or auto "
        "(the default: pbr for glTF files, blinn-phong for OBJ/MTL, PLY, OFF, STL and the built-in scenes)",
    )
    c.add_argument("--light-intensity", type=non_negative, help="I_l (default 1)")
    c.add_argument(
        "--ambient",
        type=non_negative,
        help="I_a, the constant ambient light (default 0.08): Blinn-Phong adds I_a C, pbr I_a C times the occlusion map",
    )
    m = p.add_argument_group("material")
    m.add_argument("--kd", type=non_negative, help="diffuse coefficient k_d")
    m.add_argument("--ks", type=non_negative, help="specular coefficient k_s")
    m.add_argument("--shininess", type=positive, help="Blinn-Phong exponent n")
    r = p.add_argument_group("OpenGL")
    if own_context:
        r.add_argument("--backend", choices=BACKENDS, default="auto", help="auto tries EGL, then OSMesa")
        r.add_argument(
            "--egl-device",
            type=int,
            metavar="N",
            help="EGL device index (default: $POLARBUMP_EGL_DEVICE, else the first hardware device; -v names it)",
        )
    r.add_argument(
        "--filter",
        choices=list(FILTERS),
        default=default_filter,
        help=f"normal-map filtering (default {default_filter})",
    )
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
        type=out_path,
        help="PNG path (.png is added when the name lacks it); with several methods _METHOD is added; "
        "a folder (existing, `.`, or ending in /) gets SCENE_METHOD.png (default out/SCENE_METHOD.png)",
    )
    o.add_argument(
        "--save-float",
        type=out_path,
        metavar="FILE.npy",
        help="also save the linear float32 HxWx3 frame (background NaN); named as -o is, with .npy",
    )
    o.add_argument(
        "--background",
        type=background,
        default=np.array([0.12, 0.12, 0.14]),
        metavar="R,G,B|none",
        help="background colour, sRGB 0..1 (default 0.12,0.12,0.14); none: RGBA PNGs with coverage as alpha",
    )
    o.add_argument(
        "--samples",
        type=int,
        choices=SAMPLE_COUNTS,
        default=DEFAULT_SAMPLES,
        metavar="N",
        help=f"MSAA samples per pixel for the written frames, 1, 2, 4 or 8 (default {DEFAULT_SAMPLES}; "
        "the GL may allow fewer: llvmpipe 4); compare, bench and the tests take one sample",
    )
    o.add_argument(
        "--time",
        action="store_true",
        help="print each method's steady frame time (a warm-up frame is drawn first); "
        "without it the printed time is the first frame's, compile and upload included",
    )
    o.add_argument(
        "--turntable",
        type=int,
        metavar="N",
        help="N frames around the target (camera turned about --up), named ..._000.png onwards, with a progress bar",
    )
    return p
