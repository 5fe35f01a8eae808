"""The green-channel detector over a corpus of real normal maps, each as found and flipped,
alone and on the mesh that draws it:

    python -m polarbump_gl.lab.check_corpus docs/data/check_corpus.tsv DIR [--markdown] [--material-checks]
    python -m polarbump_gl.lab.check_corpus docs/data/check_corpus.tsv DIR --extract GITDIRS

The manifest (docs/data/check_corpus.tsv) names each map's repository, path, commit, licence,
convention, where that comes from, its set, and its mesh where the repository has one
(GLTF#MATERIAL[|MATERIAL...]: the materials drawn with the map; a path that is a GLB names its
material's embedded map); the maps themselves are not committed. DIR holds them as
DIR/OWNER+NAME/PATH; rows with repository "local" are read from the checkout. --extract first
writes DIR from git directories GITDIRS/OWNER+NAME (a bare clone, or a folder with one git
directory inside), `git show COMMIT:PATH` for each row's map, glTF and buffers.

Prints one line per map (--markdown: docs/check.md's table) and the confusion matrices of
docs/check.md, of the maps alone and as `render.py check` reads them (over the texels their
mesh covers): over all maps, over each `set` (tuning: the maps the thresholds were set on;
held-out: read after, one change made then; held-out-2 to -6: collected blind and read once,
in that order) and over each kind of truth (known: declared by the map's maker, checked
against its height field or by eye; convention only: all we know is that the shipping project
draws OpenGL maps; doubtful: a declaration its own set contradicts, lab/height_audit.py); then
how often the mesh's smoothing (check/smoothing.py) decides on its own,
and how often right. A verdict the smoothing gave where the curl could not is marked
"(smoothing)". --material-checks adds every check of `render.py check` on each row's
materials: the false alarms on correct models.
"""

from __future__ import annotations

import argparse
import csv
import json
import logging
import posixpath
import subprocess
import sys
from pathlib import Path

import numpy as np

from polarbump_gl.check.asset import check_mesh_material, covered_cells, green_on_mesh, read_map, sub_mesh
from polarbump_gl.check.green import GreenVerdict, judge
from polarbump_gl.formats.loader import load_mesh_file
from polarbump_gl.scene.mikktspace import corner_tangents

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


def _show(gitdir: Path, commit: str, path: str) -> bytes:
    return subprocess.run(
        ["git", f"--git-dir={gitdir}", "show", f"{commit}:{path}"], capture_output=True, check=True
    ).stdout


def _mesh_files(gitdir: Path, commit: str, gltf: str) -> list[str]:
    """The glTF and the buffers it names (its images are not needed: the row names the map); a
    GLB holds its own."""
    if gltf.lower().endswith(".glb"):
        return [gltf]
    doc = json.loads(_show(gitdir, commit, gltf))
    base = posixpath.dirname(gltf)
    bufs = [b["uri"] for b in doc.get("buffers", []) if "uri" in b and not b["uri"].startswith("data:")]
    return [gltf] + [posixpath.normpath(posixpath.join(base, u)) for u in bufs]


def extract(rows: list[dict], gitdirs: Path, folder: Path) -> None:
    """DIR/OWNER+NAME/PATH for every row (and its mesh's glTF and buffers), from GITDIRS/OWNER+NAME
    at the row's commit."""
    for row in rows:
        if row["repo"] == "local":
            continue
        key = row["repo"].replace("/", "+")
        gitdir = _git_dir(gitdirs / key)
        paths = [row["path"]]
        if row.get("mesh"):
            paths += _mesh_files(gitdir, row["commit"], row["mesh"].split("#")[0])
        for path in dict.fromkeys(paths):
            out = folder / key / path
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_bytes(_show(gitdir, row["commit"], path))


def _materials(base: Path, mesh: str):
    """(mesh file, {material index: its faces}) of a row's mesh: GLTF#MATERIAL[|MATERIAL...]."""
    gltf, names = mesh.split("#")
    log = logging.getLogger("polarbump_gl")
    level = log.level
    log.setLevel(logging.ERROR)  # the row's map stands in for the glTF's images, which are not extracted
    try:
        mf = load_mesh_file(base / gltf)
    finally:
        log.setLevel(level)
    wanted = names.split("|")
    ids = [i for i, m in enumerate(mf.materials) if m.name in wanted]
    if len(ids) != len(wanted):
        raise SystemExit(f"{base / gltf}: no material named {names!r}")
    fm = mf.mesh.material_ids()
    return mf, {i: np.flatnonzero(fm == i) for i in ids}


def _row_inputs(row: dict, base: Path):
    """(the row's normal map as render.py check reads one, a MapSource; (mesh file, {material:
    faces}) or None): the map is the file at its path or, where the path is a GLB, its named
    material's embedded normal image. The mesh is loaded once."""
    meshed = _materials(base, row["mesh"]) if row.get("mesh") else None
    if not row["path"].lower().endswith(".glb"):
        return read_map(base / row["path"], Path(row["path"]).name), meshed
    if meshed is None:
        raise SystemExit(f"{base / row['path']}: a GLB row names the material whose map it reads, in its mesh column")
    mf, faces = meshed
    image = mf.materials[next(iter(faces))].normal_map
    if image is None:
        raise SystemExit(f"{base / row['path']}: material {row['mesh'].split('#')[1]!r} has no normal map")
    return read_map(image, f"{Path(row['path']).name} (embedded normal map)"), meshed


def _base(row: dict, folder: Path) -> Path:
    return ROOT if row["repo"] == "local" else folder / row["repo"].replace("/", "+")


def material_checks(row: dict, folder: Path) -> list:
    """Every finding at warning or above that `render.py check` gives the row's materials on its
    mesh, with the row's map (as --normal-map gives it: the glTF's images are not extracted)."""
    src, meshed = _row_inputs(row, _base(row, folder))
    assert meshed is not None
    mf, faces = meshed
    every = np.concatenate(list(faces.values()))  # the row lists every material drawn with its map
    cells = covered_cells(sub_mesh(mf.mesh, every), src.texels.shape[:2])
    found = []
    for i, f in faces.items():
        checked = check_mesh_material(mf, i, f, src, True, "up", cells)[2]
        found += [x for x in checked if x.severity in ("warning", "error")]
    return found


KINDS = ("known", "convention only", "doubtful")


def _kind(truth_from: str) -> str:
    """Known (declared, checked against a height field or by eye), convention only (the shipping
    project draws OpenGL maps) or doubtful (a declaration that the file's own set contradicts:
    python -m polarbump_gl.lab.height_audit)."""
    if truth_from.startswith("the shipping project"):
        return "convention only"
    return "doubtful" if truth_from.startswith("doubtful:") else "known"


def evaluate(rows: list[dict], folder: Path) -> list[dict]:
    """Each row with its readings: found and flipped (verdict, ratio), of the map alone and, where
    the row names its mesh, on the mesh as `render.py check` reads it (over the texels the named
    materials' UV triangles cover; else the map alone again), and its kind of truth."""
    out = []
    for row in rows:
        src, meshed = _row_inputs(row, _base(row, folder))
        v = 2.0 * src.texels[..., :3] - 1.0
        flip = v * np.array([1.0, -1.0, 1.0])
        found, flipped = judge(v), judge(flip)
        on_mesh, smooth = (found, flipped), None
        if meshed is not None:
            mf, faces = meshed
            part = sub_mesh(mf.mesh, np.concatenate(list(faces.values())))
            cells = covered_cells(part, v.shape[:2])
            ct = corner_tangents(part.positions, part.normals, part.uvs, part.indices)
            (as_found, smooth), (as_flipped, _) = (
                green_on_mesh(v, part, cells, ct),
                green_on_mesh(flip, part, cells, ct),
            )
            on_mesh = (as_found, as_flipped)
        kind = _kind(row["truth_from"])
        out.append(
            row
            | {
                "found": found,
                "flipped": flipped,
                "mesh_found": on_mesh[0],
                "mesh_flipped": on_mesh[1],
                "kind": kind,
                "smoothing": smooth,
            }
        )
    return out


def confusion(rows: list[dict], mesh: bool = False) -> dict[str, int]:
    """Right, wrong and undecided over each row's two readings (as found, flipped): of the map
    alone, or (mesh) as `render.py check` reads it, on its mesh where the row names one."""
    keys = ("mesh_found", "mesh_flipped") if mesh else ("found", "flipped")
    counts = {"right": 0, "wrong": 0, "undecided": 0}
    for r in rows:
        for truth, got in ((r["truth"], r[keys[0]].verdict), (OTHER[r["truth"]], r[keys[1]].verdict)):
            counts["undecided" if got == "undecided" else ("right" if got == truth else "wrong")] += 1
    return counts


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="python -m polarbump_gl.lab.check_corpus", description=__doc__.split("\n\n")[0])
    ap.add_argument("manifest", type=Path)
    ap.add_argument("folder", type=Path, help="the maps, as DIR/OWNER+NAME/PATH")
    ap.add_argument("--markdown", action="store_true", help="docs/check.md's table instead of one tab line per map")
    ap.add_argument("--extract", type=Path, metavar="GITDIRS", help="write DIR from these git directories first")
    ap.add_argument(
        "--material-checks",
        action="store_true",
        help="also run every check of render.py check on each row's material on its mesh: the false alarms on "
        "correct models, the DirectX maps that glTF files draw as OpenGL",
    )
    args = ap.parse_args(argv)
    rows = read_manifest(args.manifest)
    if args.extract is not None:
        extract(rows, args.extract, args.folder)
    read = evaluate(rows, args.folder)

    def cell(v: GreenVerdict) -> str:
        return f"{v.verdict} {v.ratio:.2f}" + ("" if v.witness == "curl" else f" ({v.witness})")

    if args.markdown:
        print(
            "| map | repository | truth | set | alone: as found | alone: flipped | on its mesh: as found | on its mesh: flipped |"
        )
        print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in read:
        cells = [cell(r["found"]), cell(r["flipped"])]
        cells += [cell(r["mesh_found"]), cell(r["mesh_flipped"])] if r.get("mesh") else ["-", "-"]
        if args.markdown:
            print(
                f"| {Path(r['path']).name} | {r['repo']} | {r['truth']} ({r['kind']}) | {r['set']} | "
                + " | ".join(cells)
                + " |"
            )
        else:
            print(f"{r['path']}\t{r['truth']} ({r['kind']}, {r['set']})\t" + "\t".join(cells))
    groups = [("all", read)]
    groups += [(f"set {s}", [r for r in read if r["set"] == s]) for s in dict.fromkeys(r["set"] for r in read)]
    groups += [(f"truth {k}", [r for r in read if r["kind"] == k]) for k in KINDS]
    groups += [("with a mesh", [r for r in read if r.get("mesh")])]
    for mesh in (False, True):
        print("on its mesh where the row names one, as render.py check reads it:" if mesh else "the map alone:")
        for name, group in groups:
            c = confusion(group, mesh)
            n = sum(c.values())
            figures = ", ".join(f"{k} {v} ({100 * v / max(n, 1):.1f} %)" for k, v in c.items())
            print(f"  {name}: {len(group)} maps, {n} readings: {figures}")
    _print_smoothing([r for r in read if r["smoothing"] is not None])
    if args.material_checks:
        _print_material_checks([r for r in read if r.get("mesh")], args.folder)
    return 0


def _print_smoothing(rows: list[dict]) -> None:
    """The second witness on its own (smoothing.py): how many rows with a mesh it decides, and how
    many of those it gets right, by kind of truth (each map as found; flipped is its mirror image)."""
    print("the mesh's smoothing baked into the map, on its own (each map as found):")
    for kind in KINDS:
        group = [r for r in rows if r["kind"] == kind]
        if not group:
            continue
        decided = [r for r in group if r["smoothing"].verdict != "undecided"]
        right = sum(r["smoothing"].verdict == r["truth"] for r in decided)
        print(f"  {kind}: decides {len(decided)} of {len(group)} maps: right {right}, wrong {len(decided) - right}")


def _print_material_checks(rows: list[dict], folder: Path) -> None:
    """Per row with a mesh, the checks that fire at warning or above; then, for the maps whose truth
    is OpenGL (correct as glTF draws them), how many are clean, and for the DirectX ones (a defect in
    a glTF file), how many get the green-channel error."""
    print("render.py check on each row's material (warning or above):")
    tally: dict[tuple[str, str], list[int]] = {}
    for r in rows:
        found = material_checks(r, folder)
        names = sorted({f"{f.severity} {f.check}" for f in found})
        hit = (
            not found
            if r["truth"] == "opengl"
            else any(f.check == "green-channel" and f.severity == "error" for f in found)
        )
        counts = tally.setdefault((r["truth"], r["kind"]), [0, 0])
        counts[0] += hit
        counts[1] += 1
        print(f"  {Path(r['path']).name} ({r['truth']}, {r['kind']}): {', '.join(names) or 'clean'}")
    for (truth, kind), (hit, n) in sorted(tally.items()):
        what = "clean" if truth == "opengl" else "with the green-channel error"
        print(f"  {truth} maps ({kind}): {hit} of {n} {what}")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
