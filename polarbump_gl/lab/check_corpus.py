"""The green-channel detector over a corpus of real normal maps, each as found and flipped:

    python -m polarbump_gl.lab.check_corpus docs/data/check_corpus.tsv DIR

The manifest (docs/data/check_corpus.tsv) names each map's repository, path, commit, licence
and declared convention; the maps themselves are not committed. DIR holds them as
DIR/OWNER+NAME/PATH (a clone's `git show COMMIT:PATH`); rows with repository "local" are read
from the checkout. Prints one line per map and the confusion matrix of docs/check.md.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

from polarbump_gl.check.green import judge
from polarbump_gl.formats.maps.decode import load_image

ROOT = Path(__file__).resolve().parents[2]


def evaluate(manifest: Path, folder: Path) -> list[tuple[str, str, str, float, str, float]]:
    """[(path, declared, verdict as found, ratio, verdict flipped, ratio)]."""
    out = []
    with open(manifest, newline="") as f:
        for row in csv.DictReader(f, delimiter="\t"):
            base = ROOT if row["repo"] == "local" else folder / row["repo"].replace("/", "+")
            t = load_image(base / row["path"])
            v = 2.0 * t[..., :3] - 1.0
            found = judge(v)
            v[..., 1] *= -1.0
            flipped = judge(v)
            out.append((row["path"], row["truth"], found.verdict, found.ratio, flipped.verdict, flipped.ratio))
    return out


def confusion(rows) -> dict[str, int]:
    counts = {"right": 0, "wrong": 0, "undecided": 0}
    other = {"opengl": "directx", "directx": "opengl"}
    for _, declared, found, _, flipped, _ in rows:
        for truth, got in ((declared, found), (other[declared], flipped)):
            counts["undecided" if got == "undecided" else ("right" if got == truth else "wrong")] += 1
    return counts


def main(argv: list[str]) -> int:
    rows = evaluate(Path(argv[0]), Path(argv[1]))
    for path, truth, found, r1, flipped, r2 in rows:
        print(f"{path}\t{truth}\t{found} {r1:.2f}\t{flipped} {r2:.2f}")
    c = confusion(rows)
    n = sum(c.values())
    print(f"{len(rows)} maps, {n} readings: " + ", ".join(f"{k} {v} ({100 * v / n:.1f} %)" for k, v in c.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
