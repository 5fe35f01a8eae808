"""Real-asset conventions: glTF tangents, normalTexture scale and texCoord, doubleSided, node
transforms, several materials; OBJ/MTL maps; height maps; bad normal-map images; the
normal-tangent validation scene. Each test checks a lighting result worked out by hand."""

import logging

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.builtin import primitives
from polarbump_gl.cli.main import main as cli_main
from polarbump_gl.errors import InputError
from polarbump_gl.formats.loader import parse_texture_statement, scene_from_file
from polarbump_gl.formats.maps.decode import base_color_linear
from polarbump_gl.formats.maps.height import height_to_normal
from polarbump_gl.formats.srgb import SRGB_DECODE_TOLERANCE, srgb_to_linear
from polarbump_gl.lab import validation
from polarbump_gl.reference import frame as reference
from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.light import Light
from scripts import make_assets

from .test_gltf import Builder, glb_bytes, png_bytes

pytestmark = pytest.mark.gl

SIZE = (64, 64)
# A quad of side 2 in z = 0 facing +Z; glTF UVs have v down, so the bottom-left corner has v = 1.
QUAD = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
GLTF_UV = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], float)
TILT = (204, 128, 230)  # 8-bit texel of n ~ (0.6, 0, 0.8): a normal leaning towards +T
# float32 shading against float64 maths on exactly decoded inputs: measured ~1e-7, 1e-5 is safe.
F32 = 1e-5


def decoded(texel):
    n = 2.0 * np.asarray(texel, float) / 255.0 - 1.0
    return n / np.linalg.norm(n)


def diffuse(scene, n_world, material=None):
    """I_a C + I_l k_d C max(0, n.L), k_s = 0: the expected colour of a lit, flat-mapped pixel."""
    m = material or scene.material
    c = np.asarray(m.base_color, float)
    return scene.light.ambient * c + scene.light.intensity * m.kd * c * max(0.0, float(n_world @ scene.light.direction))


def quad_glb(
    tmp_path,
    name="q.glb",
    tangent=None,
    texel=TILT,
    scale=None,
    texcoord=0,
    double_sided=False,
    node=None,
    second=False,
    drop_uv1=False,
):
    """A GLB quad with a constant normal map; optional TANGENT, normalTexture.scale/texCoord,
    doubleSided, node transform, and a second primitive (material 1, untextured) to the right."""
    b = Builder()
    img = np.zeros((4, 4, 3), np.uint8) + np.array(texel, np.uint8)
    flat = np.zeros((4, 4, 3), np.uint8) + np.array([128, 128, 255], np.uint8)
    attrs = {"POSITION": b.add(QUAD), "NORMAL": b.add(np.tile([0, 0, 1.0], (4, 1)))}
    if texcoord == 0:
        attrs["TEXCOORD_0"] = b.add(GLTF_UV)
    else:  # TEXCOORD_0 reads the flat left half of a 2-image atlas, TEXCOORD_1 the tilted right half
        attrs["TEXCOORD_0"] = b.add(GLTF_UV * [0.5, 1])
        if not drop_uv1:
            attrs["TEXCOORD_1"] = b.add(GLTF_UV * [0.5, 1] + [0.5, 0])
        img = np.concatenate([flat, img], axis=1)
    if tangent is not None:
        attrs["TANGENT"] = b.add(np.tile(np.asarray(tangent, float), (4, 1)))
    prims = [{"attributes": attrs, "indices": b.add(np.array([0, 1, 2, 0, 2, 3]), 5123), "material": 0}]
    normal = {"index": 0, "texCoord": texcoord}
    if scale is not None:
        normal["scale"] = scale
    mats = [
        {
            "name": "bumpy",
            "doubleSided": double_sided,
            "normalTexture": normal,
            "pbrMetallicRoughness": {"baseColorFactor": [1, 0.25, 0.25, 1]},
        }
    ]
    images = [{"bufferView": b.view(png_bytes(img)), "mimeType": "image/png"}]
    textures = [{"source": 0}]
    if second:
        grey = np.full((1, 1, 3), 128, np.uint8)
        images.append({"bufferView": b.view(png_bytes(grey)), "mimeType": "image/png"})
        textures.append({"source": 1})
        prims.append(
            {
                "attributes": {
                    "POSITION": b.add(QUAD + [2.2, 0, 0]),
                    "NORMAL": b.add(np.tile([0, 0, 1.0], (4, 1))),
                    "TEXCOORD_0": b.add(GLTF_UV),
                },
                "indices": b.add(np.array([0, 1, 2, 0, 2, 3]), 5123),
                "material": 1,
            }
        )
        mats.append(
            {
                "name": "plain",
                "pbrMetallicRoughness": {"baseColorFactor": [0.5, 1, 1, 1], "baseColorTexture": {"index": 1}},
            }
        )
    doc = b.doc(
        meshes=[{"primitives": prims}],
        nodes=[node or {"mesh": 0}],
        scenes=[{"nodes": [0]}],
        images=images,
        textures=textures,
        materials=mats,
    )
    p = tmp_path / name
    p.write_bytes(glb_bytes(doc, b.bin))
    return p


def lit(scene, eye=(0.0, 0.0, 3.0), light=(0.6, 0.3, 0.75), target=(0.0, 0.0, 0.0), up=(0, 1, 0)):
    """The scene with a head-on camera, a fixed light and no specular term."""
    for m in scene.materials:
        m.ks = 0.0
    return scene.with_(
        camera=Camera(np.array(eye, float), np.array(target, float), up, 40.0), light=Light(np.array(light))
    )


def centre(renderer, scene, method="tbn"):
    return renderer.render(scene, method, SIZE, filter="bilinear").color[32, 32].astype(np.float64)


# -- glTF ------------------------------------------------------------------------------------
def test_supplied_tangent_reaches_tbn(renderer, tmp_path):
    n_t = decoded(TILT)
    with_t = lit(scene_from_file(quad_glb(tmp_path, "t.glb", tangent=(0, 1, 0, 1))))
    without = lit(scene_from_file(quad_glb(tmp_path, "n.glb")))
    np.testing.assert_array_equal(with_t.mesh.tangents, np.tile([0, 1, 0, 1.0], (4, 1)))
    assert without.mesh.tangents is None  # generated from the UVs at draw time
    # supplied: T = +Y, B = w cross(N, T) = -X; generated (MikkTSpace from UVs): T = +X, B = +Y
    n_supplied = n_t[0] * np.array([0, 1, 0]) + n_t[1] * np.array([-1, 0, 0]) + n_t[2] * np.array([0, 0, 1])
    n_uv = n_t
    base = np.array([1, 0.25, 0.25])  # baseColorFactor, linear
    np.testing.assert_allclose(with_t.material.base_color, base)
    np.testing.assert_allclose(centre(renderer, with_t), diffuse(with_t, n_supplied), atol=F32)
    np.testing.assert_allclose(centre(renderer, without), diffuse(without, n_uv), atol=F32)
    assert np.abs(diffuse(with_t, n_supplied) - diffuse(without, n_uv)).max() > 0.05  # the test can tell


def test_normal_scale_and_texcoord(renderer, tmp_path):
    scene = lit(scene_from_file(quad_glb(tmp_path, scale=0.5, texcoord=1)))
    raw = 2.0 * np.array(TILT) / 255.0 - 1.0
    n = raw * [0.5, 0.5, 1.0]  # glTF: normalize((2t - 1) * (scale, scale, 1))
    n /= np.linalg.norm(n)
    np.testing.assert_allclose(scene.mesh.uvs[:, 0], [0.5, 1, 1, 0.5])  # TEXCOORD_1, the right half
    np.testing.assert_allclose(centre(renderer, scene), diffuse(scene, n), atol=F32)
    # --normal-scale multiplies the file's scale
    twice = lit(scene_from_file(quad_glb(tmp_path, scale=0.5, texcoord=1), normal_scale=2.0))
    np.testing.assert_allclose(centre(renderer, twice), diffuse(twice, decoded(TILT)), atol=F32)


@pytest.mark.parametrize("double_sided", [False, True])
def test_double_sided_flips_n_t_and_b(renderer, tmp_path, double_sided):
    scene = scene_from_file(quad_glb(tmp_path, tangent=(1, 0, 0, 1), double_sided=double_sided))
    assert scene.material.double_sided is double_sided
    back = lit(scene, eye=(0.0, 0.0, -3.0), light=(0.3, 0.2, -0.9))  # camera and light behind the quad
    got = centre(renderer, back)
    n_t = decoded(TILT)
    if double_sided:  # N, T, B all negated: the perturbed normal is -(n.x T + n.y B + n.z N)
        expected = diffuse(
            back, -(n_t[0] * np.array([1, 0, 0]) + n_t[1] * np.array([0, 1, 0]) + n_t[2] * np.array([0, 0, 1]))
        )
    else:  # the front's frame: the light is below its horizon, so ambient only
        expected = back.light.ambient * np.asarray(back.material.base_color)
    np.testing.assert_allclose(got, expected, atol=F32)
    for method in ("tbn", "polar"):  # the reference mirrors the flip pixel for pixel
        gl = renderer.render(back, method, SIZE, filter="bilinear")
        ref = reference.render(renderer, back, method, SIZE)
        assert np.abs(gl.color - ref.color)[gl.mask].max() < 1e-4  # float32 GL vs float64; measured ~1e-6


def test_node_transform_with_mirror(renderer, tmp_path):
    q = np.array([np.sin(np.radians(-45)), 0, 0, np.cos(np.radians(-45))])  # -90 deg about x
    node = {"mesh": 0, "rotation": q.tolist(), "scale": [2, 1, -1], "translation": [0, 0.5, 0]}
    scene = scene_from_file(quad_glb(tmp_path, tangent=(1, 0, 0, 1), node=node))
    x = np.radians(-90)
    rot = np.array([[1, 0, 0], [0, np.cos(x), -np.sin(x)], [0, np.sin(x), np.cos(x)]])
    m = rot @ np.diag([2.0, 1.0, -1.0])
    n = np.linalg.inv(m).T @ [0, 0, 1]
    n /= np.linalg.norm(n)
    t = m @ [1, 0, 0]
    t /= np.linalg.norm(t)
    w = np.sign(np.linalg.det(m))  # a mirroring transform flips handedness
    np.testing.assert_allclose(scene.mesh.normals[0], n, atol=1e-6)  # float32 data
    np.testing.assert_allclose(scene.mesh.tangents[0], [*t, w], atol=1e-6)
    n_t = decoded(TILT)
    n_world = n_t[0] * t + n_t[1] * w * np.cross(n, t) + n_t[2] * n
    eye = np.array([0, 0.5, 0]) + 3 * n
    # looking along -n, which is +-Y, so up is +Z
    scene = lit(scene, eye=eye, target=(0, 0.5, 0), light=0.5 * n + np.array([0.4, 0.3, 0.2]), up=(0, 0, 1))
    np.testing.assert_allclose(centre(renderer, scene), diffuse(scene, n_world), atol=F32)


def test_several_primitives_and_materials(renderer, tmp_path):
    scene = lit(
        scene_from_file(quad_glb(tmp_path, tangent=(1, 0, 0, 1), second=True)), eye=(1.1, 0, 5.0), target=(1.1, 0, 0)
    )
    assert [m.name for m in scene.materials] == ["bumpy", "plain"]
    np.testing.assert_array_equal(np.bincount(scene.mesh.face_materials), [2, 2])
    plain = scene.materials[1]
    assert plain.normal_map is None and scene.material.normal_map is not None
    # baseColorTexture is sRGB, times the linear factor
    np.testing.assert_allclose(plain.base_color_map[0, 0], srgb_to_linear(128 / 255) * np.array([0.5, 1, 1]), atol=1e-7)
    frame = renderer.render(scene, "tbn", (128, 64), filter="bilinear")
    left, right = frame.color[32, 36].astype(float), frame.color[32, 92].astype(float)
    np.testing.assert_allclose(left, diffuse(scene, decoded(TILT)), atol=F32)
    plain_view = plain.__class__(kd=plain.kd, ks=0.0, base_color=tuple(plain.base_color_map[0, 0]))
    np.testing.assert_allclose(right, diffuse(scene, np.array([0, 0, 1.0]), plain_view), atol=F32)
    for method in ("tbn", "polar"):  # the reference shades each pixel with its triangle's material
        ref = reference.render(renderer, scene, method, (128, 64))
        gl = renderer.render(scene, method, (128, 64), filter="bilinear")
        assert np.abs(gl.color - ref.color)[gl.mask].max() < 1e-4  # float32 vs float64; measured ~1e-6


def test_missing_normals_are_flat_and_missing_uv_sets_are_refused(tmp_path):
    b = Builder()
    tri = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 1]], float)
    doc = b.doc(
        meshes=[{"primitives": [{"attributes": {"POSITION": b.add(tri), "TEXCOORD_0": b.add(GLTF_UV[:3])}}]}],
        nodes=[{"mesh": 0}],
        scenes=[{"nodes": [0]}],
    )
    (tmp_path / "flat.glb").write_bytes(glb_bytes(doc, b.bin))
    mesh = scene_from_file(tmp_path / "flat.glb").mesh
    face_n = np.cross(tri[1] - tri[0], tri[2] - tri[0])
    np.testing.assert_allclose(mesh.normals, np.tile(face_n / np.linalg.norm(face_n), (3, 1)), atol=1e-7)
    with pytest.raises(InputError, match="TEXCOORD_1") as info:  # normalTexture.texCoord = 1, no such set
        scene_from_file(quad_glb(tmp_path, "uv.glb", texcoord=1, drop_uv1=True))
    assert "uv.glb" in str(info.value)


# -- OBJ / MTL -------------------------------------------------------------------------------
def _two_material_obj(tmp_path):
    """quad a (left) uses `norm`, quad b (right) `map_Bump -bm`, quad c a missing normal map;
    the MTL lives in sub/ and names its textures relative to itself."""
    (tmp_path / "sub" / "tex").mkdir(parents=True)
    Image.fromarray(np.zeros((4, 4, 3), np.uint8) + np.array(TILT, np.uint8), "RGB").save(tmp_path / "sub/tex/n.png")
    ramp = (np.abs(np.arange(64) - 32) * 4).astype(np.uint8)  # a V: slope 4/255 per texel, exact in 8 bits
    Image.fromarray(np.tile(ramp, (8, 1)), "L").save(tmp_path / "sub/tex/h.png")
    Image.fromarray(np.full((2, 2, 3), (255, 128, 0), np.uint8), "RGB").save(tmp_path / "sub/kd.png")
    (tmp_path / "sub" / "m.mtl").write_text(
        "newmtl a\nKd 0.5 0.5 0.5\nnorm tex/n.png\n"
        "newmtl b\nmap_Bump -bm 0.5 tex/h.png\nmap_Kd -o 0 0 kd.png\nNs 12\n"
        "newmtl c\nnorm tex/missing.png\n"
    )
    lines = ["mtllib sub/m.mtl"]
    for x in (-2.2, 0.0, 2.2):
        lines += [f"v {x + dx} {dy} 0" for dx, dy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    lines += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1", "vn 0 0 1"]
    for k, name in enumerate("abc"):
        o = 4 * k
        lines += [f"usemtl {name}", f"f {o + 1}/1/1 {o + 2}/2/1 {o + 3}/3/1", f"f {o + 1}/1/1 {o + 3}/3/1 {o + 4}/4/1"]
    (tmp_path / "m.obj").write_text("\n".join(lines) + "\n")
    return tmp_path / "m.obj"


def test_mtl_maps_paths_and_missing_texture(renderer, tmp_path, caplog):
    with caplog.at_level(logging.WARNING, logger="polarbump_gl"):
        scene = scene_from_file(_two_material_obj(tmp_path), bump_strength=255 / 4)
    assert any("missing.png" in r.getMessage() and "rendering without it" in r.getMessage() for r in caplog.records)
    a, b, c = scene.materials
    assert (a.name, b.name, c.name) == ("a", "b", "c") and a.kd == 0.5 and b.shininess == 12
    np.testing.assert_allclose(a.normal_map[0, 0], decoded(TILT), atol=1e-7)  # float32 storage
    assert c.normal_map is None  # rendered without the missing texture
    # map_Bump: strength 255/4 per texel times -bm 0.5 on a slope of 4/255 per texel = 0.5
    np.testing.assert_allclose(b.normal_map[4, 40], np.array([-0.5, 0, 1]) / np.sqrt(1.25), atol=1e-7)
    np.testing.assert_allclose(b.normal_map[4, 20], np.array([0.5, 0, 1]) / np.sqrt(1.25), atol=1e-7)
    assert b.base_color_map.dtype == np.uint8  # 8-bit, no Kd: kept sRGB-encoded for the GPU to decode
    np.testing.assert_allclose(base_color_linear(b)[0, 0], srgb_to_linear(np.array([1.0, 128 / 255, 0.0])), atol=1e-7)
    scene = lit(scene, eye=(0, 0, 7.0))
    frame = renderer.render(scene, "tbn", (192, 64), filter="bilinear")
    ref = reference.render(renderer, scene, "tbn", (192, 64))
    # b's base colour is an sRGB texture: the GPU's decode is within SRGB_DECODE_TOLERANCE of the
    # formula (tests/test_textures_gpu.py); float32 against float64 alone is ~1e-6
    assert np.abs(frame.color - ref.color)[frame.mask].max() < SRGB_DECODE_TOLERANCE
    col_c = frame.color[32, 124].astype(float)  # the centre of quad c (x = 2.2): flat, N = +Z
    np.testing.assert_allclose(col_c, diffuse(scene, np.array([0, 0, 1.0]), c), atol=F32)


def test_texture_statement_options():
    assert parse_texture_statement("-bm 0.5 -o 0 0 my tex.png") == ("my tex.png", {"-bm": ["0.5"], "-o": ["0", "0"]})
    assert parse_texture_statement("-clamp on -s 2 2 1 a.png") == ("a.png", {"-clamp": ["on"], "-s": ["2", "2", "1"]})


def test_map_bump_holding_a_normal_map_is_used_as_one(tmp_path, caplog):
    Image.fromarray(np.zeros((4, 4, 3), np.uint8) + np.array(TILT, np.uint8), "RGB").save(tmp_path / "n.png")
    (tmp_path / "m.mtl").write_text("newmtl a\nmap_Bump -bm 1 n.png\n")
    (tmp_path / "m.obj").write_text(
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\n"
    )
    with caplog.at_level(logging.WARNING, logger="polarbump_gl"):
        scene = scene_from_file(tmp_path / "m.obj")
    assert any("normal map" in r.getMessage() for r in caplog.records)
    np.testing.assert_allclose(scene.material.normal_map[1, 1], decoded(TILT), atol=1e-7)


# -- height maps through the CLI -------------------------------------------------------------
def test_height_map_option_gives_the_analytic_normal(tmp_path, capsys):
    ramp = (np.abs(np.arange(64) - 32) * 4).astype(np.uint8)
    Image.fromarray(np.tile(ramp, (64, 1)), "L").save(tmp_path / "h.png")
    npy = tmp_path / "f.npy"
    code = cli_main(
        [
            "--scene",
            "plane",
            "--height-map",
            str(tmp_path / "h.png"),
            "--bump-strength",
            str(255 / 8),
            "--method",
            "tbn",
            "--size",
            "64x64",
            "--eye",
            "0,0,3",
            "--target",
            "0,0,0",
            "--light-dir",
            "0,0,1",
            "--ks",
            "0",
            "--ambient",
            "0",
            "--kd",
            "1",
            "--filter",
            "bilinear",
            "-o",
            str(tmp_path / "x.png"),
            "--save-float",
            str(npy),
        ]
    )
    assert code == 0
    f = np.load(npy)
    # the plane repeats its UVs twice: u = 0.25 .. 0.5 of a tile is texels 16..32, the rising
    # left arm of the V (height falls to the right): slope -4/255 per texel, strength 255/8,
    # so n = normalize(0.5, 0, 1) and I = k_d C n.z = 0.75 / sqrt(1.25) with L = +Z.
    # The plane spans x in [-1, 1] with 2 tiles, so u_tile = 0.375 sits at x = -0.25.
    col = int(round((-0.25 / np.tan(np.radians(20)) / 3 + 1) * 32 - 0.5))
    np.testing.assert_allclose(f[32, col], 0.75 / np.sqrt(1.25), atol=F32)
    expected = height_to_normal(np.tile(ramp / 255.0, (64, 1)), 255 / 8)
    np.testing.assert_allclose(expected[0, 24], np.array([0.5, 0, 1]) / np.sqrt(1.25), atol=1e-12)


def test_height_and_normal_map_together_is_refused(tmp_path, capsys):
    Image.new("L", (4, 4), 0).save(tmp_path / "h.png")
    Image.new("RGB", (4, 4), (128, 128, 255)).save(tmp_path / "n.png")
    code = cli_main(
        [
            "--scene",
            "plane",
            "--height-map",
            str(tmp_path / "h.png"),
            "--normal-map",
            str(tmp_path / "n.png"),
            "-o",
            str(tmp_path / "x.png"),
        ]
    )
    assert code == 2 and "not both" in capsys.readouterr().err


# -- images used as normal maps ----------------------------------------------------------------
def _obj_with_norm(tmp_path, image: Image.Image, name: str):
    image.save(tmp_path / name)
    (tmp_path / "m.mtl").write_text(f"newmtl a\nnorm {name}\n")
    (tmp_path / "m.obj").write_text(
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\n"
    )
    return tmp_path / "m.obj"


def test_rgba_normal_map_ignores_alpha(tmp_path):
    img = Image.fromarray(np.zeros((2, 2, 4), np.uint8) + np.array([*TILT, 7], np.uint8), "RGBA")
    scene = scene_from_file(_obj_with_norm(tmp_path, img, "rgba.png"))
    np.testing.assert_allclose(scene.material.normal_map[0, 0], decoded(TILT), atol=1e-7)


def test_palette_normal_map_uses_its_colours(tmp_path):
    img = Image.fromarray(np.zeros((2, 2, 3), np.uint8) + np.array(TILT, np.uint8), "RGB").convert(
        "P", palette=Image.ADAPTIVE, colors=4
    )
    assert img.mode == "P"
    scene = scene_from_file(_obj_with_norm(tmp_path, img, "pal.png"))
    np.testing.assert_allclose(scene.material.normal_map[0, 0], decoded(TILT), atol=1e-7)


@pytest.mark.parametrize("mode", ["L", "LA"])
def test_greyscale_normal_map_is_refused_with_the_reason(tmp_path, mode):
    img = Image.new(mode, (2, 2), 128 if mode == "L" else (128, 255))
    with pytest.raises(InputError) as info:
        scene_from_file(_obj_with_norm(tmp_path, img, "g.png"))
    assert "g.png" in str(info.value) and "height map" in str(info.value)


# -- the normal-tangent validation scene ---------------------------------------------------------
@pytest.fixture(scope="module")
def figures(renderer):
    from polarbump_gl.methods.registry import METHODS

    return validation.measure(renderer, [METHODS["tbn"], METHODS["polar"]])


def test_validation_tbn_matches_the_real_hemisphere(figures):
    tbn = [f for f in figures if f.method == "tbn"]
    assert len(tbn) == 8 and all(f.pixels > 800 for f in tbn)  # each bump interior is well sampled
    for f in tbn:
        assert f.quad_max <= validation.TOLERANCE, f  # see validation.TOLERANCE; measured 1e-4
        # the dome geometry against the analytic hemisphere: 24 rings of flat facets with exact
        # vertex normals leave ~1e-3 (measured 9e-4)
        assert f.dome_max <= 0.002, f


def test_validation_polar_holds_only_where_the_frames_coincide(figures):
    polar = {f.variant: f for f in figures if f.method == "polar"}
    # the quads face +Z, where the polar frame is (+X, +Y, +Z): the unturned island's frame
    assert polar["rot0"].quad_max <= validation.TOLERANCE
    # a turned or mirrored island is lit from a turned direction: tenths of full intensity
    for v in ("rot90", "rot180", "rot270", "mirror-rot0", "mirror-rot90", "mirror-rot180"):
        assert polar[v].quad_max > 0.2, polar[v]


def test_validation_glb_round_trip(renderer, tmp_path):
    glb, png = make_assets.write_validation_scene(tmp_path)
    loaded = scene_from_file(glb)
    scene, layout = primitives.validation_scene()
    assert [m.name for m in loaded.materials] == ["hemisphere-map", "plain"]
    assert len(loaded.mesh.indices) == len(scene.mesh.indices) and loaded.mesh.tangents is None
    loaded = loaded.with_(camera=scene.camera, light=scene.light)
    a = renderer.render(loaded, "tbn", (640, 170), filter="bilinear")
    b = renderer.render(scene, "tbn", (640, 170), filter="bilinear")
    both = a.mask & b.mask
    d = np.abs(a.color - b.color).max(axis=2)[both]
    # 8-bit map against the float32 one: each normal component is off by <= 1/255, which moves
    # the diffuse term by <= k_d C sqrt(3)/255 = 4e-3 and the specular one by up to k_s n sqrt(3)/255
    # = 0.095 in the highlight's slope; the mean stays small (measured 4e-4 mean)
    assert np.mean(d) < 0.003 and d.max() < 0.1
