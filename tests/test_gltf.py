import base64
import io
import json
import struct

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.errors import InputError
from polarbump_gl.formats.gltf.reader import read_gltf

# float32 storage of exact small values, then float64 maths: 1e-6 covers rounding.
TOL = 1e-6
S2 = np.sqrt(0.5)


class Builder:
    """Collect arrays into one binary buffer with bufferViews and accessors."""

    def __init__(self):
        self.bin = bytearray()
        self.views, self.accessors = [], []

    def view(self, raw: bytes) -> int:
        self.bin += b"\0" * (-len(self.bin) % 4)
        self.views.append({"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(raw)})
        self.bin += raw
        return len(self.views) - 1

    def add(self, arr, ctype=5126, **extra) -> int:
        arr = np.asarray(arr)
        dtype = {5126: "<f4", 5123: "<u2", 5125: "<u4", 5121: "<u1"}[ctype]
        arr2 = arr.reshape(len(arr), -1)
        kind = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4"}[arr2.shape[1]]
        self.accessors.append(
            {
                "bufferView": self.view(arr2.astype(dtype).tobytes()),
                "componentType": ctype,
                "count": len(arr2),
                "type": kind,
                **extra,
            }
        )
        return len(self.accessors) - 1

    def doc(self, **rest) -> dict:
        return {
            "asset": {"version": "2.0"},
            "buffers": [{"byteLength": len(self.bin)}],
            "bufferViews": self.views,
            "accessors": self.accessors,
            **rest,
        }


def glb_bytes(doc: dict, binary: bytes) -> bytes:
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    binary = bytes(binary) + b"\0" * (-len(binary) % 4)
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def png_bytes(arr) -> bytes:
    out = io.BytesIO()
    Image.fromarray(np.asarray(arr, np.uint8), "RGB").save(out, format="PNG")
    return out.getvalue()


NORMAL_PIXELS = np.zeros((4, 4, 3), np.uint8) + np.array([128, 128, 255], np.uint8)
NORMAL_PIXELS[0, 0] = (10, 20, 30)  # marks row 0 (top) as stored

QUAD_POS = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
QUAD_NRM = np.array([[0, 0, 1], [S2, S2, 0], [0, 0, 1], [0, 0, 1]], float)
QUAD_UV = np.array([[0, 0], [1, 0], [1, 0.25], [0, 1]], float)
QUAD_TAN = np.array([[1, 0, 0, 1]] * 3 + [[1, 0, 0, -1]], float)


def scene(mutate=None):
    """Two primitives (two materials), one mesh used by a transformed and an identity node."""
    b = Builder()
    quad = {
        "attributes": {
            "POSITION": b.add(QUAD_POS),
            "NORMAL": b.add(QUAD_NRM),
            "TEXCOORD_0": b.add(QUAD_UV),
            "TEXCOORD_1": b.add(QUAD_UV * 0.5),
            "TANGENT": b.add(QUAD_TAN),
        },
        "indices": b.add(np.array([0, 1, 2, 0, 2, 3]), 5123),
        "material": 0,
    }
    tri = {"attributes": {"POSITION": b.add(QUAD_POS[:3] + 5)}, "material": 1}
    image_view = b.view(png_bytes(NORMAL_PIXELS))
    doc = b.doc(
        meshes=[{"primitives": [quad, tri]}],
        nodes=[
            {"children": [1]},
            # 90 degrees about z, mirroring scale: det = 2 * 3 * -1 < 0.
            {"mesh": 0, "translation": [1, 2, 3], "rotation": [0, 0, S2, S2], "scale": [2, 3, -1]},
            {"mesh": 0},
        ],
        scenes=[{"nodes": [0, 2]}],
        scene=0,
        images=[{"bufferView": image_view, "mimeType": "image/png"}],
        textures=[{"source": 0}],
        materials=[
            {
                "name": "bumpy",
                "doubleSided": True,
                "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 1, 1], "baseColorTexture": {"index": 0}},
                "normalTexture": {"index": 0, "scale": 0.5, "texCoord": 1},
            },
            {"name": "plain"},
        ],
    )
    if mutate:
        mutate(doc, b)
    return doc, b.bin


def write(tmp_path, doc, binary, name="m.glb"):
    p = tmp_path / name
    p.write_bytes(glb_bytes(doc, binary))
    return p


@pytest.fixture
def prims(tmp_path):
    return read_gltf(write(tmp_path, *scene()))


def test_instances_and_materials(prims):
    assert len(prims) == 4  # 2 primitives x 2 node instances
    quad, tri, quad_id, tri_id = prims
    assert quad.material is quad_id.material and quad.material.name == "bumpy"
    assert tri.material.name == "plain" and tri.material.normal_image is None
    np.testing.assert_array_equal(tri.indices, [[0, 1, 2]])  # generated for non-indexed
    np.testing.assert_array_equal(quad.indices, [[0, 1, 2], [0, 2, 3]])
    assert quad.indices.dtype == np.int64


def test_transformed_positions(prims):
    # p -> R_z90(S p) + t, with S = diag(2, 3, -1), R_z90 (x, y) -> (-y, x), t = (1, 2, 3).
    expected = [[1, 2, 3], [1, 4, 3], [-2, 4, 3], [-2, 2, 3]]
    np.testing.assert_allclose(prims[0].positions, expected, atol=TOL)
    np.testing.assert_allclose(prims[2].positions, QUAD_POS, atol=TOL)


def test_normals_use_inverse_transpose(prims):
    n = prims[0].normals
    # (R S)^-T = R S^-1: (0,0,1) -> (0,0,-1); (1,1,0) -> R (1/2, 1/3, 0) ~ (-2, 3, 0).
    np.testing.assert_allclose(n[0], [0, 0, -1], atol=TOL)
    np.testing.assert_allclose(n[1], np.array([-2, 3, 0]) / np.sqrt(13), atol=TOL)
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1, atol=TOL)


def test_tangents_flip_under_mirror(prims):
    t = prims[0].tangents
    # (1,0,0) -> R S (1,0,0) = (0,2,0), normalized; w negated because det < 0.
    np.testing.assert_allclose(t[:, :3], [[0, 1, 0]] * 4, atol=TOL)
    np.testing.assert_array_equal(t[:, 3], [-1, -1, -1, 1])
    np.testing.assert_array_equal(prims[2].tangents[:, 3], [1, 1, 1, -1])  # identity keeps w


def test_texcoords_flipped(prims):
    uv0, uv1 = prims[0].texcoords
    np.testing.assert_allclose(uv0, np.column_stack([QUAD_UV[:, 0], 1 - QUAD_UV[:, 1]]), atol=TOL)
    np.testing.assert_allclose(uv1[:, 1], 1 - QUAD_UV[:, 1] * 0.5, atol=TOL)
    assert prims[1].texcoords == []


def test_material_fields(prims):
    m = prims[0].material
    assert m.double_sided and m.normal_scale == 0.5 and m.normal_texcoord == 1
    np.testing.assert_array_equal(m.base_color_factor, [0.5, 0.25, 1, 1])
    assert m.normal_image.size == (4, 4)
    assert m.normal_image.convert("RGB").getpixel((0, 0)) == (10, 20, 30)  # row 0 as stored
    assert m.base_color_image is m.normal_image and m.base_color_texcoord == 0
    d = prims[1].material
    assert not d.double_sided and d.normal_scale == 1.0
    np.testing.assert_array_equal(d.base_color_factor, [1, 1, 1, 1])


def test_matches_trimesh(tmp_path):
    trimesh = pytest.importorskip("trimesh")
    path = write(tmp_path, *scene())
    ours = np.concatenate([p.positions for p in read_gltf(path)])
    theirs = trimesh.load_scene(path).to_geometry().vertices
    # Both are float32 data with float64 transforms; compare as sorted vertex sets.
    np.testing.assert_allclose(np.unique(ours.round(5), axis=0), np.unique(np.asarray(theirs).round(5), axis=0))


def test_gltf_with_external_bin_and_data_uri(tmp_path):
    doc, binary = scene()
    (tmp_path / "data.bin").write_bytes(bytes(binary))
    doc["buffers"] = [{"uri": "data.bin", "byteLength": len(binary)}]
    (tmp_path / "a.gltf").write_text(json.dumps(doc))
    doc["buffers"] = [
        {"uri": "data:application/octet-stream;base64," + base64.b64encode(binary).decode(), "byteLength": len(binary)}
    ]
    (tmp_path / "b.gltf").write_text(json.dumps(doc))
    ref = read_gltf(write(tmp_path, *scene()))
    for name in ("a.gltf", "b.gltf"):
        got = read_gltf(tmp_path / name)
        np.testing.assert_array_equal(got[0].positions, ref[0].positions)
        assert got[0].material.normal_image.size == (4, 4)


def test_image_by_relative_uri(tmp_path):
    (tmp_path / "n.png").write_bytes(png_bytes(NORMAL_PIXELS))
    doc, binary = scene(lambda d, b: d.__setitem__("images", [{"uri": "n.png"}]))
    prims = read_gltf(write(tmp_path, doc, binary))
    assert prims[0].material.normal_image.getpixel((0, 0)) == (10, 20, 30)


def test_matrix_node(tmp_path):
    def mutate(doc, b):
        # Column-major: translation lives in elements 12..14.
        doc["nodes"][1] = {"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 7, 8, 9, 1]}

    prims = read_gltf(write(tmp_path, *scene(mutate)))
    np.testing.assert_allclose(prims[0].positions, QUAD_POS + [7, 8, 9], atol=TOL)


def test_normalized_uint8_texcoords(tmp_path):
    def mutate(doc, b):
        prim = doc["meshes"][0]["primitives"][0]
        prim["attributes"]["TEXCOORD_0"] = b.add(
            np.array([[0, 0], [255, 0], [255, 51], [0, 255]]), 5121, normalized=True
        )
        doc["buffers"][0]["byteLength"] = len(b.bin)

    prims = read_gltf(write(tmp_path, *scene(mutate)))
    # 51/255 = 0.2 exactly in decimal; float64 division error is ~1e-16.
    np.testing.assert_allclose(prims[0].texcoords[0][2], [1, 0.8], atol=1e-12)


# --- bad input --------------------------------------------------------------------


def expect_error(path, *words):
    with pytest.raises(InputError) as info:
        read_gltf(path)
    msg = str(info.value)
    assert str(path) in msg and "\n" not in msg
    for w in words:
        assert w in msg, msg
    return msg


def test_random_bytes(tmp_path):
    p = tmp_path / "junk.glb"
    p.write_bytes(np.random.default_rng(1).integers(0, 256, 500, dtype=np.uint8).tobytes())
    expect_error(p, "not a glTF")


def test_truncated(tmp_path):
    p = tmp_path / "t.glb"
    p.write_bytes(glb_bytes(*scene())[:-40])
    expect_error(p, "truncated")
    p.write_bytes(b"glTF\x02\0")
    expect_error(p, "truncated")


def test_accessor_past_buffer(tmp_path):
    doc, binary = scene(lambda d, b: d["accessors"][0].__setitem__("count", 1000))
    msg = expect_error(write(tmp_path, doc, binary), "accessor 0", "past the end")
    assert "bytes 0..12000" in msg


def test_buffer_view_past_buffer(tmp_path):
    doc, binary = scene(lambda d, b: d["bufferViews"][0].__setitem__("byteLength", 10**6))
    expect_error(write(tmp_path, doc, binary), "bufferView 0", "past the end of buffer 0")


def test_texture_index_out_of_range(tmp_path):
    doc, binary = scene(lambda d, b: d["materials"][0]["normalTexture"].__setitem__("index", 5))
    expect_error(write(tmp_path, doc, binary), "texture", "out of range")


def test_material_index_out_of_range(tmp_path):
    doc, binary = scene(lambda d, b: d["meshes"][0]["primitives"][1].__setitem__("material", 9))
    expect_error(write(tmp_path, doc, binary), "material index 9", "out of range")


def test_vertex_index_out_of_range(tmp_path):
    def mutate(doc, b):
        doc["meshes"][0]["primitives"][0]["indices"] = b.add(np.array([0, 1, 7]), 5125)
        doc["buffers"][0]["byteLength"] = len(b.bin)

    expect_error(write(tmp_path, *scene(mutate)), "index 7", "out of range of 4 vertices")


def test_undecodable_image(tmp_path):
    def mutate(doc, b):
        doc["images"] = [{"bufferView": b.view(b"\x89PNG not really"), "mimeType": "image/png"}]
        doc["buffers"][0]["byteLength"] = len(b.bin)

    expect_error(write(tmp_path, *scene(mutate)), "image 0", "cannot decode image")


def test_nan_position(tmp_path):
    def mutate(doc, b):
        pos = QUAD_POS.copy()
        pos[2, 1] = np.nan
        doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = b.add(pos)
        doc["buffers"][0]["byteLength"] = len(b.bin)

    expect_error(write(tmp_path, *scene(mutate)), "POSITION", "NaN")


def test_unsupported_mode_and_sparse(tmp_path):
    doc, binary = scene(lambda d, b: d["meshes"][0]["primitives"][0].__setitem__("mode", 1))
    expect_error(write(tmp_path, doc, binary), "mode 1", "LINES")
    doc, binary = scene(lambda d, b: d["accessors"][0].__setitem__("sparse", {"count": 1}))
    # read since gltf_sparse.py (tests/test_gltf_compressed.py); one without its indices is one line
    expect_error(write(tmp_path, doc, binary, "s.glb"), "accessor 0 sparse indices must be a JSON object")


def test_missing_file(tmp_path):
    expect_error(tmp_path / "nope.glb", "no such file")


def test_an_untextured_gltf_keeps_its_uvs_for_a_map_given_on_the_command_line(tmp_path):
    """A GLB with no texture still carries TEXCOORD_0: --normal-map reads it (it was zeroed)."""
    from polarbump_gl.builtin.primitives import plane
    from polarbump_gl.formats.gltf.writer import write_glb
    from polarbump_gl.formats.loader import load_mesh_file

    mesh = plane(n=4, uv_repeat=(3.0, 2.0))
    loaded = load_mesh_file(write_glb(tmp_path / "p.glb", [(mesh, 0)], [{}])).mesh
    assert np.abs(loaded.uvs - mesh.uvs).max() < 1e-6  # the file stores float32 UVs
