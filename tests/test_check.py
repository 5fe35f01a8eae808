"""render.py check: the bundled assets come out clean, and each injected defect (green flipped,
w forced to +1, tangents turned by 90 degrees, a map saved as sRGB) is found with its fix."""

from __future__ import annotations

import functools
import json
import shutil
import struct
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from PIL.PngImagePlugin import PngInfo

from polarbump_gl.check import REPORT, check_asset, green
from polarbump_gl.check.asset import island_findings
from polarbump_gl.check.green import judge
from polarbump_gl.check.texels import check_texels
from polarbump_gl.cli.main import main
from polarbump_gl.formats.schema import declares, validate
from polarbump_gl.formats.srgb import linear_to_srgb

from . import regress

NTMT = "assets/third_party/NormalTangentMirrorTest"
BUNDLED = [
    "assets/example.glb",
    "assets/third_party/Barrel/barrel.glb",
    f"{NTMT}/NormalTangentMirrorTest.gltf",
    "assets/third_party/TextureTransformTest/TextureTransformTest.gltf",
]


def _warnings(report):
    return [f for f in report.findings if f.at_least_warning]


@functools.cache
def _pristine(asset: str):
    """check_asset of a bundled file as shipped: several tests read one report (NTMT: ~3 s)."""
    return check_asset(asset)


@pytest.mark.parametrize("asset", BUNDLED)
def test_bundled_assets_are_clean(asset):
    report = _pristine(asset)
    assert _warnings(report) == [] and report.exit_code == 0


BOOMBOX = regress.BOOMBOX.parent


def test_boombox_ships_tangents_its_map_was_not_baked_in(tmp_path):
    """The one bundled asset that is not clean, and rightly: Khronos' BoomBox carries TANGENTs
    (from its Unity exporter) far from MikkTSpace, and its map was baked in MikkTSpace (with the
    file's frames its bevels are lit from both sides, docs/check.md). The TANGENT dropped, as the
    fix says, it comes out clean."""
    report = check_asset(BOOMBOX / "BoomBox.gltf")
    (f,) = _warnings(report)
    assert f.check == "tangent-basis" and f.severity == "error" and "drop its TANGENT" in f.fix
    assert f.evidence["largest_angle_deg"] > 170 and 0.6 < f.evidence["share_off"] < 0.9  # measured 180.0, 0.755
    assert report.materials[0]["measured"]["green"]["verdict"] == "opengl"
    doc = json.loads((BOOMBOX / "BoomBox.gltf").read_text())
    del doc["meshes"][0]["primitives"][0]["attributes"]["TANGENT"]
    for name in {b["uri"] for b in doc["buffers"]} | {i["uri"] for i in doc["images"]}:
        (tmp_path / name).symlink_to((BOOMBOX / name).resolve())
    (tmp_path / "BoomBox.gltf").write_text(json.dumps(doc))
    fixed = check_asset(tmp_path / "BoomBox.gltf")
    assert _warnings(fixed) == [] and fixed.exit_code == 0


def test_mirror_model_figures():
    m = _pristine(f"{NTMT}/NormalTangentMirrorTest.gltf").materials[0]["measured"]
    assert m["green"]["verdict"] == "opengl"
    assert m["green"]["ratio"] > 5  # measured 136.2: the hemispheres hold plenty of off-axis detail
    assert m["tangents"]["handedness_off"] == 0
    assert m["tangents"]["largest_angle_deg"] < 0.01  # README: the file's tangents within 0.003 degrees of ours
    assert m["mesh"]["mirrored_faces"] > 0


def _copy(tmp_path):
    dst = tmp_path / "m"
    shutil.copytree(NTMT, dst)
    return dst, dst / "NormalTangentMirrorTest.gltf"


def _accessor(gltf_path, name):
    doc = json.loads(gltf_path.read_text())
    acc = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"][name]]
    view = doc["bufferViews"][acc["bufferView"]]
    start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    width = {"VEC3": 3, "VEC4": 4}[acc["type"]]
    stride = view.get("byteStride", 4 * width)
    return start, stride, width, acc["count"], gltf_path.parent / doc["buffers"][view["buffer"]]["uri"]


def _edit(gltf_path, name, change):
    """Every primitive's `name` attribute through change(values (count, width), primitive)."""
    doc = json.loads(gltf_path.read_text())
    for prim in doc["meshes"][0]["primitives"]:
        acc = doc["accessors"][prim["attributes"][name]]
        view = doc["bufferViews"][acc["bufferView"]]
        buf = gltf_path.parent / doc["buffers"][view["buffer"]]["uri"]
        data = bytearray(buf.read_bytes())
        width = {"VEC3": 3, "VEC4": 4}[acc["type"]]
        start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        stride = view.get("byteStride", 4 * width)
        rows = [struct.unpack_from(f"<{width}f", data, start + i * stride) for i in range(acc["count"])]
        normals = None
        if "NORMAL" in prim["attributes"]:
            nacc = doc["accessors"][prim["attributes"]["NORMAL"]]
            nview = doc["bufferViews"][nacc["bufferView"]]
            ns = nview.get("byteOffset", 0) + nacc.get("byteOffset", 0)
            nst = nview.get("byteStride", 12)
            normals = np.array([struct.unpack_from("<3f", data, ns + i * nst) for i in range(nacc["count"])])
        new = change(np.array(rows), normals)
        for i, r in enumerate(new):
            struct.pack_into(f"<{width}f", data, start + i * stride, *r)
        buf.write_bytes(bytes(data))


def _findings(path, check):
    return [f for f in check_asset(path).findings if f.check == check and f.at_least_warning]


def test_green_flipped_is_found(tmp_path):
    folder, gltf = _copy(tmp_path)
    png = folder / "NormalTangentMirrorTest_Normal.png"
    t = np.asarray(Image.open(png).convert("RGB")).copy()
    t[..., 1] = 255 - t[..., 1]
    Image.fromarray(t).save(png)
    (f,) = _findings(gltf, "green-channel")
    assert f.severity == "error" and f.evidence["verdict"] == "directx"
    assert f.evidence["ratio"] > 5  # the same 11.8 as the original, the other way round
    assert "--normal-y down" in f.fix


def test_w_forced_is_found(tmp_path):
    _, gltf = _copy(tmp_path)

    def force(t, n):
        t[:, 3] = 1.0
        return t

    _edit(gltf, "TANGENT", force)
    (f,) = _findings(gltf, "mirrored-w")
    assert f.evidence["handedness_off"] == f.evidence["handedness_off_mirrored"] > 0  # only mirrored islands
    assert f.severity == "error" and f.evidence["area_share_off"] > 0.4  # measured 0.428: every mirrored face
    assert "w = -1 on mirrored" in f.fix


def test_w_off_on_a_few_faces_is_a_warning(tmp_path):
    """w off MikkTSpace at one vertex of a 32 x 32 plane: its 6 faces cover 0.29 % of the UV area,
    under the 1 % from which it is an error, as FlightHelmet's 9 faces of RubberWoodMat (0.04 %)."""
    import io

    from polarbump_gl.formats.gltf.writer import write_glb
    from polarbump_gl.scene.mesh import Mesh

    k = 32
    a, c = np.meshgrid(np.arange(k + 1), np.arange(k + 1), indexing="ij")
    uv = np.stack([a.ravel() / k, c.ravel() / k], axis=1)
    pos = np.concatenate([uv, np.zeros((len(uv), 1))], axis=1)
    p0 = (np.arange(k)[:, None] * (k + 1) + np.arange(k)[None, :]).ravel()
    tris = np.concatenate([np.stack([p0, p0 + k + 1, p0 + k + 2], 1), np.stack([p0, p0 + k + 2, p0 + 1], 1)])
    tangents = np.tile([1.0, 0.0, 0.0, 1.0], (len(pos), 1))
    tangents[(k // 2) * (k + 1) + k // 2, 3] = -1.0  # one interior vertex
    mesh = Mesh(pos, np.tile([0.0, 0.0, 1.0], (len(pos), 1)), uv, tris, tangents)
    png = io.BytesIO()
    Image.fromarray(np.full((64, 64, 3), (128, 128, 255), np.uint8)).save(png, format="PNG")  # flat
    material = {"name": "m", "normal_png": png.getvalue(), "normal_scale": 1.0, "base_color": (0.8,) * 3}
    path = write_glb(tmp_path / "plane.glb", [(mesh, 0)], [material | {"double_sided": False}])
    (f,) = [f for f in check_asset(path).findings if "handedness_off" in f.evidence]
    assert f.severity == "warning" and f.evidence["handedness_off"] == 6  # the vertex's 6 corners
    assert f.evidence["area_share_off"] == pytest.approx(6 / (2 * k * k))  # 6 of 2048 equal faces


def test_tangents_rotated_90_are_found(tmp_path):
    _, gltf = _copy(tmp_path)

    def turn(t, n):  # T about N by 90 degrees: cross(N, T)
        t[:, :3] = np.cross(n, t[:, :3])
        return t

    _edit(gltf, "TANGENT", turn)
    found = _findings(gltf, "tangent-basis")
    angle = [f for f in found if "largest_angle_deg" in f.evidence]
    assert len(angle) == 1 and 89.0 < angle[0].evidence["largest_angle_deg"] <= 90.01  # float32 TANGENT
    assert "MikkTSpace" in angle[0].fix
    assert angle[0].severity == "error" and angle[0].evidence["share_off"] > 0.99  # every defined corner


def test_a_few_tangents_off_are_a_warning(tmp_path):
    """Tangents turned at a few vertices only (an exporter's own weld, as Khronos' FlightHelmet has
    at 0.2 to 3.1 % of its corners) are reported as a warning, not an error."""
    _, gltf = _copy(tmp_path)

    def turn_some(t, n):
        t[:3, :3] = np.cross(n[:3], t[:3, :3])
        return t

    _edit(gltf, "TANGENT", turn_some)
    (f,) = [f for f in _findings(gltf, "tangent-basis") if "largest_angle_deg" in f.evidence]
    assert 0 < f.evidence["share_off"] < 0.05 and f.severity == "warning"


def test_map_saved_as_srgb_is_found(tmp_path):
    folder, gltf = _copy(tmp_path)
    png = folder / "NormalTangentMirrorTest_Normal.png"
    t = np.asarray(Image.open(png).convert("RGB")) / 255.0
    info = PngInfo()
    info.add(b"sRGB", b"\x00")
    Image.fromarray(np.round(linear_to_srgb(t) * 255).astype(np.uint8)).save(png, pnginfo=info)
    found = _findings(gltf, "texels")
    encoded = [f for f in found if "sRGB-encoded" in f.message]
    chunk = [f for f in found if "sRGB chunk" in f.message]
    assert len(encoded) == 1 and encoded[0].severity == "error" and "linear" in encoded[0].fix
    assert len(chunk) == 1 and "without sRGB" in chunk[0].fix


def test_texel_health_of_8_bit_maps_through_level_tables():
    """An 8-bit map's lengths come from tables of its 256 levels (no float64 copies of the map):
    the same figures, to the last bit, as the float texels give, over a mask too."""
    rng = np.random.default_rng(3)
    t8 = rng.integers(0, 256, size=(64, 96, 3), dtype=np.uint8)
    t8[:20] = rng.integers(100, 156, size=(20, 96, 3))  # some near-unit texels, some z < 0
    read = rng.random((64, 96)) < 0.6
    for mask in (None, read):
        by_levels = check_texels(t8 / 255.0, t8, {}, "m", "map.png", mask)[0]
        by_floats = check_texels(t8 / 255.0, None, {}, "m", "map.png", mask)[0]
        by_levels = {k: v for k, v in by_levels.items() if k not in ("share_smooth", "banding_run")}
        assert by_levels == by_floats and 0 < by_floats["share_negative_z"] < 1


def test_green_detector_on_a_height_field():
    """A map made from a height field (v up) reads as OpenGL, flipped as DirectX, by the ratio the
    two conventions' curls give; a flat map and one with detail along the axes only are undecided."""
    j, i = np.mgrid[0:256, 0:256].astype(float)
    u, v = (i + 0.5) / 256, 1 - (j + 0.5) / 256
    h = 0.4 * np.exp(-((u - 0.4) ** 2 + (v - 0.6) ** 2) / 0.01) + 0.1 * np.sin(19 * u + 7 * v) * np.cos(17 * v - 5 * u)
    n = np.stack([-np.gradient(h, axis=1) * 40, np.gradient(h, axis=0) * 40, np.ones_like(h)], -1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    assert judge(n).verdict == "opengl"
    n[..., 1] *= -1
    assert judge(n).verdict == "directx"
    flat = np.zeros((64, 64, 3))
    flat[..., 2] = 1
    assert judge(flat).verdict == "undecided"
    axes = np.stack(
        [-np.gradient(np.sin(u * 30), axis=1) * 5, np.gradient(np.sin(v * 20), axis=0) * 5, np.ones_like(u)], -1
    )
    assert judge(axes / np.linalg.norm(axes, axis=-1, keepdims=True)).verdict == "undecided"  # h = f(u) + g(v)


def test_json_matches_its_schema(tmp_path, capsys):
    folder, gltf = _copy(tmp_path)
    png = folder / "NormalTangentMirrorTest_Normal.png"
    t = np.asarray(Image.open(png).convert("RGB")).copy()
    t[..., 1] = 255 - t[..., 1]
    Image.fromarray(t).save(png)
    out, pics = tmp_path / "r.json", tmp_path / "pics"
    assert main(["check", str(gltf), "--json", str(out), "--images", str(pics)]) == 1
    doc = json.loads(out.read_text())
    validate(doc, REPORT, out)
    assert doc["exit_code"] == 1 and doc["findings"][0]["check"] == "green-channel"
    assert doc["findings"][0]["image"] and (pics / "00_green-channel.png").exists()
    for f in doc["findings"]:
        for key in f:
            assert declares(REPORT, ("findings", 0, key))
    assert "green-channel" in capsys.readouterr().out


def test_bad_input_is_one_line(tmp_path, capsys):
    assert main(["check", str(tmp_path / "none.glb")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"render.py check: error: {tmp_path / 'none.glb'}: no such file"


def _two_island_plane(
    tmp_path,
    turn_right_island: bool,
    mirror_right: bool = False,
    no_handedness: bool = False,
    flip_right: bool = False,
    two_materials: bool = False,
):
    """A plane of two UV islands (the right one turned 90 degrees in UV), its map baked from one
    height field in each island's own MikkTSpace frame (T = +x, B = +y left; T = +y, B = -x
    right), so the seam between them shades alike; optionally the right island's map baked in a
    frame turned by 90 degrees (x and y swapped). mirror_right: the right island mirrored in UV
    (T = +y, B = +x, w = -1), baked with its handedness unless no_handedness (B = cross(N, T) = -x,
    as a baker that ignores w has it). flip_right: the right island's green channel flipped.
    two_materials: each island its own material, both drawn with the one map."""
    import io

    from polarbump_gl.formats.gltf.writer import write_glb
    from polarbump_gl.scene.mesh import Mesh

    size, k = 256, 8
    j, i = np.mgrid[0:size, 0:size].astype(float)
    u, v = (i + 0.5) / size, 1 - (j + 0.5) / size
    left = u < 0.5
    islands = (
        (left, (u - 0.02) / 0.45, (v - 0.02) / 0.45, (1, 0, 0), (0, 1, 0)),
        (~left, 2 - (v - 0.02) / 0.45, (u - 0.55) / 0.45, (0, 1, 0), (-1, 0, 0)),
    )
    if mirror_right:
        right_b = (-1, 0, 0) if no_handedness else (1, 0, 0)
        islands = (islands[0], (~left, 1 + (v - 0.02) / 0.45, (u - 0.55) / 0.45, (0, 1, 0), right_b))
    tex = np.zeros((size, size, 3))
    for mask, x, y, t, b in islands:
        slope = 0.25 * np.cos(15 * x + 15 * y)
        # the gradient of h = 0.25 sin(15x + 15y) / 15 + 0.09 sin(5y): a height field, as a baker sees one
        n = np.stack([-slope, -slope - 0.45 * np.cos(5 * y), np.ones_like(x)], -1)
        n /= np.linalg.norm(n, axis=-1, keepdims=True)
        tex[mask] = np.stack([n @ np.array(t, float), n @ np.array(b, float), n[..., 2]], -1)[mask]
    t8 = np.round((tex * 0.5 + 0.5) * 255).astype(np.uint8)
    if turn_right_island:
        t8[:, size // 2 :, :2] = t8[:, size // 2 :, 1::-1]
    if flip_right:
        t8[:, size // 2 :, 1] = 255 - t8[:, size // 2 :, 1]
    pos, uvs, tris = [], [], []
    for isl in (0, 1):
        base = len(pos)
        for a in range(k + 1):
            for c in range(k + 1):
                x, y = a / k + isl, c / k
                pos.append((x, y, 0.0))
                right = (0.55 + 0.45 * y, (0.02 + 0.45 * (x - 1)) if mirror_right else (0.47 - 0.45 * (x - 1)))
                uvs.append((0.02 + 0.45 * x, 0.02 + 0.45 * y) if isl == 0 else right)
        for a in range(k):
            for c in range(k):
                p0 = base + a * (k + 1) + c
                tris += [(p0, p0 + k + 1, p0 + k + 2), (p0, p0 + k + 2, p0 + 1)]
    normals = np.tile([0.0, 0.0, 1.0], (len(pos), 1))
    png = io.BytesIO()
    Image.fromarray(t8).save(png, format="PNG")
    flags = (turn_right_island, mirror_right, no_handedness, flip_right, two_materials)
    path = tmp_path / f"plane_{''.join(str(int(x)) for x in flags)}.glb"
    half = len(tris) // 2
    parts = [(Mesh(np.array(pos), normals, np.array(uvs), np.array(tris)), 0)]
    if two_materials:
        parts = [
            (Mesh(np.array(pos), normals, np.array(uvs), np.array(t)), i)
            for i, t in enumerate((tris[:half], tris[half:]))
        ]
    material = {"normal_png": png.getvalue(), "normal_scale": 1.0, "base_color": (0.8, 0.8, 0.8), "double_sided": False}
    write_glb(path, parts, [material | {"name": name} for name in (("left", "right") if two_materials else ("m",))])
    return path


def test_seam_test_tells_a_foreign_basis(tmp_path):
    ok = check_asset(_two_island_plane(tmp_path, False)).materials[0]["measured"]["seams"]
    assert ok["seams"] == 8 and ok["p90_mean_jump_levels"] < 2  # measured 0.95: 8-bit texels, bilinear
    bad = check_asset(_two_island_plane(tmp_path, True))
    seams = bad.materials[0]["measured"]["seams"]
    assert seams["p90_mean_jump_levels"] > 30  # measured 73.4, 77x the matched bake
    (f,) = [f for f in bad.findings if f.check == "seams"]
    assert "MikkTSpace" in f.fix


def test_a_mirrored_island_baked_without_its_handedness_is_found(tmp_path):
    """Each island judged on its own: the right island, mirrored in UV, reads as the left one when
    baked with w = -1 (MikkTSpace), and with its green upside down when baked without it."""
    ok = check_asset(_two_island_plane(tmp_path, False, mirror_right=True))
    m = ok.materials[0]["measured"]
    assert m["mesh"]["mirrored_faces"] == 128 and m["green"]["islands_opengl"] == 2  # 8 x 8 quads, 2 triangles
    assert [f for f in ok.findings if f.check == "green-channel"] == []
    bad = check_asset(_two_island_plane(tmp_path, False, mirror_right=True, no_handedness=True))
    (f,) = [f for f in bad.findings if f.check == "green-channel" and f.severity == "warning"]
    assert f.evidence["islands_off"] == 1 and f.evidence["mirrored"] is True
    assert "w = -1 on mirrored islands" in f.fix


def test_unmirrored_islands_that_disagree(tmp_path):
    """An unmirrored island reading against a map that decides has no handedness to blame: on
    correct Poly Haven bakes that is detail that is no gradient (docs/check.md), so it is a note and
    does not fail the asset. Where the islands split the map between the conventions (here the
    right island's green flipped outright: the whole map undecided) it is a warning."""
    split = check_asset(_two_island_plane(tmp_path, False, flip_right=True))
    assert split.materials[0]["measured"]["green"]["verdict"] == "undecided"  # measured ratio 1.01: halves cancel
    (f,) = [f for f in split.findings if f.check == "green-channel" and "UV island" in f.message]
    assert f.severity == "warning" and f.evidence["mirrored"] is False and f.evidence["islands_off"] == 1
    assert f.evidence["ratio"] > 3  # measured 5.3: the flipped island is a clean gradient read the other way
    assert "one convention" in f.fix and split.exit_code == 1
    # under a map that decides, one unmirrored island read the other way is the note that unmirrored
    # Poly Haven islands give (lubricant_spray's island 0: ratio 5.9 over 7830 cells)
    gl, dx = (
        green.GreenVerdict("opengl", 3.1, 0.7, 1.2, 80000, ""),
        green.GreenVerdict("directx", 5.9, 1.3, 0.5, 7830, ""),
    )
    _, (note,) = island_findings([(0, False, gl), (1, False, dx)], "opengl", "m", "map")
    assert note.severity == "info" and "bumps look inverted" in note.fix
    _, (warn,) = island_findings([(0, False, gl), (1, True, dx)], "opengl", "m", "map")  # mirrored: handedness
    assert warn.severity == "warning" and "w = -1" in warn.fix
    # a mirrored island of a correct bake read the other way at 1.9 (brass_candleholders_02's) says nothing
    weak = green.GreenVerdict("directx", 1.9, 1.1, 0.8, 5000, "")
    assert island_findings([(0, False, gl), (1, True, weak)], "opengl", "m", "map")[1] == []


def test_materials_drawn_with_one_map_read_it_together(tmp_path):
    """One image, one convention: each material's green verdict is read over the texels of every
    material drawn with that map (a sofa's fringe, 1 % of the sofa's map, read DirectX on its own)."""
    one = check_asset(_two_island_plane(tmp_path, False)).materials[0]["measured"]["green"]
    two = check_asset(_two_island_plane(tmp_path, False, two_materials=True)).materials
    assert [m["name"] for m in two] == ["left", "right"]
    for m in two:
        assert m["measured"]["green"]["cells"] == one["cells"] == 26450  # both islands' cells, as one material
        assert m["measured"]["green"]["verdict"] == "opengl" and m["measured"]["mesh"]["faces"] == 128
        assert m["normal_map"].endswith(
            f"(material {m['name']!r}, embedded normal map)"
        )  # read once, named per material


def test_green_detector_on_tiles():
    """Square tiles with bevelled edges, 4 x 4 to the map, stored in 8 bits: along the edges the
    detail lies on the axes (both conventions fit), only the corners tell; they suffice, and the
    answer is never the wrong one."""
    j, i = np.mgrid[0:256, 0:256].astype(float)
    u, v = (i + 0.5) / 64 % 1, (1 - (j + 0.5) / 256) * 4 % 1
    bevel = lambda t: np.clip(np.minimum(t, 1 - t) / 0.1, 0, 1)  # noqa: E731
    h = np.minimum(bevel(u), bevel(v)) * 0.02
    n = np.stack([-np.gradient(h, axis=1) * 256, np.gradient(h, axis=0) * 256, np.ones_like(h)], -1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    stored = np.round((n * 0.5 + 0.5) * 255) / 255 * 2 - 1
    assert judge(stored).verdict == "opengl"  # measured F = +1.000: the ratio at its cap, 19999
    stored[..., 1] *= -1
    assert judge(stored).verdict == "directx"


def test_green_detector_takes_any_map_shape_and_mask():
    """Maps of any shape (a texel, a row, odd sizes, several tiles) and any island mask, tangent
    vectors pointing anywhere (z < 0, zero vectors): a verdict, never an exception."""
    rng = np.random.default_rng(7)
    for h, w in ((1, 1), (1, 300), (2, 2), (3, 700), (9, 9), (64, 65), (513, 130), (1030, 40)):
        v = rng.normal(size=(h, w, 3))
        v[rng.random((h, w)) < 0.1] = 0.0
        for mask in (None, rng.random((max(h - 1, 1), max(w - 1, 1))) < 0.5):
            if mask is not None and (h < 2 or w < 2):
                continue
            got = judge(v, mask)
            assert got.verdict in ("opengl", "directx", "undecided") and got.ratio >= 1.0
            assert np.isfinite([got.ratio, got.curl_opengl, got.curl_directx]).all()


def test_corpus_tool_on_the_local_rows(tmp_path, capsys):
    """python -m polarbump_gl.lab.check_corpus over the manifest's two maps of this checkout: each
    read as found and flipped, alone and on the mesh the manifest names (NormalTangentMirrorTest's
    glTF, default.obj), right all four ways, counted per set and per kind of truth."""
    from polarbump_gl.lab import check_corpus

    manifest = Path("docs/data/check_corpus.tsv")
    rows = [line for line in manifest.read_text().splitlines() if line.startswith("local\t")]
    assert len(rows) == 2
    (tmp_path / "m.tsv").write_text(manifest.read_text().splitlines()[0] + "\n" + "\n".join(rows) + "\n")
    assert check_corpus.main([str(tmp_path / "m.tsv"), str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.count("  all: 2 maps, 4 readings: right 4 (100.0 %), wrong 0 (0.0 %), undecided 0 (0.0 %)") == 2
    assert out.count("  with a mesh: 2 maps, 4 readings: right 4 (100.0 %)") == 2
    assert "truth known: 2 maps" in out and "set tuning: 2 maps" in out
    # a map embedded in a GLB: the row's path is the GLB, its map the named material's normal image
    row = "local\tassets/example.glb\t-\tours\topengl\tbaked here\tglb\tassets/example.glb#bumps"
    (tmp_path / "g.tsv").write_text(manifest.read_text().splitlines()[0] + "\n" + row + "\n")
    assert check_corpus.main([str(tmp_path / "g.tsv"), str(tmp_path), "--material-checks"]) == 0
    out = capsys.readouterr().out
    assert out.count("  all: 1 maps, 2 readings: right 2 (100.0 %)") == 2
    assert "example.glb (opengl, known): clean" in out and "opengl maps (known): 1 of 1 clean" in out


def test_island_cells_equal_a_triangle_by_triangle_reading():
    """island_cells rasterises small triangles together (docs/check.md: 2M triangles in 3.0 s, not
    85.5 s): the same cells as testing each triangle's box on its own, on triangles of every size
    (a texel to half the map, slivers, zero area, some past the tile's edge)."""
    from polarbump_gl.check.islands import island_cells
    from polarbump_gl.scene.mesh import Mesh

    rng = np.random.default_rng(7)
    n, shape = 3000, (97, 131)
    centre = rng.uniform(0, 1, (n, 1, 2))
    scale = 10.0 ** rng.uniform(-3, -0.3, (n, 1, 1))
    uv = (centre + scale * rng.normal(size=(n, 3, 2))).reshape(-1, 2)
    uv[:30] = uv[30:60]  # some zero-area triangles: a corner repeated
    idx = np.arange(3 * n).reshape(n, 3)
    idx[:10, 2] = idx[:10, 1]
    mesh = Mesh(np.column_stack([uv, np.zeros(len(uv))]), np.tile([0.0, 0.0, 1.0], (len(uv), 1)), uv, idx)
    h, w = shape
    want = np.zeros((h - 1, w - 1), bool)
    cu, cv = (np.arange(w - 1) + 1.0) / w, 1.0 - (np.arange(h - 1) + 1.0) / h
    for tri in uv[idx]:
        tri = tri - np.floor(tri.min(axis=0))
        if (tri.max(axis=0) > 1.0).any():
            continue  # past the tile's edge: not read (island_cells covers all when most triangles are)
        (x0, y0), (x1, y1), (x2, y2) = tri
        d = (y1 - y2) * (x0 - x2) + (x2 - x1) * (y0 - y2)
        if abs(d) < 1e-14:
            continue
        a = ((y1 - y2) * (cu[None] - x2) + (x2 - x1) * (cv[:, None] - y2)) / d
        b = ((y2 - y0) * (cu[None] - x2) + (x0 - x2) * (cv[:, None] - y2)) / d
        want |= (a >= 0) & (b >= 0) & (a + b <= 1)
    got = island_cells(mesh, np.arange(n), shape)
    assert got.sum() > 0.3 * got.size  # a real mix of covered and not
    assert np.array_equal(got, want)


def test_island_ids_are_np_unique_ranks():
    """layout's row ids by lexsort equal np.unique(axis=0)'s inverse, ties and -0.0 included."""
    from polarbump_gl.check.islands import _ids

    rng = np.random.default_rng(3)
    keys = np.round(rng.normal(size=(5000, 5)), 1)
    keys[:2000:7] = keys[3:2003:7]  # repeated rows
    keys[::11, 2] = -0.0
    keys[1::11, 2] = 0.0
    assert np.array_equal(_ids(keys), np.unique(keys, axis=0, return_inverse=True)[1].reshape(-1))
