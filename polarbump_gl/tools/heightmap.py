"""python -m polarbump_gl.tools.heightmap HEIGHT.png NORMAL.png: bake a height map into a normal map."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.formats.heightmap import DEFAULT_STRENGTH, height_to_normal, load_height, save_normal_map
from polarbump_gl.tools.entry import run_entry
from polarbump_gl.tools.options import Parser, finite

PROG = "python -m polarbump_gl.tools.heightmap"


def _run(argv: list[str]) -> int:
    ap = Parser(prog=PROG, description=__doc__)  # a usage error is one line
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
    args = ap.parse_args(argv)
    n = height_to_normal(load_height(args.height), args.strength, y_up=args.green == "up")
    save_normal_map(n, args.normal, args.bits)
    print(f"wrote {args.normal} ({n.shape[1]}x{n.shape[0]}, {args.bits}-bit, green {args.green})")
    return 0


def main(argv=None) -> int:
    return run_entry(PROG, _run, argv)


if __name__ == "__main__":
    raise SystemExit(main())
