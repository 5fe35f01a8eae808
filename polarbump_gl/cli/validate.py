"""The normal-tangent validation: does a normal-mapped quad shade like the real hemisphere?

    python render.py validate [--size 640x170] [--method all] [--images DIR]
    python render.py validate --mirror-model [PATH/NormalTangentMirrorTest.gltf]

Prints the Markdown table of docs/conventions.md (lab/validation.py measures it); --images also
writes DIR/validation_METHOD.png. --mirror-model adds Khronos' NormalTangentMirrorTest, checked
as its author meant (lab/mirror_model.py): with the file's tangents and with generated ones.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from polarbump_gl.cli.options import size
from polarbump_gl.cli.outputs import output_folder
from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.lab import mirror_model
from polarbump_gl.lab.validation import measure, table, write_images
from polarbump_gl.methods.registry import parse_methods


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--size", type=size, default=(640, 170), metavar="WxH")
    ap.add_argument("--method", default="all", help="a method, a comma list, or all (default)")
    ap.add_argument("--images", type=Path, metavar="DIR", help="also write DIR/validation_METHOD.png")
    ap.add_argument(
        "--mirror-model",
        nargs="?",
        type=Path,
        const=mirror_model.CHECKOUT_COPY,
        metavar="GLTF",
        help="also check Khronos' NormalTangentMirrorTest (default: the checkout's assets/third_party/ copy)",
    )


def run(args: argparse.Namespace) -> int:
    if args.images:
        output_folder(args.images, create=False)
    methods = parse_methods(args.method)
    if args.mirror_model is not None:
        mirror_model.check(args.mirror_model)
    renderer = Renderer()
    print(table(measure(renderer, methods, args.size)))
    if args.mirror_model is not None:
        for file_tangents, label in ((True, "the file's TANGENT"), (False, "generated MikkTSpace tangents")):
            print()
            figures = mirror_model.measure(renderer, methods, args.mirror_model, file_tangents)
            print(mirror_model.table(figures, label))
    if args.images:
        for path in write_images(renderer, methods, args.size, args.images):
            print(f"wrote {path}")
    return 0
