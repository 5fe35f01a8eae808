"""The green-channel detector over a corpus of real normal maps, each as found and flipped:

    python -m polarbump_gl.lab.check_corpus docs/data/check_corpus.tsv DIR [--markdown]

The manifest (docs/data/check_corpus.tsv) names each map's repository, path, commit, licence
and declared convention; the maps themselves are not committed. DIR holds them as
DIR/OWNER+NAME/PATH (a clone's `git show COMMIT:PATH`); rows with repository "local" are read
from the checkout. Prints one line per map and the confusion matrices of docs/check.md: over
all maps, over each `set` (tuning: the maps the thresholds were set on; held-out: read after, one
change made then; held-out-2: collected and read once, after that change) and over each kind of truth (known: declared by the map's maker, checked against its height
field or by eye; convention only: all we know is that the shipping project draws OpenGL maps).
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

from polarbump_gl.check.green import judge
from polarbump_gl.formats.maps.decode import load_image

ROOT = Path(__file__).resolve().parents[2]


REPOS: dict[str, str] = {}  # path -> repository, as evaluate read them


def evaluate(manifest: Path, folder: Path) -> list[tuple[str, str, str, float, str, float, str, str]]:
    """[(path, truth, verdict as found, ratio, verdict flipped, ratio, set, kind of truth)]."""
    out = []
    with open(manifest, newline="") as f:
        for row in csv.DictReader(f, delimiter="\t"):
            base = ROOT if row["repo"] == "local" else folder / row["repo"].replace("/", "+")
            t = load_image(base / row["path"])
            v = 2.0 * t[..., :3] - 1.0
            found = judge(v)
            v[..., 1] *= -1.0
            flipped = judge(v)
            REPOS[row["path"]] = row["repo"]
            kind = "convention only" if row["truth_from"].startswith("the shipping project") else "known"
            out.append(
                (
                    row["path"],
                    row["truth"],
                    found.verdict,
                    found.ratio,
                    flipped.verdict,
                    flipped.ratio,
                    row["set"],
                    kind,
                )
            )
    return out


def confusion(rows) -> dict[str, int]:
    counts = {"right": 0, "wrong": 0, "undecided": 0}
    other = {"opengl": "directx", "directx": "opengl"}
    for _, declared, found, _, flipped, _, _, _ in rows:
        for truth, got in ((declared, found), (other[declared], flipped)):
            counts["undecided" if got == "undecided" else ("right" if got == truth else "wrong")] += 1
    return counts


def main(argv: list[str]) -> int:
    rows = evaluate(Path(argv[0]), Path(argv[1]))
    if "--markdown" in argv:  # docs/check.md's table
        print("| map | repository | truth | set | as found (ratio) | flipped (ratio) |")
        print("| --- | --- | --- | --- | --- | --- |")
    for path, truth, found, r1, flipped, r2, part, kind in rows:
        if "--markdown" in argv:
            repo = REPOS.get(path, "")
            print(f"| {Path(path).name} | {repo} | {truth} ({kind}) | {part} | {found} {r1:.2f} | {flipped} {r2:.2f} |")
        else:
            print(f"{path}\t{truth} ({kind}, {part})\t{found} {r1:.2f}\t{flipped} {r2:.2f}")
    groups = [("all", rows)]
    groups += [(f"set {s}", [r for r in rows if r[6] == s]) for s in dict.fromkeys(r[6] for r in rows)]
    groups += [(f"truth {k}", [r for r in rows if r[7] == k]) for k in ("known", "convention only")]
    for name, group in groups:
        c = confusion(group)
        n = sum(c.values())
        figures = ", ".join(f"{k} {v} ({100 * v / max(n, 1):.1f} %)" for k, v in c.items())
        print(f"{name}: {len(group)} maps, {n} readings: {figures}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
