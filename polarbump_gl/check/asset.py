"""render.py check's library face: every normal-mapped material of an asset (anything --mesh
takes; --normal-map overrides the map) through the checks of this package.

    from polarbump_gl.check import check_asset
    report = check_asset("assets/example.glb")   # report.table(), report.as_json(), report.exit_code
"""

from __future__ import annotations

import io
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from PIL import Image

from polarbump_gl.check import green, pictures
from polarbump_gl.check.islands import Layout, island_cells, layout
from polarbump_gl.check.report import Finding, Report
from polarbump_gl.check.seams import check_seams, seam_jumps
from polarbump_gl.check.smoothing import ISLAND_SAMPLES, Smoothing, predicted_and_read, smoothing_witness
from polarbump_gl.check.tangent_basis import compare, corner_differences
from polarbump_gl.check.texels import check_texels
from polarbump_gl.formats.files import read_input
from polarbump_gl.formats.loader import load_mesh_file, material_from
from polarbump_gl.formats.maps.decode import decode_normal_map, image_to_array, load_image, load_texels8
from polarbump_gl.progress import Stage
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.mikktspace import corner_tangents

MAX_ISLANDS = 64  # the largest islands judged one by one; the rest count towards the whole map only
# An island read against the rest is reported from this curl ratio (F = 0.43), not the whole map's 1.5:
# one island's detail that is no gradient (the low-poly's smoothing baked in) does not average out over
# other islands, and islands of correct Poly Haven bakes read against the rest at up to 1.9 (2.2 on
# grass cards; docs/check.md); a mirrored island baked without its handedness reads 3.7 on the test plane.
ISLAND_RATIO = 2.5


@dataclass
class MapSource:
    label: str
    texels: np.ndarray  # (H, W, C) float64 in [0, 1], as stored
    texels8: np.ndarray | None
    info: dict  # the PNG's chunks as Pillow reads them (srgb, gamma, icc_profile)


def read_map(source, label) -> MapSource:
    if isinstance(source, (str, Path)):
        raw = read_input(source, "image file")
        try:
            info = dict(Image.open(io.BytesIO(raw)).info)
        except Exception:  # noqa: BLE001 - load_image below names the problem in one line
            info = {}
        return MapSource(str(source), load_image(source), load_texels8(source, label), info)
    return MapSource(label, image_to_array(source, label), load_texels8(source, label), dict(source.info))


def sub_mesh(mesh: Mesh, faces: np.ndarray) -> Mesh:
    """The faces' part of the mesh (vertex arrays shared)."""
    return Mesh(mesh.positions, mesh.normals, mesh.uvs, mesh.indices[faces], mesh.tangents, mesh.name)


def covered_cells(mesh: Mesh, shape: tuple[int, int]) -> np.ndarray:
    """(H-1, W-1) bool: the map's 2x2 texel cells under the mesh's UV triangles."""
    return island_cells(mesh, np.arange(len(mesh.indices)), shape)


def green_on_mesh(
    vectors: np.ndarray, mesh: Mesh, cells: np.ndarray | None = None, ct=None
) -> tuple[green.GreenVerdict, Smoothing]:
    """(verdict, the smoothing's own reading) of the green channel of stored vectors (H, W, 3) =
    2t - 1 on a mesh. The curl is read over the texels the mesh's UV triangles cover (cells:
    covered_cells, when already known): padding and unused atlas space, whose texels no baker drew
    from a surface, do not vote. The mesh's smoothing baked into the map (smoothing.py; ct: its
    MikkTSpace corners, when already known) is a second witness: the verdict is the curl's where
    the smoothing cannot say or agrees, the smoothing's where the curl cannot say, and undecided
    where the two disagree."""
    curl = green.judge(vectors, covered_cells(mesh, vectors.shape[:2]) if cells is None else cells)
    if ct is None:
        ct = corner_tangents(mesh.positions, mesh.normals, mesh.uvs, mesh.indices)
    smooth = smoothing_witness(vectors, mesh, ct)
    if smooth.verdict in ("undecided", curl.verdict):
        return curl, smooth
    if curl.verdict == "undecided":
        return replace(curl, verdict=smooth.verdict, witness="smoothing", why=""), smooth
    why = (
        f"its curl reads {curl.verdict} (ratio {curl.ratio:.2f}) and the mesh's smoothing baked into it reads "
        f"{smooth.verdict} (green channel r = {smooth.r_green:+.2f})"
    )
    return replace(curl, verdict="undecided", witness="both disagree", why=why), smooth


def _smoothing_picture(texels: np.ndarray, vectors: np.ndarray, mesh: Mesh, ct) -> np.ndarray:
    got = predicted_and_read(vectors, mesh, ct)
    assert got is not None  # the smoothing decided, so it had points
    _, py, _, my, uv = got
    return pictures.smoothing_picture(texels, uv, py, my)


def _green(src: MapSource, mesh: Mesh, cells, lay: Layout, mirrored: np.ndarray, material: str, y_up: bool, ct):
    vectors = 2.0 * src.texels[..., :3] - 1.0
    whole, smooth = green_on_mesh(vectors, mesh, cells, ct)
    expected = "opengl" if y_up else "directx"
    figures = whole.as_dict() | smooth.as_dict() | {"expected": expected}
    out = []
    if whole.verdict == "undecided":
        out.append(
            Finding(
                "green-channel",
                "warning" if whole.witness == "both disagree" else "info",
                material,
                f"green channel undecided for {src.label}: {whole.why} (curl ratio {whole.ratio:.2f})",
                whole.as_dict() | smooth.as_dict(),
                (
                    "check that the map was baked on this mesh, with its normals; "
                    if whole.witness == "both disagree"
                    else ""
                )
                + "nothing to do unless the bumps look inverted; then pass --normal-y "
                + ("down" if y_up else "up"),
            )
        )
    elif whole.verdict != expected:
        fix = (
            "pass --normal-y down to render it as it is, or flip the map's green channel (bake with Y+ / OpenGL; "
            "glTF requires +Y up)"
            if y_up
            else "drop --normal-y down: the map is OpenGL (+Y up)"
        )
        out.append(
            Finding(
                "green-channel",
                "error",
                material,
                f"{src.label} reads as {whole.verdict}, drawn as {expected}: its curl energy is {whole.ratio:.1f}x "
                f"smaller as {whole.verdict}"
                if whole.witness == "curl"
                else f"{src.label} reads as {whole.verdict}, drawn as {expected}: the mesh's smoothing baked into it "
                f"follows its green channel read as {whole.verdict} (r = {abs(smooth.r_green):.2f}; red r = "
                f"{smooth.r_red:.2f}), where its curl cannot say (ratio {whole.ratio:.2f})",
                whole.as_dict() | smooth.as_dict(),
                fix,
                (lambda: pictures.curl_picture(src.texels, expected))
                if whole.witness == "curl"
                else lambda: _smoothing_picture(src.texels, vectors, mesh, ct),
            )
        )
    island_figures, odd = _islands(vectors, mesh, lay, mirrored, material, whole.verdict, src.label, ct)
    figures |= island_figures
    out += odd
    return figures, out


def _island_verdicts(
    vectors, mesh: Mesh, lay: Layout, mirrored, ct=None, whole: str = "undecided"
) -> list[tuple[int, bool, green.GreenVerdict]]:
    """(island, mirrored, verdict) of each large island with texels enough to judge, on its own.
    An island whose curl reads against the whole map's verdict `whole` (or any, where that is
    undecided) is undecided where the smoothing baked into it (ct: the mesh's MikkTSpace corners)
    reads it the other way: two witnesses that disagree. The smoothing clears an island; it does
    not accuse one (the two small mirrored islands of modern_ceiling_lamp_01, a correct Poly Haven
    bake, read as DirectX at curl ratios 3.3 and 3.6 and as OpenGL at smoothing r = 0.79)."""
    h, w = vectors.shape[:2]
    sizes = np.bincount(lay.face_island, minlength=lay.islands)
    out = []
    largest = np.argsort(-sizes)[:MAX_ISLANDS]
    # each island is one more reading: a band must stand out more for one of many to speak (the
    # 98-cell islands of brass_candleholders_02 spoke at 3 standard errors against the rest)
    sigma = green.family_sigma(len(largest))
    for isl in largest:
        faces = np.flatnonzero(lay.face_island == isl)
        cells = island_cells(mesh, faces, (h, w))
        if np.count_nonzero(cells) < green.MIN_CELLS:
            continue
        rows, cols = np.flatnonzero(cells.any(axis=1)), np.flatnonzero(cells.any(axis=0))  # its bounding box
        j0, j1, i0, i1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
        v = green.judge(vectors[j0 : j1 + 1, i0 : i1 + 1], cells[j0:j1, i0:i1], sigma)
        odd = v.verdict != "undecided" and (whole == "undecided" or (v.verdict != whole and v.ratio >= ISLAND_RATIO))
        if odd and ct is not None:
            smooth = smoothing_witness(vectors, mesh, ct, faces, ISLAND_SAMPLES)
            if smooth.verdict not in ("undecided", v.verdict):
                why = f"its curl reads {v.verdict}, the smoothing baked into it {smooth.verdict}"
                v = replace(v, verdict="undecided", witness="both disagree", why=why)
        out.append((int(isl), bool(mirrored[faces].mean() > 0.5), v))
    return out


def _islands(vectors, mesh: Mesh, lay: Layout, mirrored, material, verdict, label, ct) -> tuple[dict, list[Finding]]:
    """Each large island judged on its own. A mirrored island that disagrees with the whole map
    (or, where the whole map cannot say, with most of the unmirrored islands' texels) was baked
    without its handedness: a warning. Unmirrored islands that disagree with a map that decides
    have no such cause: on correct Poly Haven bakes they are detail that is no height field's
    gradient (the low-poly's smoothing baked in, a bevel strip's ends), so they are a note; where
    the map cannot say because its islands read both ways, that is a warning."""
    if lay.islands < 2:
        return {}, []
    return island_findings(_island_verdicts(vectors, mesh, lay, mirrored, ct, verdict), verdict, material, label)


def island_findings(judged: list[tuple[int, bool, green.GreenVerdict]], verdict: str, material: str, label: str):
    """(figures, findings) of the islands' verdicts (island, mirrored, verdict) under the whole
    map's verdict: see _islands."""
    decided = [(i, m, v) for i, m, v in judged if v.verdict != "undecided"]
    # the unmirrored islands' texels vote when the whole map cannot say (the mirrored ones are the suspects)
    voters = [x for x in decided if not x[1]] or decided
    votes = {c: sum(v.cells for _, _, v in voters if v.verdict == c) for c in ("opengl", "directx")}
    figures = {"islands_judged": len(judged), "islands_opengl": 0, "islands_directx": 0}
    for _, _, v in decided:
        figures[f"islands_{v.verdict}"] += 1
    reference = verdict if verdict != "undecided" else max(votes, key=lambda c: votes[c])
    odd = [(i, m, v) for i, m, v in decided if v.verdict != reference and v.ratio >= ISLAND_RATIO]
    findings = []
    for is_mirrored, group in ((True, [x for x in odd if x[1]]), (False, [x for x in odd if not x[1]])):
        if not group:
            continue
        first, _, v = max(group, key=lambda x: x[2].cells)
        kind = "mirrored" if is_mirrored else "unmirrored"
        if is_mirrored:
            fix = "rebake with a tangent basis that keeps the handedness (MikkTSpace, w = -1 on mirrored islands)"
        elif verdict == "undecided":
            fix = f"bake every island in one convention (glTF: OpenGL, +Y up); these read as {v.verdict}"
        else:
            fix = "nothing to do unless those islands' bumps look inverted; then rebake them in the map's convention"
        findings.append(
            Finding(
                "green-channel",
                "warning" if is_mirrored or verdict == "undecided" else "info",
                material,
                f"{len(group)} {kind} UV island(s) of {label} read as {v.verdict}, the rest as {reference} "
                f"(the largest, island {first}: curl ratio {v.ratio:.1f} over {v.cells} cells)",
                {"islands_off": len(group), "mirrored": is_mirrored, "first_island": first, "ratio": v.ratio},
                fix,
            )
        )
    return figures, findings


def _tangent_pictures(found: list[Finding], mesh: Mesh, ct, texels) -> None:
    """The corners' UVs over the map, coloured by their angle off MikkTSpace, or marked where w differs."""
    if texels is None:
        return
    angle, w_off = corner_differences(mesh, ct)
    uv = mesh.uvs[mesh.indices].reshape(-1, 2)
    for f in found:
        if "largest_angle_deg" in f.evidence:
            f.picture = lambda: pictures.uv_points_picture(
                texels, uv, angle.reshape(-1), 90.0, "TANGENT vs MikkTSpace", "degrees"
            )
        else:
            f.picture = lambda: pictures.uv_points_picture(
                texels, uv, w_off.reshape(-1).astype(float), 1.0, "w differs", "flag"
            )


def check_material(mesh: Mesh, faces, src: MapSource | None, decoded, wrap, name: str, y_up: bool, map_cells=None):
    """(measured figures, findings) of one material's faces. map_cells: the cells covered by every
    material drawn with the same map (one image, one convention: covered_cells of their faces), over
    which the green channel's verdict on the map is read (a sofa's fringe covers 1 % of the sofa's
    map); None: this material's own."""
    sub = sub_mesh(mesh, faces)
    with Stage(f"{name}: MikkTSpace tangents of {len(faces)} faces"):  # each a terminal line if over a second
        ct = corner_tangents(sub.positions, sub.normals, sub.uvs, sub.indices)
    mirrored = ct.w[:, 0] < 0
    with Stage(f"{name}: UV islands and seams"):
        lay = layout(sub)
    measured: dict = {"mesh": {"faces": len(faces), "islands": lay.islands, "mirrored_faces": int(mirrored.sum())}}
    findings: list[Finding] = []
    if src is not None:
        with Stage(f"{name}: texel health"):
            cells = covered_cells(sub, src.texels.shape[:2])
            measured["texels"], f = check_texels(
                src.texels, src.texels8, src.info, name, src.label, green.cell_texels(cells)
            )
        for x in f:
            x.picture = lambda x=x, t=src.texels: pictures.texel_picture(t, x.message)
        findings += f
        if src.texels.shape[2] >= 3 and not any(x.severity == "error" for x in f):
            whole = cells if map_cells is None else map_cells
            with Stage(f"{name}: green channel"):
                measured["green"], f = green_findings = _green(src, sub, whole, lay, mirrored, name, y_up, ct)
            findings += green_findings[1]
    if sub.tangents is not None:
        measured["tangents"], f = compare(sub, ct, mirrored, name)
        _tangent_pictures(f, sub, ct, src.texels if src is not None else None)
        findings += f
        tangents4 = sub.tangents[sub.indices]
        label = "the file's TANGENT"
    else:
        tangents4 = np.concatenate([ct.tangent, ct.w[..., None]], axis=-1)
        label = "MikkTSpace tangents"
    if decoded is not None:
        with Stage(f"{name}: seam test"):
            jumps = seam_jumps(sub, lay, tangents4, decoded, wrap)
        measured["seams"], f = check_seams(jumps, sub, lay, name, label)
        for x in f:
            rows = jumps[:, 2].astype(np.int64)
            seam_uv = sub.uvs[sub.indices[lay.seams[rows, 0], lay.seams[rows, 1]]]
            t = src.texels if src is not None else (decoded + 1) / 2
            x.picture = lambda t=t, uv=seam_uv, j=jumps: pictures.uv_points_picture(
                t, uv, j[:, 1], float(j[:, 1].max()), "seam jump", "8-bit levels"
            )
        findings += f
    return measured, findings


def check_mesh_material(
    mf, index: int, faces: np.ndarray, src: MapSource | None, override: bool, normal_y: str, map_cells=None
):
    """(name, measured, findings) of material `index` of a loaded mesh file over its faces, with
    src its normal map (the user's --normal-map when override), or None for an MTL height map;
    map_cells: the cells of every material drawn with that map (check_material)."""
    ms = mf.materials[index]
    name = ms.name or f"material {index}"
    over = None
    if override and src is not None:
        over = decode_normal_map(src.texels, src.label, 1.0, normal_y == "up")
    mat = material_from(ms, mf.mesh.name, over, 1.0, normal_y)
    measured, f = check_material(
        mf.mesh, faces, src, mat.normal_map, mat.normal_wrap, name, normal_y == "up", map_cells
    )
    return name, measured, f


def _map_key(source) -> object:
    if source is None:
        return None
    return str(Path(source).resolve()) if isinstance(source, (str, Path)) else id(source)


def check_asset(path, normal_map=None, normal_y: str = "up") -> Report:
    mf = load_mesh_file(path)
    mesh = mf.mesh
    override = read_map(normal_map, normal_map) if normal_map is not None else None
    materials, findings = [], []
    fm = mesh.material_ids()
    # the materials drawn with one map (--normal-map: all; a glTF image: the reader hands each material
    # the same object; a file: the same path)
    keys = ["override" if override is not None else _map_key(ms.normal_map) for ms in mf.materials]
    sources: dict = {"override": override}  # each map read once, and its materials' cells covered once
    cells_of: dict = {}
    for i, ms in enumerate(mf.materials):
        faces = np.flatnonzero(fm == i)
        if len(faces) == 0 or (override is None and ms.normal_map is None and ms.height_map is None):
            continue
        key = keys[i]
        src: MapSource | None = None  # a height map: we turn it into normals ourselves, in our own convention
        if key is not None:
            label = f"{Path(str(path)).name} (material {ms.name!r}, embedded normal map)"
            if key not in sources:
                sources[key] = read_map(ms.normal_map, label)
            src = sources[key]
            if key != "override" and not isinstance(ms.normal_map, (str, Path)):
                src = replace(src, label=label)  # the decoded texels shared, each material named in its own
        map_cells = None
        if src is not None and keys.count(key) > 1:
            if key not in cells_of:
                shared = np.flatnonzero(np.isin(fm, [j for j, k in enumerate(keys) if k == key]))
                cells_of[key] = covered_cells(sub_mesh(mesh, shared), src.texels.shape[:2])
            map_cells = cells_of[key]
        name, measured, f = check_mesh_material(mf, i, faces, src, override is not None, normal_y, map_cells)
        materials.append({"name": name, "normal_map": None if src is None else src.label, "measured": measured})
        findings += f
    return Report(str(path), materials, findings)
