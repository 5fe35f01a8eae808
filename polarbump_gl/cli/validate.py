"""The normal-tangent validation: does a normal-mapped quad shade like the real hemisphere?

    python render.py validate [--size 640x170] [--method all] [--images DIR]

Prints the Markdown table of docs/conventions.md (lab/validation.py measures it); --images also
writes DIR/validation_METHOD.png.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from polarbump_gl.cli.options import size
from polarbump_gl.cli.outputs import output_folder
from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.lab.validation import measure, table, write_images
from polarbump_gl.methods.registry import parse_methods


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--size", type=size, default=(640, 170), metavar="WxH")
    ap.add_argument("--method", default="all", help="a method, a comma list, or all (default)")
    ap.add_argument("--images", type=Path, metavar="DIR", help="also write DIR/validation_METHOD.png")


def run(args: argparse.Namespace) -> int:
    if args.images:
        output_folder(args.images, create=False)
    renderer = Renderer()
    methods = parse_methods(args.method)
    print(table(measure(renderer, methods, args.size)))
    if args.images:
        for path in write_images(renderer, methods, args.size, args.images):
            print(f"wrote {path}")
    return 0
