"""Where outputs go, and the guard that keeps them off the user's inputs.

-o (and --save-float, and a batch item's "output") names a file or a folder:
- a folder: one that exists, `.`, `..`, or any name ending in `/`: the outputs go into it
  as SCENE_METHOD.png, the names the default out/ folder gets;
- a file: the suffix (.png, or .npy for --save-float) is added when the name does not end in
  it (`-o frame` writes frame.png, `-o frame.v2` frame.v2.png); with several methods
  _METHOD goes before the suffix. Missing folders on the way are created.
Anything else (a file standing where a folder of the path should be, a name too long for the
file system, an input file) is a one-line error before anything is rendered.

Every subcommand's output folder (bench --out, compare -o, batch --out, preview --shots,
validate --images) goes through the same rule, formats/files.py `output_folder` (in the core,
so that lab/ can use it too); tests/test_inputs_outputs.py runs each against a file standing
where its folder should be.
"""

from __future__ import annotations

import os
from pathlib import Path

from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import check_name, file_in_the_way, is_input, output_folder, resolved

__all__ = ["guard_inputs", "is_folder", "output_folder", "output_path"]


def is_folder(base: Path) -> bool:
    return type(base).__name__ == "FolderPath" or base.name in ("", ".", "..") or os.path.isdir(base)


def output_path(base: Path | None, scene_name: str, method: str, many: bool, suffix=".png") -> Path:
    if base is None:
        return Path("out") / f"{scene_name}_{method}{suffix}"
    if is_folder(base):
        return check_name(Path(base) / f"{scene_name}_{method}{suffix}")
    if base.suffix.lower() != suffix:
        base = base.with_name(base.name + suffix)
    return check_name(base.with_name(f"{base.stem}_{method}{base.suffix}") if many else base)


def guard_inputs(outputs: list[Path], inputs: list[Path]) -> None:
    """Never write over a file the user gave as input, nor where no file can be written."""
    ins = {resolved(p) for p in inputs if p is not None and os.path.exists(p)}
    for out in outputs:
        check_name(out)
        if resolved(out) in ins or is_input(out):
            raise InputError(out, "refusing to overwrite an input file")
        if os.path.isdir(out):
            raise InputError(out, "is a folder; give a file name")
        blocker = file_in_the_way(out.parent)
        if blocker is not None:
            raise InputError(out, f"cannot write: {blocker} is a file, not a folder")
