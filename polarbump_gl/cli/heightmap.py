"""python render.py heightmap HEIGHT.png NORMAL.png: bake a height map into a normal map."""

from __future__ import annotations

import argparse
from pathlib import Path

from polarbump_gl.cli.options import finite
from polarbump_gl.formats.maps.height import DEFAULT_STRENGTH, height_to_normal, load_height, save_normal_map
from polarbump_gl.formats.materials import warn_if_doubtful


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("height", type=Path, help="greyscale height map (8 or 16 bits; colour is averaged)")
    ap.add_argument("normal", type=Path, help="output PNG: t = (n + 1) / 2")
    ap.add_argument(
        "--strength",
        type=finite,
        default=DEFAULT_STRENGTH,
        help=f"a 0 -> 1 step between neighbouring texels is S texels tall (default {DEFAULT_STRENGTH:g})",
    )
    ap.add_argument(
        "--green",
        choices=("up", "down"),
        default="up",
        help="up = OpenGL/glTF/Blender (default), down = DirectX/Unreal",
    )
    ap.add_argument("--bits", type=int, choices=(8, 16), default=8)


def run(args: argparse.Namespace) -> int:
    n = height_to_normal(load_height(args.height, warn_if_doubtful), args.strength, y_up=args.green == "up")
    save_normal_map(n, args.normal, args.bits)
    print(f"wrote {args.normal} ({n.shape[1]}x{n.shape[0]}, {args.bits}-bit, green {args.green})")
    return 0
