"""The green-channel detector over a corpus of real normal maps, each as found and flipped:

    python -m polarbump_gl.lab.check_corpus docs/data/check_corpus.tsv DIR [--markdown]
    python -m polarbump_gl.lab.check_corpus docs/data/check_corpus.tsv DIR --extract GITDIRS

The manifest (docs/data/check_corpus.tsv) names each map's repository, path, commit, licence,
convention, where that comes from, and its set; the maps themselves are not committed. DIR
holds them as DIR/OWNER+NAME/PATH; rows with repository "local" are read from the checkout.
--extract first writes DIR from git directories GITDIRS/OWNER+NAME (a bare clone, or a folder
with one git directory inside), `git show COMMIT:PATH` for each row.

Prints one line per map (--markdown: docs/check.md's table) and the confusion matrices of
docs/check.md: over all maps, over each `set` (tuning: the maps the thresholds were set on;
held-out: read after, one change made then; held-out-2: collected and read once, after that
change) and over each kind of truth (known: declared by the map's maker, checked against its
height field or by eye; convention only: all we know is that the shipping project draws
OpenGL maps).
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
from pathlib import Path

from polarbump_gl.check.green import judge
from polarbump_gl.formats.maps.decode import load_image

ROOT = Path(__file__).resolve().parents[2]
OTHER = {"opengl": "directx", "directx": "opengl"}


def read_manifest(manifest: Path) -> list[dict]:
    with open(manifest, newline="") as f:
        return list(csv.DictReader(f, delimiter="\t"))


def _git_dir(root: Path) -> Path:
    if (root / "HEAD").is_file():
        return root
    inner = [p.parent for p in root.glob("*/HEAD")]
    if len(inner) != 1:
        raise SystemExit(f"{root}: not a git directory, nor a folder holding one")
    return inner[0]


def extract(rows: list[dict], gitdirs: Path, folder: Path) -> None:
    """DIR/OWNER+NAME/PATH for every row, from GITDIRS/OWNER+NAME at the row's commit."""
    for row in rows:
        if row["repo"] == "local":
            continue
        key = row["repo"].replace("/", "+")
        out = folder / key / row["path"]
        out.parent.mkdir(parents=True, exist_ok=True)
        blob = subprocess.run(
            ["git", f"--git-dir={_git_dir(gitdirs / key)}", "show", f"{row['commit']}:{row['path']}"],
            capture_output=True,
            check=True,
        ).stdout
        out.write_bytes(blob)


def evaluate(rows: list[dict], folder: Path) -> list[dict]:
    """Each row with its readings: found and flipped (verdict, ratio), and its kind of truth."""
    out = []
    for row in rows:
        base = ROOT if row["repo"] == "local" else folder / row["repo"].replace("/", "+")
        v = 2.0 * load_image(base / row["path"])[..., :3] - 1.0
        found = judge(v)
        v[..., 1] *= -1.0
        flipped = judge(v)
        kind = "convention only" if row["truth_from"].startswith("the shipping project") else "known"
        out.append(row | {"found": found, "flipped": flipped, "kind": kind})
    return out


def confusion(rows: list[dict]) -> dict[str, int]:
    counts = {"right": 0, "wrong": 0, "undecided": 0}
    for r in rows:
        for truth, got in ((r["truth"], r["found"].verdict), (OTHER[r["truth"]], r["flipped"].verdict)):
            counts["undecided" if got == "undecided" else ("right" if got == truth else "wrong")] += 1
    return counts


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="python -m polarbump_gl.lab.check_corpus", description=__doc__.split("\n\n")[0])
    ap.add_argument("manifest", type=Path)
    ap.add_argument("folder", type=Path, help="the maps, as DIR/OWNER+NAME/PATH")
    ap.add_argument("--markdown", action="store_true", help="docs/check.md's table instead of one tab line per map")
    ap.add_argument("--extract", type=Path, metavar="GITDIRS", help="write DIR from these git directories first")
    args = ap.parse_args(argv)
    rows = read_manifest(args.manifest)
    if args.extract is not None:
        extract(rows, args.extract, args.folder)
    read = evaluate(rows, args.folder)
    if args.markdown:
        print("| map | repository | truth | set | as found (ratio) | flipped (ratio) |")
        print("| --- | --- | --- | --- | --- | --- |")
    for r in read:
        f, g = r["found"], r["flipped"]
        if args.markdown:
            print(
                f"| {Path(r['path']).name} | {r['repo']} | {r['truth']} ({r['kind']}) | {r['set']} "
                f"| {f.verdict} {f.ratio:.2f} | {g.verdict} {g.ratio:.2f} |"
            )
        else:
            print(
                f"{r['path']}\t{r['truth']} ({r['kind']}, {r['set']})\t{f.verdict} {f.ratio:.2f}\t{g.verdict} {g.ratio:.2f}"
            )
    groups = [("all", read)]
    groups += [(f"set {s}", [r for r in read if r["set"] == s]) for s in dict.fromkeys(r["set"] for r in read)]
    groups += [(f"truth {k}", [r for r in read if r["kind"] == k]) for k in ("known", "convention only")]
    for name, group in groups:
        c = confusion(group)
        n = sum(c.values())
        figures = ", ".join(f"{k} {v} ({100 * v / max(n, 1):.1f} %)" for k, v in c.items())
        print(f"{name}: {len(group)} maps, {n} readings: {figures}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
