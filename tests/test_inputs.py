"""Each kind of bad input the fuzz found, pinned: one line naming the file and the problem,
exit code 2, nothing written, nothing left behind (render.py in-process unless stated)."""

import json
import os
import struct
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.builtin.primitives import plane
from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import NAME_MAX, json_depth
from polarbump_gl.formats.gltf.reader import read_gltf, write_glb
from polarbump_gl.formats.loader import load_mesh_file, parse_texture_statement, scene_from_file
from polarbump_gl.formats.maps.decode import MAX_IMAGE_PIXELS, base_color_linear, load_image
from polarbump_gl.formats.obj.writer import write_obj
from tests.cli_run import run_cli

pytestmark = pytest.mark.gl


def one_line(code, err, *words):
    lines = [ln for ln in err.strip().splitlines() if ": warning: " not in ln]
    assert code == 2 and len(lines) == 1 and lines[0].startswith("render.py"), err
    assert "Traceback" not in err
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


def textured_obj(tmp_path, mtl="newmtl mat\n", name="m.obj"):
    write_obj(tmp_path / name, [plane(2.0, 2)], "m.mtl", "mat")
    (tmp_path / "m.mtl").write_text(mtl)
    return tmp_path / name


def glb_doc(tmp_path):
    """(JSON document, binary chunk) of a valid one-plane GLB."""
    p = write_glb(tmp_path / "base.glb", [(plane(2.0, 2), 0)], [{"name": "m"}])
    data = p.read_bytes()
    jlen = struct.unpack_from("<I", data, 12)[0]
    blen = struct.unpack_from("<I", data, 20 + jlen)[0]
    return json.loads(data[20 : 20 + jlen]), data[28 + jlen : 28 + jlen + blen]


def gltf_with(tmp_path, change, name="m.gltf", text=None):
    doc, binary = glb_doc(tmp_path)
    (tmp_path / "m.bin").write_bytes(binary)
    doc["buffers"][0]["uri"] = "m.bin"
    change(doc)
    p = tmp_path / name
    p.write_text(text if text is not None else json.dumps(doc))
    return p


def no_temporaries(folder):
    left = [p for p in Path(folder).rglob("*") if ".tmp" in p.name or p.name.startswith(".pb-")]
    assert left == []


# -- sizes checked against what the file holds, before allocating -------------------------------
def test_gltf_accessor_without_a_view_and_a_huge_count(tmp_path):
    def change(doc):
        acc = doc["accessors"][0]
        del acc["bufferView"]
        acc["count"] = 1_000_000_000  # 11 GiB of float64 zeros

    with pytest.raises(InputError, match="count 1000000000 and no bufferView; the limit is 16777216"):
        read_gltf(gltf_with(tmp_path, change))


def test_gltf_byte_length_of_inf(tmp_path):
    p = gltf_with(tmp_path, lambda d: d["buffers"][0].update(byteLength="INF"))
    p.write_text(p.read_text().replace('"INF"', "1e400"))  # JSON's way to say inf
    with pytest.raises(InputError, match=r"m.gltf: buffers\[0\].byteLength: expected a whole number >= 1, got inf$"):
        read_gltf(p)


def test_gltf_buffer_larger_than_its_file(tmp_path):
    p = gltf_with(tmp_path, lambda d: d["buffers"][0].update(byteLength=10**12))
    with pytest.raises(InputError, match=r"buffer 0 is truncated: byteLength says 1000000000000 bytes, m.bin has \d+"):
        read_gltf(p)


@pytest.mark.parametrize("what", ["gltf", "batch"])
def test_json_nested_100000_deep(capsys, tmp_path, what):
    deep = "[" * 100_000 + "]" * 100_000
    if what == "gltf":
        p = tmp_path / "m.gltf"
        p.write_text('{"asset": {"version": "2.0"}, "x": ' + deep + "}")
        code, _, err = run_cli(capsys, "--mesh", p, "--size", "64x48")
        one_line(code, err, "m.gltf", "nests 100001 levels deep; the limit is 64")
    else:
        p = tmp_path / "b.json"
        p.write_text(deep)
        code, _, err = run_cli(capsys, "batch", p, "--out", tmp_path / "o")
        one_line(code, err, "b.json", "nests 100000 levels deep; the limit is 64")


def test_json_depth_skips_brackets_in_strings():
    assert json_depth(b'{"a": ["[[[", {"b": "}}"}]}') == 3


def _png_claiming(w, h) -> bytes:
    b = bytearray(_png(np.zeros((2, 2, 3), np.uint8)))
    b[16:24] = struct.pack(">II", w, h)
    b[29:33] = struct.pack(">I", zlib.crc32(bytes(b[12:29])))
    return bytes(b)


def _png(arr, mode=None) -> bytes:
    import io

    buf = io.BytesIO()
    Image.fromarray(arr, mode).save(buf, format="PNG")
    return buf.getvalue()


def test_image_header_claiming_65535_squared(capsys, tmp_path):
    (tmp_path / "n.png").write_bytes(_png_claiming(65535, 65535))
    code, _, err = run_cli(capsys, "--scene", "torus", "--size", "64x48", "--normal-map", tmp_path / "n.png")
    one_line(code, err, "n.png", f"image is 65535x65535; the limit is {MAX_IMAGE_PIXELS} pixels")
    assert MAX_IMAGE_PIXELS == 8192 * 8192


def test_sixteen_bit_png_size_is_checked_before_decoding(tmp_path):
    from polarbump_gl.formats.maps.png16 import write_png16

    write_png16(tmp_path / "h.png", np.zeros((2, 2, 3), np.uint16))
    b = bytearray((tmp_path / "h.png").read_bytes())
    b[16:24] = struct.pack(">II", 20000, 20000)
    b[29:33] = struct.pack(">I", zlib.crc32(bytes(b[12:29])))
    (tmp_path / "h.png").write_bytes(bytes(b))
    with pytest.raises(InputError, match="image is 20000x20000; the limit"):
        load_image(tmp_path / "h.png")


@pytest.mark.parametrize("mode", ["LA", "L"])
def test_grey_base_colour_maps_are_grey(tmp_path, mode):
    grey = np.full((4, 4), 188, np.uint8)
    arr = grey if mode == "L" else np.dstack([grey, np.full((4, 4), 7, np.uint8)])
    (tmp_path / "c.png").write_bytes(_png(arr, mode))
    s = scene_from_file(textured_obj(tmp_path, "newmtl mat\nmap_Kd c.png\n"))
    # sRGB 188/255 decodes to 0.5029 linear; float32 storage: 1e-6
    np.testing.assert_allclose(base_color_linear(s.material), 0.502886, atol=1e-6)
    assert s.material.base_color_map.shape == (4, 4, 3)


def test_alpha_of_a_base_colour_map_is_ignored(renderer, tmp_path):
    rng = np.random.default_rng(3)
    rgb = rng.integers(0, 256, (8, 8, 3), dtype=np.uint8)
    (tmp_path / "rgb.png").write_bytes(_png(rgb))
    (tmp_path / "rgba.png").write_bytes(_png(np.dstack([rgb, rng.integers(0, 256, (8, 8), dtype=np.uint8)]), "RGBA"))
    frames = []
    for name in ("rgb", "rgba"):
        scene = scene_from_file(textured_obj(tmp_path, f"newmtl mat\nmap_Kd {name}.png\n"))
        frames.append(renderer.render(scene, "tbn", (64, 48)))
    assert frames[0].mask.sum() > 1000  # the plane fills most of the frame
    np.testing.assert_array_equal(frames[0].color, frames[1].color)  # the same texels: bit for bit


def test_ply_without_faces(capsys, tmp_path):
    p = tmp_path / "m.ply"
    p.write_text(
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 0\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
    )
    code, _, err = run_cli(capsys, "--mesh", p, "--size", "64x48")
    one_line(code, err, "m.ply")


def test_mesh_whose_points_are_all_one_point(tmp_path):
    p = tmp_path / "m.obj"
    p.write_text("v 1 1 1\nv 1 1 1\nv 1 1 1\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    with pytest.raises(InputError, match="all 3 vertices are at one point"):
        load_mesh_file(p)


def test_a_path_with_undecodable_bytes_is_printed(capsys, tmp_path):
    code, _, err = run_cli(capsys, "--mesh", os.path.join(tmp_path, os.fsdecode(b"\xff\xfe.obj")), "--size", "64x48")
    one_line(code, err, "\\xff\\xfe.obj", "no such file")


def test_names_longer_than_the_file_system_allows(capsys, tmp_path, caplog):
    long = "t" * (NAME_MAX + 10)
    obj = textured_obj(tmp_path, f"newmtl mat\nmap_Kd {long}.png\n")
    scene = scene_from_file(obj)
    assert scene.material.base_color_map is None
    assert f"a file name in this path is {NAME_MAX + 14} bytes long; the limit is {NAME_MAX}" in caplog.text
    code, _, err = run_cli(capsys, "--scene", "torus", "--size", "64x48", "-o", tmp_path / f"{long}.png")
    one_line(code, err, "-o", "the limit is 255")


def test_a_binary_file_given_as_obj(capsys, tmp_path):
    p = tmp_path / "m.obj"
    p.write_bytes(bytes(range(256)) * 4)
    code, _, err = run_cli(capsys, "--mesh", p, "--size", "64x48")
    line = one_line(code, err, "m.obj", "holds binary data; an OBJ file is text")
    assert "chardet" not in line and "ModuleNotFoundError" not in line


def test_mtl_texture_name_with_two_spaces(tmp_path):
    assert parse_texture_statement("-bm 0.5 my  tex.png") == ("my  tex.png", {"-bm": ["0.5"]})
    (tmp_path / "my  tex.png").write_bytes(_png(np.full((2, 2, 3), 90, np.uint8)))
    s = scene_from_file(textured_obj(tmp_path, "newmtl mat\nmap_Kd my  tex.png\n"))
    assert s.material.base_color_map is not None


# -- special files --------------------------------------------------------------------------------
@pytest.mark.parametrize("uri", ["pipe.bin", "/dev/zero"])
def test_gltf_buffer_that_is_a_pipe_or_a_device(capsys, tmp_path, uri):
    os.mkfifo(tmp_path / "pipe.bin")
    p = gltf_with(tmp_path, lambda d: d["buffers"][0].update(uri=uri))
    code, _, err = run_cli(capsys, "--mesh", p, "--size", "64x48")
    one_line(
        code,
        err,
        uri,
        "not a regular file (a named pipe)" if uri == "pipe.bin" else "not a regular file (a character device)",
    )


def test_gltf_image_that_is_a_pipe(tmp_path):
    os.mkfifo(tmp_path / "pipe.png")

    def change(doc):
        doc["images"] = [{"uri": "pipe.png"}]
        doc["textures"] = [{"source": 0}]
        doc["materials"][0]["normalTexture"] = {"index": 0}

    with pytest.raises(InputError, match="pipe.png: not a regular file"):
        read_gltf(gltf_with(tmp_path, change))


def test_batch_list_that_is_a_pipe(capsys, tmp_path):
    os.mkfifo(tmp_path / "b.json")
    code, _, err = run_cli(capsys, "batch", tmp_path / "b.json", "--out", tmp_path / "o")
    one_line(code, err, "b.json", "not a regular file")


def test_missing_gltf_image_is_a_warning_as_a_missing_mtl_texture_is(tmp_path, caplog):
    def change(doc):
        doc["images"] = [{"uri": "gone.png"}]
        doc["textures"] = [{"source": 0}]
        doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}

    scene = scene_from_file(gltf_with(tmp_path, change))
    assert scene.material.base_color_map is None
    assert "image 0: " in caplog.text and "gone.png not found; rendering without it" in caplog.text


def test_preview_script_that_is_a_pipe(tmp_path):
    from polarbump_gl.cli.preview.script import load_script

    os.mkfifo(tmp_path / "s.json")
    with pytest.raises(InputError, match="s.json: not a regular file"):
        load_script(tmp_path / "s.json")


def test_obj_texture_coordinates_with_a_w(renderer, tmp_path):
    p = tmp_path / "m.obj"
    p.write_text("v -1 -1 0\nv 1 -1 0\nv 0 1 0\nvt 0 0 0\nvt 1 0 0\nvt 0.5 1 0\nf 1/1 2/2 3/3\n")
    scene = scene_from_file(p)
    np.testing.assert_array_equal(scene.mesh.uvs, [[0, 0], [1, 0], [0.5, 1]])  # w dropped
    assert renderer.render(scene, "tbn", (64, 48)).mask.sum() > 100  # the triangle is in view


def test_obj_vertices_with_two_coordinates(tmp_path):
    p = tmp_path / "m.obj"
    p.write_text("v 0 0\nv 1 0\nv 0 1\nv 1 1\nv 2 2\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvt 1 1\nf 1/1 2/2 3/3\n")
    with pytest.raises(
        InputError, match=r"expected 3-D vertices and triangles, got arrays of shape \(3, 2\) and \(1, 3\)"
    ):
        load_mesh_file(p)
