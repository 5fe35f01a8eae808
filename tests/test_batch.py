"""render.py --turntable and render.py batch: file names, frame content, resume, workers, and
bad items reported at the end without stopping the batch."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.builtin import scenes
from polarbump_gl.builtin.primitives import plane
from polarbump_gl.cli.turntable import frame_path
from polarbump_gl.formats.obj.writer import write_obj
from polarbump_gl.formats.output.frame import to_srgb8
from polarbump_gl.scene.camera import Camera
from tests.cli_run import run_cli

from .test_gltf import glb_bytes
from .test_gltf import scene as gltf_scene

pytestmark = pytest.mark.gl

SMALL = ["--size", "48x36"]


def png(path):
    return np.asarray(Image.open(path))


def expected_png(renderer, scene, method, size, camera=None):
    s = scene if camera is None else scene.with_(camera=camera)
    f = renderer.render(s, method, size)
    return to_srgb8(f.color, f.mask, (0.12, 0.12, 0.14))


def test_turntable_names_and_frames(renderer, tmp_path, capsys):
    code, out, err = run_cli(
        capsys, "--scene", "torus", "--method", "tbn", "--turntable", 4, *SMALL, "-o", tmp_path / "t.png"
    )
    assert code == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"t_00{i}.png" for i in range(4)]
    assert "4/4 frames" in err  # the progress report (a bar on a terminal)
    scene = scenes.builtin_scene("torus")
    cam = scene.camera
    # frame 0 is the scene's own camera; frame 2 is half a turn about +Y round the target
    np.testing.assert_array_equal(png(tmp_path / "t_000.png"), expected_png(renderer, scene, "tbn", (48, 36)))
    opposite = cam.target + (cam.eye - cam.target) * np.array([-1, 1, -1])
    half = expected_png(renderer, scene, "tbn", (48, 36), Camera(opposite, cam.target, cam.up, cam.fov_y))
    # the rotation matrix puts the eye within ~1e-16 of the mirrored one: at most 1 level apart
    assert np.abs(png(tmp_path / "t_002.png").astype(int) - half.astype(int)).max() <= 1


def test_turntable_pads_to_the_frame_count(tmp_path):
    assert frame_path(tmp_path / "a.png", 7, 1200).name == "a_0007.png"
    assert frame_path(tmp_path / "a.png", 7, 12).name == "a_007.png"


def _bad_inputs(tmp_path):
    """The four kinds of bad input the issue names, each as its own file."""
    (tmp_path / "corrupt.glb").write_bytes(b"glTF\x02\x00\x00\x00\x40\x00\x00\x00garbage")
    doc, binary = gltf_scene(lambda d, b: d["accessors"][0].__setitem__("count", 1000))
    (tmp_path / "past.glb").write_bytes(glb_bytes(doc, binary))
    doc, binary = gltf_scene(lambda d, b: d["materials"][0]["normalTexture"].__setitem__("index", 5))
    (tmp_path / "texidx.glb").write_bytes(glb_bytes(doc, binary))
    Image.new("L", (4, 4), 128).save(tmp_path / "grey.png")


def _write_list(tmp_path, items, defaults=None):
    p = tmp_path / "list.json"
    p.write_text(json.dumps({"defaults": defaults or {"size": "48x36", "method": "tbn"}, "items": items}))
    return p


def test_batch_renders_good_items_and_reports_bad_ones(renderer, tmp_path, capsys):
    _bad_inputs(tmp_path)
    items = [
        {"scene": "plane", "turntable": 3},
        {"mesh": "corrupt.glb"},
        {"mesh": "past.glb"},
        {"mesh": "texidx.glb"},
        {"scene": "torus", "normal-map": "grey.png", "name": "grey"},
        {"scene": "torus", "size": "nonsense"},
        {"scene": "sphere-pole", "method": "tbn,polar", "eye": [0, 0, 4.2], "name": "pole"},
    ]
    out = tmp_path / "out"
    code, stdout, err = run_cli(capsys, "batch", _write_list(tmp_path, items), "--out", out)
    assert code == 1  # some items failed
    names = sorted(p.name for p in out.iterdir())
    assert names == ["plane_tbn_000.png", "plane_tbn_001.png", "plane_tbn_002.png", "pole_polar.png", "pole_tbn.png"]
    failed = [ln for ln in err.splitlines() if "failed:" in ln]
    assert len(failed) == 5
    reasons = {
        # numbered as the user counts, from 1 (the plane is item 1), with the item's name or mesh
        "item 2 (corrupt.glb)": ["truncated GLB"],
        "item 3 (past.glb)": ["accessor 0", "past the end"],
        "item 4 (texidx.glb)": ["texture index 5 out of range"],
        "item 5 (grey)": ["grey.png", "height map"],  # greyscale refused as a normal map, with the reason
        "item 6 (torus)": ["--size", "nonsense"],
    }
    for key, words in reasons.items():
        line = next(ln for ln in failed if f"failed: {key}: " in ln)
        for w in words:
            assert w in line, (w, line)
    assert "5 of 7 items failed" in err and "Traceback" not in err
    # the frames are the renderer's frames (same options, same camera)
    plane = scenes.builtin_scene("plane")
    np.testing.assert_array_equal(png(out / "plane_tbn_000.png"), expected_png(renderer, plane, "tbn", (48, 36)))
    pole = scenes.builtin_scene("sphere-pole")
    np.testing.assert_array_equal(png(out / "pole_polar.png"), expected_png(renderer, pole, "polar", (48, 36)))


def test_resume_skips_complete_frames_only(tmp_path, capsys):
    lst = _write_list(tmp_path, [{"scene": "plane", "turntable": 4}])
    out = tmp_path / "out"
    assert run_cli(capsys, "batch", lst, "--out", out)[0] == 0
    frames = sorted(out.glob("*.png"))
    stamp = {p.name: p.stat().st_mtime_ns for p in frames}
    frames[2].unlink()  # interrupted before this frame was renamed into place
    (out / f".{frames[2].name}.tmp").write_bytes(b"\x89PNG partial")  # what a killed writer leaves
    code, stdout, _ = run_cli(capsys, "batch", lst, "--out", out, "--resume")
    assert code == 0 and "1 frames written, 3 skipped" in stdout
    for p in frames:
        assert p.is_file()
        if p != frames[2]:
            assert p.stat().st_mtime_ns == stamp[p.name]  # not rewritten
    Image.open(frames[2]).load()  # complete and decodable


def test_jobs_two_gives_the_same_files(tmp_path, capsys):
    lst = _write_list(tmp_path, [{"scene": "torus", "turntable": 3}, {"scene": "plane", "method": "tbn,polar"}])
    code1, _, _ = run_cli(capsys, "batch", lst, "--out", tmp_path / "one")
    code2, stdout, _ = run_cli(capsys, "batch", lst, "--out", tmp_path / "two", "--jobs", 2)
    assert code1 == code2 == 0 and "with 2 jobs" in stdout
    one = sorted(p.name for p in (tmp_path / "one").iterdir())
    assert one == sorted(p.name for p in (tmp_path / "two").iterdir()) and len(one) == 5
    for name in one:  # each worker has its own context; llvmpipe is deterministic
        np.testing.assert_array_equal(png(tmp_path / "one" / name), png(tmp_path / "two" / name))


def test_colliding_outputs_and_bad_lists(tmp_path, capsys):
    lst = _write_list(tmp_path, [{"scene": "plane"}, {"scene": "plane", "kd": 0.2}])
    code, _, err = run_cli(capsys, "batch", lst, "--out", tmp_path / "o")
    assert code == 1
    assert "render.py batch: failed: item 2 (plane): " in err and "also written by item 1 (plane);" in err
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    code, _, err = run_cli(capsys, "batch", bad)
    assert code == 2 and "not valid JSON" in err and len(err.strip().splitlines()) == 1
    bad.write_text(json.dumps({"items": {"scene": "plane"}}))
    code, _, err = run_cli(capsys, "batch", bad)
    assert (
        code == 2 and err.strip() == f"render.py batch: error: {bad}: items: expected a list, got {{'scene': 'plane'}}"
    )


def test_resume_renders_cut_or_wrong_sized_frames_again(tmp_path, capsys):
    lst = _write_list(tmp_path, [{"scene": "plane", "turntable": 4, "save-float": "p.npy"}])
    out = tmp_path / "out"
    assert run_cli(capsys, "batch", lst, "--out", out)[0] == 0
    good = {p.name: p.read_bytes() for p in sorted(out.iterdir())}
    assert len(good) == 8  # 4 PNGs, 4 .npy
    (out / "plane_tbn_000.png").write_bytes(good["plane_tbn_000.png"][:120])  # cut after the header
    Image.new("RGB", (20, 10)).save(out / "plane_tbn_001.png")  # whole, but another --size
    (out / "p_002.npy").write_bytes(good["p_002.npy"][:-4])  # its PNG is whole, its float frame is not
    code, stdout, _ = run_cli(capsys, "batch", lst, "--out", out, "--resume")
    assert code == 0 and "3 frames written, 1 skipped" in stdout
    assert {p.name: p.read_bytes() for p in sorted(out.iterdir())} == good


def test_frame_complete_reads_headers_and_chunks(tmp_path):
    from polarbump_gl.cli.batch.resume import frame_complete

    Image.new("RGB", (48, 36), (10, 20, 30)).save(tmp_path / "f.png")
    np.save(tmp_path / "f.npy", np.zeros((36, 48, 3), np.float32))
    assert frame_complete(tmp_path / "f.png", tmp_path / "f.npy", (48, 36))
    assert not frame_complete(tmp_path / "f.png", None, (36, 48))  # w and h swapped
    assert not frame_complete(tmp_path / "missing.png", None, (48, 36))
    np.save(tmp_path / "g.npy", np.zeros((36, 48, 3), np.float64))
    assert not frame_complete(tmp_path / "f.png", tmp_path / "g.npy", (48, 36))  # not the float32 frame
    data = bytearray((tmp_path / "f.png").read_bytes())
    data[-20] ^= 0xFF  # one flipped bit in the IDAT data: its CRC no longer matches
    (tmp_path / "h.png").write_bytes(bytes(data))
    assert not frame_complete(tmp_path / "h.png", None, (48, 36))
    Image.new("L", (48, 36)).save(tmp_path / "grey.png")
    assert not frame_complete(tmp_path / "grey.png", None, (48, 36))  # batch frames are RGB


def test_worker_warnings_are_said_once_with_the_prefix(tmp_path):
    """--jobs 2: both workers build the item's scene and each meets the missing MTL; the driver
    says the warning once, as `render.py batch: warning: ...`, as the render command would."""
    write_obj(tmp_path / "m.obj", [plane(2.0, 2)], "missing.mtl", "mat")  # no missing.mtl written
    lst = _write_list(tmp_path, [{"mesh": "m.obj", "method": "tbn", "size": "32x24", "turntable": 6}])
    cmd = [sys.executable, "render.py", "batch", str(lst), "--out", str(tmp_path / "o"), "--jobs", "2"]
    proc = subprocess.run(cmd, cwd=Path(__file__).parents[1], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    lines = [ln for ln in proc.stderr.splitlines() if "material library" in ln]
    mtl = tmp_path / "missing.mtl"
    assert lines == [
        f"render.py batch: warning: {tmp_path / 'm.obj'}: material library {mtl} not found; rendering without it"
    ]
    warnings = [ln for ln in proc.stderr.splitlines() if "warning" in ln]
    assert len(warnings) == len(set(warnings)) and all(w.startswith("render.py batch: warning: ") for w in warnings)


def test_captured_warnings_and_the_scene_cache():
    """The two pieces both engines share: what a worker would have printed is kept for the
    driver (log warnings and Python warnings, not NumPy's RuntimeWarnings, and nothing after
    the block); a scene is built once, two are held, and a failure is held as well."""
    import logging
    import warnings

    from polarbump_gl.cli.batch.core import SceneCache, captured_warnings

    with captured_warnings() as said:
        logging.getLogger("polarbump_gl.formats.obj.mtl").warning("m.obj: texture %s not found", "a.png")
        warnings.warn("truncated file", UserWarning, stacklevel=1)
        warnings.warn("overflow", RuntimeWarning, stacklevel=1)
    assert said == ["m.obj: texture a.png not found", "truncated file"]
    builds = []
    cache = SceneCache(keep=2)

    def build(k):
        builds.append(k)
        if k == 3:
            raise ValueError("bad item")
        return f"scene {k}"

    assert [cache.get(k, lambda k=k: build(k)) for k in (1, 1, 2, 1)] == ["scene 1", "scene 1", "scene 2", "scene 1"]
    assert builds == [1, 2]  # 1 and 2 held
    for _ in range(2):
        with pytest.raises(ValueError, match="bad item"):
            cache.get(3, lambda: build(3))
    assert builds == [1, 2, 3]  # the failure held too (1 dropped for it)
    assert cache.get(1, lambda: build(1)) == "scene 1" and builds == [1, 2, 3, 1]
