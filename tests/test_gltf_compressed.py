"""Compressed and sparse glTF: KHR_draco_mesh_compression (the draco extra, formats/gltf/draco.py)
on a real Draco sample and on a Draco copy of assets/example.glb; sparse accessors
(formats/gltf/sparse.py) with every index and byte range checked; meshopt and KTX2 files
refused in one line that names the converting command."""

import base64
import json
import struct
import sys
from pathlib import Path

import numpy as np
import pytest

from polarbump_gl.errors import InputError
from polarbump_gl.formats.gltf.reader import read_gltf
from polarbump_gl.formats.loader import scene_from_file

from .cli_run import run_cli
from .draco_files import draco_copy, read_glb, write_glb

BOX = Path(__file__).resolve().parents[1] / "assets" / "third_party" / "BoxDraco"
EXAMPLE = Path(__file__).resolve().parents[1] / "assets" / "example.glb"
SIZE = (160, 120)


def _error(path) -> str:
    with pytest.raises(InputError) as info:
        read_gltf(path)
    return str(info.value)


# --- Draco ------------------------------------------------------------------------------


def test_the_draco_sample_decodes_to_the_uncompressed_box():
    (draco,), (plain,) = read_gltf(BOX / "Box_Draco.glb"), read_gltf(BOX / "Box.glb")
    # the cube's coordinates are +-0.5 and its normals axes: exact at Draco's default 14 bits
    assert np.array_equal(draco.positions, plain.positions) and np.array_equal(draco.normals, plain.normals)
    assert np.array_equal(draco.indices, plain.indices) and draco.indices.shape == (12, 3)
    assert draco.positions.min() == -0.5 and draco.positions.max() == 0.5


@pytest.mark.gl
def test_the_draco_sample_renders_the_uncompressed_frame(renderer):
    draco, plain = scene_from_file(BOX / "Box_Draco.glb"), scene_from_file(BOX / "Box.glb")
    for method in ("tbn", "flat"):
        a, b = renderer.render(draco, method, SIZE, "bilinear"), renderer.render(plain, method, SIZE, "bilinear")
        assert np.array_equal(a.color, b.color) and a.mask.sum() > 3000, method  # the same vertices: bit-equal


def test_a_draco_copy_maps_every_attribute_by_its_id(tmp_path):
    """POSITION, NORMAL, TEXCOORD_0 and TANGENT (a Draco generic attribute) at ids 10, 9, 8, 7:
    not in the order the primitive lists them, so a reader taking them in order would fail."""
    path, ids = draco_copy(EXAMPLE, tmp_path / "example_draco.glb", bits=14)
    assert ids == {"TANGENT": 7, "TEXCOORD_0": 8, "NORMAL": 9, "POSITION": 10}
    (draco,), (plain,) = read_gltf(path), read_gltf(EXAMPLE)
    span = np.ptp(plain.positions, axis=0).max()
    # Draco quantises positions on a grid of span / (2^14 - 1) over the largest extent: half a step at most
    assert np.abs(draco.positions - plain.positions).max() <= 0.5 * span / (2**14 - 1) + 1e-7
    # normals, UVs and tangents the encoder was given no bits for stay float32: as stored
    assert np.array_equal(draco.normals, plain.normals) and np.array_equal(draco.tangents, plain.tangents)
    assert np.array_equal(draco.texcoords[0], plain.texcoords[0]) and np.array_equal(draco.indices, plain.indices)


@pytest.mark.gl
def test_a_draco_copy_renders_as_its_original(renderer, tmp_path):
    path, _ = draco_copy(EXAMPLE, tmp_path / "example_draco.glb", bits=20)
    draco, plain = scene_from_file(path), scene_from_file(EXAMPLE)
    for method in ("tbn", "polar", "flat"):
        a, b = renderer.render(draco, method, SIZE, "bilinear"), renderer.render(plain, method, SIZE, "bilinear")
        assert np.array_equal(a.mask, b.mask) and a.mask.sum() > 5000, method
        # 0.15 levels measured (tbn): 20-bit positions move by 2e-6 of the 2.2 span, far below a texel
        # of the 6x2-tiled bump map; 0.5 absorbs llvmpipe's float32 differences between CPUs, while a
        # wrong attribute (normals read as tangents) is tens of levels off
        assert np.abs(a.color - b.color).max() * 255 <= 0.5, method


def test_a_draco_attribute_given_the_wrong_id_is_one_line(tmp_path):
    wrong = {"TANGENT": 9, "TEXCOORD_0": 8, "NORMAL": 7, "POSITION": 10}  # normals and tangents swapped
    # (checked in the extension's order: TANGENT is named first)
    path, _ = draco_copy(EXAMPLE, tmp_path / "swapped.glb", ids=wrong)
    n = len(read_gltf(EXAMPLE)[0].positions)
    assert (
        _error(path) == f"{path}: mesh 0 primitive 0: Draco TANGENT decodes to {n} x 3 values, accessor 3 says {n} x 4"
    )
    right = {"TANGENT": 7, "TEXCOORD_0": 8, "NORMAL": 3, "POSITION": 10}  # no attribute has id 3
    path, _ = draco_copy(EXAMPLE, tmp_path / "missing.glb", ids=right)
    assert _error(path) == f"{path}: mesh 0 primitive 0: NORMAL's Draco attribute id 3 is not in bufferView 6"


def test_corrupt_draco_data_is_one_line(tmp_path):
    doc, binary = read_glb(BOX / "Box_Draco.glb")
    path = write_glb(tmp_path / "corrupt.glb", doc, b"\xff" * len(binary))
    msg = _error(path)
    assert (
        msg.startswith(f"{path}: mesh 0 primitive 0: the Draco data in bufferView 0 does not decode (")
        and "\n" not in msg
    )


def test_without_dracopy_the_error_names_the_extra(capsys, monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "DracoPy", None)  # import DracoPy raises ImportError
    box = BOX / "Box_Draco.glb"
    code, out, err = run_cli(capsys, "--mesh", box, "-o", tmp_path / "box.png", "--size", "64x48")
    line = f"{box}: mesh 0 primitive 0 is Draco-compressed (KHR_draco_mesh_compression); "
    assert code == 2 and err == f'render.py: error: {line}install the draco extra: pip install -e ".[draco]"\n'
    assert not (tmp_path / "box_tbn.png").exists()


# --- sparse accessors -------------------------------------------------------------------

GRID = np.array([[x, y, 0.0] for y in (0.0, 0.5, 1.0) for x in (0.0, 0.5, 1.0)])
FACES = np.array([[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4], [3, 4, 7], [3, 7, 6], [4, 5, 8], [4, 8, 7]])


def _gltf(path: Path, positions, sparse: dict | None = None, uv_sparse: dict | None = None) -> Path:
    """A 3 x 3 vertex plane (views: 0 positions, 1 and 2 their sparse indices and values, then the rest): POSITION (dense, or its base with `sparse`: {"indices", "values",
    "type", "count", "values_bytes"}), NORMAL +Z, TEXCOORD_0 = xy (zeros plus `uv_sparse`)."""
    binary, views = bytearray(), []

    def view(raw: bytes) -> int:
        binary.extend(b"\0" * (-len(binary) % 4))
        views.append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(raw)})
        binary.extend(raw)
        return len(views) - 1

    def sparse_of(spec, values_dtype):
        idx = np.asarray(spec["indices"], {5121: "<u1", 5123: "<u2", 5125: "<u4", 5126: "<f4"}[spec.get("type", 5123)])
        vals = np.asarray(spec["values"], values_dtype).tobytes()[: spec.get("values_bytes")]
        return {
            "count": spec.get("count", len(spec["indices"])),
            "indices": {"bufferView": view(idx.tobytes()), "componentType": spec.get("type", 5123)},
            "values": {"bufferView": view(vals)},
        }

    pos = {
        "componentType": 5126,
        "type": "VEC3",
        "count": 9,
        "bufferView": view(np.asarray(positions, "<f4").tobytes()),
    }
    pos.update({"min": [0, 0, -1], "max": [1, 1, 1]})
    if sparse is not None:
        pos["sparse"] = sparse_of(sparse, "<f4")
    nrm = {
        "componentType": 5126,
        "type": "VEC3",
        "count": 9,
        "bufferView": view(np.tile([0, 0, 1.0], 9).astype("<f4").tobytes()),
    }
    uv = {"componentType": 5126, "type": "VEC2", "count": 9}  # no bufferView: zeros, then the sparse values
    uv["sparse"] = sparse_of(uv_sparse or {"indices": range(9), "values": GRID[:, :2]}, "<f4")
    ind = {"componentType": 5123, "type": "SCALAR", "count": 24, "bufferView": view(FACES.astype("<u2").tobytes())}
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3}]}],
        "accessors": [pos, nrm, uv, ind],
        "bufferViews": views,
        "buffers": [
            {
                "byteLength": len(binary),
                "uri": "data:application/octet-stream;base64," + base64.b64encode(binary).decode(),
            }
        ],
    }
    path.write_text(json.dumps(doc))
    return path


MOVED = {"indices": [4, 8], "values": [[0.5, 0.5, 0.3], [1.0, 1.0, -0.2]]}


def _moved_grid() -> np.ndarray:
    out = GRID.copy()
    out[4, 2], out[8, 2] = np.float32(0.3), np.float32(-0.2)  # as the file stores them
    return out


def test_a_sparse_accessor_replaces_the_elements_it_names(tmp_path):
    (prim,) = read_gltf(_gltf(tmp_path / "s.gltf", GRID, MOVED))
    assert np.array_equal(prim.positions, _moved_grid())  # the base with vertices 4 and 8 moved, exactly
    assert np.array_equal(prim.positions[:, 2], np.float32([0, 0, 0, 0, 0.3, 0, 0, 0, -0.2]).astype(np.float64))
    # the UVs: a base of zeros (no bufferView) with all nine filled in, v flipped as every glTF UV
    assert np.array_equal(prim.texcoords[0], np.column_stack([GRID[:, 0], 1.0 - GRID[:, 1]]))


@pytest.mark.gl
def test_a_sparse_file_renders_as_its_dense_twin(renderer, tmp_path):
    sparse = scene_from_file(_gltf(tmp_path / "s.gltf", GRID, MOVED))
    dense = scene_from_file(_gltf(tmp_path / "d.gltf", _moved_grid()))
    for method in ("tbn", "flat"):
        a, b = renderer.render(sparse, method, SIZE, "bilinear"), renderer.render(dense, method, SIZE, "bilinear")
        assert np.array_equal(a.color, b.color) and a.mask.sum() > 3000, method  # the same vertices: bit-equal


@pytest.mark.parametrize(
    "sparse, problem",
    [
        ({**MOVED, "indices": [4, 9]}, "accessor 0 sparse index 9 out of range of the accessor's 9 elements"),
        ({**MOVED, "indices": [4, 4]}, "accessor 0 sparse indices must strictly increase: index 1 is 4 after 4"),
        ({**MOVED, "count": 10}, "accessor 0 sparse count must be an integer from 1 to 9, got 10"),
        ({**MOVED, "type": 5126}, "accessor 0 sparse indices componentType must be 5121, 5123 or 5125, got 5126"),
        (
            {**MOVED, "values_bytes": 20},
            "accessor 0 sparse values reads bytes 112..136 past the end of bufferView 2 (bytes 112..132)",
        ),
        (
            {**MOVED, "count": 3},
            "accessor 0 sparse indices reads bytes 108..114 past the end of bufferView 1 (bytes 108..112)",
        ),
    ],
)
def test_a_bad_sparse_accessor_is_one_line(tmp_path, sparse, problem):
    path = _gltf(tmp_path / "bad.gltf", GRID, sparse)
    assert _error(path) == f"{path}: {problem}"


# --- meshopt and KTX2: the converter ----------------------------------------------------


def test_meshopt_and_ktx2_files_name_the_command_that_converts_them(tmp_path, capsys):
    path = _gltf(tmp_path / "m.gltf", GRID)
    doc = json.loads(path.read_text())
    doc["extensionsRequired"] = doc["extensionsUsed"] = ["EXT_meshopt_compression"]
    path.write_text(json.dumps(doc))
    code, _, err = run_cli(capsys, "--mesh", path, "-o", tmp_path / "m.png", "--size", "64x48")
    assert code == 2 and err == (
        f"render.py: error: {path}: requires EXT_meshopt_compression, which is not read here; convert it first: "
        f"gltfpack -i {path} -o plain.glb -noq (gltfpack 0.21 or newer), or gltf-transform copy {path} plain.glb\n"
    )
    doc["extensionsRequired"] = doc["extensionsUsed"] = ["KHR_texture_basisu"]
    doc["images"] = [{"uri": "bumps.ktx2"}]
    doc["textures"] = [{"extensions": {"KHR_texture_basisu": {"source": 0}}}]
    doc["materials"] = [{"normalTexture": {"index": 0}}]
    doc["meshes"][0]["primitives"][0]["material"] = 0
    path.write_text(json.dumps(doc))
    convert = f"convert it first: gltf-transform ktxdecompress {path} plain.glb (KTX2 textures to PNG)"
    assert _error(path) == f"{path}: requires KHR_texture_basisu, which is not read here; {convert}"
    doc["extensionsRequired"] = []  # only used, without a PNG fallback: the texture says it
    path.write_text(json.dumps(doc))
    assert _error(path) == f"{path}: texture 0: requires KHR_texture_basisu, which is not read here; {convert}"


def test_struct_layout_of_the_test_glb_writer(tmp_path):
    """draco_files.write_glb writes what read_glb reads (the helpers the Draco tests stand on)."""
    doc, binary = read_glb(EXAMPLE)
    again = read_glb(write_glb(tmp_path / "again.glb", doc, binary))
    assert again == (doc, binary) and struct.unpack_from("<4s", EXAMPLE.read_bytes())[0] == b"glTF"
