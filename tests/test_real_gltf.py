"""glTF as real files use it (issue 18): KHR_texture_transform on every map the renderer reads,
with the tangent frame turned under a rotated normal map; texCoord 1; alphaMode MASK and BLEND;
extensions that change what is read. Each test failed on the tree before."""

import io
import json
import logging
import re
import struct

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.builtin.primitives import bump_normals, encode_normals_8bit, plane
from polarbump_gl.errors import InputError
from polarbump_gl.formats.gltf.writer import write_glb
from polarbump_gl.formats.loader import scene_from_file
from polarbump_gl.formats.output.frame import to_srgb8
from polarbump_gl.geometry.tangents import compute_tangents
from polarbump_gl.metrics import measure_pair
from polarbump_gl.reference.frame import visibility_buffer
from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.mesh import Mesh

from . import third_party

pytestmark = pytest.mark.gl

SIZE = (96, 96)


def transform_matrix(*args):
    """gltf_texture.transform_matrix, imported late: on a tree without it, only the tests
    that use it fail (each test here is a regression test that failed there)."""
    from polarbump_gl.formats.gltf.texture_transform import transform_matrix

    return transform_matrix(*args)


def _png(pixels, mode=None) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(np.asarray(pixels, np.uint8), mode).save(buf, format="PNG")
    return buf.getvalue()


NORMAL_PNG = _png(np.asarray(encode_normals_8bit(bump_normals(64, 3))))
BASE_PNG = _png(np.dstack([*np.meshgrid(np.linspace(0, 255, 16), np.linspace(255, 0, 16)), np.full((16, 16), 90)]))


def _split(path):
    data = path.read_bytes()
    jlen = struct.unpack_from("<I", data, 12)[0]
    blen = struct.unpack_from("<I", data, 20 + jlen)[0]
    return json.loads(data[20 : 20 + jlen]), bytearray(data[28 + jlen : 28 + jlen + blen])


def _join(path, doc, binary):
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    binary = bytes(binary) + b"\0" * (-len(binary) % 4)
    doc["buffers"][0]["byteLength"] = len(binary)
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(binary), 0x004E4942) + binary
    path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    return path


def _add_image(doc, binary, png: bytes) -> int:
    """A texture of `png` stored in the binary chunk; its texture index."""
    binary.extend(b"\0" * (-len(binary) % 4))
    doc["bufferViews"].append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(png)})
    binary.extend(png)
    doc.setdefault("images", []).append({"bufferView": len(doc["bufferViews"]) - 1, "mimeType": "image/png"})
    doc.setdefault("textures", []).append({"source": len(doc["images"]) - 1})
    return len(doc["textures"]) - 1


def _glb(tmp_path, name, mesh, change=None, normal=True):
    """A one-plane GLB (normal map unless told otherwise), its JSON changed by `change(doc, bin)`."""
    p = write_glb(tmp_path / name, [(mesh, 0)], [{"name": "m", "normal_png": NORMAL_PNG if normal else None}])
    doc, binary = _split(p)
    if change is not None:
        change(doc, binary)
    return _join(p, doc, binary)


def _view(scene):
    scene.camera = Camera(np.array([0.3, -0.4, 2.6]), np.zeros(3), np.array([0.0, 1.0, 0.0]), 40.0)
    return scene


def _frame(renderer, path, method="tbn"):
    f = renderer.render(_view(scene_from_file(path)), method, SIZE, "bilinear")
    return to_srgb8(f.color, f.mask).astype(int), f


# -- KHR_texture_transform -----------------------------------------------------------------


def test_transform_direction_is_the_extensions_own_example():
    """The extension's example: offset (0, 1), rotation pi/2, scale 0.5 reads the lower-left
    quadrant of the image (glTF UV, v down), rotated: (0,0) -> (0,1), (1,0) -> (0,0.5),
    (1,1) -> (0.5,0.5). The opposite rotation would read outside the image."""
    m = transform_matrix((0.0, 1.0), np.pi / 2, (0.5, 0.5))
    got = [m @ [u, v, 1.0] for u, v in ((0, 0), (1, 0), (1, 1), (0, 1))]
    want = [(0, 1), (0, 0.5), (0.5, 0.5), (0.5, 1)]
    assert np.abs(np.array(got)[:, :2] - want).max() < 1e-12


def test_texture_transform_test_model_is_read_and_matches_the_reference(renderer):
    """Khronos's TextureTransformTest (CC0): no warning of an unread extension, the "Offset U"
    quad's UVs moved by half the image, and GL equal to the float64 reference."""
    scene = third_party.scene("TextureTransformTest")
    names = [m.name for m in scene.materials]
    faces = np.flatnonzero(scene.mesh.face_materials == names.index("Offset U"))
    u = scene.mesh.uvs[scene.mesh.indices[faces].reshape(-1), 0]
    # the file's u runs 0 .. 0.5 and the offset adds 0.5 (float32 storage: 1e-6)
    assert abs(u.min() - 0.5) < 1e-6 and abs(u.max() - 1.0) < 1e-6
    p = measure_pair(renderer, scene, "tbn", (160, 120))
    # float32 GLSL against float64 on the same pixels: the project's 2/255 on 99.9 % of them
    assert p.implementation["all"]["fraction_within_tolerance"] >= 0.999


def test_required_texture_transform_is_accepted(tmp_path):
    def change(doc, _):
        doc["extensionsUsed"] = doc["extensionsRequired"] = ["KHR_texture_transform"]

    scene = scene_from_file(_glb(tmp_path, "req.glb", plane(2.0, 2), change))
    assert scene.material.normal_map is not None


def _transformed(doc, _, rotation=0.7, scale=(1.5, 0.8), offset=(0.2, -0.1), tex_coord=None):
    ext = {"offset": list(offset), "rotation": rotation, "scale": list(scale)}
    if tex_coord is not None:
        ext["texCoord"] = tex_coord
    doc["materials"][0]["normalTexture"]["extensions"] = {"KHR_texture_transform": ext}
    doc["extensionsUsed"] = ["KHR_texture_transform"]


def _baked(mesh, rotation=0.7, scale=(1.5, 0.8), offset=(0.2, -0.1)):
    """The same plane with the transform applied to its UVs in the file (glTF UV space), by
    the extension's formula written out here: u' = ou + sx (c u) + sy (s v), v' = ov - sx s u + sy c v."""
    c, s = np.cos(rotation), np.sin(rotation)
    u, v = mesh.uvs[:, 0] * scale[0], (1.0 - mesh.uvs[:, 1]) * scale[1]
    t = np.column_stack([offset[0] + c * u + s * v, offset[1] - s * u + c * v])
    return Mesh(mesh.positions, mesh.normals, np.column_stack([t[:, 0], 1.0 - t[:, 1]]), mesh.indices, None, "baked")


def test_rotated_normal_map_turns_the_files_tangent_frame(renderer, tmp_path):
    """A file's own TANGENT is in TEXCOORD_0's frame; under a rotated, non-uniformly scaled
    normal map the map's x and y lie along the transformed coordinates. Rendered from the
    file's tangents turned with the transform, the frame equals the one generated from UVs
    that already hold the transform; left unturned, it differs by tens of levels."""
    mesh = plane(2.0, 4)
    with_tangents = Mesh(mesh.positions, mesh.normals, mesh.uvs, mesh.indices, compute_tangents(mesh), "t")
    turned, f_turned = _frame(renderer, _glb(tmp_path, "t.glb", with_tangents, _transformed))
    baked, f_baked = _frame(renderer, _glb(tmp_path, "b.glb", _baked(mesh)))
    assert np.array_equal(f_turned.mask, f_baked.mask)
    # two float32 paths to one frame (a turned tangent vs one generated): 1 level is rounding
    assert np.abs(turned - baked).max() <= 1
    unturned, _ = _frame(renderer, _glb(tmp_path, "u.glb", with_tangents, lambda d, b: _transformed(d, b, 0.0)))
    assert np.abs(unturned - baked).max() > 20  # the test can tell a wrong frame


def test_texcoord_override_reads_texcoord_1(renderer, tmp_path):
    """KHR_texture_transform's texCoord picks the set: TEXCOORD_1 here holds the baked UVs."""
    mesh, baked = plane(2.0, 4), _baked(plane(2.0, 4))

    def change(doc, binary):
        _transformed(doc, binary, 0.0, (1.0, 1.0), (0.0, 0.0), tex_coord=1)
        _add_texcoord_1(doc, binary, baked.uvs)

    got, _ = _frame(renderer, _glb(tmp_path, "tc1.glb", mesh, change))
    want, _ = _frame(renderer, _glb(tmp_path, "b.glb", baked))
    assert np.abs(got - want).max() <= 1  # the same UVs, the same frame: float32 rounding at most


def _add_texcoord_1(doc, binary, uvs):
    """TEXCOORD_1 = `uvs` (our convention) on the plane's primitive."""
    raw = np.column_stack([uvs[:, 0], 1.0 - uvs[:, 1]]).astype("<f4").tobytes()
    binary.extend(b"\0" * (-len(binary) % 4))
    doc["bufferViews"].append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(raw)})
    binary.extend(raw)
    acc = {"bufferView": len(doc["bufferViews"]) - 1, "componentType": 5126, "count": len(uvs), "type": "VEC2"}
    doc["accessors"].append(acc)
    doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_1"] = len(doc["accessors"]) - 1


@pytest.mark.parametrize("how", ["transform", "texCoord 1"])
def test_base_colour_on_its_own_coordinates(renderer, tmp_path, how):
    """The base colour under its own transform, or on TEXCOORD_1 while the normal map reads
    TEXCOORD_0 (Mesh.base_uvs, in_uv_base in GLSL): GL equals the float64 reference, and the
    colours moved from the plain file's."""
    mesh = plane(2.0, 4)

    def change(doc, binary, own=True):
        tex = _add_image(doc, binary, BASE_PNG)
        info = {"index": tex}
        if own and how == "transform":
            info["extensions"] = {"KHR_texture_transform": {"offset": [0.25, 0.0], "rotation": 0.4}}
            doc["extensionsUsed"] = ["KHR_texture_transform"]
        elif own:
            _add_texcoord_1(doc, binary, _baked(mesh).uvs)
            info["texCoord"] = 1
        doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = info

    path = _glb(tmp_path, "base.glb", mesh, change)
    scene = _view(scene_from_file(path))
    assert scene.mesh.base_uvs is not None
    p = measure_pair(renderer, scene, "tbn", SIZE)
    # as in tests/test_reference.py: 2/255 on 99.9 % of covered pixels
    assert p.implementation["all"]["fraction_within_tolerance"] >= 0.999
    plain, _ = _frame(renderer, _glb(tmp_path, "plain.glb", mesh, lambda d, b: change(d, b, False)))
    got, _ = _frame(renderer, path)
    assert np.abs(got - plain).max() > 20


# -- alphaMode -------------------------------------------------------------------------------


def _two_planes(tmp_path, name, mode, cutoff=None, factor_alpha=1.0, alpha_image=True):
    """A front plane (material 0, alphaMode `mode`) half transparent by its base colour's alpha
    (left half 0, right half 255), over a back plane (material 1, opaque, another colour)."""
    front, back = plane(2.0, 4), plane(3.0, 4)
    back = Mesh(back.positions - [0.0, 0.0, 0.6], back.normals, back.uvs, back.indices, None, "back")
    alpha = np.zeros((8, 8), np.uint8)
    alpha[:, 4:] = 255
    rgba = _png(np.dstack([np.full((8, 8, 3), 200, np.uint8), alpha]), "RGBA")
    p = write_glb(
        tmp_path / name, [(front, 0), (back, 1)], [{"name": "front"}, {"name": "back", "base_color": (0.1, 0.2, 0.9)}]
    )
    doc, binary = _split(p)
    mat = doc["materials"][0]
    mat["alphaMode"] = mode
    if cutoff is not None:
        mat["alphaCutoff"] = cutoff
    mat["pbrMetallicRoughness"]["baseColorFactor"][3] = factor_alpha
    if alpha_image:
        mat["pbrMetallicRoughness"]["baseColorTexture"] = {"index": _add_image(doc, binary, rgba)}
    return _join(p, doc, binary)


def test_alpha_mask_discards_below_the_cutoff_and_the_reference_agrees(renderer, tmp_path):
    scene = _view(scene_from_file(_two_planes(tmp_path, "mask.glb", "MASK", 0.5)))
    assert scene.material.alpha_cutoff == 0.5 and scene.material.alpha_map is not None
    p = measure_pair(renderer, scene, "tbn", SIZE)  # asserts equal coverage of GL and reference
    assert p.implementation["all"]["fraction_within_tolerance"] >= 0.999  # 2/255 on 99.9 %, as everywhere
    _, tri, _ = visibility_buffer(renderer, scene, SIZE)
    mask = p.gl.mask
    front = (scene.mesh.face_materials[tri] == 0) & mask
    h, w = mask.shape
    cols = np.nonzero(front.any(axis=0))[0]
    # the front plane is seen only where its texture's alpha is 1: its right half
    assert front.any() and cols.min() > w // 2 - 8, cols.min()
    # through its left half the back plane shows (its blue base colour)
    left = mask & ~front & (np.arange(w)[None, :] < w // 2)
    assert left.sum() > 100 and np.all(p.gl.color[left][:, 2] > p.gl.color[left][:, 0])
    opaque = _view(scene_from_file(_two_planes(tmp_path, "opaque.glb", "OPAQUE")))
    _, tri_o, _ = visibility_buffer(renderer, opaque, SIZE)
    assert ((opaque.mesh.face_materials[tri_o] == 0) & mask).sum() > 1.5 * front.sum()


def test_alpha_mask_factor_alone_hides_the_material(renderer, tmp_path):
    scene = _view(scene_from_file(_two_planes(tmp_path, "f.glb", "MASK", 0.5, 0.3, alpha_image=False)))
    f = renderer.render(scene, "tbn", SIZE, "bilinear")
    _, tri, _ = visibility_buffer(renderer, scene, SIZE)
    assert not ((scene.mesh.face_materials[tri] == 0) & f.mask).any()


def test_alpha_blend_is_opaque_with_one_warning(renderer, tmp_path, caplog):
    with caplog.at_level(logging.WARNING, logger="polarbump_gl"):
        scene = scene_from_file(_two_planes(tmp_path, "blend.glb", "BLEND"))
    notes = [r.getMessage() for r in caplog.records if "BLEND" in r.getMessage()]
    assert len(notes) == 1 and notes[0].endswith(
        "material front: alphaMode BLEND is rendered opaque (no blending here)"
    )
    assert scene.material.alpha_cutoff is None


# -- extensions --------------------------------------------------------------------------------


def test_an_unsupported_used_extension_that_changes_what_is_read_is_named(tmp_path, caplog):
    def change(doc, _):
        doc["extensionsUsed"] = ["KHR_lights_punctual", "KHR_materials_pbrSpecularGlossiness", "KHR_texture_transform"]

    with caplog.at_level(logging.WARNING, logger="polarbump_gl"):
        scene_from_file(_glb(tmp_path, "ext.glb", plane(2.0, 2), change))
    notes = [r.getMessage() for r in caplog.records if "not supported here" in r.getMessage()]
    assert len(notes) == 1 and "uses KHR_materials_pbrSpecularGlossiness, not supported here" in notes[0], notes


def test_a_required_unsupported_extension_is_still_refused(tmp_path):
    def change(doc, _):
        doc["extensionsUsed"] = doc["extensionsRequired"] = [
            "EXT_mesh_gpu_instancing"
        ]  # Draco is read since gltf/draco.py

    with pytest.raises(InputError, match="requires unsupported extension EXT_mesh_gpu_instancing"):
        scene_from_file(_glb(tmp_path, "instancing.glb", plane(2.0, 2), change))


# -- samplers --------------------------------------------------------------------------------
CLAMP, MIRRORED, REPEAT = 33071, 33648, 10497


def _sampled(tmp_path, name, wrap, normal_too=True):
    """A plane whose UVs run -0.5 .. 1.5 (half of it outside the image), base colour and normal
    map both read through one sampler with wrapS = wrapT = `wrap` (None: no sampler)."""
    p0 = plane(2.0, 4)
    mesh = Mesh(p0.positions, p0.normals, p0.uvs * 2.0 - 0.5, p0.indices, None, "wide-uv")

    def change(doc, binary):
        tex = _add_image(doc, binary, BASE_PNG)
        doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": tex}
        if wrap is not None:
            doc["samplers"] = [{"wrapS": wrap, "wrapT": wrap}]
            for t in doc["textures"] if normal_too else doc["textures"][tex : tex + 1]:
                t["sampler"] = 0

    return _glb(tmp_path, name, mesh, change)


def test_clamp_to_edge_is_read_drawn_and_mirrored_by_the_reference(renderer, tmp_path):
    """TextureTransformTest's sampler (CLAMP_TO_EDGE): beyond the unit square each map shows its
    edge texels, in GL and in the float64 reference alike, and the frame differs from REPEAT's."""
    scene = _view(scene_from_file(_sampled(tmp_path, "clamp.glb", CLAMP)))
    assert scene.material.base_wrap == ("clamp", "clamp") and scene.material.normal_wrap == ("clamp", "clamp")
    p = measure_pair(renderer, scene, "tbn", SIZE)
    # as in tests/test_reference.py: 2/255 on 99.9 % of covered pixels
    assert p.implementation["all"]["fraction_within_tolerance"] >= 0.999
    clamped, _ = _frame(renderer, _sampled(tmp_path, "clamp2.glb", CLAMP))
    repeated, _ = _frame(renderer, _sampled(tmp_path, "repeat.glb", REPEAT))
    default, _ = _frame(renderer, _sampled(tmp_path, "none.glb", None))
    assert np.array_equal(repeated, default)  # no sampler: REPEAT, as the spec says
    assert np.abs(clamped - repeated).max() > 50


def test_each_texture_keeps_its_own_sampler(tmp_path):
    scene = scene_from_file(_sampled(tmp_path, "one.glb", CLAMP, normal_too=False))
    assert scene.material.base_wrap == ("clamp", "clamp") and scene.material.normal_wrap == ("repeat", "repeat")


def test_texture_transform_test_model_clamps_as_its_sampler_says():
    """The model's one sampler is CLAMP_TO_EDGE; the textures that name it clamp, the others
    (its marker images) repeat."""
    path = third_party.ASSET_DIR / third_party.ASSETS["TextureTransformTest"]
    doc = json.loads(path.read_text())
    want = {
        m["name"]: "clamp"
        if "sampler" in doc["textures"][m["pbrMetallicRoughness"]["baseColorTexture"]["index"]]
        else "repeat"
        for m in doc["materials"]
    }
    got = {m.name: m.base_wrap for m in third_party.scene("TextureTransformTest").materials}
    assert {k: (v, v) for k, v in want.items()} == got
    assert sorted(set(want.values())) == ["clamp", "repeat"]


def test_mirrored_repeat_is_drawn_as_repeat_with_one_warning(tmp_path, caplog):
    with caplog.at_level(logging.WARNING, logger="polarbump_gl"):
        scene = scene_from_file(_sampled(tmp_path, "mirror.glb", MIRRORED))
    notes = [r.getMessage() for r in caplog.records if "MIRRORED_REPEAT" in r.getMessage()]
    assert len(notes) == 1 and notes[0].endswith("sampler 0: MIRRORED_REPEAT is drawn as REPEAT (not supported here)")
    assert scene.material.base_wrap == ("repeat", "repeat")


@pytest.mark.parametrize(
    "sampler, problem",
    [(3, "normal texture sampler index 3 out of range (file has 1 samplers)"), ("x", "textures[0].sampler: expected")],
)
def test_a_bad_sampler_is_one_line_naming_it(tmp_path, sampler, problem):
    def change(doc, _):
        doc["samplers"] = [{"wrapS": CLAMP}]
        doc["textures"][0]["sampler"] = sampler

    with pytest.raises(InputError, match=re.escape(problem)):
        scene_from_file(_glb(tmp_path, "bad.glb", plane(2.0, 2), change))


def test_an_unknown_wrap_mode_is_refused_by_name(tmp_path):
    def change(doc, _):
        doc["samplers"] = [{"wrapS": 1234}]
        doc["textures"][0]["sampler"] = 0

    with pytest.raises(InputError, match=r"samplers\[0\]\.wrapS"):
        scene_from_file(_glb(tmp_path, "wrap.glb", plane(2.0, 2), change))
