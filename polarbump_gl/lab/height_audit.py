"""The corpus's declared conventions against the height maps shipped beside them:

    python -m polarbump_gl.lab.height_audit docs/data/check_corpus.tsv GITDIRS

Poly Haven and ambientCG sets ship a displacement map baked from the same scan as the normal map.
A map that belongs with its set follows the height's slopes: x with -dh/du and y with -dh/dv read
as OpenGL (v up; -dh/dv read as DirectX). For every row whose name declares its convention and
whose repository holds such a height map (same folder and asset name, `_disp`/`Displacement`),
this prints the two correlations and what they say:

- "agrees": the map follows the height (r of x >= MIN_R) and y's sign is the declared convention;
- "contradicts": it follows the height and y's sign is the other convention;
- "unrelated": x does not follow the height, so the file is not the map of the set its name
  claims and the name declares nothing about it (the corpus marks such a row "doubtful");
- "constant": the height map holds no relief.

No green-channel detector is involved: this checks the labels the detector is scored against.
"""

from __future__ import annotations

import argparse
import io
import posixpath
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

from polarbump_gl.check.smoothing import pearson
from polarbump_gl.lab.check_corpus import _git_dir, _show, read_manifest

# r of x with -dh/du from which the map belongs with its height: correct sets read 0.25 to 0.99
# (JPEG, a blurred height), a map of another asset -0.03.
MIN_R = 0.2
# A height map whose texels vary by less than this (of full scale) is constant: Metal049A's 2K
# displacement spans 126 to 129 of 255, standard deviation 0.006 levels.
FLAT_STD = 0.5 / 255.0
_NAMED = re.compile(r"(_nor_(gl|dx)|_Normal(GL|DX)).*$")
_HEIGHT = re.compile(r"(disp|displacement|height)", re.I)


def companion_path(files: list[str], path: str, kind: re.Pattern) -> str | None:
    """The set's map of `kind` (a pattern of its file name) beside the normal map `path`: same asset
    name, same folder where there is one."""
    stem = _NAMED.sub("", Path(path).name)
    found = [
        f
        for f in files
        if kind.search(Path(f).name)
        and Path(f).name.startswith(stem)
        and f.lower().endswith((".png", ".jpg", ".jpeg", ".webp"))
    ]
    same = [f for f in found if posixpath.dirname(f) == posixpath.dirname(path)]
    return (same or found or [None])[0]


def named_rows(manifest: Path, gitdirs: Path, kind: re.Pattern):
    """(row, the normal map's stored vectors (H, W, 3) = 2t - 1, the companion's path, its bytes) for
    every row whose name declares its convention (or is doubtful) and whose repository stores a
    companion map of `kind` beside it (companion_path)."""
    listing: dict[tuple[str, str], list[str]] = {}
    for row in read_manifest(manifest):
        if not row["truth_from"].startswith(("declared: Poly Haven", "declared: ambientCG", "doubtful:")):
            continue
        gitdir = _git_dir(gitdirs / row["repo"].replace("/", "+"))
        key = (row["repo"], row["commit"])
        if key not in listing:
            out = subprocess.run(
                ["git", f"--git-dir={gitdir}", "ls-tree", "-r", "--name-only", row["commit"]],
                capture_output=True,
                text=True,
                check=True,
            ).stdout
            listing[key] = out.splitlines()
        companion = companion_path(listing[key], row["path"], kind)
        if companion is None:
            continue
        try:
            raw = _show(gitdir, row["commit"], companion)
        except subprocess.CalledProcessError:
            continue  # named in the tree but not stored (LFS, a submodule)
        stored = np.asarray(Image.open(io.BytesIO(_show(gitdir, row["commit"], row["path"]))).convert("RGB"))
        yield row, stored.astype(np.float64) / 255.0 * 2.0 - 1.0, companion, raw


def _gray(raw: bytes, shape: tuple[int, int]) -> np.ndarray:
    im = Image.open(io.BytesIO(raw))
    a = np.asarray(im, dtype=np.float64) if im.mode.startswith("I") else np.asarray(im.convert("L"), np.float64)
    if a.shape != shape:
        a = np.asarray(Image.fromarray(a.astype(np.float32), mode="F").resize(shape[::-1], Image.BILINEAR), np.float64)
    return a


def against_height(vectors: np.ndarray, height: np.ndarray) -> tuple[float, float]:
    """(r of x with -dh/du, r of y with -dh/dv as OpenGL reads it) for stored vectors (H, W, 3) = 2t - 1
    and a height (H, W), rows running down (v up = -row), central differences wrapped (tiling sets)."""
    dh_du = (np.roll(height, -1, 1) - np.roll(height, 1, 1)) / 2
    dh_drow = (np.roll(height, -1, 0) - np.roll(height, 1, 0)) / 2
    nan = float("nan")  # a constant height (or channel) says nothing: r is undefined
    return pearson(vectors[..., 0], -dh_du, nan), pearson(vectors[..., 1], dh_drow, nan)


def verdict(r_x: float, r_y: float, truth: str, height_std: float) -> str:
    if height_std < FLAT_STD or not np.isfinite(r_x):
        return "constant"
    if r_x < MIN_R:
        return "unrelated"
    return "agrees" if ("opengl" if r_y > 0 else "directx") == truth else "contradicts"


def audit_main(argv: list[str], prog: str, doc: str, kinds, read) -> int:
    """An audit's command line: for each companion kind of `kinds` (pattern, tag) in turn, every named
    row that has one and no earlier kind's, `read(row, vectors, companion path, its bytes, tag)` giving
    (verdict, the line's figures); one line a row, then the tally of the verdicts."""
    ap = argparse.ArgumentParser(prog=prog, description=doc.split("\n\n")[0])
    ap.add_argument("manifest", type=Path)
    ap.add_argument("gitdirs", type=Path, help="git directories GITDIRS/OWNER+NAME, as check_corpus --extract takes")
    args = ap.parse_args(argv)
    tally: dict[str, int] = {}
    seen = set()
    for kind, tag in kinds:
        for row, vectors, path, raw in named_rows(args.manifest, args.gitdirs, kind):
            if (row["repo"], row["path"]) not in seen:
                seen.add((row["repo"], row["path"]))
                said, figures = read(row, vectors, path, raw, tag)
                tally[said] = tally.get(said, 0) + 1
                print(f"{row['path']}\t{row['truth']}\t{path}\t{figures}\t{said.split()[-1]}")
    print("  " + ", ".join(f"{k} {v}" for k, v in sorted(tally.items())))
    return 0


def _read(row: dict, vectors: np.ndarray, path: str, raw: bytes, tag: str) -> tuple[str, str]:
    h = _gray(raw, vectors.shape[:2])
    r_x, r_y = against_height(vectors, h)
    said = verdict(r_x, r_y, row["truth"], float(h.std()) / (65535.0 if h.max() > 255 else 255.0))
    return said, f"r_x {r_x:+.2f}\tr_y {r_y:+.2f}"


def main(argv: list[str]) -> int:
    return audit_main(argv, "python -m polarbump_gl.lab.height_audit", __doc__, [(_HEIGHT, "")], _read)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
