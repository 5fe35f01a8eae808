"""Tell what is wrong with an asset's normal maps before an engine shows it.

    python render.py check ASSET [--normal-map MAP] [--normal-y up|down] [--json FILE] [--images DIR]

ASSET is anything --mesh takes. For each normal-mapped material: the green channel read off
the map (OpenGL or DirectX, from the curl of its slopes), the file's TANGENT against
MikkTSpace, a seam test, and texel health (docs/check.md). Prints a table; --json writes the
report (its schema: polarbump_gl/check/report.py REPORT); --images writes a picture per finding.
Exit code 0 when clean, 1 when any finding is a warning or worse, 2 on bad input.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from polarbump_gl.check import REPORT, check_asset
from polarbump_gl.cli.outputs import guard_inputs, output_folder
from polarbump_gl.formats.files import save_json
from polarbump_gl.formats.output.frame import save_png
from polarbump_gl.formats.schema import validate


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("asset", type=Path, help="the mesh file (.glb .gltf .obj .ply .off .stl)")
    ap.add_argument("--normal-map", type=Path, help="check this map instead of the materials' own")
    ap.add_argument(
        "--normal-y", choices=("up", "down"), default="up", help="the convention the map is drawn with (default up)"
    )
    ap.add_argument("--json", type=Path, metavar="FILE", help="also write the report as JSON")
    ap.add_argument("--images", type=Path, metavar="DIR", help="write a picture per finding into DIR")


def run(args: argparse.Namespace) -> int:
    if args.images:
        output_folder(args.images, create=False)
    inputs = [args.asset, args.normal_map]
    if args.json:
        guard_inputs([args.json], inputs)
    report = check_asset(args.asset, args.normal_map, args.normal_y)
    if args.images:
        folder = output_folder(args.images)
        for i, f in enumerate(report.findings):
            if f.picture is not None:
                path = folder / f"{i:02d}_{f.check}.png"
                guard_inputs([path], inputs)
                save_png(path, f.picture())
                f.image = str(path)
    print(report.table())
    if args.json:
        doc = validate(report.as_json(), REPORT, args.json)
        save_json(args.json, doc)
    return report.exit_code
